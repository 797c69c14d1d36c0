// Reading the `simulation` block (docs/commands/simulate.md).
#pragma once

#include "sting/io/json_reader.h"
#include "sting/model/problem.h"

namespace sting {

inline constexpr double kMaxOutputSamples = 2e6;

SimulationSettings ReadSimulation(const JsonNode& node, const Problem& problem);

}  // namespace sting

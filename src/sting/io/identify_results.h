// Results of `sting identify` (docs/commands/identify.md): the JSON
// result, the readable table, the problem file with the fitted constants
// and the plots of measured against fitted traces.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sting/identify/identify.h"
#include "sting/io/plot.h"
#include "sting/model/problem.h"

namespace sting {

// The quantity kind of a parameter's value (offsets: their signal's).
QuantityKind ParameterQuantity(const IdentifySettings& settings, std::size_t index);

// The source problem's JSON with the fitted constants put in: the damping
// into /simulation/damping, a stiffness scale as E overrides of the
// sections' materials in materials.define, joint springs into their joints
// (all in the file's units); relative paths re-expressed from the target's
// folder. Time shifts and offsets describe the traces and are not written.
nlohmann::json FittedProblemJson(const nlohmann::json& source, const Problem& problem,
                                 const IdentifyResult& result, const std::string& source_file,
                                 const std::string& target_file);

nlohmann::json IdentifyJson(const Problem& problem, const IdentifyResult& result);
std::string IdentifyTable(const Problem& problem, const IdentifyResult& result);
// Per run and signal: measured and fitted against time, and the residual.
std::vector<PlotOutcome> PlotIdentify(const std::string& directory, const Problem& problem,
                                      const IdentifyResult& result);

}  // namespace sting

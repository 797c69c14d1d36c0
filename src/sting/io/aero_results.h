// Results of `sting divergence` and `sting trim` in the problem file's unit
// system (docs/commands/divergence.md and "sting trim").
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sting/aero/static_aeroelastic.h"
#include "sting/beam/lumping.h"

namespace sting {

nlohmann::json DivergenceJson(const Problem& problem, const std::vector<Lump>& lumps,
                              const AeroSystem& system, const DivergenceResult& d);
std::string DivergenceTable(const Problem& problem, const std::vector<Lump>& lumps,
                            const AeroSystem& system, const DivergenceResult& d);

nlohmann::json TrimJson(const Problem& problem, const BeamModel& model,
                        const std::vector<Lump>& lumps, const AeroSystem& system,
                        const TrimResult& t, const DivergenceResult& d);
std::string TrimTable(const Problem& problem, const BeamModel& model,
                      const std::vector<Lump>& lumps, const AeroSystem& system,
                      const TrimResult& t, const DivergenceResult& d);
std::string TrimCsv(const Problem& problem, const std::vector<Lump>& lumps,
                    const TrimResult& t);

}  // namespace sting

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
// `sting divergence --csv`, `--plot DIR`: the divergent shape of `json`
// (DivergenceJson), a row per lump: lump, x, z, theta_deg; its plot of z and
// theta along the sting. Empty CSV rows and no plot when it does not diverge.
std::string DivergenceCsv(const Problem& problem, const nlohmann::json& json);
std::vector<PlotOutcome> PlotDivergence(const std::string& directory, const Problem& problem,
                                        const nlohmann::json& json);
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

// Results of `sting simulate` in the problem file's unit system (docs/commands/simulate.md):
// the JSON summary, the CSV time history and the plots.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "sting/dynamics/transient.h"
#include "sting/io/plot.h"

namespace sting {

nlohmann::json SimulateJson(const Problem& problem, const BeamModel& model,
                            const TransientModel& system, const SimulationSettings& settings,
                            const TransientResult& r);
std::string SimulateTable(const Problem& problem, const BeamModel& model,
                          const TransientModel& system, const SimulationSettings& settings,
                          const TransientResult& r);
// Header row, then one row per output time: t, theta_1_deg, z_1,
// alpha_T_1_deg, alpha_plunge_1_deg, z_nose, root_moment, max_stress, then
// z_i, theta_i_deg for every lump.
std::string SimulateCsv(const Problem& problem, const TransientResult& r);
// theta_1 and z_1 against time with the window's mean and envelope.
std::vector<PlotOutcome> PlotSimulation(const std::string& directory, const Problem& problem,
                                        const TransientResult& r);

}  // namespace sting

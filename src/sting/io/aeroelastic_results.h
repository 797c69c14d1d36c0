// Results of `sting aeroelastic` in the problem file's unit system (docs/commands/aeroelastic.md):
// JSON, the readable table, the CSV and the V-g plots.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sting/dynamics/aeroelastic.h"
#include "sting/io/plot.h"

namespace sting {

// What the command chose and why, printed and written beside the numbers.
struct AeroelasticContext {
  int lumps = 0;
  double q_max_Pa = 0.0;
  std::string flow_source;  // where V and alpha_p came from
  double flow_time_s = 0.0;
  std::string structural_damping;  // "none", "rayleigh", "modal", "rayleigh + modal"
  // The divergence root's check under refinement (DivergenceRefinement's
  // status) and, where the lumped root did not converge, why none is given.
  std::string divergence_check;
  std::string divergence_note;
};

nlohmann::json AeroelasticJson(const Problem& problem, const AeroelasticContext& c,
                               const AeroelasticResult& r);
std::string AeroelasticTable(const Problem& problem, const AeroelasticContext& c,
                             const AeroelasticResult& r);
// One row per pressure: q, then per mode frequency, undamped frequency,
// damping ratio, real part (units in the header); empty cells where undefined.
std::string AeroelasticCsv(const Problem& problem, const AeroelasticResult& r);
// Frequency, frequency over its q = 0 value and damping ratio against q
// (the V-g diagram), one line per mode, with q_max and q_D marked.
std::vector<PlotOutcome> PlotAeroelastic(const std::string& directory, const Problem& problem,
                                         const AeroelasticResult& r, double q_max_Pa);

}  // namespace sting

#include "sting/model/analysis.h"

#include <iterator>
#include <stdexcept>

namespace sting {

std::string ToString(BeamTheory theory) { return NameOf(kBeamTheoryNames, theory, "rayleigh"); }

BeamTheory BeamTheoryFromString(const std::string& text) {
  if (const auto theory = FromName(kBeamTheoryNames, text)) return *theory;
  throw std::invalid_argument("unknown beam theory '" + text +
                              "' (valid: euler-bernoulli, rayleigh, timoshenko)");
}

std::optional<Analysis> AnalysisFromName(const std::string& name) {
  for (std::size_t i = 0; i < std::size(kAnalysisNames); ++i)
    if (name == kAnalysisNames[i]) return static_cast<Analysis>(i);
  return std::nullopt;
}

const char* ToString(Analysis a) { return kAnalysisNames[static_cast<int>(a)]; }

const std::vector<std::string>& ResponseKeys(Analysis a) {
  // Kept equal to the builders' keys by tests/study/study_test.cc.
  static const std::vector<std::string> keys[] = {
      // static: top level, then the first load case
      {"load_cases", "rayleigh", "sting", "units", "failure_probability", "max_stress",
       "min_margin", "name", "stations", "tip"},
      // modes
      {"count", "lumped", "lumped_translational", "reference", "rayleigh", "units"},
      // divergence: top level, then "divergence"
      {"divergence", "lumps", "sting_loads", "units", "alpha_p_deg", "complex_real_part",
       "diverges", "eigenproblem_size", "lambda", "margin", "q_divergence", "q_max",
       "q_nonconservative", "refinement", "residual", "shape"},
      // trim: top level, then "trim"
      {"trim", "units", "alpha_T_deg", "alpha_p_deg", "alpha_p_iterations", "bodies",
       "complex_real_part", "failure_probability", "iterations", "lambda", "lumps", "max_stress", "min_margin",
       "model_lump", "q", "q_divergence", "residual", "root_moment", "stability",
       "stations", "sting_loads", "theta_1_deg", "z_1"},
      // simulate: top level, then "summary"
      {"lumps", "simulation", "summary", "units", "alpha_plunge_1_peak_deg", "diverged",
       "failure_probability", "max_stress", "message", "min_margin", "theta_1", "z_1"},
      // optimize
      {"active_constraints", "candidates", "constraints", "design", "evaluations", "feasible",
       "history", "interrupted", "materials", "max_violation", "message", "method",
       "objective", "objective_terms", "responses", "seconds", "solver", "solver_success",
       "status", "units", "variables", "winner"},
  };
  return keys[static_cast<int>(a)];
}

}  // namespace sting

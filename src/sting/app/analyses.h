// The analyses of the single commands, each from a validated Problem to the
// JSON that the command writes with --json, with the command's default
// options (RunAnalysis, for `sting study`'s cases), and the pieces the
// commands share with it: the aeroelastic context, the modes report, the
// trim with its divergence, the optimisation with its re-check, the load
// cases of `static`. A study's response is therefore what the single
// command prints for the same problem (tests/cli/study_cli_test.cc).
#pragma once

#include <Eigen/Dense>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "sting/aero/aero_system.h"
#include "sting/aero/static_aeroelastic.h"
#include "sting/beam/beam_model.h"
#include "sting/beam/influence.h"
#include "sting/beam/lumping.h"
#include "sting/io/modes_results.h"
#include "sting/io/optimize_results.h"
#include "sting/model/analysis.h"
#include "sting/model/problem.h"
#include "sting/optimize/optimizer.h"

namespace sting {

// A problem with its lumped aeroelastic system.
struct AeroContext {
  Problem problem;
  std::unique_ptr<BeamModel> model;
  std::vector<Lump> lumps;
  InfluenceResult influence;
  AeroSystem system;
};
// Builds the system; a problem without an `aerodynamics` block with a body
// is bad input for `command`.
AeroContext BuildAeroContext(Problem problem, const std::string& command);

// The problem's load cases, or its self-weight alone when it has none.
std::vector<LoadCase> LoadCasesOrSelfWeight(const Problem& problem);

ModesReport ComputeModes(const Problem& problem, const BeamModel& model,
                         const ModesSettings& settings);

// The trim with the divergence pressure beside it, linearised at the trim's
// alpha_p (unknown, q_divergence NaN, where that solve fails). A failed trim
// throws NumericalError naming the pressure and the divergence.
struct TrimReport {
  TrimResult trim;
  DivergenceResult divergence;
};
TrimReport SolveTrimReport(const AeroContext& c, const TrimRequest& request);
// The command's default request: q_max, alpha_p(0), no self-weight.
TrimRequest DefaultTrimRequest(const Problem& problem);

// The optimisation with its exact re-check: the winning design written as a
// problem (paths relative to `target_file`), read back and analysed again.
// Throws InterruptedError when interrupted before any design was analysed,
// NumericalError when the design does not read back or re-check.
struct OptimizeOutcome {
  OptimizeResult result;
  Problem design;
  nlohmann::json design_json;
  Recheck recheck;
  nlohmann::json json;  // OptimizeJson
};
OptimizeOutcome RunOptimization(const nlohmann::json& source, const Problem& problem,
                                const std::string& target_file);

// One analysis of a problem with the command's default options: the JSON of
// the command, or the reason it fails (what the command reports with exit 1:
// a reference that did not converge, a diverging transient, a failed trim).
// Bad input throws InputError; a numerical failure gives `failure`.
struct AnalysisOutcome {
  nlohmann::json json;
  std::string failure;  // empty when the analysis succeeded
};
AnalysisOutcome RunAnalysis(Analysis a, const Problem& problem, const nlohmann::json& source,
                            const AnalysisSettings& settings);

}  // namespace sting

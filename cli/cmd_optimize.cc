// sting optimize PROBLEM: size the sting of the problem's `optimize` block
// (radii, lengths, materials) with NLopt or Ipopt, re-check the optimal
// design exactly from its written form, and report it. Exit 1 when no
// candidate satisfies every constraint (the message names the violated
// ones; the results are still written).
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cstdio>
#include <memory>

#include "common.h"
#include "sting/core/errors.h"
#include "sting/io/json_reader.h"
#include "sting/io/optimize_reader.h"
#include "sting/io/optimize_results.h"
#include "sting/io/problem_reader.h"
#include "sting/io/results.h"
#include "sting/optimize/optimizer.h"

namespace sting::cli {
namespace {


struct OptimizeCommandOptions : CommonOptions, ProgressOptions {
  std::string out_problem, library, algorithm;
  int starts = -1, jobs = -1, max_evaluations = -1;
  bool gradient_check = false;
};

int RunOptimize(const OptimizeCommandOptions& options) {
  nlohmann::json source;
  Problem problem =
      ReadProblemChecked(options, options.Outputs({{"--out-problem", options.out_problem}}), &source);
  if (!problem.optimize)
    throw InputError(problem.file, "/optimize",
                     "`sting optimize` needs an optimize block (see docs/commands/optimize.md)");
  OptimizerSettings& s = problem.optimize->solver;
  if (!options.library.empty()) {
    if (options.library == "nlopt")
      s.library = OptimizerLibrary::kNlopt;
    else if (options.library == "ipopt")
      s.library = OptimizerLibrary::kIpopt;
    else
      throw InputError("", "--library", fmt::format("unknown library '{}' (nlopt, ipopt)", EchoInput(options.library)));
  }
  if (!options.algorithm.empty()) {
    if (std::none_of(std::begin(kNloptAlgorithms), std::end(kNloptAlgorithms),
                     [&](const char* k) { return options.algorithm == k; }))
      throw InputError("", "--algorithm",
                       fmt::format("unknown NLopt algorithm '{}' ({})", options.algorithm,
                                   fmt::join(kNloptAlgorithms, ", ")));
    if ((options.algorithm == "LD_MMA" || options.algorithm == "LD_CCSAQ") &&
        problem.optimize->constraints.total_length_m)
      throw InputError("", "--algorithm",
                       fmt::format("{} takes no equality constraint (total_length)", options.algorithm));
    s.algorithm = options.algorithm;
    if (options.library.empty()) s.library = OptimizerLibrary::kNlopt;
  }
  // Ipopt's module missing is said before any analysis, naming where Ipopt
  // was asked for.
  if (std::string why; s.library == OptimizerLibrary::kIpopt && !IpoptAvailable(&why)) {
    if (options.library == "ipopt") throw InputError("", "--library", why);
    throw InputError(problem.file, "/optimize/solver/library", why);
  }
  if (options.starts > 0) s.multistart = options.starts - 1;
  if (options.jobs >= 0) s.threads = options.jobs;
  if (options.max_evaluations > 0) s.max_evaluations = options.max_evaluations;
  if (options.gradient_check) s.gradient_check = true;

  // The design as written: relative paths from the folder it goes to.
  const std::string target =
      options.out_problem.empty() || options.out_problem == "-" ? problem.file : options.out_problem;
  OptimizeOutcome outcome;
  {
    // Ctrl-C stops the solves and keeps what they found.
    const InterruptScope interrupt;
    const auto progress = options.Open("optimize");
    try {
      outcome = RunOptimization(source, problem, target);
    } catch (const InterruptedError&) {
      throw NumericalError("interrupted before any design was analysed: nothing written");
    }
  }
  const OptimizeResult& result = outcome.result;
  const CandidateResult& w = result.candidates[static_cast<std::size_t>(result.winner)];
  const Problem& design = outcome.design;
  const nlohmann::json& design_json = outcome.design_json;
  const Recheck& recheck = outcome.recheck;
  const nlohmann::json& json = outcome.json;
  CheckFinite(json, "optimize", problem);
  Report(options.json, json, problem.source_sha256)
      .File(options.out_problem, [&] { return design_json.dump(2) + "\n"; })
      .Quiet(options.quiet)
      .Write([&] { return OptimizeTable(problem, result, recheck); });
  if (!options.plot.empty())
    for (const PlotOutcome& p : PlotOptimum(options.plot, design))
      if (!p.message.empty()) PrintMessage(fmt::format("note: {}", p.message));
  if (result.interrupted) {
    return Fail(Failure::kInterrupted,
                fmt::format("the results so far are written ({} of {} material assignments "
                            "finished; the best design {})",
                            std::count_if(result.candidates.begin(), result.candidates.end(),
                                          [](const CandidateResult& c) { return !c.interrupted; }),
                            result.candidates.size(),
                            recheck.feasible ? "is feasible" : "is not feasible"));
  }
  if (!recheck.feasible) {
    return Fail(Failure::kCheck, json["message"].get<std::string>());
  }
  if (!w.solver_success) {
    return Fail(Failure::kNumerical,
                fmt::format("the solver did not converge on the winning assignment ({}); "
                            "the design written is feasible but not shown optimal",
                            w.status));
  }
  return 0;
}

}  // namespace

void SetupOptimize(CLI::App& app, Runner* runner) {
  auto [sub, options] = AddCommand(app, runner, "optimize", &RunOptimize);
  sub->add_option("--out-problem", options->out_problem,
                  "Write the optimal design as a problem file to FILE ('-': stdout)");
  AddPlot(sub, options, "Write the radius profile and stress plots (CSV, PNG, SVG) into DIR");
  sub->add_option("--library", options->library, "nlopt or ipopt (overrides solver.library)");
  sub->add_option("--algorithm", options->algorithm,
                  "NLopt algorithm: LD_SLSQP, LD_MMA, LD_CCSAQ, LN_COBYLA, GN_ISRES");
  CLI::Option* starts = sub->add_option("--starts", options->starts,
                  "Starting points per material assignment: the design's own and N - 1 random (overrides "
                  "solver.multistart + 1)")
      ->type_name("N")
      ->check(CLI::Range(1, 1001));
  AddDeprecated<int>(sub, "--multistart", "--starts N + 1", starts, [options = options](const int& n) {
    if (n < 0 || n > 1000) throw InputError("", "--multistart", fmt::format("{} is not in [0, 1000]", n));
    options->starts = n + 1;
  });
  AddJobs(sub, &options->jobs, "Material assignments solved");
  AddProgress(sub, options, "Evaluations, objective and worst violation");
  sub->add_option("--max-evaluations", options->max_evaluations,
                  "NLopt evaluations (Ipopt iterations) per start")
      ->check(CLI::Range(1, 10000000));
  sub->add_flag("--gradient-check", options->gradient_check,
                "Compare the finite-difference gradients with a fourth-order stencil first");
}

}  // namespace sting::cli

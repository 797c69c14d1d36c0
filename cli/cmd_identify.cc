// sting identify PROBLEM: fit the damping and stiffness constants of the
// problem's `identify` block to its measured traces, calibration points and
// frequencies; report them with their uncertainty, the identifiability
// warnings and the damping laws compared; write the problem with the fitted
// constants. Exit 1 when the fit did not converge or was interrupted (the
// results so far are still written).
#include <fmt/format.h>

#include <filesystem>
#include <memory>

#include "common.h"
#include "sting/core/errors.h"
#include "sting/identify/identify.h"
#include "sting/io/identify_results.h"
#include "sting/io/json_reader.h"
#include "sting/io/problem_reader.h"
#include "sting/io/results.h"

namespace sting::cli {
namespace {


struct IdentifyCommandOptions : CommonOptions, ProgressOptions {
  std::string out_problem;
  std::vector<std::string> traces;
  int starts = -1, jobs = -1;
};

int RunIdentify(const IdentifyCommandOptions& options) {
  std::string sha256;
  nlohmann::json source = ReadJsonFile(options.problem, &sha256);
  if (!options.traces.empty()) {
    // Each --trace replaces the file of the next run (paths from here).
    const nlohmann::json* runs = nullptr;
    if (source.is_object() && source.contains("identify") && source["identify"].is_object() &&
        source["identify"].contains("runs") && source["identify"]["runs"].is_array())
      runs = &source["identify"]["runs"];
    const std::size_t have = runs ? runs->size() : 0;
    if (options.traces.size() > have)
      throw InputError("", "--trace",
                       fmt::format("{} traces given for {} runs in {}", options.traces.size(), have,
                                   options.problem));
    for (std::size_t i = 0; i < options.traces.size(); ++i)
      source["identify"]["runs"][i]["file"] = std::filesystem::absolute(options.traces[i]).string();
  }
  Problem problem = ReadProblem(source, options.problem);
  problem.source_sha256 = sha256;
  ApplyUnits(options.units, &problem);
  // Before the fit: an output it could not write would lose it.
  CheckOutputs(options.Outputs({{"--out-problem", options.out_problem}}), ProblemInputs(source, options.problem));
  if (!problem.identify)
    throw InputError(problem.file, "/identify",
                     "`sting identify` needs an identify block (see docs/commands/identify.md)");
  if (options.starts > 0) problem.identify->starts = options.starts;
  if (options.jobs >= 0) problem.identify->threads = options.jobs;

  IdentifyResult result;
  {
    const InterruptScope interrupt;
    const auto progress = options.Open("identify");
    try {
      result = Identify(problem);
    } catch (const InterruptedError&) {
      throw NumericalError("interrupted before any start of the fit finished: nothing written");
    }
  }

  const std::string target =
      options.out_problem.empty() || options.out_problem == "-" ? problem.file : options.out_problem;
  const nlohmann::json fitted = FittedProblemJson(source, problem, result, problem.file, target);
  try {
    (void)ReadProblem(fitted, target);
  } catch (const InputError& e) {
    throw NumericalError(fmt::format("the fitted problem does not read back as a valid problem: {}", e.what()));
  }
  const nlohmann::json json = IdentifyJson(problem, result);
  CheckFinite(json, "identify", problem);
  Report(options.json, json, problem.source_sha256)
      .File(options.out_problem, [&] { return fitted.dump(2) + "\n"; })
      .Quiet(options.quiet)
      .Write([&] { return IdentifyTable(problem, result); });
  if (!options.plot.empty())
    for (const PlotOutcome& p : PlotIdentify(options.plot, problem, result))
      if (!p.message.empty()) PrintMessage(fmt::format("note: {}", p.message));
  for (const std::string& w : result.warnings) PrintMessage(fmt::format("warning: {}", w));
  if (result.interrupted) {
    return Fail(Failure::kInterrupted, "the best fit so far is written");
  }
  if (!result.converged) {
    return Fail(
        Failure::kNumerical,
        fmt::format("the fit did not converge ({}); the best point is written", result.status));
  }
  return 0;
}

}  // namespace

void SetupIdentify(CLI::App& app, Runner* runner) {
  auto [sub, options] = AddCommand(app, runner, "identify", &RunIdentify);
  sub->add_option("--trace", options->traces,
                  "CSV trace replacing the file of run 1, 2, ... in order (repeat the option)");
  sub->add_option("--out-problem", options->out_problem,
                  "Write the problem with the fitted constants to FILE ('-': stdout)");
  AddPlot(sub, options, "Write measured against fitted traces and the residuals (CSV, PNG, SVG) into DIR");
  sub->add_option("--starts", options->starts, "Starting points of the fit (overrides fit.starts)")
      ->type_name("N")
      ->check(CLI::Range(1, 1000));
  AddJobs(sub, &options->jobs, "Starts");
  AddProgress(sub, options, "Starts, evaluations and residual");
}

}  // namespace sting::cli

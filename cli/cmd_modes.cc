// sting modes PROBLEM: natural frequencies and mode shapes three ways (the
// lumped 2n-DOF model, the report's Eq. 11 translational form and a converged
// finite-element reference), their errors, and Rayleigh's estimate.
#include <fmt/format.h>

#include <cstdio>
#include <memory>

#include "common.h"
#include "sting/beam/beam_model.h"
#include "sting/beam/lumping.h"
#include "sting/core/errors.h"
#include "sting/io/modes_results.h"
#include "sting/io/problem_reader.h"
#include "sting/io/results.h"

namespace sting::cli {
namespace {

struct ModesCommandOptions : CommonOptions {
  int count = 6;
  std::string theory = "rayleigh";
  double tolerance = 1e-6;
};

int RunModes(const ModesCommandOptions& options) {
  // Higher modes need meshes where round-off in K exceeds 1e-6 (fem.h).
  if (options.count < 1 || options.count > 12)
    throw InputError("", "--count", fmt::format("{} is out of range [1, 12]", options.count));
  // Round-off limits the reference near 1e-7 relative (fem.h).
  if (!(options.tolerance >= 1e-7 && options.tolerance <= 1e-2))
    throw InputError("", "--tolerance", fmt::format("{} is out of range [1e-7, 1e-2]", options.tolerance));
  BeamTheory theory;
  try {
    theory = BeamTheoryFromString(options.theory);
  } catch (const std::invalid_argument& e) {
    throw InputError("", "--theory", e.what());
  }
  const Problem problem = ReadProblemChecked(options, options.Outputs());
  const BeamModel model(problem);
  ModesSettings settings;
  settings.count = options.count;
  settings.tolerance = options.tolerance;
  settings.theory = theory;
  const ModesReport report = ComputeModes(problem, model, settings);
  const nlohmann::json json = ModesJson(problem, report);
  CheckFinite(json, "modes", problem);
  Report(options.json, json, problem.source_sha256)
      .File(options.csv, [&] { return ModesCsv(problem, report); })
      .Write([&] { return ModesTable(problem, report); });
  if (!options.plot.empty()) {
    const PlotOutcome plot = PlotModeShapes(options.plot, problem, report);
    if (!plot.message.empty()) PrintMessage(fmt::format("note: {}", plot.message));
  }
  if (report.shear && !report.shear->converged)
    PrintMessage(fmt::format("note: the Timoshenko shear estimate did not converge to {:.0e} (last change {:.2e})",
               options.tolerance, report.shear->relative_change));
  if (!report.reference.converged) {
    return Fail(Failure::kNumerical,
                fmt::format("the finite-element reference did not converge to {:.0e} "
                            "(last change {:.2e} at {} elements)",
                            options.tolerance, report.reference.relative_change,
                            report.reference.solution.elements));
  }
  return 0;
}

}  // namespace

void SetupModes(CLI::App& app, Runner* runner) {
  auto [sub, options] = AddCommand(app, runner, "modes", &RunModes);
  AddCsv(sub, options, "the mode table");
  AddPlot(sub, options, "Write mode-shape plots (CSV, PNG, SVG) into DIR");
  sub->add_option("--count", options->count, "Number of modes (1 to 12, default 6)");
  sub->add_option("--theory", options->theory,
                  "Reference beam theory: rayleigh (bending + rotary inertia, default), "
                  "euler-bernoulli or timoshenko (with shear deformation)");
  sub->add_option("--tolerance", options->tolerance,
                  "Reference convergence: relative change of every frequency (default 1e-6)");
}

}  // namespace sting::cli

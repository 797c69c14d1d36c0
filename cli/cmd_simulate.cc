// sting simulate PROBLEM: the transient motion of the sting and model (the
// report's SMD2NDOF) over the problem's `simulation` block: summary table,
// --json summary, --csv time history, --plot theta_1 and z_1. Exit 1 when the
// sting diverges (the results up to that time are still written).
#include <fmt/format.h>

#include <numbers>

#include <cmath>
#include <cstdio>
#include <memory>

#include "common.h"
#include "sting/core/errors.h"
#include "sting/dynamics/transient.h"
#include "sting/io/problem_reader.h"
#include "sting/io/results.h"
#include "sting/io/transient_results.h"

namespace sting::cli {
namespace {

struct SimulateCommandOptions : CommonOptions, ProgressOptions {
  std::string t_end, integrator, tolerance, alpha_p;
};

int RunSimulate(const SimulateCommandOptions& options) {
  // Ctrl-C from the Python module stops the run at once (the program's own
  // Ctrl-C ends the process: a transient keeps nothing).
  const InterruptibleScope interruptible;
  Problem problem = ReadProblemChecked(options, options.Outputs());
  if (!options.alpha_p.empty()) {
    if (!problem.aerodynamics)
      throw InputError(problem.file, "/aerodynamics", "--alpha-p needs an aerodynamics block");
    const double a =
        ParseOptionQuantity(options.alpha_p, QuantityKind::kAngle, problem.units, "--alpha-p");
    if (!(std::fabs(a) < 1.5707963267948966))
      throw InputError("", "--alpha-p", fmt::format("'{}' is not between -90 and 90 deg", EchoInput(options.alpha_p)));
    problem.aerodynamics->flow.alpha_p = TimeHistory::Constant(a);
  }
  if (!problem.simulation && options.t_end.empty())
    throw InputError(problem.file, "/simulation",
                     "`sting simulate` needs a simulation block (or --t-end)");
  SimulationSettings settings = problem.simulation.value_or(SimulationSettings{});
  if (!options.t_end.empty()) {
    settings.t_end_s = ParseOptionQuantity(options.t_end, QuantityKind::kTime, problem.units, "--t-end");
    if (!(settings.t_end_s > settings.t_start_s))
      throw InputError("", "--t-end", "the run must end after it starts");
    if ((settings.t_end_s - settings.t_start_s) * settings.output_rate_Hz > 2e6)
      throw InputError("", "--t-end", "more than 2e6 output samples");
    if (settings.window_s && settings.window_s->second > settings.t_end_s)
      settings.window_s.reset();
  }
  if (!options.integrator.empty()) {
    if (options.integrator == "dopri5")
      settings.integrator = SimulationSettings::Integrator::kDopri5;
    else if (options.integrator == "rk4")
      settings.integrator = SimulationSettings::Integrator::kRk4;
    else
      throw InputError("", "--integrator",
                       fmt::format("unknown integrator '{}' (dopri5, rk4)", EchoInput(options.integrator)));
  }
  if (!options.tolerance.empty()) {
    char* end = nullptr;
    settings.tolerance = std::strtod(options.tolerance.c_str(), &end);
    if (*end != '\0' || !(settings.tolerance >= 1e-13 && settings.tolerance <= 1e-2))
      throw InputError("", "--tolerance", fmt::format("'{}' is not in [1e-13, 1e-2]", EchoInput(options.tolerance)));
  }
  const BeamModel model(problem);
  const TransientModel system(problem, model, settings);
  TransientResult r;
  {
    const auto progress = options.Open("simulate");
    r = system.Simulate();
  }
  const nlohmann::json json = SimulateJson(problem, model, system, settings, r);
  CheckFinite(json, "simulate", problem);
  Report(options.json, json, problem.source_sha256)
      .File(options.csv, [&] { return SimulateCsv(problem, r); })
      .Quiet(options.quiet)
      .Write([&] { return SimulateTable(problem, model, system, settings, r); });
  if (!options.plot.empty())
    for (const PlotOutcome& p : PlotSimulation(options.plot, problem, r))
      if (!p.message.empty()) PrintMessage(fmt::format("note: {}", p.message));
  // A full model whose explicit steps the top lumped mode holds: the
  // stability bound of dopri5, 3.5 / omega, sets the step count within a
  // factor 5 (the low modes alone would take far fewer steps), and a modal
  // reduction would drop that mode.
  const bool reduced = settings.modal_cutoff_Hz > 0 || settings.modal_count > 0;
  if (!reduced && settings.integrator == SimulationSettings::Integrator::kDopri5 && r.steps > 100000) {
    const double f = system.highest_frequency_hz();
    const double least = (settings.t_end_s - settings.t_start_s) * 2.0 * std::numbers::pi * f / 3.5;
    if (static_cast<double>(r.steps) < 5.0 * least)
      PrintMessage(fmt::format(
          "note: the highest lumped mode ({:.4g} Hz) held the step ({} steps, at least {:.3g} for "
          "it): a modal reduction keeps the modes below a frequency and runs in far fewer steps, e.g. "
          "simulation.reduction {{\"cutoff\": \"{:.0f} Hz\"}}, 50 times the first mode "
          "(docs/commands/simulate.md)",
          f, r.steps, least, 50.0 * system.lowest_frequency_hz()));
  }
  if (r.diverged) {
    return Fail(Failure::kCheck, r.message);
  }
  return 0;
}

}  // namespace

void SetupSimulate(CLI::App& app, Runner* runner) {
  auto [sub, options] = AddCommand(app, runner, "simulate", &RunSimulate);
  AddCsv(sub, options, "the time history");
  AddPlot(sub, options, "Write theta_1 and z_1 plots (CSV, PNG, SVG) into DIR");
  sub->add_option("--t-end", options->t_end, "End of the run, s or with a unit (overrides simulation.t_end)")
      ->type_name("TIME");
  sub->add_option("--integrator", options->integrator, "dopri5 (default) or rk4")->type_name("NAME");
  sub->add_option("--alpha-p", options->alpha_p,
                  "A constant sting preset angle, deg or with a unit (replaces flow.alpha_p)")
      ->type_name("ANGLE");
  sub->add_option("--tolerance", options->tolerance, "Relative tolerance of dopri5, 1e-13 to 1e-2")
      ->type_name("NUMBER");
  AddProgress(sub, options, "Simulated time and steps");
}

}  // namespace sting::cli

// sting divergence PROBLEM: the lowest dynamic pressure q_D at which the
// lumped sting-model system has a non-trivial static equilibrium under its
// own aerodynamic loads (K x = q_D A x), the margin q_D / q_max - 1 and the
// divergent shape. With an axial force the root is checked under refinement
// of the stations (SolveDivergenceRefined): a root that does not converge is
// not reported as divergence. Exit 1 when the margin is negative
// (q_D < q_max).
#include <fmt/format.h>

#include <cstdio>
#include <memory>

#include "common.h"
#include "sting/aero/static_aeroelastic.h"
#include "sting/core/errors.h"
#include "sting/io/aero_results.h"
#include "sting/io/results.h"

namespace sting::cli {
namespace {

struct DivergenceCommandOptions : CommonOptions {
  std::string alpha_p;
  std::string q_max;
  bool full = false;
};

int RunDivergence(const DivergenceCommandOptions& options) {
  const auto c = LoadAeroContext(options, "divergence", options.Outputs());
  const Aerodynamics& aero = *c.problem.aerodynamics;
  double alpha_p = aero.flow.alpha_p.Value(0.0);
  if (!options.alpha_p.empty())
    alpha_p = ParseOptionQuantity(options.alpha_p, QuantityKind::kAngle, c.problem.units,
                                  "--alpha-p");
  double q_max = aero.q_max_Pa;
  if (!options.q_max.empty()) {
    q_max = ParseOptionQuantity(options.q_max, QuantityKind::kStress, c.problem.units, "--q-max");
    if (!(q_max > 0.0)) throw InputError("", "--q-max", "q_max must be positive");
  }
  const DivergenceResult d = SolveDivergenceRefined(c.problem, *c.model, c.lumps, c.system,
                                                    c.influence, alpha_p, q_max, options.full);
  const nlohmann::json json = DivergenceJson(c.problem, c.lumps, c.system, d);
  CheckFinite(json, "divergence", c.problem);
  Report(options.json, json, c.problem.source_sha256)
      .File(options.csv, [&] { return DivergenceCsv(c.problem, json); })
      .Write([&] { return DivergenceTable(c.problem, c.lumps, c.system, d); });
  if (!options.plot.empty())
    for (const PlotOutcome& p : PlotDivergence(options.plot, c.problem, json))
      if (!p.message.empty()) PrintMessage(fmt::format("note: {}", p.message));
  if (d.diverges && d.margin < 0.0) {
    return Fail(
        Failure::kCheck,
        fmt::format("the sting diverges at q = {:.6g} {}, below q_max",
                    UnitConverter{c.problem}(d.q_divergence_Pa, QuantityKind::kPressure),
                    UnitConverter{c.problem}.label(QuantityKind::kPressure)));
  }
  return 0;
}

}  // namespace

void SetupDivergence(CLI::App& app, Runner* runner) {
  auto [sub, options] = AddCommand(app, runner, "divergence", &RunDivergence);
  AddCsv(sub, options, "the divergent shape (a row per lump)");
  AddPlot(sub, options, "Write the divergent shape, z and theta along the sting (CSV, PNG, SVG) into DIR");
  sub->add_option("--alpha-p", options->alpha_p,
                  "Sting pitch to linearise about, deg or with a unit (default: alpha_p(0))");
  sub->add_option("--q-max", options->q_max,
                  "Largest dynamic pressure of the run, in the file's unit or with one "
                  "(default: aerodynamics.q_max or the largest q(t))");
  sub->add_flag("--full", options->full,
                "Solve the full 2n eigenproblem instead of its reduction to the loaded rotations");
}

}  // namespace sting::cli

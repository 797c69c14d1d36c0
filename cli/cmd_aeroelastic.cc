// sting aeroelastic PROBLEM: the frequencies and damping ratios of the
// lumped sting-model system linearised about its static trim at each dynamic
// pressure from 0 to q_max (and on to the divergence pressure), the
// divergence and flutter pressures, and the V-g plots. Exit 1 when the system
// is unstable at or below q_max (divergence or flutter).
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>

#include "common.h"
#include "sting/aero/static_aeroelastic.h"
#include "sting/core/errors.h"
#include "sting/dynamics/aeroelastic.h"
#include "sting/io/aeroelastic_results.h"
#include "sting/io/results.h"

namespace sting::cli {
namespace {

struct AeroelasticCommandOptions : CommonOptions {
  std::string q, q_max, alpha_p;
  int q_points = 41;
  int count = 4;
};

int RunAeroelastic(const AeroelasticCommandOptions& options) {
  if (options.q_points < 2 || options.q_points > 2001)
    throw InputError("", "--q-points",
                     fmt::format("{} is not between 2 and 2001", options.q_points));
  if (options.count < 1)
    throw InputError("", "--count", fmt::format("{} is not a positive count", options.count));
  const auto c = LoadAeroContext(options, "aeroelastic", options.Outputs());
  const Problem& problem = c.problem;
  const Aerodynamics& aero = *problem.aerodynamics;
  AeroelasticContext context;
  context.lumps = static_cast<int>(c.lumps.size());
  context.q_max_Pa = aero.q_max_Pa;
  if (!options.q_max.empty()) {
    context.q_max_Pa =
        ParseOptionQuantity(options.q_max, QuantityKind::kStress, problem.units, "--q-max");
    if (!(context.q_max_Pa > 0.0))
      throw InputError("", "--q-max", fmt::format("'{}' is not positive", options.q_max));
  }
  AeroelasticRequest request;
  const PeakFlow peak = FlowAtPeakQ(problem);
  request.V_mps = peak.V_mps;
  request.alpha_p_rad = peak.alpha_p_rad;
  context.flow_time_s = peak.t_s;
  context.flow_source = fmt::format("the flow history at t = {:.6g} s, where q(t) peaks", peak.t_s);
  if (!options.alpha_p.empty()) {
    request.alpha_p_rad =
        ParseOptionQuantity(options.alpha_p, QuantityKind::kAngle, problem.units, "--alpha-p");
    if (!(std::fabs(request.alpha_p_rad) < 0.5 * std::numbers::pi))
      throw InputError("", "--alpha-p",
                       fmt::format("'{}' is not between -90 and 90 deg", options.alpha_p));
    context.flow_source = fmt::format(
        "alpha_p from --alpha-p; V from the flow history at t = {:.6g} s, where q(t) peaks",
        peak.t_s);
  }
  request.settings = problem.simulation.value_or(SimulationSettings{});
  request.count = options.count;
  request.q_max_Pa = context.q_max_Pa;
  const DampingSettings& d = request.settings.damping;
  const bool rayleigh = d.rayleigh_mass != 0.0 || d.rayleigh_stiffness != 0.0;
  const bool modal = !d.modal_ratios.empty();
  context.structural_damping = rayleigh && modal ? "rayleigh + modal"
                               : rayleigh        ? "rayleigh"
                               : modal           ? "modal"
                                                 : "none";
  // The divergence pressure of `divergence` at this alpha_p sets the range:
  // the sweep runs to max(q_max, q_D), the root-crossing search to
  // max(q_max, 1.1 q_D) so that the crossing lies inside it.
  // With an axial force the lumped root is checked under refinement, as in
  // `divergence`: a root that does not converge is the lumping's, and the
  // eigenvalue crossing it gives is not reported either.
  const DivergenceResult div = SolveDivergenceRefined(problem, *c.model, c.lumps, c.system,
                                                      c.influence, request.alpha_p_rad,
                                                      context.q_max_Pa);
  context.divergence_check = ToString(div.refinement.status);
  const double q_D = div.diverges ? div.q_divergence_Pa : std::numeric_limits<double>::infinity();
  request.q_search_Pa = std::isfinite(q_D) ? std::max(context.q_max_Pa, 1.1 * q_D)
                                           : context.q_max_Pa;
  if (!options.q.empty()) {
    const double q = ParseOptionQuantity(options.q, QuantityKind::kStress, problem.units, "--q");
    if (!(q >= 0.0) || !std::isfinite(q))
      throw InputError("", "--q", fmt::format("'{}' is not a non-negative pressure", options.q));
    request.q_Pa = {q};
  } else {
    // N points from 0 to q_max, then on at the same spacing to q_D.
    const double dq = context.q_max_Pa / (options.q_points - 1);
    for (int k = 0; k < options.q_points; ++k) request.q_Pa.push_back(dq * k);
    if (std::isfinite(q_D) && q_D > context.q_max_Pa) {
      const int more = static_cast<int>(std::ceil((q_D - context.q_max_Pa) / dq - 1e-9));
      for (int k = 1; k < more; ++k) request.q_Pa.push_back(context.q_max_Pa + dq * k);
      request.q_Pa.push_back(q_D);
    }
  }
  AeroelasticResult r = SolveAeroelastic(problem, *c.model, c.system, c.influence.C, request);
  if (div.refinement.status == DivergenceRefinement::Status::kNotConverged &&
      std::isfinite(r.q_divergence_Pa)) {
    context.divergence_note = fmt::format(
        "the lumped system's real root at q = {:.6g} {} does not converge as the stations are "
        "refined (the lumping's, not the sting's: see `sting divergence`); no divergence is "
        "claimed",
        UnitConverter{problem}(r.q_divergence_Pa, QuantityKind::kPressure),
        UnitConverter{problem}.label(QuantityKind::kPressure));
    r.q_divergence_Pa = std::numeric_limits<double>::infinity();
  }
  const nlohmann::json json = AeroelasticJson(problem, context, r);
  Report(options.json, json, problem.source_sha256)
      .File(options.csv, [&] { return AeroelasticCsv(problem, r); })
      .Write([&] { return AeroelasticTable(problem, context, r); });
  if (!options.plot.empty())
    for (const PlotOutcome& p : PlotAeroelastic(options.plot, problem, r, context.q_max_Pa))
      if (!p.message.empty()) PrintMessage(fmt::format("note: {}", p.message));
  const UnitConverter q{problem};
  const std::string q_unit = q.label(QuantityKind::kPressure);
  if (r.q_divergence_Pa <= context.q_max_Pa) {
    return Fail(Failure::kCheck,
                fmt::format("a real root crosses zero (divergence) at q = {:.6g} {}, below q_max",
                            q(r.q_divergence_Pa, QuantityKind::kPressure), q_unit));
  }
  if (r.q_flutter_Pa <= context.q_max_Pa) {
    return Fail(Failure::kCheck,
                fmt::format("mode {} flutters (a complex pair's real part passes zero) "
                            "at q = {:.6g} {}, below q_max",
                            r.flutter_mode + 1, q(r.q_flutter_Pa, QuantityKind::kPressure), q_unit));
  }
  return 0;
}

}  // namespace

void SetupAeroelastic(CLI::App& app, Runner* runner) {
  auto [sub, options] = AddCommand(app, runner, "aeroelastic", &RunAeroelastic);
  AddCsv(sub, options, "the table");
  AddPlot(sub, options, "Write frequency and damping ratio against q (CSV, PNG, SVG) into DIR");
  auto* q = sub->add_option("--q", options->q,
                            "One dynamic pressure, in the file's unit or with one (instead of "
                            "the sweep)");
  auto* points = sub->add_option("--q-points", options->q_points,
                                 "Pressures of the sweep from 0 to q_max (default 41), continued at the same spacing "
                                 "to q_D when q_D > q_max");
  q->excludes(points);
  sub->add_option("--q-max", options->q_max,
                  "Largest dynamic pressure of the run, in the file's unit or with one "
                  "(default: aerodynamics.q_max or the largest q(t))");
  sub->add_option("--alpha-p", options->alpha_p,
                  "Sting pitch to trim at, deg or with a unit (default: alpha_p where q(t) peaks)");
  sub->add_option("--count", options->count, "Modes reported, lowest first (default 4)");
}

}  // namespace sting::cli

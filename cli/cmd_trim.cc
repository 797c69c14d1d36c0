// sting trim PROBLEM: the static aeroelastic equilibrium at a dynamic
// pressure and a sting pitch alpha_p, or the alpha_p that gives the model a
// target angle of attack alpha_T1 (report Section 3.1). Reports theta_1,
// z_1, alpha_T1, the loads and the largest stress with its margin. Exit 1
// when the stress exceeds the allowable somewhere.
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>

#include "common.h"
#include "sting/aero/static_aeroelastic.h"
#include "sting/core/errors.h"
#include "sting/io/aero_results.h"
#include "sting/io/results.h"

namespace sting::cli {
namespace {

struct TrimCommandOptions : CommonOptions {
  std::string alpha_p;
  std::string target, target_normal_force;
  std::string q;
  bool self_weight = false;
};

int RunTrim(const TrimCommandOptions& options) {
  if (static_cast<int>(!options.alpha_p.empty()) + static_cast<int>(!options.target.empty()) +
          static_cast<int>(!options.target_normal_force.empty()) > 1)
    throw InputError("", !options.target.empty() ? "--target-alpha" : "--target-normal-force",
                     "give one of --alpha-p, --target-alpha and --target-normal-force");
  const auto c =
      LoadAeroContext(options, "trim", options.Outputs());
  const UnitSystem units = c.problem.units;
  const Aerodynamics& aero = *c.problem.aerodynamics;
  TrimRequest request;
  request.self_weight = options.self_weight;
  request.q_inf_Pa = aero.q_max_Pa;
  if (!options.q.empty()) {
    request.q_inf_Pa = ParseOptionQuantity(options.q, QuantityKind::kStress, units, "--q");
    if (!(request.q_inf_Pa >= 0.0)) throw InputError("", "--q", "q must not be negative");
  }
  auto angle = [&](const std::string& text, const char* option) {
    const double a = ParseOptionQuantity(text, QuantityKind::kAngle, units, option);
    if (!(std::fabs(a) < 1.5707963267948966))
      throw InputError("", option, fmt::format("'{}' is not between -90 and 90 deg", EchoInput(text)));
    return a;
  };
  if (!options.target.empty()) {
    request.target_alpha_T_rad = angle(options.target, "--target-alpha");
  } else if (!options.target_normal_force.empty()) {
    // The model's force depends on alpha_T alone: the trim to the alpha_T
    // that gives it carries it.
    const double n = ParseOptionQuantity(options.target_normal_force, QuantityKind::kForce, units,
                                         "--target-normal-force");
    if (!(request.q_inf_Pa > 0.0))
      throw InputError("", "--target-normal-force", "a normal force needs a dynamic pressure above zero (--q)");
    try {
      request.target_alpha_T_rad = AlphaForNormalForce(aero.bodies.front(), request.q_inf_Pa, n, units);
    } catch (const NumericalError& e) {
      throw InputError("", "--target-normal-force", e.what());
    }
  } else if (!options.alpha_p.empty())
    request.alpha_p_rad = angle(options.alpha_p, "--alpha-p");
  else
    request.alpha_p_rad = aero.flow.alpha_p.Value(0.0);
  const TrimReport report = SolveTrimReport(c, request);
  const TrimResult& t = report.trim;
  const DivergenceResult& d = report.divergence;
  const nlohmann::json json = TrimJson(c.problem, *c.model, c.lumps, c.system, t, d);
  CheckFinite(json, "trim", c.problem);
  Report(options.json, json, c.problem.source_sha256)
      .File(options.csv, [&] { return TrimCsv(c.problem, c.lumps, t); })
      .Write([&] { return TrimTable(c.problem, *c.model, c.lumps, c.system, t, d); });
  if (t.structure.min_margin.margin < 0.0) {
    return Fail(Failure::kCheck, fmt::format("the stress exceeds the allowable (margin {:+.4f})",
                                             t.structure.min_margin.margin));
  }
  return 0;
}

}  // namespace

void SetupTrim(CLI::App& app, Runner* runner) {
  auto [sub, options] = AddCommand(app, runner, "trim", &RunTrim);
  AddCsv(sub, options, "the lump table");
  sub->add_option("--alpha-p", options->alpha_p,
                  "Sting preset angle, deg or with a unit (default: alpha_p(0) of the flow)");
  sub->add_option("--target-alpha", options->target,
                  "Find the preset that gives the model this alpha_T, deg or with a unit");
  sub->add_option("--target-normal-force", options->target_normal_force,
                  "Find the preset that gives the model this normal force, in the file's unit or with one");
  sub->add_option("--q", options->q,
                  "Dynamic pressure, in the file's unit or with one (default: q_max)");
  sub->add_flag("--self-weight", options->self_weight,
                "Include the weight of the sting and the masses (pitched by alpha_p)");
}

}  // namespace sting::cli

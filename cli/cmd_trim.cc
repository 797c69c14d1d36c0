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
#include "sting/io/aero_results.h"
#include "sting/io/results.h"
#include "sting/model/errors.h"

namespace sting::cli {
namespace {

struct TrimCommandOptions {
  std::string problem;
  std::string json;
  std::string csv;
  std::string alpha_p;
  std::string target;
  std::string q;
  bool self_weight = false;
};

int RunTrim(const TrimCommandOptions& options) {
  CheckDistinctOutputs({options.json, options.csv});
  if (!options.alpha_p.empty() && !options.target.empty())
    throw InputError("", "--target-alpha", "give --alpha-p or --target-alpha, not both");
  const auto c = LoadAeroContext(options.problem, "trim");
  const UnitSystem units = c->problem.units;
  const Aerodynamics& aero = *c->problem.aerodynamics;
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
      throw InputError("", option, fmt::format("'{}' is not between -90 and 90 deg", text));
    return a;
  };
  if (!options.target.empty())
    request.target_alpha_T_rad = angle(options.target, "--target-alpha");
  else if (!options.alpha_p.empty())
    request.alpha_p_rad = angle(options.alpha_p, "--alpha-p");
  else
    request.alpha_p_rad = aero.flow.alpha_p.Value(0.0);
  const double q_ref = request.q_inf_Pa > 0 ? request.q_inf_Pa : aero.q_max_Pa;
  // The divergence pressure beside the trim, linearised at its alpha_p; for
  // tables it may fail where the trim does not, and then it is reported as
  // unknown rather than failing the trim.
  auto divergence_at = [&](double alpha_p) {
    try {
      return SolveDivergence(c->system, c->influence.C, c->influence.K, alpha_p, q_ref);
    } catch (const NumericalError&) {
      DivergenceResult none;
      none.q_divergence_Pa = std::numeric_limits<double>::quiet_NaN();
      none.shape = Eigen::VectorXd::Zero(2 * c->system.n);
      return none;
    }
  };
  TrimResult t;
  try {
    t = SolveTrim(c->problem, *c->model, c->system, c->influence.C, request);
  } catch (const NumericalError& e) {
    const DivergenceResult d0 =
        divergence_at(request.alpha_p_rad.value_or(request.target_alpha_T_rad.value_or(0.0)));
    const double to = SystemUnit(units, QuantityKind::kStress).to_si;
    const std::string label = SystemUnit(units, QuantityKind::kStress).label;
    throw NumericalError(fmt::format(
        "trim at q = {:.6g} {} (divergence at {}): {}", request.q_inf_Pa / to, label,
        d0.diverges ? fmt::format("{:.6g} {}", d0.q_divergence_Pa / to, label) : "none found",
        e.what()));
  }
  const DivergenceResult d = divergence_at(t.alpha_p_rad);
  const nlohmann::json json = TrimJson(c->problem, *c->model, c->lumps, c->system, t, d);
  CheckFinite(json, "trim");
  std::vector<std::pair<std::string, std::string>> outputs;
  if (!options.json.empty()) outputs.emplace_back(options.json, json.dump(2) + "\n");
  if (!options.csv.empty()) outputs.emplace_back(options.csv, TrimCsv(c->problem, c->lumps, t));
  if (options.json != "-" && options.csv != "-")
    outputs.emplace_back("-", TrimTable(c->problem, *c->model, c->lumps, c->system, t, d));
  WriteOutputs(outputs);
  if (t.structure.min_margin.margin < 0.0) {
    fmt::print(stderr, "check failed: the stress exceeds the allowable (margin {:+.4f})\n",
               t.structure.min_margin.margin);
    return 1;
  }
  return 0;
}

}  // namespace

void SetupTrim(CLI::App& app, Runner* runner) {
  auto options = std::make_shared<TrimCommandOptions>();
  CLI::App* sub = app.add_subcommand(
      "trim", "Static aeroelastic equilibrium at q and alpha_p, or the alpha_p that gives "
              "a target model angle of attack. Exit 1 if the stress exceeds the allowable.");
  sub->add_option("problem", options->problem, "Problem JSON file with an aerodynamics block")
      ->required();
  sub->add_option("--json", options->json, "Write the results as JSON to FILE ('-': stdout)");
  sub->add_option("--csv", options->csv, "Write the lump table as CSV to FILE ('-': stdout)");
  sub->add_option("--alpha-p", options->alpha_p,
                  "Sting preset angle, deg or with a unit (default: alpha_p(0) of the flow)");
  sub->add_option("--target-alpha", options->target,
                  "Find the preset that gives the model this alpha_T, deg or with a unit");
  sub->add_option("--q", options->q,
                  "Dynamic pressure, in the file's unit or with one (default: q_max)");
  sub->add_flag("--self-weight", options->self_weight,
                "Include the weight of the sting and the masses (pitched by alpha_p)");
  sub->callback([options, runner] { *runner = [options] { return RunTrim(*options); }; });
}

}  // namespace sting::cli

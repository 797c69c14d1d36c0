#include "sting/io/optimize_results.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "sting/beam/beam_model.h"
#include "sting/beam/statics.h"
#include "sting/io/results.h"

namespace sting {
namespace {

using QK = QuantityKind;

// The kind of quantity a constraint compares.
QK KindOf(const ConstraintValue& c) {
  if (c.kind == "stress") return QK::kStress;
  if (c.kind == "frequency") return QK::kFrequency;
  if (c.kind == "mass") return QK::kMass;
  if (c.kind == "wall" || c.kind == "envelope" || c.kind == "length") return QK::kLength;
  if (c.name == "settle_before_window") return QK::kTime;
  if (c.name == "transient_stress") return QK::kStress;
  return QK::kDimensionless;
}

const char* ObjectiveName(ObjectiveKind k) {
  switch (k) {
    case ObjectiveKind::kTipDeflection: return "tip_deflection";
    case ObjectiveKind::kTipRotation: return "tip_rotation";
    case ObjectiveKind::kFrequency: return "frequency";
    case ObjectiveKind::kMass: return "mass";
    case ObjectiveKind::kTransientPeak: return "transient_peak";
    case ObjectiveKind::kSettlingTime: return "settling_time";
  }
  return "";
}

QK ObjectiveKindUnit(ObjectiveKind k) {
  switch (k) {
    case ObjectiveKind::kTipDeflection: return QK::kLength;
    case ObjectiveKind::kTipRotation: return QK::kAngle;
    case ObjectiveKind::kFrequency: return QK::kFrequency;
    case ObjectiveKind::kMass: return QK::kMass;
    case ObjectiveKind::kTransientPeak: return QK::kAngle;
    case ObjectiveKind::kSettlingTime: return QK::kTime;
  }
  return QK::kDimensionless;
}

std::vector<std::string> MaterialNames(const Problem& p) {
  std::vector<std::string> names;
  for (const auto& s : p.sections) names.push_back(s.material.name);
  return names;
}

}  // namespace

nlohmann::json DesignJson(const nlohmann::json& source, const Problem& design) {
  nlohmann::json out = source;
  const UnitConverter u{design.units};
  auto& sections = out["sting"]["sections"];
  for (std::size_t k = 0; k < design.sections.size(); ++k) {
    const Section& s = design.sections[k];
    auto& j = sections[k];
    j["length"] = u(s.length_m, QK::kLength);
    j["r_start"] = u(s.r_start_m, QK::kLength);
    j["r_end"] = u(s.r_end_m, QK::kLength);
    if (s.r_hole_m > 0.0 || j.contains("r_hole")) j["r_hole"] = u(s.r_hole_m, QK::kLength);
    j["material"] = s.material.name;
  }
  return out;
}

nlohmann::json OptimizeJson(const Problem& problem, const OptimizeResult& result,
                            const nlohmann::json& design, const Recheck& recheck) {
  const UnitConverter u{problem.units};
  const OptimizeSettings& o = *problem.optimize;
  const CandidateResult& w = result.candidates[static_cast<std::size_t>(result.winner)];
  nlohmann::json j;
  j["status"] = w.status;
  j["solver_success"] = w.solver_success;
  j["feasible"] = recheck.feasible;
  j["objective"] = NumberOrNull(recheck.evaluation.objective);
  j["max_violation"] = NumberOrNull(recheck.evaluation.max_violation);
  j["active_constraints"] = recheck.active;
  j["evaluations"] = result.evaluations;
  j["materials"] = MaterialNames([&] {
    Problem p = problem;
    for (std::size_t k = 0; k < p.sections.size(); ++k)
      p.sections[k].material.name = w.material_names[k];
    return p;
  }());
  j["method"] = result.method;
  j["solver"] = {{"library", o.solver.library == OptimizerLibrary::kIpopt ? "ipopt" : "nlopt"},
                 {"algorithm", o.solver.library == OptimizerLibrary::kIpopt ? "ipopt" : o.solver.algorithm},
                 {"tolerance", o.solver.tolerance},
                 {"multistart", o.solver.multistart}};
  j["seconds"] = result.seconds;
  nlohmann::json terms = nlohmann::json::array();
  for (std::size_t k = 0; k < o.objective.size(); ++k) {
    const ObjectiveTerm& t = o.objective[k];
    const QK kind = ObjectiveKindUnit(t.kind);
    nlohmann::json tj = {{"type", ObjectiveName(t.kind)}, {"weight", t.weight}};
    if (k < recheck.evaluation.terms.size())
      tj["value"] = NumberOrNull(u(recheck.evaluation.terms[k], kind));
    tj["unit"] = u.label(kind);
    if (!t.load_case.empty()) tj["load_case"] = t.load_case;
    terms.push_back(tj);
  }
  j["objective_terms"] = terms;
  nlohmann::json vars = nlohmann::json::array();
  for (std::size_t i = 0; i < o.variables.size(); ++i) {
    const DesignVariable& v = o.variables[i];
    const double x = w.x(static_cast<Eigen::Index>(i));
    const double range = v.upper - v.lower;
    vars.push_back({{"section", v.section},
                    {"field", ToString(v.field)},
                    {"value", u(x, QK::kLength)},
                    {"lower", u(v.lower, QK::kLength)},
                    {"upper", u(v.upper, QK::kLength)},
                    {"at_bound", x <= v.lower + 1e-6 * range   ? "lower"
                                 : x >= v.upper - 1e-6 * range ? "upper"
                                                               : "none"}});
  }
  j["variables"] = vars;
  nlohmann::json cons = nlohmann::json::array();
  const auto& ce = recheck.evaluation.constraints;
  for (std::size_t k = 0; k < ce.size(); ++k) {
    const ConstraintValue& c = ce[k];
    const QK kind = KindOf(c);
    nlohmann::json cj = {{"name", c.name},
                         {"kind", c.kind},
                         {"g", NumberOrNull(c.value)},
                         {"equality", c.equality},
                         {"quantity", NumberOrNull(u(c.quantity, kind))},
                         {"limit", NumberOrNull(u(c.limit, kind))},
                         {"unit", kind == QK::kDimensionless ? "" : u.label(kind)},
                         {"satisfied", c.equality ? std::fabs(c.value) <= 1e-6 : c.value <= 1e-6},
                         {"active", std::find(recheck.active.begin(), recheck.active.end(),
                                              c.name) != recheck.active.end()}};
    cj["multiplier"] = k < w.multipliers.size() ? NumberOrNull(w.multipliers[k]) : nlohmann::json();
    cons.push_back(cj);
  }
  j["constraints"] = cons;
  nlohmann::json cands = nlohmann::json::array();
  for (const CandidateResult& c : result.candidates) {
    nlohmann::json cj = {{"materials", c.material_names},
                         {"objective", c.evaluation.ok ? NumberOrNull(c.evaluation.objective)
                                                       : nlohmann::json()},
                         {"feasible", c.feasible},
                         {"max_violation", c.evaluation.ok ? NumberOrNull(c.evaluation.max_violation)
                                                           : nlohmann::json()},
                         {"status", c.status},
                         {"evaluations", c.evaluations},
                         {"active_constraints", ActiveConstraints(c.evaluation)}};
    if (!c.error.empty()) cj["error"] = c.error;
    cands.push_back(cj);
  }
  j["candidates"] = cands;
  j["winner"] = result.winner;
  nlohmann::json history = nlohmann::json::array();
  for (double f : w.history) history.push_back(NumberOrNull(f));
  j["history"] = history;
  if (result.gradient_check)
    j["gradient_check"] = {{"max_relative_difference", result.gradient_check->max_relative_difference},
                           {"worst", result.gradient_check->worst}};
  j["responses"] = {{"mass", u(recheck.evaluation.mass_kg, QK::kMass)},
                    {"tip_deflection", u(recheck.evaluation.tip_deflection_m, QK::kLength)},
                    {"tip_rotation", u(recheck.evaluation.tip_rotation_rad, QK::kAngle)}};
  if (recheck.evaluation.frequency_Hz > 0)
    j["responses"]["frequency"] = recheck.evaluation.frequency_Hz;
  if (recheck.evaluation.q_divergence_Pa)
    j["responses"]["q_divergence"] = u(*recheck.evaluation.q_divergence_Pa, QK::kStress);
  std::string message;
  if (recheck.feasible) {
    message = "the design satisfies every constraint";
  } else {
    std::vector<std::string> violated;
    for (const auto& c : ce)
      if ((c.equality ? std::fabs(c.value) : c.value) > 1e-6) violated.push_back(c.name);
    message = "no feasible design: violated " + fmt::format("{}", fmt::join(violated, ", "));
  }
  j["message"] = message;
  j["design"] = design;
  j["units"] = UnitsJson(problem.units);
  return j;
}

std::string OptimizeTable(const Problem& problem, const OptimizeResult& result,
                          const Recheck& recheck) {
  const UnitConverter u{problem.units};
  const OptimizeSettings& o = *problem.optimize;
  const CandidateResult& w = result.candidates[static_cast<std::size_t>(result.winner)];
  std::string out;
  out += fmt::format("optimize: {} ({} material assignment{}, {}, {} analyses, {:.2f} s)\n",
                     problem.name.empty() ? problem.file : problem.name, result.candidates.size(),
                     result.candidates.size() == 1 ? "" : "s", result.method, result.evaluations,
                     result.seconds);
  out += fmt::format("solver status: {}\n", w.status);
  out += fmt::format("feasible (exact re-check of the written design): {}, max violation {:.3g}\n",
                     recheck.feasible ? "yes" : "NO", recheck.evaluation.max_violation);
  out += fmt::format("objective {:.6g}", recheck.evaluation.objective);
  for (std::size_t k = 0; k < o.objective.size() && k < recheck.evaluation.terms.size(); ++k) {
    const QK kind = ObjectiveKindUnit(o.objective[k].kind);
    out += fmt::format("; {} {:.6g} {}", ObjectiveName(o.objective[k].kind),
                       u(recheck.evaluation.terms[k], kind), u.label(kind));
  }
  out += "\n\nsection  material   length      r_start     r_end       r_hole\n";
  const Problem design = [&] {
    const DesignSpace space(problem, w.materials);
    return space.Apply(w.x);
  }();
  for (std::size_t k = 0; k < design.sections.size(); ++k) {
    const Section& s = design.sections[k];
    out += fmt::format("{:<8} {:<10} {:<11.5g} {:<11.5g} {:<11.5g} {:<11.5g}\n", k,
                       s.material.name, u(s.length_m, QK::kLength), u(s.r_start_m, QK::kLength),
                       u(s.r_end_m, QK::kLength), u(s.r_hole_m, QK::kLength));
  }
  out += fmt::format("(lengths and radii in {})\n\nconstraint                                g        quantity     limit\n",
                     u.label(QK::kLength));
  for (const auto& c : recheck.evaluation.constraints) {
    const QK kind = KindOf(c);
    const bool active =
        std::find(recheck.active.begin(), recheck.active.end(), c.name) != recheck.active.end();
    out += fmt::format("{:<38} {:>+10.3e} {:>11.5g} {:>11.5g} {}{}\n", c.name, c.value,
                       u(c.quantity, kind), u(c.limit, kind),
                       kind == QK::kDimensionless ? "" : u.label(kind), active ? "  active" : "");
  }
  out += "\ncandidates:\n";
  for (const CandidateResult& c : result.candidates)
    out += fmt::format("  {:<40} objective {:>12.6g}  {}  {}\n",
                       fmt::format("{}", fmt::join(c.material_names, "/")),
                       c.evaluation.objective, c.feasible ? "feasible  " : "infeasible", c.status);
  return out;
}

std::vector<PlotOutcome> PlotOptimum(const std::string& directory, const Problem& design,
                                     const OptimizeResult& result) {
  (void)result;
  const UnitConverter u{design.units};
  const OptimizeConstraints& oc = design.optimize->constraints;
  std::vector<PlotOutcome> out;
  PlotSpec radius;
  radius.name = "optimum_radius";
  radius.title = "Optimal sting: radius along the sting";
  radius.x_label = fmt::format("x ({})", u.label(QK::kLength));
  radius.y_label = fmt::format("radius ({})", u.label(QK::kLength));
  PlotSeries outer{"outer radius", {}, {}}, hole{"hole", {}, {}};
  double x0 = 0.0;
  for (const Section& s : design.sections) {
    for (double xx : {x0, x0 + s.length_m}) {
      outer.x.push_back(u(xx, QK::kLength));
      hole.x.push_back(u(xx, QK::kLength));
    }
    outer.y.push_back(u(s.r_start_m, QK::kLength));
    outer.y.push_back(u(s.r_end_m, QK::kLength));
    hole.y.push_back(u(s.r_hole_m, QK::kLength));
    hole.y.push_back(u(s.r_hole_m, QK::kLength));
    x0 += s.length_m;
  }
  radius.series = {outer, hole};
  if (!oc.envelope.empty()) {
    PlotSeries env{"envelope r_max", {}, {}};
    for (const auto& p : oc.envelope) {
      env.x.push_back(u(p.x_m, QK::kLength));
      env.y.push_back(u(p.r_max_m, QK::kLength));
    }
    radius.series.push_back(env);
  }
  out.push_back(WritePlot(directory, radius));
  if (oc.stress) {
    const BeamModel model(design);
    PlotSpec stress;
    stress.name = "optimum_stress";
    stress.title = "Optimal sting: bending stress against the allowable";
    stress.x_label = radius.x_label;
    stress.y_label = fmt::format("stress ({})", u.label(QK::kStress));
    StaticOptions so;
    const double L = design.Length();
    for (int i = 1; i < 400; ++i) so.extra_stations_m.push_back(L * i / 400.0);
    PlotSeries allowable{"allowable", {}, {}};
    bool first = true;
    for (const LoadCase& lc : design.load_cases) {
      if (!oc.stress_load_cases.empty() &&
          std::find(oc.stress_load_cases.begin(), oc.stress_load_cases.end(), lc.name) ==
              oc.stress_load_cases.end())
        continue;
      const StaticResult r = SolveLoadCase(design, model, lc, so);
      PlotSeries s{lc.name, {}, {}};
      for (const StationResult& st : r.stations) {
        if (!st.on_sting) continue;
        s.x.push_back(u(st.x_m, QK::kLength));
        s.y.push_back(u(st.stress_Pa, QK::kStress));
        if (first) {
          allowable.x.push_back(u(st.x_m, QK::kLength));
          allowable.y.push_back(u(st.allowable_Pa, QK::kStress));
        }
      }
      first = false;
      stress.series.push_back(s);
    }
    stress.series.push_back(allowable);
    out.push_back(WritePlot(directory, stress));
  }
  return out;
}

}  // namespace sting

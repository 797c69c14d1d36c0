#include "sting/io/optimize_results.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <cmath>
#include <numbers>

#include "sting/beam/beam_model.h"
#include "sting/beam/statics.h"
#include "sting/core/constants.h"
#include "sting/io/results.h"

namespace sting {
namespace {

using QK = QuantityKind;

// The kind of quantity a constraint compares.
QK KindOf(const ConstraintValue& c) {
  switch (c.kind) {
    case ConstraintKind::kStress:
    case ConstraintKind::kTransientStress: return QK::kStress;
    case ConstraintKind::kFrequency: return QK::kFrequency;
    case ConstraintKind::kMass: return QK::kMass;
    case ConstraintKind::kWall:
    case ConstraintKind::kEnvelope:
    case ConstraintKind::kLength: return QK::kLength;
    case ConstraintKind::kSettling: return QK::kTime;
    case ConstraintKind::kTipDeflection: return QK::kLength;
    case ConstraintKind::kTipRotation: return QK::kAngle;
    case ConstraintKind::kFailureProbability:
    case ConstraintKind::kDivergence: return QK::kDimensionless;
  }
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

namespace {

// A path of the source file, relative to the source's folder, re-expressed
// relative to the target's folder (absolute when there is no relative way).
std::string Rebase(const std::string& path, std::filesystem::path from, std::filesystem::path to) {
  const std::filesystem::path p(path);
  if (from.empty()) from = ".";  // a bare file name: the working folder
  if (to.empty()) to = ".";
  if (p.is_absolute() || from == to) return path;
  std::error_code ec;
  const auto absolute = std::filesystem::weakly_canonical(std::filesystem::absolute(from / p), ec);
  if (ec) return (from / p).string();
  const auto relative = std::filesystem::relative(absolute, std::filesystem::absolute(to), ec);
  return ec || relative.empty() ? absolute.string() : relative.string();
}

// Every "file" (a trace) under a block.
template <typename Json, typename F>
void ForEachFile(Json& j, const F& f) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (it.key() == "file" && it->is_string())
        f(*it);
      else
        ForEachFile(*it, f);
    }
  } else if (j.is_array()) {
    for (auto& e : j) ForEachFile(e, f);
  }
}

// Each path a problem refers to: the material library and the traces of
// the aerodynamics and identify blocks (the keys the readers resolve).
template <typename Json, typename F>
void ForEachPath(Json& problem, const F& f) {
  if (!problem.is_object()) return;
  if (problem.contains("materials") && problem["materials"].is_object() &&
      problem["materials"].contains("library") && problem["materials"]["library"].is_string())
    f(problem["materials"]["library"]);
  for (const char* block : {"aerodynamics", "identify"})
    if (problem.contains(block)) ForEachFile(problem[block], f);
}

}  // namespace

nlohmann::json DesignJson(const nlohmann::json& source, const Problem& original,
                          const Problem& design, const std::string& source_file,
                          const std::string& target_file) {
  nlohmann::json out = source;
  const UnitConverter u{design.units};  // a problem file: its own units, never the display's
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
  // Stations that moved with changed lengths.
  auto put = [&](nlohmann::json& node, const char* key, double before, double after) {
    if (after != before) node[key] = u(after, QK::kLength);
  };
  for (std::size_t i = 0; i < design.masses.size(); ++i)
    put(out["masses"][i], "x", original.masses[i].x_m, design.masses[i].x_m);
  for (std::size_t c = 0; c < design.load_cases.size(); ++c) {
    for (std::size_t i = 0; i < design.load_cases[c].forces.size(); ++i)
      put(out["load_cases"][c]["forces"][i], "x", original.load_cases[c].forces[i].x_m,
          design.load_cases[c].forces[i].x_m);
    for (std::size_t i = 0; i < design.load_cases[c].moments.size(); ++i)
      put(out["load_cases"][c]["moments"][i], "x", original.load_cases[c].moments[i].x_m,
          design.load_cases[c].moments[i].x_m);
  }
  if (!design.joints.empty()) {
    nlohmann::json& joints = source["sting"].contains("joints") ? out["sting"]["joints"] : out["joints"];
    for (std::size_t i = 0; i < design.joints.size(); ++i)
      put(joints[i], "x", original.joints[i].x_m, design.joints[i].x_m);
  }
  if (source.contains("lumping") && source["lumping"].contains("boundaries"))
    for (std::size_t i = 0; i < design.lump_boundaries_m.size(); ++i)
      out["lumping"]["boundaries"][i] = u(design.lump_boundaries_m[i], QK::kLength);
  if (design.pitch_center_m && original.pitch_center_m)
    put(out["sting"], "pitch_center", *original.pitch_center_m, *design.pitch_center_m);
  if (design.simulation && design.simulation->nose_x_m && original.simulation->nose_x_m)
    put(out["simulation"], "nose_x", *original.simulation->nose_x_m, *design.simulation->nose_x_m);
  // The brittle materials' safety factor of the optimisation, so that every
  // command checks the design against the allowable it was sized for.
  for (const Section& s : design.sections) {
    if (!s.material.brittle || !s.material.safety_factor) continue;
    const Material* before = nullptr;
    for (const Section& o : original.sections)
      if (o.material.name == s.material.name) before = &o.material;
    if (before && before->safety_factor == s.material.safety_factor) continue;
    nlohmann::json& define = out["materials"]["define"];
    if (!define.is_array()) define = nlohmann::json::array();
    bool found = false;
    for (auto& e : define)
      if (e.value("name", "") == s.material.name) {
        e["safety_factor"] = *s.material.safety_factor;
        found = true;
      }
    if (!found) define.push_back({{"name", s.material.name}, {"safety_factor", *s.material.safety_factor}});
  }
  RebasePaths(&out, source_file, target_file);
  return out;
}

void RebasePaths(nlohmann::json* problem, const std::string& source_file,
                 const std::string& target_file) {
  const auto from = std::filesystem::path(source_file).parent_path();
  const auto to = std::filesystem::path(target_file).parent_path();
  ForEachPath(*problem, [&](nlohmann::json& path) { path = Rebase(path.get<std::string>(), from, to); });
}

std::vector<std::string> ReferencedFiles(const nlohmann::json& problem, const std::string& source_file) {
  std::vector<std::string> files;
  const auto from = std::filesystem::path(source_file).parent_path();
  ForEachPath(problem, [&](const nlohmann::json& path) {
    const std::filesystem::path p(path.get<std::string>());
    files.push_back(p.is_absolute() ? p.string() : (from / p).string());
  });
  return files;
}

namespace {

// Each term's physical value and the scale it is divided by in the objective
// (objective = sum of weight * value / scale, minus for a frequency).
nlohmann::json ObjectiveTermsJson(const OptimizeSettings& o, const Evaluation& e, const UnitConverter& u,
                                  const std::vector<double>& scales) {
  nlohmann::json terms = nlohmann::json::array();
  for (std::size_t k = 0; k < o.objective.size(); ++k) {
    const ObjectiveTerm& t = o.objective[k];
    const QK kind = ObjectiveKindUnit(t.kind);
    nlohmann::json tj = {{"type", ObjectiveName(t.kind)}, {"weight", t.weight}};
    if (k < e.terms.size()) tj["value"] = NumberOrNull(u(e.terms[k], kind));
    tj["unit"] = u.label(kind);
    if (k < scales.size()) tj["scale"] = NumberOrNull(u(scales[k], kind));
    if (!t.load_case.empty()) tj["load_case"] = t.load_case;
    terms.push_back(tj);
  }
  return terms;
}

nlohmann::json VariablesJson(const OptimizeSettings& o, const Eigen::VectorXd& x_opt, const UnitConverter& u) {
  nlohmann::json vars = nlohmann::json::array();
  for (std::size_t i = 0; i < o.variables.size(); ++i) {
    const DesignVariable& v = o.variables[i];
    const double x = x_opt(static_cast<Eigen::Index>(i));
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
  return vars;
}

nlohmann::json ConstraintsJson(const Recheck& recheck, const std::vector<double>& multipliers,
                               const UnitConverter& u) {
  nlohmann::json cons = nlohmann::json::array();
  const auto& ce = recheck.evaluation.constraints;
  for (std::size_t k = 0; k < ce.size(); ++k) {
    const ConstraintValue& c = ce[k];
    const QK kind = KindOf(c);
    nlohmann::json cj = {{"name", c.name},
                         {"kind", ToString(c.kind)},
                         {"g", NumberOrNull(c.value)},
                         {"equality", c.equality},
                         {"quantity", NumberOrNull(u(c.quantity, kind))},
                         {"limit", NumberOrNull(u(c.limit, kind))},
                         {"unit", kind == QK::kDimensionless ? "" : u.label(kind)},
                         {"satisfied", c.equality ? std::fabs(c.value) <= 1e-6 : c.value <= 1e-6},
                         {"active", std::find(recheck.active.begin(), recheck.active.end(),
                                              c.name) != recheck.active.end()}};
    cj["multiplier"] = k < multipliers.size() ? NumberOrNull(multipliers[k]) : nlohmann::json();
    cons.push_back(cj);
  }
  return cons;
}

// Each candidate with its physical objective terms (the objective itself is
// the weighted sum of the terms over their scales: "objective_scales").
nlohmann::json CandidatesJson(const OptimizeSettings& o, const std::vector<CandidateResult>& candidates,
                              const UnitConverter& u, const std::vector<double>& scales) {
  nlohmann::json cands = nlohmann::json::array();
  for (const CandidateResult& c : candidates) {
    nlohmann::json cj = {{"materials", c.material_names},
                         {"objective", c.evaluation.ok ? NumberOrNull(c.evaluation.objective)
                                                       : nlohmann::json()},
                         {"feasible", c.feasible},
                         {"max_violation", c.evaluation.ok ? NumberOrNull(c.evaluation.max_violation)
                                                           : nlohmann::json()},
                         {"status", c.status},
                         {"evaluations", c.evaluations},
                         {"active_constraints", ActiveConstraints(c.evaluation)},
                         {"interrupted", c.interrupted}};
    cj["objective_terms"] = c.evaluation.ok ? ObjectiveTermsJson(o, c.evaluation, u, scales) : nlohmann::json::array();
    if (!c.error.empty()) cj["error"] = c.error;
    cands.push_back(cj);
  }
  return cands;
}

nlohmann::json ResponsesJson(const OptimizeSettings& o, const Evaluation& e, const UnitConverter& u) {
  nlohmann::json r = {{"mass", u(e.mass_kg, QK::kMass)}};
  for (const ObjectiveTerm& t : o.objective) {
    if (t.kind == ObjectiveKind::kTipDeflection) r["tip_deflection"] = u(e.tip_deflection_m, QK::kLength);
    if (t.kind == ObjectiveKind::kTipRotation) r["tip_rotation"] = u(e.tip_rotation_rad, QK::kAngle);
  }
  if (e.frequency_Hz > 0) r["frequency"] = e.frequency_Hz;
  if (e.q_divergence_Pa) r["q_divergence"] = u(*e.q_divergence_Pa, QK::kPressure);
  return r;
}

// What the run found, in a sentence.
std::string OutcomeMessage(const OptimizeResult& result, const CandidateResult& w, const Recheck& recheck) {
  if (result.interrupted)
    return std::string("interrupted: the best design so far, ") + (recheck.feasible ? "feasible" : "not feasible");
  if (recheck.feasible && !w.solver_success)
    return "the design satisfies every constraint, but the solver did not converge (" + w.status +
           "): it is not shown optimal";
  if (recheck.feasible) return "the design satisfies every constraint";
  std::vector<std::string> violated;
  for (const auto& c : recheck.evaluation.constraints)
    if ((c.equality ? std::fabs(c.value) : c.value) > 1e-6) violated.push_back(c.name);
  return "no feasible design: violated " + fmt::format("{}", fmt::join(violated, ", "));
}

}  // namespace

nlohmann::json OptimizeJson(const Problem& problem, const OptimizeResult& result,
                            const nlohmann::json& design, const Recheck& recheck) {
  const UnitConverter u{problem};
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
  j["interrupted"] = result.interrupted;
  j["solver"] = {{"library", NameOf(kOptimizerLibraryNames, o.solver.library)},
                 {"algorithm", o.solver.library == OptimizerLibrary::kIpopt ? "ipopt" : o.solver.algorithm},
                 {"tolerance", o.solver.tolerance},
                 {"multistart", o.solver.multistart}};
  j["seconds"] = result.seconds;
  j["objective_terms"] = ObjectiveTermsJson(o, recheck.evaluation, u, result.scales);
  j["variables"] = VariablesJson(o, w.x, u);
  j["constraints"] = ConstraintsJson(recheck, w.multipliers, u);
  j["candidates"] = CandidatesJson(o, result.candidates, u, result.scales);
  j["winner"] = result.winner;
  nlohmann::json history = nlohmann::json::array();
  for (double f : w.history) history.push_back(NumberOrNull(f));
  j["history"] = history;
  if (result.gradient_check)
    j["gradient_check"] = {{"max_relative_difference", result.gradient_check->max_relative_difference},
                           {"worst", result.gradient_check->worst}};
  j["responses"] = ResponsesJson(o, recheck.evaluation, u);
  j["message"] = OutcomeMessage(result, w, recheck);
  j["design"] = design;
  j["units"] = UnitsJson(problem);
  return j;
}

std::string OptimizeTable(const Problem& problem, const OptimizeResult& result,
                          const Recheck& recheck) {
  const UnitConverter u{problem};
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
  // The physical terms beside the scaled objective (sum of weight x term /
  // scale), for the winner and each candidate.
  auto terms = [&](const Evaluation& e) {
    std::string t;
    for (std::size_t k = 0; k < o.objective.size() && k < e.terms.size(); ++k) {
      const QK kind = ObjectiveKindUnit(o.objective[k].kind);
      t += fmt::format("; {} {:.6g} {}", ObjectiveName(o.objective[k].kind), u(e.terms[k], kind), u.label(kind));
    }
    return t;
  };
  out += fmt::format("objective {:.6g} (scaled: the sum of weight x term / scale)", recheck.evaluation.objective);
  out += terms(recheck.evaluation);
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
    // A US mass (lbf*s^2/in) reads better as the weight beside it.
    const std::string weight = kind == QK::kMass && u.label(QK::kMass) == "lbf*s^2/in"
                                   ? fmt::format(" (weight {:.5g} of {:.5g} {})",
                                                 u(c.quantity * kStandardGravity, QK::kForce),
                                                 u(c.limit * kStandardGravity, QK::kForce), u.label(QK::kForce))
                                   : "";
    out += fmt::format("{:<38} {:>+10.3e} {:>11.5g} {:>11.5g} {}{}{}\n", c.name, c.value,
                       u(c.quantity, kind), u(c.limit, kind),
                       kind == QK::kDimensionless ? "" : u.label(kind), weight, active ? "  active" : "");
  }
  out += "\ncandidates:\n";
  for (const CandidateResult& c : result.candidates)
    out += fmt::format("  {:<40} objective {:>12}{}  {}  {}{}\n",
                       fmt::format("{}", fmt::join(c.material_names, "/")),
                       c.evaluation.ok ? fmt::format("{:.6g}", c.evaluation.objective) : "-",
                       c.evaluation.ok ? terms(c.evaluation) : "",
                       c.feasible ? "feasible  " : "infeasible", c.status,
                       c.error.empty() ? "" : ": " + c.error);
  return out;
}

std::vector<PlotOutcome> PlotOptimum(const std::string& directory, const Problem& design) {
  const UnitConverter u{design};
  const OptimizeConstraints& oc = design.optimize->constraints;
  std::vector<PlotOutcome> out;
  PlotSpec radius;
  radius.name = "optimum_radius";
  radius.title = "Optimal sting: radius along the sting";
  radius.x_label = fmt::format("x [{}]", u.label(QK::kLength));
  radius.y_label = fmt::format("radius [{}]", u.label(QK::kLength));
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
    stress.y_label = fmt::format("stress [{}]", u.label(QK::kStress));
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

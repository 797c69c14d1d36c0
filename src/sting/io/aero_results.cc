#include "sting/io/aero_results.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "sting/core/constants.h"
#include "sting/io/results.h"
#include "sting/io/weibull_results.h"

namespace sting {
namespace {

using QK = QuantityKind;

using Units = UnitConverter;

std::string Maybe(double v, const char* format = "{:.6g}") {
  return std::isfinite(v) ? fmt::format(fmt::runtime(format), v) : std::string("none");
}

nlohmann::json StingLoadsJson(const AeroSystem& s, const Units& o) {
  nlohmann::json C = nlohmann::json::array(), area = nlohmann::json::array();
  for (int i = 0; i < s.n; ++i) {
    C.push_back(s.sting_C[static_cast<std::size_t>(i)]);
    area.push_back(o(s.sting_planform_m2[static_cast<std::size_t>(i)], QK::kArea));
  }
  std::string mode = "none";
  if (s.aero != nullptr && s.aero->sting.mode == StingAirloads::Mode::kGiven) mode = "given";
  if (s.aero != nullptr && s.aero->sting.mode == StingAirloads::Mode::kEstimated)
    mode = "estimated";
  if (s.aero != nullptr && s.aero->sting.mode == StingAirloads::Mode::kPlanform)
    mode = "planform";
  return {{"mode", mode}, {"sum_C", s.sum_C}, {"C", C}, {"planform_area", area}};
}

nlohmann::json RefinementJson(const DivergenceRefinement& r, const Units& o) {
  nlohmann::json levels = nlohmann::json::array();
  for (const auto& l : r.levels)
    levels.push_back({{"factor", l.factor},
                      {"stations", l.stations},
                      {"q_divergence", NumberOrNull(o(l.q_Pa, QK::kPressure))},
                      {"kL", std::isfinite(l.q_Pa) ? nlohmann::json(l.kL) : nlohmann::json()}});
  return {{"status", ToString(r.status)},
          {"tolerance", r.tolerance},
          {"relative_change", r.levels.size() > 1 ? NumberOrNull(r.relative_change)
                                                  : nlohmann::json()},
          {"levels", levels}};
}

std::string Levels(const DivergenceRefinement& r, const Units& o, const std::string& P) {
  std::string t;
  for (const auto& l : r.levels)
    t += std::isfinite(l.q_Pa)
             ? fmt::format("    {:>3} x stations ({:>3}): q = {:<12.6g} {}  kL = {:.4g}\n",
                           l.factor, l.stations, o(l.q_Pa, QK::kPressure), P, l.kL)
             : fmt::format("    {:>3} x stations ({:>3}): no real root\n", l.factor, l.stations);
  return t;
}

}  // namespace

nlohmann::json DivergenceJson(const Problem& problem, const std::vector<Lump>& lumps,
                              const AeroSystem& s, const DivergenceResult& d) {
  const Units o{problem};
  nlohmann::json stations = nlohmann::json::array(), z = nlohmann::json::array(),
                 theta = nlohmann::json::array();
  for (int i = 0; i < s.n; ++i) {
    stations.push_back(o(lumps[static_cast<std::size_t>(i)].x_m, QK::kLength));
    z.push_back(o(d.shape(i), QK::kLength));
    theta.push_back(d.shape(s.n + i) * kRadToDeg);
  }
  nlohmann::json div = {
      {"diverges", d.diverges},
      {"q_divergence", NumberOrNull(o(d.q_divergence_Pa, QK::kPressure))},
      {"q_max", o(d.q_max_Pa, QK::kPressure)},
      {"margin", NumberOrNull(d.margin)},
      {"lambda", d.diverges ? d.q_max_Pa / d.q_divergence_Pa : 0.0},
      {"alpha_p_deg", d.alpha_p_rad * kRadToDeg},
      {"eigenproblem_size", d.reduced_size},
      {"complex_real_part", NumberOrNull(d.complex_real_part)},
      {"q_nonconservative", NumberOrNull(d.complex_real_part > 0
                                       ? o(1.0 / d.complex_real_part, QK::kPressure)
                                       : std::numeric_limits<double>::infinity())},
      {"residual", d.residual},
      {"refinement", RefinementJson(d.refinement, o)},
      {"shape", {{"normalisation", "largest |theta| = 1 deg"},
                 {"stations", stations}, {"z", z}, {"theta_deg", theta}}}};
  return {{"units", UnitsJson(problem)},
          {"lumps", s.n},
          {"divergence", div},
          {"sting_loads", StingLoadsJson(s, o)}};
}

std::string DivergenceTable(const Problem& problem, const std::vector<Lump>& lumps,
                            const AeroSystem& s, const DivergenceResult& d) {
  const Units o{problem};
  const std::string P = o.label(QK::kPressure), L = o.label(QK::kLength);
  std::string t = fmt::format("{}: static divergence ({} lumps, {})\n\n", problem.name,
                              s.n, UnitsCaption(problem));
  t += fmt::format("  linearised at alpha_p = {:.6g} deg; sting airloads sum C_i = {:.6g}\n",
                   d.alpha_p_rad * kRadToDeg, s.sum_C);
  t += fmt::format("  q_max        {:.6g} {}\n", o(d.q_max_Pa, QK::kPressure), P);
  const DivergenceRefinement& ref = d.refinement;
  using Status = DivergenceRefinement::Status;
  const std::string complex_note =
      d.complex_real_part > 0
          ? fmt::format("  note: C A has a complex pair (non-conservative axial force); above\n"
                        "  q = {:.6g} {} the static analysis is not the whole story\n",
                        o(1.0 / d.complex_real_part, QK::kPressure), P)
          : std::string();
  if (!d.diverges && ref.status == Status::kNotConverged) {
    const double q1 = ref.levels.front().q_Pa;
    t += std::isfinite(q1)
             ? fmt::format("  q_divergence none found: the lumped model's root, {:.6g} {}, is not\n"
                           "  converged under refinement: with more stations (no mass, no load)\n"
                           "  the roots change by {:.3g} against the tolerance {:.0e}. That is a\n"
                           "  discretisation artefact of the axial force (the lumps cannot follow\n"
                           "  the beam-column's cos kx at this kL), and no divergence is claimed:\n",
                           o(q1, QK::kPressure), P, ref.relative_change, ref.tolerance)
             : fmt::format("  q_divergence none found: the refined models' roots do not converge\n"
                           "  (change {:.3g} against the tolerance {:.0e}):\n",
                           ref.relative_change, ref.tolerance);
    t += Levels(ref, o, P);
    return t + complex_note;
  }
  if (!d.diverges) {
    t += "  q_divergence none: no real divergence eigenvalue (the loads unload the sting)\n";
    if (ref.status == Status::kConverged && std::isfinite(ref.levels.front().q_Pa)) {
      t += "  (the lumped model's own root is a discretisation artefact of the axial force:\n"
           "  refined, it disappears)\n";
      t += Levels(ref, o, P);
    }
    return t + complex_note;
  }
  t += fmt::format("  q_divergence {:.6g} {}\n", o(d.q_divergence_Pa, QK::kPressure), P);
  t += fmt::format("  margin       {:+.4f}  (q_D / q_max - 1){}\n", d.margin,
                   d.margin < 0 ? "  DIVERGES BELOW q_max" : "");
  t += fmt::format("  amplification at q_max: 1 / (1 - q_max/q_D) = {:.4g}\n",
                   d.margin > 0 ? 1.0 / (1.0 - d.q_max_Pa / d.q_divergence_Pa)
                                : std::numeric_limits<double>::infinity());
  t += complex_note;
  if (ref.status == Status::kConverged) {
    t += fmt::format("  converged under refinement (relative change {:.2g}; the root above is\n"
                     "  the finest level's):\n",
                     ref.relative_change);
    t += Levels(ref, o, P);
  } else if (ref.status == Status::kUnchecked) {
    t += "  note: with the axial force the root depends on the station spacing, and this\n"
         "  lumping has too many stations to check it by refinement\n";
  }
  t += "\n  divergent shape (largest |theta| = 1 deg)\n";
  t += fmt::format("  {:>3} {:>12} {:>14} {:>12}  {}\n", "#", "x [" + L + "]", "z [" + L + "]",
                   "theta [deg]", "lump");
  for (int i = 0; i < s.n; ++i)
    t += fmt::format("  {:>3} {:>12.6g} {:>14.6g} {:>12.6g}  {}\n", i + 1,
                     o(lumps[static_cast<std::size_t>(i)].x_m, QK::kLength),
                     o(d.shape(i), QK::kLength), d.shape(s.n + i) * kRadToDeg,
                     lumps[static_cast<std::size_t>(i)].label);
  return t;
}

nlohmann::json TrimJson(const Problem& problem, const BeamModel& model,
                        const std::vector<Lump>& lumps, const AeroSystem& s,
                        const TrimResult& t, const DivergenceResult& d) {
  const Units o{problem};
  nlohmann::json bodies = nlohmann::json::array();
  for (std::size_t k = 0; k < t.forces.bodies.size(); ++k) {
    const BodyLoads& b = t.forces.bodies[k];
    bodies.push_back({{"mass", s.aero->bodies[k].mass},
                      {"alpha_T_deg", b.alpha_T_rad * kRadToDeg},
                      {"normal_force", o(b.normal_N, QK::kForce)},
                      {"moment", o(b.moment_Nm, QK::kMoment)},
                      {"axial_force", o(b.axial_N, QK::kForce)}});
  }
  double sting_total = 0.0;
  for (double f : t.forces.sting_normal_N) sting_total += f;
  nlohmann::json lump_rows = nlohmann::json::array();
  for (int i = 0; i < s.n; ++i)
    lump_rows.push_back({{"x", o(lumps[static_cast<std::size_t>(i)].x_m, QK::kLength)},
                         {"label", lumps[static_cast<std::size_t>(i)].label},
                         {"z", o(t.x(i), QK::kLength)},
                         {"theta_deg", t.x(s.n + i) * kRadToDeg},
                         {"force", o(t.forces.Q(i), QK::kForce)},
                         {"moment", o(t.forces.Q(s.n + i), QK::kMoment)}});
  nlohmann::json stations = nlohmann::json::array();
  for (const auto& st : t.structure.stations)
    stations.push_back({{"x", o(st.x_m, QK::kLength)},
                        {"deflection", o(st.deflection_m, QK::kLength)},
                        {"rotation_deg", st.rotation_rad * kRadToDeg},
                        {"moment", o(st.moment_Nm, QK::kMoment)},
                        {"stress", st.on_sting ? nlohmann::json(o(st.stress_Pa, QK::kStress))
                                               : nlohmann::json(nullptr)}});
  const double lambda = d.diverges ? t.q_inf_Pa / d.q_divergence_Pa : 0.0;
  nlohmann::json trim = {
      {"q", o(t.q_inf_Pa, QK::kPressure)},
      {"alpha_p_deg", t.alpha_p_rad * kRadToDeg},
      {"alpha_T_deg", t.forces.bodies.front().alpha_T_rad * kRadToDeg},
      {"theta_1_deg", t.x(s.n + s.bodies.front().lump) * kRadToDeg},
      {"z_1", o(t.x(s.bodies.front().lump), QK::kLength)},
      {"model_lump", s.bodies.front().lump + 1},
      {"complex_real_part", NumberOrNull(t.complex_real_part)},
      {"lambda", lambda},
      {"q_divergence", NumberOrNull(o(d.q_divergence_Pa, QK::kPressure))},
      {"stability", t.stability},
      {"iterations", t.iterations},
      {"alpha_p_iterations", t.outer_iterations},
      {"residual", t.residual},
      {"bodies", bodies},
      {"sting_loads", {{"sum_C", s.sum_C}, {"normal_force", o(sting_total, QK::kForce)}}},
      {"lumps", lump_rows},
      {"root_moment", o(t.structure.stations.back().moment_Nm, QK::kMoment)},
      {"max_stress", StressExtremeJson(problem, model, t.structure.max_stress, true)},
      {"min_margin", StressExtremeJson(problem, model, t.structure.min_margin, false)},
      {"failure_probability",
       FailureProbabilityJson(problem, model, t.structure.failure_probability)},
      {"stations", stations}};
  return {{"units", UnitsJson(problem)}, {"trim", trim}};
}

std::string TrimTable(const Problem& problem, const BeamModel& model,
                      const std::vector<Lump>& lumps, const AeroSystem& s, const TrimResult& t,
                      const DivergenceResult& d) {
  const Units o{problem};
  const std::string P = o.label(QK::kStress), L = o.label(QK::kLength),
                    F = o.label(QK::kForce), M = o.label(QK::kMoment);
  std::string r = fmt::format("{}: static aeroelastic trim ({} lumps, {})\n\n",
                              problem.name, s.n, UnitsCaption(problem));
  const std::string Q = o.label(QK::kPressure);
  r += fmt::format("  q = {:.6g} {}   q_D = {} {}   q/q_D = {:.4f}\n", o(t.q_inf_Pa, QK::kPressure),
                   Q, Maybe(o(d.q_divergence_Pa, QK::kPressure)), Q,
                   d.diverges ? t.q_inf_Pa / d.q_divergence_Pa : 0.0);
  r += fmt::format("  alpha_p  {:10.5f} deg   (sting preset)\n", t.alpha_p_rad * kRadToDeg);
  const int m = s.bodies.front().lump;
  r += fmt::format("  theta_1  {:10.5f} deg   z_1 = {:.6g} {}   (lump {})\n",
                   t.x(s.n + m) * kRadToDeg, o(t.x(m), QK::kLength), L, m + 1);
  r += fmt::format("  alpha_T1 {:10.5f} deg\n", t.forces.bodies.front().alpha_T_rad * kRadToDeg);
  for (std::size_t k = 0; k < t.forces.bodies.size(); ++k) {
    const BodyLoads& b = t.forces.bodies[k];
    r += fmt::format("  body '{}': alpha_T {:.5f} deg, N {:.6g} {}, M {:.6g} {}, AF {:.6g} {}\n",
                     s.aero->bodies[k].mass, b.alpha_T_rad * kRadToDeg, o(b.normal_N, QK::kForce),
                     F, o(b.moment_Nm, QK::kMoment), M, o(b.axial_N, QK::kForce), F);
  }
  if (s.sum_C != 0.0) {
    double total = 0.0;
    for (double f : t.forces.sting_normal_N) total += f;
    r += fmt::format("  sting airloads: sum C_i = {:.4g}, {:.6g} {}\n", s.sum_C,
                     o(total, QK::kForce), F);
  }
  const StressExtreme& ms = t.structure.max_stress;
  r += fmt::format("  max stress {:.6g} {} at x = {:.6g} {} ({}), allowable {:.6g} {}, margin {:+.4f}{}\n",
                   o(ms.stress_Pa, QK::kStress), P, o(ms.x_m, QK::kLength), L,
                   model.section(ms.section).material.name, o(ms.allowable_Pa, QK::kStress), P,
                   ms.margin, ms.margin < 0 ? "  EXCEEDS THE ALLOWABLE" : "");
  const StressExtreme& mm = t.structure.min_margin;
  r += fmt::format("  min margin {:+.4f} at x = {:.6g} {} ({})\n", mm.margin,
                   o(mm.x_m, QK::kLength), L, model.section(mm.section).material.name);
  r += FailureProbabilityTable(problem, model, t.structure.failure_probability);
  r += fmt::format("\n  {:>3} {:>10} {:>12} {:>11} {:>12} {:>12}  {}\n", "#", "x [" + L + "]",
                   "z [" + L + "]", "theta [deg]", "Q_z [" + F + "]", "Q_th [" + M + "]", "lump");
  for (int i = 0; i < s.n; ++i)
    r += fmt::format("  {:>3} {:>10.5g} {:>12.6g} {:>11.6g} {:>12.6g} {:>12.6g}  {}\n", i + 1,
                     o(lumps[static_cast<std::size_t>(i)].x_m, QK::kLength), o(t.x(i), QK::kLength),
                     t.x(s.n + i) * kRadToDeg, o(t.forces.Q(i), QK::kForce),
                     o(t.forces.Q(s.n + i), QK::kMoment), lumps[static_cast<std::size_t>(i)].label);
  return r;
}

std::string DivergenceCsv(const Problem& problem, const nlohmann::json& json) {
  const Units o{problem};
  std::string c = fmt::format("lump,{},{},theta_deg\n", o.csv("x", QK::kLength), o.csv("z", QK::kLength));
  const nlohmann::json& shape = json["divergence"]["shape"];
  for (std::size_t i = 0; i < shape["stations"].size(); ++i)
    c += fmt::format("{},{:.10g},{:.10g},{:.10g}\n", i + 1, shape["stations"][i].get<double>(),
                     shape["z"][i].get<double>(), shape["theta_deg"][i].get<double>());
  return c;
}

std::vector<PlotOutcome> PlotDivergence(const std::string& directory, const Problem& problem,
                                        const nlohmann::json& json) {
  const Units o{problem};
  const nlohmann::json& d = json["divergence"];
  std::vector<PlotOutcome> out;
  if (!d["diverges"].get<bool>()) return out;
  const nlohmann::json& shape = d["shape"];
  const std::vector<double> x = shape["stations"].get<std::vector<double>>();
  const std::string title = fmt::format("Divergent shape at q_D = {:.4g} {} (largest |theta| = 1 deg)",
                                        d["q_divergence"].get<double>(), o.label(QK::kPressure));
  const std::string x_label = fmt::format("x [{}] (model end at 0, root at the right)", o.label(QK::kLength));
  out.push_back(WritePlot(directory, {"divergence_z", title, x_label, fmt::format("z [{}]", o.label(QK::kLength)),
                                      {{"z at the lumps", x, shape["z"].get<std::vector<double>>(), false, 1}}}));
  out.push_back(WritePlot(directory, {"divergence_theta", title, x_label, "theta [deg]",
                                      {{"theta at the lumps", x, shape["theta_deg"].get<std::vector<double>>(),
                                        false, 2}}}));
  return out;
}

std::string TrimCsv(const Problem& problem, const std::vector<Lump>& lumps, const TrimResult& t) {
  const Units o{problem};
  const int n = static_cast<int>(lumps.size());
  std::string c = fmt::format("lump,{},{},theta_deg,{},{}\n", o.csv("x", QK::kLength), o.csv("z", QK::kLength),
                              o.csv("Q_z", QK::kForce), o.csv("Q_theta", QK::kMoment));
  for (int i = 0; i < n; ++i)
    c += fmt::format("{},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g}\n", i + 1,
                     o(lumps[static_cast<std::size_t>(i)].x_m, QK::kLength), o(t.x(i), QK::kLength),
                     t.x(n + i) * kRadToDeg, o(t.forces.Q(i), QK::kForce),
                     o(t.forces.Q(n + i), QK::kMoment));
  return c;
}

}  // namespace sting

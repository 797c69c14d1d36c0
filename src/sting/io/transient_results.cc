#include "sting/io/transient_results.h"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "sting/core/constants.h"
#include "sting/io/results.h"

namespace sting {
namespace {

using QK = QuantityKind;

using Units = UnitConverter;

// A summary in output units: `scale` converts SI to them.
nlohmann::json SummaryJson(const SeriesSummary& s, double scale) {
  return {{"peak", s.peak * scale},
          {"time_of_peak", s.time_of_peak},
          {"mean", NumberOrNull(s.mean * scale)},
          {"oscillation_amplitude", NumberOrNull(s.oscillation_amplitude * scale)},
          {"frequency_hz", NumberOrNull(s.frequency_hz)},
          {"window_cycles", NumberOrNull(s.window_cycles)},
          {"oscillation_note", s.oscillation_note.empty() ? nlohmann::json(nullptr)
                                                          : nlohmann::json(s.oscillation_note)},
          {"settling_time", NumberOrNull(s.settling_time)},
          {"window_worst_deviation", NumberOrNull(s.window_worst_deviation * scale)}};
}

std::string Opt(double v, const char* unit) {
  return std::isfinite(v) ? fmt::format("{:.6g}{}", v, unit) : std::string("none");
}

}  // namespace

nlohmann::json SimulateJson(const Problem& problem, const BeamModel& model,
                            const TransientModel& system, const SimulationSettings& s,
                            const TransientResult& r) {
  const Units o{problem};
  const double to_len = 1.0 / o.unit(QK::kLength).to_si;
  nlohmann::json lumps = nlohmann::json::array();
  for (const auto& l : system.lump_list())
    lumps.push_back({{"x", o(l.x_m, QK::kLength)}, {"label", l.label}});
  double plunge = 0.0;
  for (double p : r.alpha_plunge1) plunge = std::fabs(p) > std::fabs(plunge) ? p : plunge;
  const std::string& material = model.section(r.peak_stress_section).material.name;
  nlohmann::json summary = {
      {"theta_1", SummaryJson(r.theta_1, kRadToDeg)},
      {"z_1", SummaryJson(r.z_1, to_len)},
      {"max_stress", {{"value", o(r.peak_stress, QK::kStress)},
                      {"time", r.peak_stress_time},
                      {"x", o(r.peak_stress_x, QK::kLength)},
                      {"material", material},
                      {"allowable", o(model.AllowableStress(r.peak_stress_section), QK::kStress)},
                      {"margin", NumberOrNull(r.peak_stress_margin)}}},
      {"min_margin", {{"value", NumberOrNull(r.min_margin)},
                      {"time", r.min_margin_time},
                      {"x", o(r.min_margin_x, QK::kLength)},
                      {"material", model.section(r.min_margin_section).material.name}}},
      {"alpha_plunge_1_peak_deg", plunge * kRadToDeg},
      {"failure_probability",
       r.failure_probability
           ? nlohmann::json{{"value", r.failure_probability->value},
                            {"time", r.failure_probability->time},
                            {"envelope", r.failure_probability->envelope}}
           : nlohmann::json(nullptr)},
      {"diverged", r.diverged},
      {"message", r.message}};
  nlohmann::json sim = {
      {"t_start", s.t_start_s},
      {"t_end", s.t_end_s},
      {"t_last", r.t.empty() ? s.t_start_s : r.t.back()},
      {"samples", r.t.size()},
      {"output_rate_hz", s.output_rate_Hz},
      {"integrator", NameOf(SimulationSettings::kIntegratorNames, s.integrator)},
      {"tolerance", s.tolerance},
      {"lumps", system.lumps()},
      {"lowest_frequency_hz", system.lowest_frequency_hz()},
      {"highest_frequency_hz", system.highest_frequency_hz()},
      {"steps", r.steps},
      {"rhs_evaluations", r.rhs_evaluations},
      {"friction_events", r.friction_events},
      {"window", {r.window.first, r.window.second}},
      {"settling_amplitude_deg", r.settling_amplitude_rad * kRadToDeg}};
  return {{"units", UnitsJson(problem)},
          {"simulation", sim},
          {"lumps", lumps},
          {"summary", summary}};
}

std::string SimulateTable(const Problem& problem, const BeamModel& model,
                          const TransientModel& system, const SimulationSettings& s,
                          const TransientResult& r) {
  const Units o{problem};
  const std::string L = o.label(QK::kLength), P = o.label(QK::kStress);
  std::string t = fmt::format("{}: transient, {} lumps, {} to {} s ({})\n", problem.name,
                              system.lumps(), s.t_start_s, s.t_end_s, UnitsCaption(problem));
  t += fmt::format("  {} steps, {} evaluations, {} friction events; lumped frequencies "
                   "{:.4g} to {:.4g} Hz\n",
                   r.steps, r.rhs_evaluations, r.friction_events, system.lowest_frequency_hz(),
                   system.highest_frequency_hz());
  t += fmt::format("  data window {} to {} s\n\n", r.window.first, r.window.second);
  auto row = [&](const char* name, const SeriesSummary& x, double scale, const std::string& unit) {
    return fmt::format(
        "  {:<8} peak {:>11.5g} {} at {:.5g} s; mean {} ; oscillation {} ; {} ; settled {}\n",
        name, x.peak * scale, unit, x.time_of_peak, Opt(x.mean * scale, (" " + unit).c_str()),
        Opt(x.oscillation_amplitude * scale, (" " + unit).c_str()),
        Opt(x.frequency_hz, " Hz"), Opt(x.settling_time, " s"));
  };
  t += row("theta_1", r.theta_1, kRadToDeg, "deg");
  t += row("z_1", r.z_1, 1.0 / UnitConverter{problem}.unit(QK::kLength).to_si, L);
  for (const auto* x : {&r.theta_1, &r.z_1})
    if (!x->oscillation_note.empty())
      t += fmt::format("  {}: {}\n", x == &r.theta_1 ? "theta_1" : "z_1", x->oscillation_note);
  t += fmt::format("  max stress {:.6g} {} at x = {:.5g} {} ({}), t = {:.5g} s, margin {:+.4f}\n",
                   o(r.peak_stress, QK::kStress), P, o(r.peak_stress_x, QK::kLength), L,
                   model.section(r.peak_stress_section).material.name, r.peak_stress_time,
                   r.peak_stress_margin);
  t += fmt::format("  min margin {:+.4f} at x = {:.5g} {} ({}), t = {:.5g} s{}\n", r.min_margin,
                   o(r.min_margin_x, QK::kLength), L,
                   model.section(r.min_margin_section).material.name, r.min_margin_time,
                   r.min_margin < 0 ? "  EXCEEDS THE ALLOWABLE" : "");
  if (r.failure_probability)
    t += fmt::format("  failure probability (Weibull) {:.4g} at t = {:.5g} s; of the stress "
                     "envelope over the run {:.4g}\n",
                     r.failure_probability->value, r.failure_probability->time,
                     r.failure_probability->envelope);
  t += fmt::format("  {}\n", r.diverged ? "DIVERGED: " + r.message : r.message);
  return t;
}

std::string SimulateCsv(const Problem& problem, const TransientResult& r) {
  const Units o{problem};
  // The model's z_1 and theta_1 lead; the other lumps follow (each column
  // once).
  std::string c = fmt::format("t_s,theta_1_deg,{},alpha_T_1_deg,alpha_plunge_1_deg,{},{},{}",
                              o.csv("z_1", QK::kLength), o.csv("z_nose", QK::kLength),
                              o.csv("root_moment", QK::kMoment), o.csv("max_stress", QK::kStress));
  for (int i = 2; i <= r.n; ++i)
    c += fmt::format(",{},theta_{}_deg", o.csv(fmt::format("z_{}", i), QK::kLength), i);
  c += "\n";
  for (std::size_t k = 0; k < r.t.size(); ++k) {
    const auto& q = r.q[k];
    c += fmt::format("{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}", r.t[k],
                     q(r.n) * kRadToDeg, o(q(0), QK::kLength), r.alpha_T1[k] * kRadToDeg,
                     r.alpha_plunge1[k] * kRadToDeg, o(r.z_nose[k], QK::kLength),
                     o(r.root_moment[k], QK::kMoment), o(r.max_stress[k], QK::kStress));
    for (int i = 1; i < r.n; ++i)
      c += fmt::format(",{:.9g},{:.9g}", o(q(i), QK::kLength), q(r.n + i) * kRadToDeg);
    c += "\n";
  }
  return c;
}

std::vector<PlotOutcome> PlotSimulation(const std::string& directory, const Problem& problem,
                                        const TransientResult& r) {
  const Units o{problem};
  std::vector<PlotOutcome> out;
  auto plot = [&](const char* name, const char* title, const std::string& y_label,
                  const SeriesSummary& s, double scale, int dof) {
    PlotSpec spec;
    spec.name = name;
    spec.title = title;
    spec.x_label = "t [s]";
    spec.y_label = y_label;
    PlotSeries trace{title, {}, {}, false, 1};
    for (std::size_t k = 0; k < r.t.size(); ++k) {
      trace.x.push_back(r.t[k]);
      trace.y.push_back(r.q[k](dof) * scale);
    }
    spec.series.push_back(trace);
    const double m = s.mean * scale, a = s.oscillation_amplitude * scale;
    if (std::isfinite(m))
      spec.series.push_back({"window mean", {r.window.first, r.window.second}, {m, m}, false, 2});
    if (std::isfinite(m) && std::isfinite(a)) {
      // Both lines of the envelope in one colour under one legend entry.
      spec.series.push_back({"envelope: mean +- oscillation amplitude", {r.window.first, r.window.second},
                             {m + a, m + a}, false, 3});
      spec.series.push_back({"", {r.window.first, r.window.second}, {m - a, m - a}, false, 3});
    }
    out.push_back(WritePlot(directory, spec));
  };
  plot("theta_1", "theta_1 (model rotation)", "theta_1 [deg]", r.theta_1, kRadToDeg, r.n);
  plot("z_1", "z_1 (model deflection)", "z_1 [" + o.label(QK::kLength) + "]", r.z_1,
       1.0 / UnitConverter{problem}.unit(QK::kLength).to_si, 0);
  return out;
}

}  // namespace sting

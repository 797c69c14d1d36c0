#include "sting/io/aeroelastic_results.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "sting/core/constants.h"
#include "sting/io/results.h"

namespace sting {
namespace {

using QK = QuantityKind;

// A table cell; "-" where undefined, and no "-0.0000" for a roundoff.
std::string Cell(double v, const char* format = "{:.6g}") {
  if (!std::isfinite(v)) return "-";
  const std::string s = fmt::format(fmt::runtime(format), v);
  return s.find_first_not_of("-0.") == std::string::npos ? fmt::format(fmt::runtime(format), 0.0) : s;
}

nlohmann::json Numbers(const std::vector<double>& v, double scale = 1.0) {
  nlohmann::json a = nlohmann::json::array();
  for (double x : v) a.push_back(NumberOrNull(x * scale));
  return a;
}

std::string Friction(const AeroelasticResult& r) {
  return r.friction_ignored ? "left out (the simulation block's friction is not linear)"
                            : "none in the problem (friction would be left out)";
}

}  // namespace

nlohmann::json AeroelasticJson(const Problem& problem, const AeroelasticContext& c,
                               const AeroelasticResult& r) {
  const UnitConverter o{problem};
  nlohmann::json units = UnitsJson(problem);
  units["real_part"] = "1/s";
  units["damping_ratio"] = "1";
  nlohmann::json modes = nlohmann::json::array();
  for (std::size_t k = 0; k < r.modes.size(); ++k) {
    const AeroelasticMode& m = r.modes[k];
    nlohmann::json overdamped = nlohmann::json::array();
    for (bool b : m.overdamped) overdamped.push_back(b);
    modes.push_back({{"index", k + 1},
                     {"structural_frequency_hz", m.structural_frequency_Hz},
                     {"frequency_hz", Numbers(m.frequency_Hz)},
                     {"undamped_frequency_hz", Numbers(m.undamped_frequency_Hz)},
                     {"damping_ratio", Numbers(m.damping_ratio)},
                     {"real_part", Numbers(m.real_part)},
                     {"overdamped", overdamped}});
  }
  nlohmann::json state = nlohmann::json::array();
  for (bool b : r.trimmed) state.push_back(b ? "trim" : "undeflected");
  const double stress = 1.0 / o.unit(QK::kPressure).to_si;
  return {{"units", units},
          {"q", Numbers(r.q_Pa, stress)},
          {"modes", modes},
          {"q_divergence", NumberOrNull(o(r.q_divergence_Pa, QK::kPressure))},
          {"q_flutter", NumberOrNull(o(r.q_flutter_Pa, QK::kPressure))},
          {"flutter_mode", r.flutter_mode >= 0 ? nlohmann::json(r.flutter_mode + 1)
                                               : nlohmann::json(nullptr)},
          {"q_max", o(c.q_max_Pa, QK::kPressure)},
          {"q_divergence_search_to", o(r.q_search_Pa, QK::kPressure)},
          {"divergence_check", c.divergence_check},
          {"divergence_note", c.divergence_note.empty() ? nlohmann::json(nullptr)
                                                        : nlohmann::json(c.divergence_note)},
          {"state", state},
          {"theta_1_deg", Numbers(r.theta_1_rad, kRadToDeg)},
          {"equilibrium_residual", Numbers(r.equilibrium_residual)},
          {"flow", {{"V", o(r.V_mps, QK::kVelocity)},
                    {"alpha_p_deg", r.alpha_p_rad * kRadToDeg},
                    {"source", c.flow_source},
                    {"t", c.flow_time_s}}},
          {"damping", {{"aerodynamic", r.V_mps > 0.0 ? "plunge and rate terms"
                                                      : "none (no velocity V)"},
                       {"structural", c.structural_damping},
                       {"friction", Friction(r)}}},
          {"lumps", c.lumps},
          {"finite_modes", r.finite_modes},
          {"infinite_roots", r.infinite_roots},
          {"eigenproblem", r.generalized ? "generalized (QZ; M singular)" : "standard (M invertible)"},
          {"tracking_points", r.tracking_points}};
}

std::string AeroelasticTable(const Problem& problem, const AeroelasticContext& c,
                             const AeroelasticResult& r) {
  const UnitConverter o{problem};
  const std::string P = o.label(QK::kPressure);
  std::string t = fmt::format("{}: aeroelastic modes against q ({} lumps, {})\n\n",
                              problem.name, c.lumps, UnitsCaption(problem));
  t += fmt::format("  flow       V = {:.6g} {}, alpha_p = {:.6g} deg ({})\n",
                   o(r.V_mps, QK::kVelocity), o.label(QK::kVelocity), r.alpha_p_rad * kRadToDeg,
                   c.flow_source);
  t += fmt::format("  damping    aerodynamic: {}; structural: {}; friction: {}\n",
                   r.V_mps > 0.0 ? "plunge and rate terms" : "none (no velocity V)",
                   c.structural_damping, Friction(r));
  t += fmt::format("  q_max      {:.6g} {}\n", o(c.q_max_Pa, QK::kPressure), P);
  t += fmt::format("  q_D        {} (a real root crosses zero; searched to {:.6g} {})\n",
                   std::isfinite(r.q_divergence_Pa)
                       ? fmt::format("{:.6g} {}", o(r.q_divergence_Pa, QK::kPressure), P)
                       : std::string("none"),
                   o(r.q_search_Pa, QK::kPressure), P);
  if (!c.divergence_note.empty()) t += fmt::format("             {}\n", c.divergence_note);
  t += fmt::format("  q_flutter  {}\n",
                   std::isfinite(r.q_flutter_Pa)
                       ? fmt::format("{:.6g} {} (mode {})", o(r.q_flutter_Pa, QK::kPressure), P,
                                     r.flutter_mode + 1)
                       : std::string("none in the range"));
  t += fmt::format("  modes      {} finite{}\n", r.finite_modes,
                   r.infinite_roots > 0
                       ? fmt::format(", {} infinite roots dropped (DOFs without inertia)",
                                     r.infinite_roots)
                       : std::string());
  t += "\n  f: damped frequency Im(lambda)/2pi [Hz]; f_n: undamped |lambda|/2pi [Hz]; zeta: "
       "damping ratio (> 1: overdamped)\n\n";
  t += fmt::format("  {:>10}", "q [" + P + "]");
  for (std::size_t k = 0; k < r.modes.size(); ++k)
    t += fmt::format("  {:>9} {:>9} {:>8}", fmt::format("f{}", k + 1), fmt::format("f_n{}", k + 1),
                     fmt::format("zeta{}", k + 1));
  t += "\n";
  bool untrimmed = false;
  for (std::size_t i = 0; i < r.q_Pa.size(); ++i) {
    t += fmt::format("  {:>10.5g}", o(r.q_Pa[i], QK::kPressure));
    for (const AeroelasticMode& m : r.modes)
      t += fmt::format("  {:>9} {:>9} {:>8}", Cell(m.frequency_Hz[i], "{:.4f}"),
                       Cell(m.undamped_frequency_Hz[i], "{:.4f}"),
                       Cell(m.damping_ratio[i], "{:.4f}"));
    if (!r.trimmed[i]) {
      t += " *";
      untrimmed = true;
    }
    t += "\n";
  }
  if (untrimmed)
    t += "\n  * no static trim at this q (at or past divergence): linearised about the "
         "undeflected sting\n";
  return t;
}

std::string AeroelasticCsv(const Problem& problem, const AeroelasticResult& r) {
  const UnitConverter o{problem};
  std::string t = o.csv("q", QK::kPressure) + ",state";
  for (std::size_t k = 0; k < r.modes.size(); ++k)
    t += fmt::format(",f{0}_Hz,f_n{0}_Hz,zeta{0},real_part{0}_per_s", k + 1);
  t += "\n";
  auto cell = [](double v) { return std::isfinite(v) ? fmt::format("{:.10g}", v) : std::string(); };
  for (std::size_t i = 0; i < r.q_Pa.size(); ++i) {
    t += fmt::format("{:.10g},{}", o(r.q_Pa[i], QK::kPressure), r.trimmed[i] ? "trim" : "undeflected");
    for (const AeroelasticMode& m : r.modes)
      t += "," + cell(m.frequency_Hz[i]) + "," + cell(m.undamped_frequency_Hz[i]) + "," +
           cell(m.damping_ratio[i]) + "," + cell(m.real_part[i]);
    t += "\n";
  }
  return t;
}

std::vector<PlotOutcome> PlotAeroelastic(const std::string& directory, const Problem& problem,
                                         const AeroelasticResult& r, double q_max_Pa) {
  const UnitConverter o{problem};
  const std::string q_label = "q [" + o.label(QK::kPressure) + "]";
  std::vector<PlotOutcome> out;
  auto plot = [&](const char* name, const char* title, const char* y_label, auto value) {
    PlotSpec spec;
    spec.name = name;
    spec.title = title;
    spec.x_label = q_label;
    spec.y_label = y_label;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (std::size_t k = 0; k < r.modes.size(); ++k) {
      PlotSeries s{fmt::format("mode {}", k + 1), {}, {}, false};
      for (std::size_t i = 0; i < r.q_Pa.size(); ++i) {
        const double v = value(r.modes[k], i);
        if (!std::isfinite(v)) continue;
        s.x.push_back(o(r.q_Pa[i], QK::kPressure));
        s.y.push_back(v);
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
      spec.series.push_back(s);
    }
    // Vertical marks at q_max and q_D across the data's range.
    auto mark = [&](const std::string& label, double q) {
      if (std::isfinite(q) && std::isfinite(lo) && q <= r.q_Pa.back() * (1.0 + 1e-9))
        spec.series.push_back({label, {o(q, QK::kPressure), o(q, QK::kPressure)}, {lo, hi}, false});
    };
    mark("q_max", q_max_Pa);
    mark("q_D", r.q_divergence_Pa);
    out.push_back(WritePlot(directory, spec));
  };
  plot("aeroelastic_frequency", "Damped frequency against q", "f = Im(lambda)/2pi [Hz]",
       [](const AeroelasticMode& m, std::size_t i) { return m.frequency_Hz[i]; });
  plot("aeroelastic_frequency_ratio", "Damped frequency over its value at q = 0",
       "f / f(q = 0)", [](const AeroelasticMode& m, std::size_t i) {
         return m.frequency_Hz[i] / m.structural_frequency_Hz;
       });
  plot("aeroelastic_damping", "Damping ratio against q (V-g)", "zeta",
       [](const AeroelasticMode& m, std::size_t i) { return m.damping_ratio[i]; });
  return out;
}

}  // namespace sting

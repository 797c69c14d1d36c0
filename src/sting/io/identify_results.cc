#include "sting/io/identify_results.h"

#include <fmt/format.h>

#include <cmath>

#include "sting/beam/beam_model.h"
#include "sting/beam/lumping.h"
#include "sting/io/identify_reader.h"
#include "sting/io/optimize_results.h"
#include "sting/io/results.h"

namespace sting {
namespace {

using QK = QuantityKind;

QK KindQuantity(IdentifyKind kind) {
  switch (kind) {
    case IdentifyKind::kCoulombForce: return QK::kForce;
    case IdentifyKind::kCoulombMoment: return QK::kMoment;
    case IdentifyKind::kRayleighMass: return QK::kFrequency;
    case IdentifyKind::kRayleighStiffness: return QK::kTime;
    case IdentifyKind::kJointKTheta: return QK::kRotationalStiffness;
    case IdentifyKind::kJointKz: return QK::kTranslationalStiffness;
    case IdentifyKind::kTimeShift: return QK::kTime;
    default: return QK::kDimensionless;
  }
}

QK SignalQuantity(TraceQuantity q) { return q == TraceQuantity::kTheta1 ? QK::kAngle : QK::kLength; }

std::string Unit(const UnitConverter& u, QK kind) {
  if (kind == QK::kDimensionless) return "1";
  if (kind == QK::kAngle) return "deg";
  return u.label(kind);
}

std::vector<double> Values(const IdentifyResult& r) {
  std::vector<double> v;
  for (const ParameterEstimate& p : r.parameters) v.push_back(p.value);
  return v;
}

nlohmann::json PerLumpJson(const PerLump& p, const UnitConverter& u, QK kind) {
  if (p.values.size() == 1) return u(p.values.front(), kind);
  nlohmann::json a = nlohmann::json::array();
  for (double v : p.values) a.push_back(u(v, kind));
  return a;
}

}  // namespace

QuantityKind ParameterQuantity(const IdentifySettings& s, std::size_t index) {
  const IdentifyParameter& p = s.parameters[index];
  if (p.kind == IdentifyKind::kOffset)
    return SignalQuantity(s.runs[static_cast<std::size_t>(p.run)].signals[static_cast<std::size_t>(p.signal)].quantity);
  return KindQuantity(p.kind);
}

nlohmann::json FittedProblemJson(const nlohmann::json& source, const Problem& problem,
                                 const IdentifyResult& result, const std::string& source_file,
                                 const std::string& target_file) {
  const IdentifySettings& s = *problem.identify;
  Problem fitted = problem;
  const int lumps = static_cast<int>(BuildLumps(problem, BeamModel(problem)).size());
  ApplyIdentified(s, Values(result), lumps, &fitted);
  const UnitConverter u{problem.units};  // a problem file: its own units, never the display's
  nlohmann::json out = source;
  bool scaled = false;
  std::vector<bool> joint_fitted(problem.joints.size(), false);
  for (const IdentifyParameter& p : s.parameters) {
    if (p.kind == IdentifyKind::kStiffnessScale) scaled = true;
    if (p.joint >= 0) joint_fitted[static_cast<std::size_t>(p.joint)] = true;
    if (!IsDamping(p.kind)) continue;
    nlohmann::json& d = out["simulation"]["damping"];
    const DampingSettings& f = fitted.simulation->damping;
    switch (p.kind) {
      case IdentifyKind::kFcof: d["fcof"] = PerLumpJson(f.fcof, u, QK::kDimensionless); break;
      case IdentifyKind::kFcom: d["fcom"] = PerLumpJson(f.fcom, u, QK::kDimensionless); break;
      case IdentifyKind::kCoulombForce: d["coulomb_force"] = PerLumpJson(f.coulomb_force, u, QK::kForce); break;
      case IdentifyKind::kCoulombMoment: d["coulomb_moment"] = PerLumpJson(f.coulomb_moment, u, QK::kMoment); break;
      case IdentifyKind::kViscousRatio: d["modal"] = f.modal_ratios; break;
      case IdentifyKind::kRayleighMass: d["rayleigh"]["mass"] = u(f.rayleigh_mass, QK::kFrequency); break;
      case IdentifyKind::kRayleighStiffness: d["rayleigh"]["stiffness"] = u(f.rayleigh_stiffness, QK::kTime); break;
      default: break;
    }
  }
  if (scaled) {
    nlohmann::json& define = out["materials"]["define"];
    if (!define.is_array()) define = nlohmann::json::array();
    for (const Section& sec : fitted.sections) {
      bool found = false;
      for (auto& e : define)
        if (e.value("name", "") == sec.material.name) {
          e["E"] = u(sec.material.youngs_modulus_Pa, QK::kStress);
          found = true;
        }
      if (!found) define.push_back({{"name", sec.material.name}, {"E", u(sec.material.youngs_modulus_Pa, QK::kStress)}});
    }
  }
  if (!problem.joints.empty()) {
    nlohmann::json& joints = source.contains("sting") && source["sting"].contains("joints")
                                 ? out["sting"]["joints"]
                                 : out["joints"];
    for (std::size_t i = 0; i < fitted.joints.size(); ++i) {
      if (!scaled && !joint_fitted[i]) continue;
      const Joint& j = fitted.joints[i];
      if (std::isfinite(j.k_theta_Nm_per_rad)) joints[i]["k_theta"] = u(j.k_theta_Nm_per_rad, QK::kRotationalStiffness);
      if (std::isfinite(j.k_z_N_per_m)) joints[i]["k_z"] = u(j.k_z_N_per_m, QK::kTranslationalStiffness);
    }
  }
  RebasePaths(&out, source_file, target_file);
  return out;
}

nlohmann::json IdentifyJson(const Problem& problem, const IdentifyResult& r) {
  const IdentifySettings& s = *problem.identify;
  const UnitConverter u{problem};
  nlohmann::json j;
  j["units"] = UnitsJson(problem);
  nlohmann::json params = nlohmann::json::object();
  for (std::size_t k = 0; k < r.parameters.size(); ++k) {
    const ParameterEstimate& p = r.parameters[k];
    const QK q = ParameterQuantity(s, k);
    params[p.name] = {{"parameter", ToString(p.kind)},
                      {"value", u(p.value, q)},
                      {"uncertainty", NumberOrNull(u(p.uncertainty, q))},
                      {"standard_error", NumberOrNull(u(p.standard_error, q))},
                      {"lower", u(p.lower, q)},
                      {"upper", u(p.upper, q)},
                      {"start", u(p.start, q)},
                      {"at_bound", p.at_bound},
                      {"unit", Unit(u, q)}};
  }
  j["parameters"] = params;
  j["residual_rms"] = r.residual_rms;
  j["objective"] = r.objective;
  j["rows"] = r.rows;
  j["warnings"] = r.warnings;
  nlohmann::json laws = nlohmann::json::array();
  for (const LawFit& l : r.laws) {
    nlohmann::json lp = nlohmann::json::object();
    for (const ParameterEstimate& p : l.parameters) lp[p.name] = u(p.value, KindQuantity(p.kind));
    laws.push_back({{"law", ToString(l.law)},
                    {"residual_rms", NumberOrNull(l.residual_rms)},
                    {"best", l.best},
                    {"parameters", lp},
                    {"status", l.status}});
  }
  j["damping_laws"] = laws;
  nlohmann::json runs = nlohmann::json::array();
  for (std::size_t k = 0; k < s.runs.size(); ++k) {
    const IdentifyRun& run = s.runs[k];
    nlohmann::json sig = nlohmann::json::array();
    for (const SignalFit& f : r.signals) {
      if (f.run != static_cast<int>(k)) continue;
      const QK q = SignalQuantity(f.quantity);
      sig.push_back({{"quantity", ToString(f.quantity)},
                     {"samples", f.t.size()},
                     {"residual_rms", u(f.residual_rms, q)},
                     {"scale", u(f.scale, q)},
                     {"mean", {{"measured", u(f.measured_mean, q)}, {"fitted", u(f.fitted_mean, q)}}},
                     {"oscillation_amplitude",
                      {{"measured", u(f.measured_amplitude, q)}, {"fitted", u(f.fitted_amplitude, q)}}},
                     {"unit", Unit(u, q)}});
    }
    runs.push_back({{"name", run.name},
                    {"file", run.file},
                    {"window", {run.window.first, run.window.second}},
                    {"signals", sig}});
  }
  j["runs"] = runs;
  nlohmann::json cal = nlohmann::json::array();
  for (const CalibrationFit& c : r.calibration) {
    nlohmann::json e = nlohmann::json::object();
    if (c.deflection_measured)
      e["deflection"] = {{"measured", u(*c.deflection_measured, QK::kLength)},
                         {"fitted", u(*c.deflection_fitted, QK::kLength)}};
    if (c.rotation_measured)
      e["rotation_deg"] = {{"measured", u(*c.rotation_measured, QK::kAngle)},
                           {"fitted", u(*c.rotation_fitted, QK::kAngle)}};
    cal.push_back(e);
  }
  j["calibration"] = cal;
  nlohmann::json freq = nlohmann::json::array();
  for (const FrequencyFit& f : r.frequencies)
    freq.push_back({{"mode", f.mode}, {"measured_hz", f.measured_hz}, {"fitted_hz", f.fitted_hz}});
  j["frequencies"] = freq;
  nlohmann::json corr = nlohmann::json::array();
  for (Eigen::Index a = 0; a < r.correlation.rows(); ++a) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index b = 0; b < r.correlation.cols(); ++b) row.push_back(NumberOrNull(r.correlation(a, b)));
    corr.push_back(row);
  }
  j["correlation"] = corr;
  j["condition"] = NumberOrNull(r.condition);
  j["fit"] = {{"algorithm", s.algorithm},
              {"starts", s.starts},
              {"staged", s.staged},
              {"stages", r.stages},
              {"status", r.status},
              {"converged", r.converged},
              {"interrupted", r.interrupted},
              {"evaluations", r.evaluations},
              {"seconds", r.seconds}};
  return j;
}

std::string IdentifyTable(const Problem& problem, const IdentifyResult& r) {
  const IdentifySettings& s = *problem.identify;
  const UnitConverter u{problem};
  std::string out = fmt::format("{}: identification, {} parameters from {} measured values ({})\n\n",
                                problem.name, r.parameters.size(), r.rows, UnitsCaption(problem));
  out += fmt::format("  {:<28} {:>13} {:>12}   {:<24} {}\n", "parameter", "value", "+- 95 %", "range", "unit");
  for (std::size_t k = 0; k < r.parameters.size(); ++k) {
    const ParameterEstimate& p = r.parameters[k];
    const QK q = ParameterQuantity(s, k);
    out += fmt::format("  {:<28} {:>13.6g} {:>12}   {:<24} {}{}\n", p.name, u(p.value, q),
                       std::isfinite(p.uncertainty) ? fmt::format("{:.3g}", u(p.uncertainty, q)) : "-", fmt::format("[{:.4g}, {:.4g}]", u(p.lower, q), u(p.upper, q)),
                       q == QK::kDimensionless ? "-" : Unit(u, q), p.at_bound ? "  (on a bound)" : "");
  }
  out += fmt::format("\n  residual rms {:.5g} (each row divided by its scale); {}; {} evaluations, {:.2f} s\n",
                     r.residual_rms, r.status, r.evaluations, r.seconds);
  for (const SignalFit& f : r.signals) {
    const QK q = SignalQuantity(f.quantity);
    out += fmt::format("  {} {}: rms {:.4g} {}; mean {:.5g} / {:.5g}; oscillation {:.5g} / {:.5g} "
                       "(measured / fitted)\n",
                       s.runs[static_cast<std::size_t>(f.run)].name, ToString(f.quantity),
                       u(f.residual_rms, q), Unit(u, q), u(f.measured_mean, q), u(f.fitted_mean, q),
                       u(f.measured_amplitude, q), u(f.fitted_amplitude, q));
  }
  for (std::size_t k = 0; k < r.calibration.size(); ++k) {
    const CalibrationFit& c = r.calibration[k];
    if (c.deflection_measured)
      out += fmt::format("  calibration {}: deflection {:.5g} / {:.5g} {}\n", k,
                         u(*c.deflection_measured, QK::kLength), u(*c.deflection_fitted, QK::kLength),
                         u.label(QK::kLength));
    if (c.rotation_measured)
      out += fmt::format("  calibration {}: rotation {:.5g} / {:.5g} deg\n", k,
                         u(*c.rotation_measured, QK::kAngle), u(*c.rotation_fitted, QK::kAngle));
  }
  for (const FrequencyFit& f : r.frequencies)
    out += fmt::format("  mode {}: {:.5g} / {:.5g} Hz (measured / fitted)\n", f.mode, f.measured_hz, f.fitted_hz);
  if (!r.laws.empty()) {
    out += "\n  damping laws (each fitted alone; residual rms over the traces):\n";
    for (const LawFit& l : r.laws) {
      std::string values;
      for (const ParameterEstimate& p : l.parameters)
        values += fmt::format(" {} = {:.5g}", p.name, u(p.value, KindQuantity(p.kind)));
      out += fmt::format("    {:<13} {:>10}{}  {}\n", ToString(l.law),
                         std::isfinite(l.residual_rms) ? fmt::format("{:.5g}", l.residual_rms) : "failed",
                         l.best ? " (best)" : "       ", values);
    }
  }
  if (!r.warnings.empty()) out += "\n";
  for (const std::string& w : r.warnings) out += fmt::format("  warning: {}\n", w);
  if (r.interrupted) out += "  interrupted: the best point so far\n";
  return out;
}

std::vector<PlotOutcome> PlotIdentify(const std::string& directory, const Problem& problem,
                                      const IdentifyResult& r) {
  const IdentifySettings& s = *problem.identify;
  const UnitConverter u{problem};
  std::vector<PlotOutcome> out;
  for (const SignalFit& f : r.signals) {
    const QK q = SignalQuantity(f.quantity);
    const std::string label = fmt::format("{} [{}]", ToString(f.quantity), Unit(u, q));
    PlotSeries measured{"measured", f.t, {}, true}, fitted{"fitted", f.t, {}, false},
        residual{"fitted - measured", f.t, {}, false};
    for (std::size_t i = 0; i < f.t.size(); ++i) {
      measured.y.push_back(u(f.measured[i], q));
      fitted.y.push_back(u(f.fitted[i], q));
      residual.y.push_back(u(f.fitted[i] - f.measured[i], q));
    }
    const std::string stem = fmt::format("identify_run{}_{}", f.run + 1, ToString(f.quantity));
    const std::string run = s.runs[static_cast<std::size_t>(f.run)].name;
    out.push_back(WritePlot(directory, {stem, fmt::format("{}: {} measured and fitted", run, ToString(f.quantity)),
                                        "t [s]", label, {measured, fitted}}));
    out.push_back(WritePlot(directory, {stem + "_residual", fmt::format("{}: {} residual", run, ToString(f.quantity)),
                                        "t [s]", label, {residual}}));
  }
  return out;
}

}  // namespace sting

#include "sting/io/modes_results.h"

#include <fmt/format.h>

#include <cmath>

#include "sting/io/results.h"

namespace sting {
namespace {

using QK = QuantityKind;

struct OutUnits {
  double length, mass, energy;  // SI per output unit
  // The energy unit is mass x length^2 / s^2 (lbf*in in US), so that the
  // shapes stay mass-normalised in any display units.
  explicit OutUnits(const UnitConverter& u)
      : length(u.unit(QK::kLength).to_si),
        mass(u.unit(QK::kMass).to_si),
        energy(mass * length * length) {}
};

nlohmann::json NullableNumbers(const std::vector<double>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (double x : v) a.push_back(std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr));
  return a;
}

// Mass-normalised shapes in the output units: phi_out = sqrt(E) D^-1 phi_SI
// with D = diag(length for z, 1 for theta) and E the energy unit, so that
// phi_out^T M_out phi_out = 1 in the file's units.
nlohmann::json ShapesJson(const Eigen::MatrixXd& shapes, int n_z, const OutUnits& u) {
  nlohmann::json all = nlohmann::json::array();
  for (Eigen::Index k = 0; k < shapes.cols(); ++k) {
    nlohmann::json mode = nlohmann::json::array();
    for (Eigen::Index i = 0; i < shapes.rows(); ++i)
      mode.push_back(shapes(i, k) * std::sqrt(u.energy) / (i < n_z ? u.length : 1.0));
    all.push_back(mode);
  }
  return all;
}

nlohmann::json ModalJson(const ModalResult& m, const std::vector<double>& reference, int n_z,
                         const OutUnits& u, bool with_shapes) {
  nlohmann::json stations = nlohmann::json::array();
  for (double x : m.stations_m) stations.push_back(x / u.length);
  nlohmann::json eff = nlohmann::json::array();
  for (double e : m.effective_mass_kg) eff.push_back(e / u.mass);
  nlohmann::json j = {{"frequencies_hz", m.frequencies_Hz},
                      {"errors", NullableNumbers(RelativeErrors(m.frequencies_Hz, reference))},
                      {"stations", stations},
                      {"effective_mass", eff},
                      {"total_mass", m.total_mass_kg / u.mass}};
  if (with_shapes) j["shapes"] = ShapesJson(m.shapes, n_z, u);
  return j;
}

std::string Percent(double e) {
  return std::isfinite(e) ? fmt::format("{:+.4f} %", 100 * e) : "-";
}

// Timoshenko against the main reference: f_T / f - 1 per mode.
nlohmann::json ShearJson(const ModesReport& r) {
  if (!r.shear) return nullptr;
  const auto effect = RelativeErrors(r.shear->solution.frequencies_Hz,
                                     r.reference.solution.frequencies_Hz);
  return {{"frequencies_hz", r.shear->solution.frequencies_Hz},
          {"effect", NullableNumbers(effect)},
          {"elements", r.shear->solution.elements},
          {"extrapolated", r.shear->extrapolated},
          {"relative_change", r.shear->relative_change},
          {"converged", r.shear->converged}};
}

}  // namespace

std::vector<double> RelativeErrors(const std::vector<double>& f, const std::vector<double>& ref) {
  std::vector<double> e;
  for (std::size_t k = 0; k < f.size(); ++k)
    e.push_back(k < ref.size() ? f[k] / ref[k] - 1.0 : NAN);
  return e;
}

nlohmann::json ModesJson(const Problem& problem, const ModesReport& r) {
  const OutUnits u{UnitConverter{problem}};
  const auto& ref = r.reference.solution;
  const int n = static_cast<int>(r.lumped.stations_m.size());
  nlohmann::json x = nlohmann::json::array();
  for (double v : ref.node_x_m) x.push_back(v / u.length);
  nlohmann::json ref_eff = nlohmann::json::array();
  for (double e : ref.effective_mass_kg) ref_eff.push_back(e / u.mass);
  nlohmann::json ref_shapes = nlohmann::json::array();
  for (Eigen::Index k = 0; k < ref.z_shapes.cols(); ++k) {
    nlohmann::json mode = nlohmann::json::array();
    for (Eigen::Index i = 0; i < ref.z_shapes.rows(); ++i)
      mode.push_back(ref.z_shapes(i, k) * std::sqrt(u.energy) / u.length);
    ref_shapes.push_back(mode);
  }
  nlohmann::json units = UnitsJson(problem);
  units["shapes"] = "mass-normalised in the units of the results (phi^T M phi = 1); theta entries per rad";
  const double rayleigh_error =
      ref.frequencies_Hz.empty() ? NAN : r.rayleigh.frequency_Hz / ref.frequencies_Hz[0] - 1.0;
  return {{"units", units},
          {"count", r.count},
          {"lumped", ModalJson(r.lumped, ref.frequencies_Hz, n, u, true)},
          {"lumped_translational",
           ModalJson(r.translational, ref.frequencies_Hz,
                     static_cast<int>(r.translational.stations_m.size()), u, true)},
          {"reference",
           {{"frequencies_hz", ref.frequencies_Hz},
            {"elements", ref.elements},
            {"dofs", ref.dofs},
            {"theory", ToString(r.reference.theory)},
            {"converged", r.reference.converged},
            {"tolerance", r.tolerance},
            {"relative_change", r.reference.relative_change},
            {"effective_mass", ref_eff},
            {"total_mass", ref.total_mass_kg / u.mass},
            {"x", x},
            {"shapes_z", ref_shapes},
            {"shear", ShearJson(r)}}},
          {"rayleigh",
           {{"frequency_hz", r.rayleigh.frequency_Hz},
            {"frequency_hz_without_masses", r.rayleigh.frequency_without_masses_Hz},
            {"error", std::isfinite(rayleigh_error) ? nlohmann::json(rayleigh_error)
                                                    : nlohmann::json(nullptr)}}}};
}

std::string ModesTable(const Problem& problem, const ModesReport& r) {
  const OutUnits u{UnitConverter{problem}};
  const auto& ref = r.reference.solution;
  const auto lumped_err = RelativeErrors(r.lumped.frequencies_Hz, ref.frequencies_Hz);
  const auto trans_err = RelativeErrors(r.translational.frequencies_Hz, ref.frequencies_Hz);
  std::string t = fmt::format("{}: natural frequencies ({})\n\n",
                              problem.name.empty() ? problem.file : problem.name,
                              UnitsCaption(problem));
  t += fmt::format("  {:>4} {:>14} {:>14} {:>12} {:>14} {:>12} {:>14}\n", "mode", "reference Hz",
                   "lumped 2n Hz", "error", "Eq. 11 Hz", "error",
                   "eff. mass [" + UnitConverter{problem}.label(QK::kMass) + "]");
  const std::size_t rows = std::max({ref.frequencies_Hz.size(), r.lumped.frequencies_Hz.size(),
                                     r.translational.frequencies_Hz.size()});
  auto cell = [](const std::vector<double>& v, std::size_t k, const char* spec) {
    return k < v.size() ? fmt::format(fmt::runtime(spec), v[k]) : std::string("-");
  };
  for (std::size_t k = 0; k < rows; ++k) {
    t += fmt::format("  {:>4} {:>14} {:>14} {:>12} {:>14} {:>12} {:>14}\n", k + 1,
                     cell(ref.frequencies_Hz, k, "{:.6g}"), cell(r.lumped.frequencies_Hz, k, "{:.6g}"),
                     k < lumped_err.size() ? Percent(lumped_err[k]) : "-",
                     cell(r.translational.frequencies_Hz, k, "{:.6g}"),
                     k < trans_err.size() ? Percent(trans_err[k]) : "-",
                     k < ref.effective_mass_kg.size()
                         ? fmt::format("{:.4g}", ref.effective_mass_kg[k] / u.mass)
                         : "-");
  }
  const double rayleigh_error =
      ref.frequencies_Hz.empty() ? NAN : r.rayleigh.frequency_Hz / ref.frequencies_Hz[0] - 1.0;
  t += fmt::format("\n  Rayleigh (Eq. 4): {:.6g} Hz ({} against the reference first mode)\n",
                   r.rayleigh.frequency_Hz, Percent(rayleigh_error));
  if (r.shear && !r.shear->solution.frequencies_Hz.empty()) {
    const auto effect = RelativeErrors(r.shear->solution.frequencies_Hz, ref.frequencies_Hz);
    std::string list;
    for (std::size_t k = 0; k < std::min<std::size_t>(effect.size(), 3); ++k)
      list += (k ? ", " : "") + Percent(effect[k]);
    t += fmt::format("  shear deformation (Timoshenko): modes 1-3 change by {}{}\n", list,
                     r.shear->converged ? "" : " (NOT CONVERGED)");
  }
  t += fmt::format("  reference: {} finite elements, {} beam, {} (last change {:.2e}, tolerance {:.0e})\n",
                   ref.elements, ToString(r.reference.theory),
                   r.reference.converged ? "converged" : "NOT CONVERGED",
                   r.reference.relative_change, r.tolerance);
  t += fmt::format("  lumped: {} lumps ({} DOF); Eq. 11: {} point masses\n", r.lump_count,
                   2 * r.lump_count, r.translational.stations_m.size());
  return t;
}

std::string ModesCsv(const Problem&, const ModesReport& r) {
  const auto& ref = r.reference.solution;
  const auto le = RelativeErrors(r.lumped.frequencies_Hz, ref.frequencies_Hz);
  const auto te = RelativeErrors(r.translational.frequencies_Hz, ref.frequencies_Hz);
  // Errors in percent, as the table shows them.
  std::string t = "mode,reference_Hz,lumped_Hz,lumped_error_percent,translational_Hz,translational_error_percent\n";
  const std::size_t rows = std::max({ref.frequencies_Hz.size(), r.lumped.frequencies_Hz.size(),
                                     r.translational.frequencies_Hz.size()});
  auto cell = [](const std::vector<double>& v, std::size_t k) {
    return k < v.size() && std::isfinite(v[k]) ? fmt::format("{:.12g}", v[k]) : std::string();
  };
  auto percent = [](const std::vector<double>& v, std::size_t k) {
    return k < v.size() && std::isfinite(v[k]) ? fmt::format("{:.12g}", 100.0 * v[k]) : std::string();
  };
  for (std::size_t k = 0; k < rows; ++k)
    t += fmt::format("{},{},{},{},{},{}\n", k + 1, cell(ref.frequencies_Hz, k),
                     cell(r.lumped.frequencies_Hz, k), percent(le, k),
                     cell(r.translational.frequencies_Hz, k), percent(te, k));
  return t;
}

PlotOutcome PlotModeShapes(const std::string& directory, const Problem& problem,
                           const ModesReport& r) {
  const OutUnits u{UnitConverter{problem}};
  const auto& ref = r.reference.solution;
  PlotSpec spec;
  spec.name = "mode_shapes";
  spec.title = (problem.name.empty() ? std::string("sting") : problem.name) + ": mode shapes";
  spec.x_label = "x [" + UnitConverter{problem}.label(QK::kLength) + "] (model end at 0, root at the right)";
  spec.y_label = "z / max |z|";
  const int n = static_cast<int>(r.lumped.stations_m.size());
  const int modes = std::min<int>(4, static_cast<int>(ref.frequencies_Hz.size()));
  for (int k = 0; k < modes; ++k) {
    PlotSeries line;
    line.color = k + 1;
    line.title = fmt::format("mode {} reference {:.4g} Hz", k + 1, ref.frequencies_Hz[k]);
    const double scale = ref.z_shapes.col(k).cwiseAbs().maxCoeff();
    for (Eigen::Index i = 0; i < ref.z_shapes.rows(); ++i) {
      line.x.push_back(ref.node_x_m[static_cast<std::size_t>(i)] / u.length);
      line.y.push_back(ref.z_shapes(i, k) / scale);
    }
    spec.series.push_back(line);
    if (k < r.lumped.shapes.cols()) {
      PlotSeries points;
      points.points = true;
      points.color = k + 1;
      points.title = fmt::format("mode {} lumped {:.4g} Hz", k + 1, r.lumped.frequencies_Hz[k]);
      const double s = r.lumped.shapes.col(k).head(n).cwiseAbs().maxCoeff();
      for (int i = 0; i < n; ++i) {
        points.x.push_back(r.lumped.stations_m[i] / u.length);
        points.y.push_back(r.lumped.shapes(i, k) / s);
      }
      spec.series.push_back(points);
    }
  }
  return WritePlot(directory, spec);
}

}  // namespace sting

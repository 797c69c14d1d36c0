#include "sting/core/version.h"
#include "sting/io/results.h"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "sting/aero/aero_system.h"
#include "sting/core/constants.h"
#include "sting/core/errors.h"
#include "sting/core/station.h"
#include "sting/io/weibull_results.h"

namespace sting {
namespace {

using QK = QuantityKind;

using Out = UnitConverter;

const std::string& MaterialOf(const BeamModel& model, int section) {
  return model.section(section).material.name;
}

// The first non-finite number and the station (the "x" of the innermost
// object around it that has one, NaN if none).
void FindNonFinite(const nlohmann::json& j, const std::string& path, double x,
                   std::string* found, double* found_x) {
  if (!found->empty()) return;
  if (j.is_number_float() && !std::isfinite(j.get<double>())) {
    *found = path.empty() ? "/" : path;
    *found_x = x;
  } else if (j.is_object()) {
    if (j.contains("x") && j["x"].is_number() && std::isfinite(j["x"].get<double>())) x = j["x"].get<double>();
    for (const auto& [k, v] : j.items()) FindNonFinite(v, path + "/" + k, x, found, found_x);
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i)
      FindNonFinite(j[i], path + "/" + std::to_string(i), x, found, found_x);
  }
}

// The lumps (x, m, Iy about the station and about the cg, cg offsets).
nlohmann::json LumpsJson(const std::vector<Lump>& lumps, const UnitConverter& o) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& l : lumps)
    list.push_back({{"x", o(l.x_m, QK::kLength)},
                    {"mass", o(l.mass_kg, QK::kMass)},
                    {"Iy", o(l.inertia_station_kgm2, QK::kMassInertia)},
                    {"Iy_cg", o(l.InertiaAboutCg(), QK::kMassInertia)},
                    {"cg", {o(l.cg_dx_m, QK::kLength), o(l.cg_dz_m, QK::kLength)}},
                    {"label", l.label}});
  return list;
}

}  // namespace

nlohmann::json NumberOrNull(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

void CheckFinite(const nlohmann::json& document, const std::string& what, const Problem& problem) {
  std::string found;
  double x = NAN;
  FindNonFinite(document, "", NAN, &found, &x);
  if (found.empty()) return;
  std::string where;
  if (std::isfinite(x)) {
    // The input that made it: the section holding the station.
    const UnitInfo length = UnitConverter{problem}.unit(QK::kLength);
    const double x_m = x * length.to_si;
    double start = 0.0;
    for (std::size_t k = 0; k < problem.sections.size(); ++k) {
      const Section& s = problem.sections[k];
      if (x_m <= start + s.length_m * (1 + 1e-12) || k + 1 == problem.sections.size()) {
        where = fmt::format(" (at x = {:.6g} {}: /sting/sections/{}, {}, r {:.6g} to {:.6g} {}, hole {:.6g} {})", x,
                            length.label, k, s.material.name, s.r_start_m / length.to_si,
                            s.r_end_m / length.to_si, length.label, s.r_hole_m / length.to_si, length.label);
        break;
      }
      start += s.length_m;
    }
  }
  throw NumericalError(fmt::format("{}: the result {} is not a finite number{}", what, found, where));
}

nlohmann::json ProgramJson(const std::string& input_sha256) {
  return {{"name", "sting"},
          {"version", std::string(ProgramVersion())},
          {"commit", std::string(ProgramCommit())},
          {"problem_sha256", input_sha256.empty() ? nlohmann::json(nullptr) : nlohmann::json(input_sha256)}};
}

std::string UnitsCaption(const Problem& problem) {
  const std::string system = ToString(problem.units) + " units";
  return problem.display.name.empty() ? system : system + ", results in " + problem.display.name;
}

nlohmann::json UnitsJson(const UnitConverter& units) {
  const Out o{units};
  const std::string f = o.label(QK::kForce), l = o.label(QK::kLength),
                    m = o.label(QK::kMoment);
  // z per moment: 1/force when the moment unit is force x length.
  const double F = o.unit(QK::kForce).to_si, L = o.unit(QK::kLength).to_si, M = o.unit(QK::kMoment).to_si;
  const bool consistent = std::fabs(M - F * L) <= 1e-12 * M;
  // A compound unit below the line in brackets ("rad/(lbf*in)").
  auto below = [](const std::string& u) {
    return u.find_first_of("*/") == std::string::npos ? u : "(" + u + ")";
  };
  const std::string ctm = consistent ? "1/" + below(f) : l + "/" + below(m);
  nlohmann::json j = {{"system", ToString(units.display.system)},
          {"length", l},
          {"deflection", l},
          {"rotation", "deg"},
          {"force", f},
          {"weight", f},
          {"moment", m},
          {"shear", f},
          {"stress", o.label(QK::kStress)},
          {"strain", "1"},
          {"dynamic_pressure", o.label(QK::kPressure)},
          {"area", o.label(QK::kArea)},
          {"volume", o.label(QK::kVolume)},
          {"velocity", o.label(QK::kVelocity)},
          {"time", "s"},
          {"mass", o.label(QK::kMass)},
          {"inertia", o.label(QK::kMassInertia)},
          {"frequency", "Hz"},
          {"CTF", l + "/" + below(f)},
          {"CTM", ctm},
          {"CAF", "rad/" + below(f)},
          {"CAM", "rad/" + below(m)},
          {"K_zz", o.label(QK::kTranslationalStiffness)},
          {"K_ztheta", below(f) + "/rad"},
          {"K_thetatheta", o.label(QK::kRotationalStiffness)}};
  // The lower off-diagonal block of K, theta against z, where the moment
  // unit is not force x length (a moment chosen apart).
  if (!consistent) j["K_thetaz"] = m + "/" + below(l);
  if (!units.display.name.empty()) j["display"] = units.display.name;
  return j;
}

// ---------------------------------------------------------------- check

namespace {
// The time histories of the aerodynamics block: their form, span and, for a
// least-squares fit, its residual (in the history's own units).
nlohmann::json HistoryJson(const TimeHistory& h, QK kind, const Out& o) {
  nlohmann::json j = {{"form", h.Describe()}};
  if (h.IsBounded()) j["span"] = {h.Span().first, h.Span().second};
  if (h.fit())
    j["fit"] = {{"samples", h.fit()->samples},
                {"rms", o(h.fit()->rms, kind)},
                {"max_abs", o(h.fit()->max_abs, kind)},
                {"data_rms", o(h.fit()->data_rms, kind)}};
  return j;
}

const char* StingLoadsMode(StingAirloads::Mode m) { return NameOf(kStingLoadsModeNames, m, "none"); }

nlohmann::json AerodynamicsJson(const Problem& problem, const BeamModel& model,
                                const std::vector<Lump>& lumps) {
  if (!problem.aerodynamics) return nullptr;
  const Out o{problem};
  const Aerodynamics& a = *problem.aerodynamics;
  nlohmann::json h = {{"q", HistoryJson(a.flow.q, QK::kPressure, o)},
                      {"V", HistoryJson(a.flow.V, QK::kVelocity, o)},
                      {"alpha_p", HistoryJson(a.flow.alpha_p, QK::kAngle, o)},
                      {"x_o", HistoryJson(a.flow.x_o, QK::kLength, o)},
                      {"z_o", HistoryJson(a.flow.z_o, QK::kLength, o)}};
  if (a.measured_normal) h["N_T1"] = HistoryJson(*a.measured_normal, QK::kForce, o);
  if (a.measured_moment) h["M_T1"] = HistoryJson(*a.measured_moment, QK::kMoment, o);
  nlohmann::json bodies = nlohmann::json::array();
  for (const auto& b : a.bodies) bodies.push_back(b.mass);
  // The sting airloads per lump, as the analyses apply them.
  const StingLoadCoefficients st = StingAirloadCoefficients(problem, model, lumps);
  nlohmann::json C = nlohmann::json::array(), area = nlohmann::json::array();
  for (std::size_t i = 0; i < lumps.size(); ++i) {
    C.push_back(st.C[i]);
    area.push_back(o(st.planform_m2[i], QK::kArea));
  }
  return {{"q_max", o(a.q_max_Pa, QK::kPressure)},
          {"bodies", bodies},
          {"histories", h},
          {"sting_loads", {{"mode", StingLoadsMode(a.sting.mode)},
                           {"sum_C", st.sum},
                           {"shielded_to", o(a.sting.shielded_to_m, QK::kLength)},
                           {"C", C},
                           {"planform_area", area}}}};
}
}  // namespace

nlohmann::json CheckJson(const Problem& problem, const BeamModel& model,
                         const std::vector<Lump>& lumps) {
  const Out o{problem};
  nlohmann::json sections = nlohmann::json::array();
  for (int k = 0; k < model.section_count(); ++k) {
    const Section& s = model.section(k);
    const double mass =
        IntegrateSegment(model, model.section_start(k), model.section_start(k + 1))
            .mass_kg;
    sections.push_back({{"x_start", o(model.section_start(k), QK::kLength)},
                        {"x_end", o(model.section_start(k + 1), QK::kLength)},
                        {"length", o(s.length_m, QK::kLength)},
                        {"r_start", o(s.r_start_m, QK::kLength)},
                        {"r_end", o(s.r_end_m, QK::kLength)},
                        {"r_hole", o(s.r_hole_m, QK::kLength)},
                        {"material", s.material.name},
                        {"E", o(s.material.youngs_modulus_Pa, QK::kStress)},
                        {"yield_stress", o(s.material.yield_stress_Pa, QK::kStress)},
                        {"allowable", o(model.AllowableStress(k), QK::kStress)},
                        {"brittle", s.material.brittle},
                        {"mass", o(mass, QK::kMass)},
                        {"weight", o(mass * kStandardGravity, QK::kForce)}});
  }
  nlohmann::json masses = nlohmann::json::array();
  for (const auto& m : problem.masses)
    masses.push_back({{"name", m.name},
                      {"x", o(m.x_m, QK::kLength)},
                      {"mass", o(m.mass_kg, QK::kMass)},
                      {"weight", o(m.mass_kg * kStandardGravity, QK::kForce)},
                      {"Iy_cg", o(m.inertia_cg_kgm2, QK::kMassInertia)},
                      {"Iy", o(m.InertiaAboutStation(), QK::kMassInertia)},
                      {"cg", {o(m.cg_dx_m, QK::kLength), o(m.cg_dz_m, QK::kLength)}}});
  const nlohmann::json lump_json = LumpsJson(lumps, o);
  nlohmann::json cases = nlohmann::json::array();
  for (const auto& c : problem.load_cases)
    cases.push_back({{"name", c.name},
                     {"self_weight", c.self_weight},
                     {"forces", c.forces.size()},
                     {"moments", c.moments.size()}});
  nlohmann::json joints = nlohmann::json::array();
  for (const auto& j : problem.joints)
    joints.push_back({{"x", o(j.x_m, QK::kLength)},
                      {"k_theta", NumberOrNull(o(j.k_theta_Nm_per_rad, QK::kRotationalStiffness))},
                      {"k_z", NumberOrNull(o(j.k_z_N_per_m, QK::kTranslationalStiffness))}});
  const double mass = IntegrateSegment(model, 0.0, model.length()).mass_kg;
  return {{"name", problem.name},
          {"units", UnitsJson(problem)},
          {"sting", {{"length", o(model.length(), QK::kLength)},
                     {"mass", o(mass, QK::kMass)},
                     {"weight", o(mass * kStandardGravity, QK::kForce)},
                     {"sections", sections}}},
          {"joints", joints},
          {"masses", masses},
          {"load_cases", cases},
          {"lumps", lump_json},
          {"safety_factor", problem.safety_factor},
          {"aerodynamics", AerodynamicsJson(problem, model, lumps)}};
}

std::string CheckTable(const Problem& problem, const BeamModel& model,
                       const std::vector<Lump>& lumps) {
  const Out o{problem};
  const std::string L = o.label(QK::kLength), S = o.label(QK::kStress),
                    W = o.label(QK::kForce);
  std::string t;
  t += fmt::format("Problem: {}\nFile: {}\nUnits: {}\n\n",
                   problem.name.empty() ? "(unnamed)" : problem.name,
                   problem.file, UnitsCaption(problem));
  const double mass = IntegrateSegment(model, 0.0, model.length()).mass_kg;
  t += fmt::format("Sting: length {:.6g} {}, weight {:.6g} {}, {} section(s)\n",
                   o(model.length(), QK::kLength), L,
                   o(mass * kStandardGravity, QK::kForce), W,
                   model.section_count());
  t += fmt::format("  {:>3} {:>10} {:>10} {:>9} {:>9} {:>9}  {:<22} {:>11} {:>11} {:>10}\n",
                   "#", "x0 [" + L + "]", "x1 [" + L + "]", "r_start", "r_end",
                   "r_hole", "material", "E [" + S + "]", "allow [" + S + "]",
                   "weight");
  for (int k = 0; k < model.section_count(); ++k) {
    const Section& s = model.section(k);
    const double m = IntegrateSegment(model, model.section_start(k),
                                      model.section_start(k + 1)).mass_kg;
    t += fmt::format("  {:>3} {:>10.4f} {:>10.4f} {:>9.4f} {:>9.4f} {:>9.4f}  {:<22} {:>11.4g} {:>11.4g} {:>10.4g}\n",
                     k + 1, o(model.section_start(k), QK::kLength),
                     o(model.section_start(k + 1), QK::kLength),
                     o(s.r_start_m, QK::kLength), o(s.r_end_m, QK::kLength),
                     o(s.r_hole_m, QK::kLength),
                     s.material.name + (s.material.brittle ? " (brittle)" : ""),
                     o(s.material.youngs_modulus_Pa, QK::kStress),
                     o(model.AllowableStress(k), QK::kStress),
                     o(m * kStandardGravity, QK::kForce));
  }
  if (!problem.joints.empty()) {
    t += "\nJoints:\n";
    for (const auto& j : problem.joints)
      t += fmt::format("  x = {:.6g} {}  k_theta = {}  k_z = {}\n", o(j.x_m, QK::kLength), L,
                       std::isfinite(j.k_theta_Nm_per_rad)
                           ? fmt::format("{:.6g} {}", o(j.k_theta_Nm_per_rad, QK::kRotationalStiffness),
                                         o.label(QK::kRotationalStiffness))
                           : "rigid",
                       std::isfinite(j.k_z_N_per_m)
                           ? fmt::format("{:.6g} {}", o(j.k_z_N_per_m, QK::kTranslationalStiffness),
                                         o.label(QK::kTranslationalStiffness))
                           : "rigid");
  }
  t += fmt::format("\nMasses: {}\n", problem.masses.size());
  for (const auto& m : problem.masses)
    t += fmt::format("  {:<16} x = {:.6g} {}  weight {:.6g} {}  Iy_cg {:.6g} {}  cg ({:.6g}, {:.6g}) {}\n",
                     m.name, o(m.x_m, QK::kLength), L,
                     o(m.mass_kg * kStandardGravity, QK::kForce), W,
                     o(m.inertia_cg_kgm2, QK::kMassInertia), o.label(QK::kMassInertia),
                     o(m.cg_dx_m, QK::kLength), o(m.cg_dz_m, QK::kLength), L);
  t += fmt::format("\nLoad cases: {}\n", problem.load_cases.size());
  for (const auto& c : problem.load_cases)
    t += fmt::format("  {:<24} self weight: {:<3}  forces: {}  moments: {}\n", c.name,
                     c.self_weight ? "yes" : "no", c.forces.size(), c.moments.size());
  const bool loads = problem.aerodynamics &&
                     problem.aerodynamics->sting.mode != StingAirloads::Mode::kNone;
  const StingLoadCoefficients st = StingAirloadCoefficients(problem, model, lumps);
  t += fmt::format("\nLumps: {} ({} segments + masses)\n", lumps.size(),
                   problem.LumpSegmentCount());
  t += fmt::format("  {:>3} {:>12} {:>14} {:>14}{}  {}\n", "#", "x [" + L + "]",
                   "mass", "Iy", loads ? fmt::format(" {:>9}", "C_i") : "", "from");
  for (std::size_t i = 0; i < lumps.size(); ++i)
    t += fmt::format("  {:>3} {:>12.6g} {:>14.6g} {:>14.6g}{}  {}\n", i + 1,
                     o(lumps[i].x_m, QK::kLength), o(lumps[i].mass_kg, QK::kMass),
                     o(lumps[i].inertia_station_kgm2, QK::kMassInertia),
                     loads ? fmt::format(" {:>9.4f}", st.C[i]) : "", lumps[i].label);
  t += fmt::format("  (mass in {}, Iy about the station in {})\n", o.label(QK::kMass),
                   o.label(QK::kMassInertia));
  if (loads) {
    const StingAirloads& sl = problem.aerodynamics->sting;
    t += fmt::format("  sting airloads N_T_i = C_i N_T_1 ({}): sum C_i = {:.6g}{}\n",
                     StingLoadsMode(sl.mode), st.sum,
                     sl.mode == StingAirloads::Mode::kGiven
                         ? ""
                         : fmt::format(", none ahead of x = {:.6g} {}",
                                       o(sl.shielded_to_m, QK::kLength), L));
  }
  return t;
}

// ---------------------------------------------------------------- static

namespace {
nlohmann::json ExtremeJson(const Out& o, const BeamModel& model,
                           const StressExtreme& e, bool with_stress) {
  nlohmann::json j = {{"x", o(e.x_m, QK::kLength)},
                      {"material", MaterialOf(model, e.section)}};
  if (with_stress) {
    j["value"] = o(e.stress_Pa, QK::kStress);
    j["allowable"] = o(e.allowable_Pa, QK::kStress);
    j["margin"] = NumberOrNull(e.margin);
  } else {
    j["value"] = NumberOrNull(e.margin);
    j["stress"] = o(e.stress_Pa, QK::kStress);
    j["allowable"] = o(e.allowable_Pa, QK::kStress);
  }
  return j;
}
}  // namespace

nlohmann::json StressExtremeJson(const UnitConverter& units, const BeamModel& model,
                                 const StressExtreme& extreme, bool with_stress) {
  return ExtremeJson(Out{units}, model, extreme, with_stress);
}

nlohmann::json StaticJson(const Problem& problem, const BeamModel& model,
                          const std::vector<StaticResult>& cases,
                          const RayleighResult& rayleigh) {
  const Out o{problem};
  nlohmann::json out_cases = nlohmann::json::array();
  for (const auto& c : cases) {
    nlohmann::json stations = nlohmann::json::array();
    for (const auto& s : c.stations) {
      nlohmann::json row = {{"x", o(s.x_m, QK::kLength)},
                            {"deflection", o(s.deflection_m, QK::kLength)},
                            {"rotation_deg", s.rotation_rad * kRadToDeg},
                            {"moment", o(s.moment_Nm, QK::kMoment)},
                            {"shear", o(s.shear_N, QK::kForce)}};
      if (s.on_sting) {
        row["stress"] = o(s.stress_Pa, QK::kStress);
        row["strain"] = s.strain;
        row["material"] = MaterialOf(model, s.section);
        row["allowable"] = o(s.allowable_Pa, QK::kStress);
        row["margin"] = NumberOrNull(Margin(s.allowable_Pa, s.stress_Pa));
      } else {
        row["stress"] = nullptr;
        row["strain"] = nullptr;
        row["material"] = nullptr;
        row["allowable"] = nullptr;
        row["margin"] = nullptr;
      }
      stations.push_back(row);
    }
    out_cases.push_back(
        {{"name", c.name},
         {"tip", {{"deflection", o(c.tip_deflection_m, QK::kLength)},
                  {"rotation_deg", c.tip_rotation_rad * kRadToDeg}}},
         {"max_stress", ExtremeJson(o, model, c.max_stress, true)},
         {"min_margin", ExtremeJson(o, model, c.min_margin, false)},
         {"failure_probability", FailureProbabilityJson(problem, model, c.failure_probability)},
         {"stations", stations}});
  }
  const double mass = IntegrateSegment(model, 0.0, model.length()).mass_kg;
  return {{"units", UnitsJson(problem)},
          {"sting", {{"length", o(model.length(), QK::kLength)},
                     {"mass", o(mass, QK::kMass)},
                     {"weight", o(mass * kStandardGravity, QK::kForce)}}},
          {"load_cases", out_cases},
          {"rayleigh", {{"frequency_hz", rayleigh.frequency_Hz},
                        {"frequency_hz_without_masses",
                         rayleigh.frequency_without_masses_Hz}}}};
}

std::string StaticTable(const Problem& problem, const BeamModel& model,
                        const std::vector<StaticResult>& cases,
                        const RayleighResult& rayleigh) {
  const Out o{problem};
  const std::string L = o.label(QK::kLength), S = o.label(QK::kStress),
                    M = o.label(QK::kMoment);
  std::string t = fmt::format("{}: static analysis ({})\n",
                              problem.name.empty() ? problem.file : problem.name,
                              UnitsCaption(problem));
  for (const auto& c : cases) {
    t += fmt::format("\nLoad case '{}'\n", c.name);
    t += fmt::format("  tip deflection {:.6g} {}, tip rotation {:.6g} deg\n",
                     o(c.tip_deflection_m, QK::kLength), L,
                     c.tip_rotation_rad * kRadToDeg);
    const auto& ms = c.max_stress;
    t += fmt::format("  max stress     {:.6g} {} at x = {:.6g} {} ({}), allowable {:.6g} {}, margin {}\n",
                     o(ms.stress_Pa, QK::kStress), S, o(ms.x_m, QK::kLength), L,
                     MaterialOf(model, ms.section), o(ms.allowable_Pa, QK::kStress), S,
                     std::isfinite(ms.margin) ? fmt::format("{:+.4f}", ms.margin) : "none");
    const auto& mm = c.min_margin;
    t += fmt::format("  min margin     {} at x = {:.6g} {} ({})\n",
                     std::isfinite(mm.margin) ? fmt::format("{:+.4f}", mm.margin) : "none",
                     o(mm.x_m, QK::kLength), L, MaterialOf(model, mm.section));
    if (mm.margin < 0.0)
      t += "  WARNING: the stress exceeds the allowable (negative margin)\n";
    t += FailureProbabilityTable(problem, model, c.failure_probability);
    t += fmt::format("  {:>11} {:>13} {:>12} {:>14} {:>12} {:>11} {:>9}  {}\n",
                     "x [" + L + "]", "z [" + L + "]", "theta [deg]",
                     "M [" + M + "]", "stress [" + S + "]", "strain", "margin",
                     "material");
    const double length = model.length();
    auto row = [&](const StationResult& s, int section, double stress, double allowable,
                   const std::string& where) {
      const double margin = Margin(allowable, stress);
      const double E = model.section(section).material.youngs_modulus_Pa;
      // The governing stations, marked: always in the table
      // (StaticOptions::governing_stations).
      const bool at_max = SameStation(s.x_m, ms.x_m, length) && section == ms.section;
      const bool at_min = SameStation(s.x_m, mm.x_m, length) && section == mm.section;
      const std::string mark = at_max && at_min ? "  <- max stress, min margin"
                               : at_max         ? "  <- max stress"
                               : at_min         ? "  <- min margin"
                                                : "";
      t += fmt::format("  {:>11.5g} {:>13.6g} {:>12.6g} {:>14.6g} {:>12.6g} {:>11.4e} {:>9}  {}{}{}\n",
                       o(s.x_m, QK::kLength), o(s.deflection_m, QK::kLength),
                       s.rotation_rad * kRadToDeg, o(s.moment_Nm, QK::kMoment),
                       o(stress, QK::kStress), stress / E,
                       std::isfinite(margin) ? fmt::format("{:.3f}", margin) : "-",
                       MaterialOf(model, section), where, mark);
    };
    for (const auto& s : c.stations) {
      if (s.on_sting) {
        // A joint reports the root-side section; where an extreme is on the
        // model side of it, that side gets a row of its own.
        for (const StressExtreme* e : {&ms, &mm})
          if (SameStation(s.x_m, e->x_m, length) && e->section != s.section &&
              (e == &ms || mm.section != ms.section || !SameStation(ms.x_m, mm.x_m, length)))
            row(s, e->section, e->stress_Pa, e->allowable_Pa, " (model side)");
        row(s, s.section, s.stress_Pa, s.allowable_Pa, "");
      } else {
        t += fmt::format("  {:>11.5g} {:>13.6g} {:>12.6g} {:>14.6g} {:>12} {:>11} {:>9}  {}\n",
                         o(s.x_m, QK::kLength), o(s.deflection_m, QK::kLength),
                         s.rotation_rad * kRadToDeg, o(s.moment_Nm, QK::kMoment), "-",
                         "-", "-", "(rigid extension)");
      }
    }
  }
  t += fmt::format("\nRayleigh first frequency (Eq. 4, self-weight curve): {:.6g} Hz with the masses, {:.6g} Hz bare sting\n",
                   rayleigh.frequency_Hz, rayleigh.frequency_without_masses_Hz);
  return t;
}

std::string CsvName(const std::string& name, const std::string& unit_label) {
  // The label's factors: separated by *, a space, a middle dot (U+00B7) or
  // /, each with an optional ^exponent; a factor after / or with a negative
  // exponent goes below the line.
  std::vector<std::string> above, below;
  std::string factor;
  bool dividing = false;
  auto flush = [&] {
    if (factor.empty()) return;
    std::string base = factor, exponent;
    if (const std::size_t caret = factor.find('^'); caret != std::string::npos) {
      base = factor.substr(0, caret);
      exponent = factor.substr(caret + 1);
    }
    bool negative = !exponent.empty() && exponent[0] == '-';
    if (!exponent.empty() && (exponent[0] == '-' || exponent[0] == '+')) exponent.erase(0, 1);
    if (exponent == "1") exponent.clear();
    if (base != "1") (dividing != negative ? below : above).push_back(base + exponent);
    factor.clear();
  };
  for (std::size_t i = 0; i < unit_label.size(); ++i) {
    const char ch = unit_label[i];
    const bool dot = ch == '\xC2' && i + 1 < unit_label.size() && unit_label[i + 1] == '\xB7';
    if (ch == '*' || ch == ' ' || dot) {
      flush();
      if (dot) ++i;
    } else if (ch == '/') {
      flush();
      dividing = true;
    } else if (ch != '(' && ch != ')') {
      factor += ch;
    }
  }
  flush();
  if (above.empty() && below.empty()) return name;
  std::string unit;
  for (const std::string& f : above) unit += (unit.empty() ? "" : "_") + f;
  if (!below.empty()) unit += unit.empty() ? "per" : "_per";
  for (const std::string& f : below) unit += "_" + f;
  return name + "_" + unit;
}

std::vector<PlotOutcome> PlotStatic(const std::string& directory, const Problem& problem,
                                    const BeamModel& model, const std::vector<LoadCase>& cases) {
  const Out o{problem};
  const double L = model.length();
  // 400 stations along the sting, and each joint from both sides (the
  // stress jumps there with the section).
  StaticOptions so;
  for (int i = 0; i <= 400; ++i) so.extra_stations_m.push_back(L * i / 400.0);
  for (int k = 1; k < model.section_count(); ++k) {
    const double xj = model.section_start(k);
    so.extra_stations_m.push_back(xj - 1e-9 * L);
    so.extra_stations_m.push_back(xj + 1e-9 * L);
  }
  const std::string x_label = fmt::format("x [{}] (model end at 0, root at the right)", o.label(QK::kLength));
  PlotSpec deflection{"static_deflection", "Deflection along the sting", x_label,
                      fmt::format("z [{}]", o.label(QK::kLength)), {}};
  PlotSpec moment{"static_moment", "Bending moment along the sting", x_label,
                  fmt::format("M [{}]", o.label(QK::kMoment)), {}};
  PlotSpec stress{"static_stress", "Outer-fibre bending stress against the allowable", x_label,
                  fmt::format("stress [{}]", o.label(QK::kStress)), {}};
  PlotSeries allowable{"allowable (yield / safety factor)", {}, {}, false, 0};
  for (std::size_t c = 0; c < cases.size(); ++c) {
    const StaticResult r = SolveLoadCase(problem, model, cases[c], so);
    const int color = static_cast<int>(c) + 1;
    PlotSeries z{cases[c].name, {}, {}, false, color}, m{cases[c].name, {}, {}, false, color};
    const StressExtreme& mm = r.min_margin;
    PlotSeries sigma{fmt::format("{} (min margin {} at x = {:.4g} {}, {})", cases[c].name,
                                 std::isfinite(mm.margin) ? fmt::format("{:+.3f}", mm.margin) : "none",
                                 o(mm.x_m, QK::kLength), o.label(QK::kLength), MaterialOf(model, mm.section)),
                     {}, {}, false, color};
    for (const StationResult& st : r.stations) {
      if (!st.on_sting) continue;
      z.x.push_back(o(st.x_m, QK::kLength));
      z.y.push_back(o(st.deflection_m, QK::kLength));
      m.x.push_back(z.x.back());
      m.y.push_back(o(st.moment_Nm, QK::kMoment));
      sigma.x.push_back(z.x.back());
      sigma.y.push_back(o(st.stress_Pa, QK::kStress));
      if (c == 0) {
        allowable.x.push_back(z.x.back());
        allowable.y.push_back(o(st.allowable_Pa, QK::kStress));
      }
    }
    deflection.series.push_back(z);
    moment.series.push_back(m);
    stress.series.push_back(sigma);
  }
  allowable.color = static_cast<int>(cases.size()) + 1;
  stress.series.push_back(allowable);
  stress.key = "below";
  std::vector<PlotOutcome> out;
  for (const PlotSpec* spec : {&deflection, &moment, &stress}) out.push_back(WritePlot(directory, *spec));
  return out;
}

std::string StaticCsv(const Problem& problem, const BeamModel& model,
                      const std::vector<StaticResult>& cases) {
  const Out o{problem};
  std::string t = fmt::format(
      "case,{},{},rotation_deg,{},{},{},strain,{},margin,material\n", o.csv("x", QK::kLength),
      o.csv("deflection", QK::kLength), o.csv("moment", QK::kMoment), o.csv("shear", QK::kForce),
      o.csv("stress", QK::kStress), o.csv("allowable", QK::kStress));
  auto quote = [](const std::string& s) {
    std::string q = "\"";
    for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
    return q + "\"";
  };
  for (const auto& c : cases) {
    for (const auto& s : c.stations) {
      t += fmt::format("{},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}", quote(c.name),
                       o(s.x_m, QK::kLength), o(s.deflection_m, QK::kLength),
                       s.rotation_rad * kRadToDeg, o(s.moment_Nm, QK::kMoment),
                       o(s.shear_N, QK::kForce));
      if (s.on_sting) {
        const double margin = Margin(s.allowable_Pa, s.stress_Pa);
        t += fmt::format(",{:.17g},{:.17g},{:.17g},{},{}\n", o(s.stress_Pa, QK::kStress),
                         s.strain, o(s.allowable_Pa, QK::kStress),
                         std::isfinite(margin) ? fmt::format("{:.17g}", margin) : "",
                         quote(MaterialOf(model, s.section)));
      } else {
        t += ",,,,,\n";
      }
    }
  }
  return t;
}

// ---------------------------------------------------------------- influence

namespace {
// Diagonal conversion factors: generalised displacement (z: length, theta:
// rad) and generalised force (force, moment) from SI to the system's units.
// The generalised displacements (length, rad) and forces (force, moment) in
// the display units; CTM and CAM follow the moment unit as chosen.
void Scales(int n, const UnitConverter& units, Eigen::VectorXd* disp, Eigen::VectorXd* force) {
  const double L = units.unit(QK::kLength).to_si;
  const double F = units.unit(QK::kForce).to_si;
  const double M = units.unit(QK::kMoment).to_si;
  disp->resize(2 * n);
  force->resize(2 * n);
  for (int i = 0; i < n; ++i) {
    (*disp)(i) = L;
    (*disp)(n + i) = 1.0;
    (*force)(i) = F;
    (*force)(n + i) = M;
  }
}
}  // namespace

Eigen::MatrixXd FlexibilityInUnits(const Eigen::MatrixXd& C, const UnitConverter& units) {
  Eigen::VectorXd d, f;
  Scales(static_cast<int>(C.rows() / 2), units, &d, &f);
  return d.cwiseInverse().asDiagonal() * C * f.asDiagonal();
}

Eigen::MatrixXd StiffnessInUnits(const Eigen::MatrixXd& K, const UnitConverter& units) {
  Eigen::VectorXd d, f;
  Scales(static_cast<int>(K.rows() / 2), units, &d, &f);
  return f.cwiseInverse().asDiagonal() * K * d.asDiagonal();
}

nlohmann::json InfluenceJson(const Problem& problem, const InfluenceResult& r,
                             const std::vector<Lump>& lumps) {
  const Out o{problem};
  auto matrix = [](const Eigen::MatrixXd& m) {
    nlohmann::json rows = nlohmann::json::array();
    for (Eigen::Index i = 0; i < m.rows(); ++i) {
      nlohmann::json row = nlohmann::json::array();
      for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
      rows.push_back(row);
    }
    return rows;
  };
  nlohmann::json stations = nlohmann::json::array();
  for (double x : r.stations_m) stations.push_back(o(x, QK::kLength));
  nlohmann::json j = {{"units", UnitsJson(problem)},
                      {"stations", stations},
                      {"C", matrix(FlexibilityInUnits(r.C, problem))},
                      {"K", matrix(StiffnessInUnits(r.K, problem))},
                      {"symmetry_error", r.symmetry_error},
                      {"stiffness_symmetry_error", r.stiffness_symmetry_error},
                      {"identity_error", r.identity_error},
                      {"rcond", r.rcond}};
  if (!lumps.empty()) {
    j["lumps"] = LumpsJson(lumps, o);
  }
  return j;
}

std::string InfluenceTable(const Problem& problem, const InfluenceResult& r,
                           const std::vector<Lump>& lumps) {
  const Out o{problem};
  const int n = static_cast<int>(r.stations_m.size());
  const Eigen::MatrixXd C = FlexibilityInUnits(r.C, problem);
  const Eigen::MatrixXd K = StiffnessInUnits(r.K, problem);
  const auto u = UnitsJson(problem);
  std::string t = fmt::format("{}: influence coefficients at {} station(s) ({})\n\n",
                              problem.name.empty() ? problem.file : problem.name, n,
                              UnitsCaption(problem));
  t += fmt::format("  {:>3} {:>11} {:>13} {:>13} {:>13} {:>13} {:>13}  {}\n", "i",
                   "x [" + o.label(QK::kLength) + "]", "CTF_ii", "CTM_ii", "CAM_ii",
                   "K_zz,ii", "K_tt,ii", lumps.empty() ? "" : "lump");
  for (int i = 0; i < n; ++i)
    t += fmt::format("  {:>3} {:>11.6g} {:>13.6e} {:>13.6e} {:>13.6e} {:>13.6e} {:>13.6e}  {}\n",
                     i + 1, o(r.stations_m[i], QK::kLength), C(i, i), C(i, n + i),
                     C(n + i, n + i), K(i, i), K(n + i, n + i),
                     lumps.empty() ? "" : lumps[i].label);
  t += fmt::format("\n  units: CTF {}, CTM {}, CAM {}, K_zz {}, K_tt {}\n",
                   u["CTF"].get<std::string>(), u["CTM"].get<std::string>(),
                   u["CAM"].get<std::string>(), u["K_zz"].get<std::string>(),
                   u["K_thetatheta"].get<std::string>());
  t += fmt::format("  symmetry error of C {:.3e}, of K {:.3e}; max |C K - I| {:.3e}; rcond(C) {:.3e}\n",
                   r.symmetry_error, r.stiffness_symmetry_error, r.identity_error, r.rcond);
  t += "  (the full 2n x 2n C and K are in the --json output)\n";
  return t;
}

std::string InfluenceCsv(const Problem& problem, const InfluenceResult& r,
                         const std::vector<Lump>& lumps) {
  const Out o{problem};
  const int n = static_cast<int>(r.stations_m.size());
  const Eigen::MatrixXd C = FlexibilityInUnits(r.C, problem);
  std::string t = fmt::format("i,{},{},{},CTF_ii,CTM_ii,CAF_ii,CAM_ii,label\n", o.csv("x", QK::kLength),
                              o.csv("mass", QK::kMass), o.csv("Iy", QK::kMassInertia));
  for (int i = 0; i < n; ++i) {
    const bool has_lump = static_cast<int>(lumps.size()) == n;
    t += fmt::format("{},{:.17g},{},{},{:.17g},{:.17g},{:.17g},{:.17g},\"{}\"\n", i + 1,
                     o(r.stations_m[i], QK::kLength),
                     has_lump ? fmt::format("{:.17g}", o(lumps[i].mass_kg, QK::kMass)) : "",
                     has_lump ? fmt::format("{:.17g}", o(lumps[i].inertia_station_kgm2, QK::kMassInertia)) : "",
                     C(i, i), C(i, n + i), C(n + i, i), C(n + i, n + i),
                     has_lump ? lumps[i].label : "");
  }
  return t;
}

}  // namespace sting

#include "sting/aero/aero_system.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "sting/beam/influence.h"
#include "sting/beam/quadrature.h"
#include "sting/core/constants.h"
#include "sting/core/errors.h"

namespace sting {
namespace {

// The shortening matrix H = int_{x_b}^{L} r(x) r(x)^T dx of a body at x_b:
// 8-point Gauss on every interval between lump stations, section ends and
// joints (the rotation field is smooth inside each), plus the rigid extension
// ahead of x = 0, which turns with theta(0).
Eigen::MatrixXd ShorteningIntegral(const BeamModel& model,
                                   const std::vector<double>& stations, double x_b) {
  const double L = model.length();
  std::vector<double> breaks = {std::max(x_b, 0.0), L};
  for (double a : stations)
    if (a > x_b && a < L) breaks.push_back(a);
  for (int k = 1; k < model.section_count(); ++k) breaks.push_back(model.section_start(k));
  for (const auto& j : model.joints())
    if (j.x_m > 0.0 && j.x_m < L) breaks.push_back(j.x_m);
  std::sort(breaks.begin(), breaks.end());
  std::vector<double> unique;
  for (double b : breaks)
    if (b >= std::max(x_b, 0.0) && (unique.empty() || b > unique.back() + 1e-9 * L))
      unique.push_back(b);
  const GaussRule& g = GaussLegendre(8);
  std::vector<double> points, weights;
  if (x_b < 0.0) {
    points.push_back(0.0);
    weights.push_back(-x_b);
  }
  for (std::size_t i = 0; i + 1 < unique.size(); ++i) {
    const double a = unique[i], b = unique[i + 1];
    for (int q = 0; q < g.n; ++q) {
      points.push_back(0.5 * (a + b) + 0.5 * (b - a) * g.nodes[q]);
      weights.push_back(0.5 * (b - a) * g.weights[q]);
    }
  }
  const Eigen::MatrixXd R = RotationInfluence(model, stations, points);
  const Eigen::Map<const Eigen::VectorXd> w(weights.data(),
                                            static_cast<Eigen::Index>(weights.size()));
  return R.transpose() * w.asDiagonal() * R;
}

// Planform area int 2 r dx over [a, b], split into its cylindrical and
// conical parts.
void Planform(const BeamModel& model, double a, double b, double* cylinder,
              double* cone) {
  for (int k = 0; k < model.section_count(); ++k) {
    const double lo = std::max(a, model.section_start(k));
    const double hi = std::min(b, model.section_start(k + 1));
    if (hi <= lo) continue;
    const Section& s = model.section(k);
    const double r_lo = model.PropertiesAt(k, lo).outer_radius_m;
    const double r_hi = model.PropertiesAt(k, hi).outer_radius_m;
    const double area = (r_lo + r_hi) * (hi - lo);  // 2 r averaged, exact
    (s.r_start_m == s.r_end_m ? *cylinder : *cone) += area;
  }
}

}  // namespace

CurvePoint EvaluateCurve(const CoefficientCurve& c, double alpha, const std::string& body,
                         const char* coefficient) {
  if (!c.IsTable()) return {c.slope_per_rad * alpha, c.slope_per_rad};  // Eqs. 24, 28
  const auto& a = c.alpha_rad;
  const double tol = 1e-12 * (a.back() - a.front());
  if (!(alpha >= a.front() - tol && alpha <= a.back() + tol))
    throw TableRangeError(fmt::format(
        "body '{}' {}: alpha_T = {:.6g} deg lies outside the table at {} ({:.6g} to {:.6g} deg); "
        "extend the table",
        body, coefficient, alpha / kDeg, c.pointer, a.front() / kDeg, a.back() / kDeg));
  // The table as a history in alpha: the same interpolants, exact slopes
  // (at the last point, the last piece's).
  const TimeHistory& h = c.Interpolant();
  const HistorySample s = h.At(std::clamp(alpha, a.front(), a.back()));
  return {s.value, s.rate};
}

StingLoadCoefficients StingAirloadCoefficients(const Problem& problem, const BeamModel& model,
                                               const std::vector<Lump>& lumps) {
  StingLoadCoefficients s;
  s.C.assign(lumps.size(), 0.0);
  s.planform_m2.assign(lumps.size(), 0.0);
  if (!problem.aerodynamics) return s;
  const Aerodynamics& a = *problem.aerodynamics;
  const StingAirloads& st = a.sting;
  const auto& bounds = problem.lump_boundaries_m;
  if (st.mode == StingAirloads::Mode::kGiven) {
    for (std::size_t i = 0; i < lumps.size(); ++i)
      for (int seg : lumps[i].segments) s.C[i] += st.given[static_cast<std::size_t>(seg)];
  }
  // Eq. 41 on the exposed planform of each lump, its cylindrical part
  // weighted by C_N_cyl / C_N_1 (41a), its conical part by 1 (41b); then
  // divided by the model's planform A_P_1, or scaled to the given total.
  auto exposed = [&](double cylinder_weight) {
    for (std::size_t i = 0; i < lumps.size(); ++i) {
      for (int seg : lumps[i].segments) {
        const double lo = std::max(bounds[static_cast<std::size_t>(seg)], st.shielded_to_m);
        const double hi = bounds[static_cast<std::size_t>(seg) + 1];
        if (hi <= lo) continue;
        double cylinder = 0.0, cone = 0.0;
        Planform(model, lo, hi, &cylinder, &cone);
        s.planform_m2[i] += cylinder + cone;
        s.C[i] += cylinder_weight * cylinder + cone;  // A_P_1 C_i (Eqs. 41a, 41b)
      }
    }
  };
  if (st.mode == StingAirloads::Mode::kEstimated) {
    const AeroBody& model_body = a.bodies.front();
    const double cn_ref =
        EvaluateCurve(model_body.normal, st.alpha_ref_rad, model_body.mass, "C_N at alpha_ref").value;
    if (!(cn_ref > 0.0))
      throw InputError(problem.file, "/aerodynamics/sting_loads/estimate/alpha_ref",
                       fmt::format("the model's C_N at {:.6g} deg is {:.6g}: the estimate "
                                   "needs it positive",
                                   st.alpha_ref_rad / kDeg, cn_ref));
    const double sin_a = std::sin(st.alpha_ref_rad);
    // Newtonian cylinder on its planform area: C_p = Cp_max sin^2(alpha)
    // cos^2(phi) on the windward half gives a normal force per length
    // q Cp_max sin^2(alpha) r int cos^3 = (4/3) q Cp_max r sin^2(alpha),
    // i.e. C_N = (2/3) Cp_max sin^2(alpha) on 2 r.
    const double cn_cylinder = 2.0 / 3.0 * st.cp_max * sin_a * sin_a;
    const double model_cn_planform = cn_ref * model_body.area_m2 / st.model_planform_m2;
    exposed(cn_cylinder / model_cn_planform);  // the C_N_i / C_N_1 of Eq. 41a
    for (double& c : s.C) c /= st.model_planform_m2;  // over A_P_1 (Eqs. 41a, 41b)
  } else if (st.mode == StingAirloads::Mode::kPlanform) {
    // A_P_1 = sum E / sum_C: C_i = sum_C E_i / sum_j E_j.
    exposed(st.cylinder_factor);
    double total = 0.0;
    for (double c : s.C) total += c;
    // The reader keeps shielded_to inside the sting, the factor positive
    // and the segments more than none, so some planform is exposed.
    if (!(total > 0.0))
      throw InputError(problem.file, "/aerodynamics/sting_loads/planform",
                       "no exposed sting planform carries the loads");
    for (double& c : s.C) c *= st.sum_C / total;  // Eq. 42: the C_i sum to sum_C
  }
  for (double c : s.C) s.sum += c;
  return s;
}

AeroSystem BuildAeroSystem(const Problem& problem, const BeamModel& model,
                           const std::vector<Lump>& lumps, const Eigen::MatrixXd& K) {
  AeroSystem s;
  s.n = static_cast<int>(lumps.size());
  for (const auto& l : lumps) s.stations_m.push_back(l.x_m);
  s.sting_C.assign(lumps.size(), 0.0);
  s.sting_planform_m2.assign(lumps.size(), 0.0);
  if (!problem.aerodynamics) return s;
  const Aerodynamics& a = *problem.aerodynamics;
  s.aero = std::make_shared<const AeroBodies>(AeroBodies{a.bodies, a.sting});
  for (std::size_t b = 0; b < a.bodies.size(); ++b) {
    const AeroBody& body = a.bodies[b];
    BodyOnLump on;
    on.body = static_cast<int>(b);
    on.lump = -1;
    for (std::size_t i = 0; i < lumps.size(); ++i)
      if (std::count(lumps[i].masses.begin(), lumps[i].masses.end(), body.mass_index))
        on.lump = static_cast<int>(i);
    if (on.lump < 0)
      throw InputError(problem.file, body.pointer + "/mass",
                       fmt::format("mass '{}' is no lump of the system", body.mass));
    on.x_b = problem.masses[static_cast<std::size_t>(body.mass_index)].x_m;
    on.offset_m = lumps[static_cast<std::size_t>(on.lump)].x_m - on.x_b;
    s.bodies.push_back(on);
    if (body.CA != 0.0)
      s.shortening.push_back(K * ShorteningIntegral(model, s.stations_m, on.x_b) * K);
    else
      s.shortening.emplace_back();
  }
  const StingLoadCoefficients st = StingAirloadCoefficients(problem, model, lumps);
  s.sting_C = st.C;
  s.sting_planform_m2 = st.planform_m2;
  s.sum_C = st.sum;
  return s;
}

StaticAeroForces EvaluateStaticAero(const AeroSystem& s, double q_inf, double alpha_p,
                                    const Eigen::VectorXd& x) {
  const int n = s.n;
  StaticAeroForces f;
  f.Q = Eigen::VectorXd::Zero(2 * n);
  f.dQdq = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  f.dQdalpha = Eigen::VectorXd::Zero(2 * n);
  f.sting_normal_N.assign(static_cast<std::size_t>(n), 0.0);
  if (s.aero == nullptr) return f;
  for (std::size_t k = 0; k < s.bodies.size(); ++k) {
    const BodyOnLump& on = s.bodies[k];
    const AeroBody& body = s.aero->bodies[static_cast<std::size_t>(on.body)];
    const int zi = on.lump, ti = n + on.lump;
    BodyLoads loads;
    loads.alpha_T_rad = alpha_p + x(ti);  // Eq. 29, static part
    const CurvePoint cn = EvaluateCurve(body.normal, loads.alpha_T_rad, body.mass, "C_N");
    const CurvePoint cm = EvaluateCurve(body.pitching, loads.alpha_T_rad, body.mass, "C_m");
    const double qS = q_inf * body.area_m2;
    loads.normal_N = qS * cn.value;  // Eq. 22
    loads.moment_Nm = qS * body.length_m * cm.value;  // Eq. 26
    loads.axial_N = qS * body.CA;  // Eq. 32
    const double dN = qS * cn.slope;
    const double dM = qS * body.length_m * cm.slope + dN * on.offset_m;
    f.Q(zi) += loads.normal_N;
    f.Q(ti) += loads.moment_Nm + loads.normal_N * on.offset_m;
    f.dQdq(zi, ti) += dN;
    f.dQdq(ti, ti) += dM;
    f.dQdalpha(zi) += dN;
    f.dQdalpha(ti) += dM;
    if (k == 0) {  // the model: the sting airloads follow its normal force
      for (int j = 0; j < n; ++j) {
        const double c = s.sting_C[static_cast<std::size_t>(j)];
        if (c == 0.0) continue;
        f.sting_normal_N[static_cast<std::size_t>(j)] = c * loads.normal_N;  // Eq. 41c
        f.Q(j) += c * loads.normal_N;
        f.dQdq(j, ti) += c * dN;
        f.dQdalpha(j) += c * dN;
      }
    }
    if (body.CA != 0.0) {
      const Eigen::MatrixXd& G = s.shortening[k];
      const double AF = loads.axial_N;
      f.Q += AF * (G * x);  // Eq. 25's AF term, by virtual work (see the header)
      f.dQdq += AF * G;
      // The follower's transverse component -AF theta_i at x_b.
      f.Q(zi) -= AF * x(ti);
      f.Q(ti) -= AF * x(ti) * on.offset_m;
      f.dQdq(zi, ti) -= AF;
      f.dQdq(ti, ti) -= AF * on.offset_m;
    }
    f.bodies.push_back(loads);
  }
  return f;
}

}  // namespace sting

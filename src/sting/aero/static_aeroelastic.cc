#include "sting/aero/static_aeroelastic.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

#include "sting/core/constants.h"
#include "sting/core/errors.h"
#include "sting/core/station.h"

namespace sting {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kMaxTrimRotation = 45.0 * kDeg;

// Scales a shape so that its largest |theta| is 1 deg, positive.
Eigen::VectorXd NormaliseShape(const Eigen::VectorXd& x, int n) {
  Eigen::Index k = 0;
  x.tail(n).cwiseAbs().maxCoeff(&k);
  const double t = x(n + k);
  return t == 0.0 ? x : Eigen::VectorXd(x * (kDeg / t));
}

// Gravity loads with the sting pitched by alpha_p: every weight's component
// normal to the sting, g cos(alpha_p).
// A mass's weight W at its cg offset (dx, dz) gives the normal force
// -W cos(alpha_p) and the moment W (dx cos(alpha_p) + dz sin(alpha_p)) about its
// station; the sting's axial weight component is left out (no beam-column
// effect in the statics).
Loads PitchedGravity(const Problem& problem, double alpha_p) {
  Loads g = GravityLoads(problem, true);
  const double c = std::cos(alpha_p);
  g.self_weight_gravity_m_per_s2 *= c;
  for (auto& f : g.forces) f.fz_N *= c;
  for (auto& m : g.moments) m.my_Nm *= c;
  for (const Mass& m : problem.masses)
    if (m.cg_dz_m != 0.0)
      g.moments.push_back({m.x_m, m.mass_kg * kStandardGravity * m.cg_dz_m * std::sin(alpha_p)});
  return g;
}

Eigen::VectorXd GravityDeflection(const Problem& problem, const BeamModel& model,
                                  const AeroSystem& s, double alpha_p) {
  const StaticResult r = SolveStatic(model, PitchedGravity(problem, alpha_p), s.stations_m);
  Eigen::VectorXd x(2 * s.n);
  for (int i = 0; i < s.n; ++i) {
    const double a = s.stations_m[static_cast<std::size_t>(i)];
    const auto it = std::min_element(r.stations.begin(), r.stations.end(),
                                     [a](const StationResult& u, const StationResult& v) {
                                       return std::fabs(u.x_m - a) < std::fabs(v.x_m - a);
                                     });
    x(i) = it->deflection_m;
    x(s.n + i) = it->rotation_rad;
  }
  return x;
}

// Eigenvalues with |Im| <= 1e-6 |mu| count as real (a defective real
// eigenvalue splits by about sqrt(eps)).
bool IsReal(const std::complex<double>& mu) {
  return std::fabs(mu.imag()) <= 1e-6 * std::abs(mu);
}

// The largest real eigenvalue of M (static stability: below 1) and the
// largest real part of its complex ones (non-conservative loads).
std::pair<double, double> StabilityOf(const Eigen::MatrixXd& M) {
  const Eigen::EigenSolver<Eigen::MatrixXd> es(M, false);
  if (es.info() != Eigen::Success) throw NumericalError("the eigenvalue solver failed");
  double real = -kInf, complex = -kInf;
  for (Eigen::Index i = 0; i < es.eigenvalues().size(); ++i) {
    const std::complex<double> mu = es.eigenvalues()(i);
    (IsReal(mu) ? real : complex) = std::max(IsReal(mu) ? real : complex, mu.real());
  }
  return {real, complex};
}

struct Equilibrium {
  Eigen::VectorXd x;
  StaticAeroForces forces;
  Eigen::PartialPivLU<Eigen::MatrixXd> jacobian;
  int iterations = 0;
  double residual = 0.0;
  std::string failure;  // why no equilibrium was found (empty: found)
};

// Newton's method on F(x) = x - C Q(x) - x_g, with step halving when the
// residual grows. A singular system (at divergence), a non-finite iterate or
// no convergence in 100 steps is an outcome, given in `failure`.
Equilibrium Solve(const AeroSystem& s, const Eigen::MatrixXd& C, double q_inf,
                  double alpha_p, const Eigen::VectorXd& x_g, Eigen::VectorXd x) {
  const int N = 2 * s.n;
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(N, N);
  Equilibrium e;
  auto residual = [&](const Eigen::VectorXd& y, StaticAeroForces* f) {
    *f = EvaluateStaticAero(s, q_inf, alpha_p, y);
    return Eigen::VectorXd(y - C * f->Q - x_g);  // Eq. 6: x = C Q + x_g
  };
  StaticAeroForces f;
  Eigen::VectorXd F = residual(x, &f);
  const double scale = std::max(x_g.norm(), 1e-12);
  for (int it = 0; it < 100; ++it) {
    e.jacobian.compute(I - C * f.dQdq);
    const double det_scale = e.jacobian.matrixLU().diagonal().cwiseAbs().minCoeff();
    if (!(det_scale > 1e-14)) {
      e.failure = fmt::format(
          "no static equilibrium at alpha_p = {:.6g} deg: the system is singular there "
          "(at divergence)",
          alpha_p / kDeg);
      return e;
    }
    const Eigen::VectorXd dx = e.jacobian.solve(F);
    double step = 1.0;
    Eigen::VectorXd trial;
    StaticAeroForces ft;
    Eigen::VectorXd Ft;
    for (int h = 0;; ++h) {
      trial = x - step * dx;
      bool inside = true;
      try {
        Ft = residual(trial, &ft);
      } catch (const TableRangeError&) {
        // A trial step outside a coefficient table: step back toward x.
        if (h >= 40) throw;
        inside = false;
      }
      if (inside && (Ft.norm() <= F.norm() || h >= 30)) break;
      step *= 0.5;
    }
    x = trial;
    F = Ft;
    f = ft;
    e.iterations = it + 1;
    const double size = std::max({x.norm(), scale, 1e-12});
    if (!x.allFinite()) {
      e.failure = "the equilibrium iteration produced non-finite deflections";
      return e;
    }
    if (step * dx.norm() <= 1e-13 * size && F.norm() <= 1e-10 * size) {
      e.x = x;
      e.forces = f;
      e.jacobian.compute(I - C * f.dQdq);
      e.residual = F.norm() / size;
      return e;
    }
  }
  e.failure = fmt::format(
      "Newton's method found no static equilibrium at alpha_p = {:.6g} deg in 100 steps "
      "(residual {:.3g})",
      alpha_p / kDeg, F.norm());
  return e;
}

}  // namespace

DivergenceResult SolveDivergence(const AeroSystem& s, const Eigen::MatrixXd& C,
                                 const Eigen::MatrixXd& K, double alpha_p, double q_max,
                                 bool full) {
  const int N = 2 * s.n;
  DivergenceResult r;
  r.alpha_p_rad = alpha_p;
  r.q_max_Pa = q_max;
  r.A = EvaluateStaticAero(s, 1.0, alpha_p, Eigen::VectorXd::Zero(N)).dQdq;
  std::vector<Eigen::Index> cols;
  for (Eigen::Index j = 0; j < N; ++j)
    if (r.A.col(j).cwiseAbs().maxCoeff() > 0.0) cols.push_back(j);
  const auto nr = static_cast<Eigen::Index>(cols.size());
  r.q_divergence_Pa = kInf;
  r.margin = kInf;
  r.shape = Eigen::VectorXd::Zero(N);
  if (nr == 0) return r;
  Eigen::MatrixXd CA_J(N, nr);  // C A restricted to the non-zero columns
  for (Eigen::Index k = 0; k < nr; ++k) CA_J.col(k) = C * r.A.col(cols[static_cast<std::size_t>(k)]);
  const bool reduce = !full && 2 * nr <= N;
  Eigen::MatrixXd B;
  if (reduce) {
    B.resize(nr, nr);
    for (Eigen::Index i = 0; i < nr; ++i) B.row(i) = CA_J.row(cols[static_cast<std::size_t>(i)]);
  } else {
    B = Eigen::MatrixXd::Zero(N, N);
    for (Eigen::Index k = 0; k < nr; ++k) B.col(cols[static_cast<std::size_t>(k)]) = CA_J.col(k);
  }
  r.reduced_size = static_cast<int>(B.rows());
  const Eigen::EigenSolver<Eigen::MatrixXd> es(B, true);
  if (es.info() != Eigen::Success) throw NumericalError("the divergence eigensolver failed");
  const auto& mu = es.eigenvalues();
  const double scale = mu.cwiseAbs().maxCoeff();
  Eigen::Index best = -1;
  for (Eigen::Index i = 0; i < mu.size(); ++i) {
    if (!IsReal(mu(i))) {
      if (mu(i).real() > 1e-13 * scale) r.complex_real_part = std::max(r.complex_real_part, mu(i).real());
      continue;
    }
    if (!(mu(i).real() > 1e-13 * scale)) continue;
    if (best < 0 || mu(i).real() > mu(best).real()) best = i;
  }
  if (best < 0) return r;
  const double m = mu(best).real();
  const Eigen::VectorXd v = es.eigenvectors().col(best).real();
  Eigen::VectorXd x;
  if (reduce)
    x = CA_J * v / m;
  else
    x = v;
  r.diverges = true;
  r.q_divergence_Pa = 1.0 / m;
  r.margin = r.q_divergence_Pa / q_max - 1.0;
  r.shape = NormaliseShape(x, s.n);
  const Eigen::VectorXd Kx = K * r.shape;
  r.residual = (Kx - r.q_divergence_Pa * (r.A * r.shape)).norm() / Kx.norm();
  return r;
}

const char* ToString(DivergenceRefinement::Status status) {
  return NameOf(kRefinementStatusNames, status, "unknown");
}

namespace {

// The lumped model can hold at most this many stations in a refinement: the
// eigenproblem with an axial force is a full 2N one.
constexpr int kMaxRefinedStations = 400;
constexpr int kMaxRefinement = 16;

// The lumps with every interval between successive stations, and the last
// one to the root, split into `factor` equal parts by lumps that carry no
// mass, segment or load (on the beam only: x > 0, short of the root).
// index[i] is where lump i went.
std::vector<Lump> RefinedLumps(const std::vector<Lump>& lumps, double length, int factor,
                               std::vector<int>* index) {
  std::vector<Lump> out;
  index->clear();
  for (std::size_t i = 0; i < lumps.size(); ++i) {
    index->push_back(static_cast<int>(out.size()));
    out.push_back(lumps[i]);
    const double a = std::max(lumps[i].x_m, 0.0);
    const double b = i + 1 < lumps.size() ? lumps[i + 1].x_m : length;
    if (!(b - a > 1e-9 * length)) continue;  // a lump at an elastic root
    for (int k = 1; k < factor; ++k) {
      Lump extra;
      extra.x_m = a + (b - a) * k / factor;
      extra.label = "refinement";
      out.push_back(extra);
    }
  }
  return out;
}

// k L = int_{x_b}^{L} sqrt(AF(x) / EI(x)) dx at dynamic pressure q, AF(x)
// the axial force of the bodies ahead of x.
double AxialPhase(const AeroSystem& s, const BeamModel& model, double q) {
  if (!std::isfinite(q)) return 0.0;
  std::vector<double> points;
  for (const BodyOnLump& on : s.bodies) points.push_back(std::max(on.x_b, 0.0));
  const Discretization d = Discretize(model, points);
  double phase = 0.0;
  for (const Piece& p : d.pieces) {
    double af = 0.0;
    for (const BodyOnLump& on : s.bodies)
      if (std::max(on.x_b, 0.0) <= p.a + StationTolerance(model.length()))
        af += q * s.aero->bodies[static_cast<std::size_t>(on.body)].area_m2 *
              s.aero->bodies[static_cast<std::size_t>(on.body)].CA;
    if (!(af > 0.0)) continue;
    for (std::size_t k = 0; k < p.x.size(); ++k)
      phase += p.weight[k] * std::sqrt(af * p.inv_EI[k]);
  }
  return phase;
}

}  // namespace

// Why the check, and what the limit is: the closed form of a uniform
// cantilever (EI, length L, clamped at x = L) with a body at its tip x = 0
// carrying the normal force N = q S C_N_alpha (alpha_p + theta_1), normal to
// its axis, and the axial force P = q S C_A aft along it (a follower, as
// aero_system.h models it). With x from the tip and theta = -z' (nose-up),
// a tip force T normal to the undeflected sting and a compressive P give
//   EI z'' + P z = T x + P z_1,   z(L) = z'(L) = 0,
//   z = z_1 + T x / P - T sin(kx) / (P k cos kL),   k^2 = P / EI,
//   theta_1 = (T / P) (1 - cos kL) / cos kL.
// A follower tilts with the body: T = N - P theta_1, so
//   theta_1 = N (1 - cos kL) / P = beta (alpha_p + theta_1),
//   beta = (C_N_alpha / C_A) (1 - cos kL),
// and the sting diverges where beta = 1: cos kL = 1 - C_A / C_N_alpha,
//   q_D = (kL)^2 EI / (L^2 S C_A),   kL = arccos(1 - C_A / C_N_alpha),
// which exists only for C_A <= 2 C_N_alpha (C_A -> 0 gives the plain
// 2 EI / (L^2 S C_N_alpha)). Past that, no q diverges the continuous beam,
// but the lumped one has roots at k h of several radians (h the station
// spacing), which move out as the stations are refined (as f^2 at fixed
// lumps): the artefact this check catches. (A dead axial load, T = N, would
// diverge at cos kL = C_N_alpha / (C_N_alpha + C_A), below Euler's kL = pi/2,
// for every C_A; the program does not model it.)
DivergenceResult SolveDivergenceRefined(const Problem& problem, const BeamModel& model,
                                        const std::vector<Lump>& lumps, const AeroSystem& s,
                                        const InfluenceResult& influence, double alpha_p,
                                        double q_max, bool full) {
  DivergenceResult r = SolveDivergence(s, influence.C, influence.K, alpha_p, q_max, full);
  DivergenceRefinement& ref = r.refinement;
  const bool axial = std::any_of(s.shortening.begin(), s.shortening.end(),
                                 [](const Eigen::MatrixXd& G) { return G.size() > 0; });
  ref.levels.push_back({1, s.n, r.q_divergence_Pa, AxialPhase(s, model, r.q_divergence_Pa)});
  if (!axial) return r;
  ref.status = DivergenceRefinement::Status::kUnchecked;
  ref.relative_change = kInf;
  for (int factor = 2; factor <= kMaxRefinement; factor *= 2) {
    std::vector<int> index;
    const std::vector<Lump> fine = RefinedLumps(lumps, model.length(), factor, &index);
    if (static_cast<int>(fine.size()) > kMaxRefinedStations) break;
    std::vector<double> stations;
    for (const Lump& l : fine) stations.push_back(l.x_m);
    const InfluenceResult inf = ComputeInfluence(model, stations);
    const AeroSystem fs = BuildAeroSystem(problem, model, fine, inf.K);
    const DivergenceResult d = SolveDivergence(fs, inf.C, inf.K, alpha_p, q_max, full);
    const double previous = ref.levels.back().q_Pa, q = d.q_divergence_Pa;
    ref.levels.push_back({factor, fs.n, q, AxialPhase(fs, model, q)});
    const bool both_none = !std::isfinite(previous) && !std::isfinite(q);
    ref.relative_change = std::isfinite(previous) && std::isfinite(q)
                              ? std::fabs(q - previous) / q
                              : (both_none ? 0.0 : kInf);
    ref.status = DivergenceRefinement::Status::kNotConverged;
    if (!(ref.relative_change <= ref.tolerance)) continue;
    ref.status = DivergenceRefinement::Status::kConverged;
    // The finest level's answer, its shape at the lumps' own stations.
    const int n = s.n;
    r.diverges = d.diverges;
    r.q_divergence_Pa = d.q_divergence_Pa;
    r.margin = d.margin;
    r.residual = d.residual;
    r.complex_real_part = d.complex_real_part;
    r.reduced_size = d.reduced_size;
    r.shape = Eigen::VectorXd::Zero(2 * n);
    for (int i = 0; i < n; ++i) {
      r.shape(i) = d.shape(index[static_cast<std::size_t>(i)]);
      r.shape(n + i) = d.shape(fs.n + index[static_cast<std::size_t>(i)]);
    }
    if (r.diverges) r.shape = NormaliseShape(r.shape, n);
    return r;
  }
  if (ref.status == DivergenceRefinement::Status::kNotConverged) {
    // No divergence is established: the lumped root is an artefact of the
    // station spacing (or the lumping is too coarse to tell).
    r.diverges = false;
    r.q_divergence_Pa = kInf;
    r.margin = kInf;
    r.residual = 0.0;
    r.shape = Eigen::VectorXd::Zero(2 * s.n);
  }
  return r;
}

namespace {

TrimResult Failed(TrimResult r, std::string failure) {
  r.failure = std::move(failure);
  return r;
}


// TrySolveTrim but for an angle outside a coefficient table, which
// EvaluateCurve throws from inside the loads.
TrimResult Trim(const Problem& problem, const BeamModel& model, const AeroSystem& s,
                const Eigen::MatrixXd& C, const TrimRequest& req) {
  if (s.aero == nullptr || s.bodies.empty())
    throw std::invalid_argument("trim needs an aerodynamic body (aerodynamics.bodies)");
  if (req.alpha_p_rad.has_value() == req.target_alpha_T_rad.has_value())
    throw std::invalid_argument("give either alpha_p or the target alpha_T");
  const int n = s.n, N = 2 * n;
  const int t1 = n + s.bodies.front().lump;
  auto gravity = [&](double alpha_p) {
    return req.self_weight ? GravityDeflection(problem, model, s, alpha_p)
                           : Eigen::VectorXd(Eigen::VectorXd::Zero(N));
  };
  TrimResult r;
  r.q_inf_Pa = req.q_inf_Pa;
  Equilibrium e;
  if (req.alpha_p_rad) {
    r.alpha_p_rad = *req.alpha_p_rad;
    const Eigen::VectorXd xg = gravity(r.alpha_p_rad);
    e = Solve(s, C, req.q_inf_Pa, r.alpha_p_rad, xg, xg);
    if (!e.failure.empty()) return Failed(std::move(r), e.failure);
  } else {
    const double target = *req.target_alpha_T_rad;
    // Predictor: the loads frozen at alpha_T = target on an undeflected
    // sting, x0 = C Q(alpha_p = target, x = 0) + x_g; then alpha_p =
    // target - theta_1(x0), exact for one body without an axial force.
    const Eigen::VectorXd xg0 = gravity(target);
    const StaticAeroForces f0 =
        EvaluateStaticAero(s, req.q_inf_Pa, target, Eigen::VectorXd::Zero(N));
    const Eigen::VectorXd x0 = C * f0.Q + xg0;  // Eq. 6
    double alpha_p = target - x0(t1);
    Eigen::VectorXd x = x0;
    double previous_g = kInf;
    for (int it = 0;; ++it) {
      if (std::fabs(alpha_p) >= 0.5 * std::numbers::pi)
        return Failed(std::move(r), fmt::format("the preset angle for alpha_T = {:.6g} deg left "
                                                "(-90, 90) deg",
                                                target / kDeg));
      const Eigen::VectorXd xg = gravity(alpha_p);
      e = Solve(s, C, req.q_inf_Pa, alpha_p, xg, x);
      if (!e.failure.empty()) return Failed(std::move(r), e.failure);
      x = e.x;
      const double g = alpha_p + x(t1) - target;  // Eq. 29, static: alpha_p + theta_1
      r.outer_iterations = it + 1;
      if (std::fabs(g) <= 1e-12 * std::max(1.0, std::fabs(target))) break;
      if (it >= 50)
        return Failed(std::move(r),
                      fmt::format("no preset angle found for alpha_T = {:.6g} deg in 50 iterations",
                                  target / kDeg));
      const Eigen::VectorXd dx = e.jacobian.solve(C * e.forces.dQdalpha);
      const double slope = 1.0 + dx(t1);
      if (!(slope > 0.0))
        return Failed(std::move(r), "alpha_T no longer grows with alpha_p: past divergence");
      // Newton on alpha_p, halved when it would not reduce the miss.
      const double step = std::fabs(g) < std::fabs(previous_g) || it == 0 ? g / slope
                                                                           : 0.5 * g / slope;
      previous_g = g;
      alpha_p -= step;
    }
    r.alpha_p_rad = alpha_p;
  }
  r.x = e.x;
  r.forces = e.forces;
  r.iterations = e.iterations;
  r.residual = e.residual;
  const auto [real, complex] = StabilityOf(C * e.forces.dQdq);
  r.stability = real;
  r.complex_real_part = complex;
  if (r.stability >= 1.0 - 1e-9)
    return Failed(std::move(r),
                  fmt::format("the equilibrium is statically unstable (C dQ/dq has the real "
                              "eigenvalue {:.9g}, not below 1): q is at or past divergence",
                              r.stability));
  for (int i = 0; i < n; ++i)
    if (std::fabs(r.x(n + i)) > kMaxTrimRotation)
      return Failed(std::move(r),
                    fmt::format("the equilibrium rotation theta_{} = {:.4g} deg passes the {:.0f} "
                                "deg bound of the small-deflection model (q too close to "
                                "divergence)",
                                i + 1, r.x(n + i) / kDeg, kMaxTrimRotation / kDeg));
  // The stresses: the generalized forces as point loads at the lump
  // stations, with gravity when asked.
  Loads loads = req.self_weight ? PitchedGravity(problem, r.alpha_p_rad) : Loads{};
  for (int i = 0; i < n; ++i) {
    const double x_i = s.stations_m[static_cast<std::size_t>(i)];
    if (r.forces.Q(i) != 0.0) loads.forces.push_back({x_i, r.forces.Q(i)});
    if (r.forces.Q(n + i) != 0.0) loads.moments.push_back({x_i, r.forces.Q(n + i)});
  }
  // The lump stations and the root, where root_moment is read.
  std::vector<double> stations = s.stations_m;
  if (stations.empty() || stations.back() < model.length()) stations.push_back(model.length());
  r.structure = SolveStatic(model, loads, stations);
  return r;
}

}  // namespace

TrimResult TrySolveTrim(const Problem& problem, const BeamModel& model, const AeroSystem& s,
                        const Eigen::MatrixXd& C, const TrimRequest& req) {
  try {
    return Trim(problem, model, s, C, req);
  } catch (const TableRangeError& e) {
    TrimResult r;
    r.q_inf_Pa = req.q_inf_Pa;
    r.failure = e.what();
    return r;
  }
}

double AlphaForNormalForce(const AeroBody& body, double q_Pa, double normal_N, UnitSystem units) {
  if (!(q_Pa > 0.0)) throw NumericalError("a normal force needs a dynamic pressure above zero");
  const double target = normal_N / (q_Pa * body.area_m2);  // the C_N to reach
  const double limit = 0.5 * std::numbers::pi;
  const CoefficientCurve& c = body.normal;
  auto fail = [&](const std::string& range) {
    const UnitInfo force = SystemUnit(units, QuantityKind::kForce), pressure = SystemUnit(units, QuantityKind::kStress);
    return NumericalError(fmt::format("no angle of attack in {} gives the model the normal force {:.6g} {} "
                                      "(C_N = {:.6g} at q = {:.6g} {})",
                                      range, normal_N / force.to_si, force.label, target,
                                      q_Pa / pressure.to_si, pressure.label));
  };
  if (!c.IsTable()) {
    const double alpha = c.slope_per_rad != 0.0 ? target / c.slope_per_rad : (target == 0.0 ? 0.0 : kInf);
    if (!(std::fabs(alpha) < limit)) throw fail("(-90, 90) deg");
    return alpha;
  }
  // The table: every bracket between its knots (and eight points between
  // each pair, where a cubic interpolant can turn), bisected; the root
  // nearest zero wins. A value within round-off of the target at a point
  // is a root there (a table's end included).
  const std::vector<double>& a = c.alpha_rad;
  const double lo = std::max(a.front(), -limit), hi = std::min(a.back(), limit);
  const double tol = 1e-12 * std::max(1.0, std::fabs(target));
  auto g = [&](double alpha) { return EvaluateCurve(c, alpha, "", "C_N").value - target; };
  std::vector<double> points = {lo, hi};
  for (std::size_t i = 0; i + 1 < a.size(); ++i)
    for (int j = 0; j < 8; ++j) {
      const double x = a[i] + (a[i + 1] - a[i]) * j / 8.0;
      if (x > lo && x < hi) points.push_back(x);
    }
  std::sort(points.begin(), points.end());
  double best = kInf, root = kNaN;
  auto keep = [&](double x) {
    if (std::fabs(x) < best) best = std::fabs(x), root = x;
  };
  for (std::size_t i = 0; i < points.size(); ++i) {
    double x0 = points[i];
    double g0 = g(x0);
    if (std::fabs(g0) <= tol) {
      keep(x0);
      continue;
    }
    if (i + 1 == points.size()) break;
    double x1 = points[i + 1];
    const double g1 = g(x1);
    if (std::fabs(g1) <= tol || (g0 < 0.0) == (g1 < 0.0)) continue;
    for (int it = 0; it < 200 && x1 - x0 > 1e-15 * std::max(1.0, std::fabs(x0)); ++it) {
      const double xm = 0.5 * (x0 + x1), gm = g(xm);
      if ((gm < 0.0) == (g0 < 0.0))
        x0 = xm, g0 = gm;
      else
        x1 = xm;
    }
    keep(0.5 * (x0 + x1));
  }
  if (!std::isfinite(root))
    throw fail(fmt::format("the table at {} ({:.6g} to {:.6g} deg)", c.pointer, lo / kDeg, hi / kDeg));
  return root;
}

TrimResult SolveTrim(const Problem& problem, const BeamModel& model, const AeroSystem& s,
                     const Eigen::MatrixXd& C, const TrimRequest& req) {
  TrimResult r = TrySolveTrim(problem, model, s, C, req);
  if (!r.failure.empty()) throw NumericalError(r.failure);
  return r;
}

}  // namespace sting

// `sting aeroelastic` against a state-space solution written out by hand:
// the model alone on a massless uniform cantilever (one lump, the report's
// n = 1), with its closed-form 2 x 2 mass, the stiffness from the closed-form
// influence coefficients, the aerodynamic stiffness q S C_N_alpha,
// q S d C_m_alpha and the rate damping of the plunge, C_N_alphadot, C_N_q,
// C_m_alphadot and C_m_q, solved by Eigen's EigenSolver. Also the
// divergence pressure against det(K - q A) = 0, Rayleigh damping against
// the ratios it gives, and a rotation without inertia (a singular mass
// matrix) against the statically condensed one-DOF oscillator.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>

#include "sting/aero/aero_system.h"
#include "sting/dynamics/aeroelastic.h"
#include "sting/dynamics/transient.h"
#include "sting/app/analyses.h"
#include "test_support.h"

namespace sting {
namespace {

using test::kPi;
using test::Relative;
using test::UniformBeam;

constexpr double kDeg = kPi / 180.0;
constexpr double L = 1.5, R = 0.06;
constexpr double kMass = 200.0, kIcg = 8.0, kDx = -0.15;
constexpr double S = 0.8, D = 0.6, V = 250.0, kAlphaP = 3.0 * kDeg;
constexpr double CNa = 4.0, Cma = -0.4, CNad = -1.5, CNq = 2.0, Cmad = -3.0, Cmq = -6.0;

// The model (mass centre 0.15 m ahead of its station at x = 0) on a
// massless uniform steel cantilever; the body sits at the station.
Problem OneLump(double iy_cg = kIcg, double dx = kDx) {
  // A massless sting: the model is the only lump.
  Problem p = test::ModelOnSting(0, kMass, iy_cg, dx, L, R);
  Aerodynamics a;
  a.flow.q = TimeHistory::Constant(1e5);
  a.flow.V = TimeHistory::Constant(V);
  a.flow.alpha_p = TimeHistory::Constant(kAlphaP);
  a.q_max_Pa = 1e5;
  AeroBody b;
  b.mass = "model";
  b.area_m2 = S;
  b.length_m = D;
  b.normal.slope_per_rad = CNa;
  b.pitching.slope_per_rad = Cma;
  b.CN_alphadot = CNad;
  b.CN_q = CNq;
  b.Cm_alphadot = Cmad;
  b.Cm_q = Cmq;
  a.bodies = {b};
  p.aerodynamics = a;
  return p;
}

// The closed-form cantilever stiffness at the tip (z, theta).
Eigen::Matrix2d TipStiffness() {
  const double EI = UniformBeam(L, R).EI();
  Eigen::Matrix2d C;
  C << L * L * L / (3 * EI), L * L / (2 * EI), L * L / (2 * EI), L / EI;
  return C.inverse();
}

struct Pair {
  double f_damped, zeta;
};

// The linearised one-lump equations, written out: M x'' + Cd x' + Ke x = 0.
std::vector<Pair> HandSolution(double q, const Eigen::Matrix2d& Cs = Eigen::Matrix2d::Zero()) {
  const Eigen::Matrix2d K = TipStiffness();
  const double Vc = V * std::cos(kAlphaP), k = D / (2 * V);
  // The trim: (K - q A) x = q alpha_p (S C_N_alpha, S d C_m_alpha).
  Eigen::Matrix2d A;
  A << 0, S * CNa, 0, S * D * Cma;
  const Eigen::Vector2d x = (K - q * A).lu().solve(q * kAlphaP * Eigen::Vector2d(S * CNa, S * D * Cma));
  const double th = x(1);
  // Mass at the trim (p = dx cos theta), plus the C_N_alphadot, C_m_alphadot
  // terms on z'' (alpha_T' holds -z''/V cos alpha_p).
  const double p = kDx * std::cos(th), Ista = kIcg + kMass * kDx * kDx;
  Eigen::Matrix2d M;
  M << kMass + q * S * k * CNad / Vc, -kMass * p, -kMass * p + q * S * D * k * Cmad / Vc, Ista;
  // Q_z = q S [C_N_alpha (theta - z'/Vc) + k (C_N_alphadot theta' + C_N_q theta')],
  // Q_theta = q S d [C_m_alpha (theta - z'/Vc) + k (C_m_alphadot + C_m_q) theta'].
  Eigen::Matrix2d Ke = K - q * A;
  Eigen::Matrix2d Cd;
  Cd << q * S * CNa / Vc, -q * S * k * (CNad + CNq), q * S * D * Cma / Vc,
      -q * S * D * k * (Cmad + Cmq);
  Cd += Cs;
  Eigen::Matrix4d Ss = Eigen::Matrix4d::Zero();
  Ss.topRightCorner(2, 2).setIdentity();
  Ss.bottomLeftCorner(2, 2) = -M.inverse() * Ke;
  Ss.bottomRightCorner(2, 2) = -M.inverse() * Cd;
  const Eigen::EigenSolver<Eigen::Matrix4d> es(Ss);
  std::vector<std::complex<double>> up;
  for (int i = 0; i < 4; ++i)
    if (es.eigenvalues()(i).imag() > 0) up.push_back(es.eigenvalues()(i));
  std::sort(up.begin(), up.end(), [](auto a, auto b) { return std::abs(a) < std::abs(b); });
  std::vector<Pair> out;
  for (auto l : up) out.push_back({l.imag() / (2 * kPi), -l.real() / std::abs(l)});
  return out;
}

AeroelasticRequest Request(std::vector<double> q) {
  AeroelasticRequest r;
  r.q_Pa = std::move(q);
  r.alpha_p_rad = kAlphaP;
  r.V_mps = V;
  r.q_max_Pa = 1e5;
  r.count = 2;
  return r;
}

double DivergenceClosedForm() {
  // det(K - q A) = 0 with A = [[0, S CNa], [0, S d Cma]].
  const Eigen::Matrix2d K = TipStiffness();
  return K.determinant() / (K(0, 0) * S * D * Cma - K(1, 0) * S * CNa);
}

// The lumped aeroelastic system keeps its own copy of the bodies: it
// gives the same loads once the problem it was built from is gone (a
// dangling reference would be a use after free under ASan), and a context
// moved elsewhere still diverges at the closed form.
TEST(Aeroelastic, TheSystemOutlivesItsProblem) {
  const Problem kept = OneLump();
  const BeamModel model(kept);
  const std::vector<Lump> lumps = BuildLumps(kept, model);
  std::vector<double> stations;
  for (const Lump& l : lumps) stations.push_back(l.x_m);
  const InfluenceResult influence = ComputeInfluence(model, stations);
  const AeroSystem reference = BuildAeroSystem(kept, model, lumps, influence.K);
  AeroSystem alone;
  {
    const Problem temporary = OneLump();
    alone = BuildAeroSystem(temporary, model, lumps, influence.K);
  }
  Eigen::VectorXd x(2 * reference.n);
  for (int i = 0; i < x.size(); ++i) x(i) = 1e-3 * (i + 1);
  const StaticAeroForces a = EvaluateStaticAero(reference, 4e4, kAlphaP, x);
  const StaticAeroForces b = EvaluateStaticAero(alone, 4e4, kAlphaP, x);
  ASSERT_GT(a.Q.norm(), 0.0);
  EXPECT_EQ(a.Q, b.Q);
  EXPECT_EQ(a.dQdq, b.dQdq);

  AeroContext first = BuildAeroContext(OneLump(), "aeroelastic");
  const AeroContext moved = std::move(first);
  const DivergenceResult d =
      SolveDivergence(moved.system, moved.influence.C, moved.influence.K, kAlphaP, 1e9);
  ASSERT_TRUE(d.diverges);
  EXPECT_LT(Relative(d.q_divergence_Pa, DivergenceClosedForm()), 1e-8);
}

TEST(Aeroelastic, OneLumpMatchesHandWrittenStateSpace) {
  const auto c = BuildAeroContext(OneLump(), "aeroelastic");
  const double qD = DivergenceClosedForm();
  ASSERT_GT(qD, 0.0);
  std::vector<double> qs = {0.0, 0.2 * qD, 0.5 * qD, 0.8 * qD};
  AeroelasticRequest req = Request(qs);
  req.q_search_Pa = 1.2 * qD;
  const AeroelasticResult r = SolveAeroelastic(c.problem, *c.model, c.system, c.influence.C, req);
  ASSERT_EQ(r.finite_modes, 2);
  EXPECT_EQ(r.infinite_roots, 0);
  ASSERT_EQ(r.q_Pa.size(), qs.size());
  for (std::size_t i = 0; i < qs.size(); ++i) {
    const std::vector<Pair> h = HandSolution(qs[i]);
    ASSERT_EQ(h.size(), 2u) << "q = " << qs[i];
    EXPECT_TRUE(r.trimmed[i]);
    for (int k = 0; k < 2; ++k) {
      const AeroelasticMode& m = r.modes[static_cast<std::size_t>(k)];
      EXPECT_LT(Relative(m.frequency_Hz[i], h[static_cast<std::size_t>(k)].f_damped), 1e-6)
          << "mode " << k + 1 << " at q = " << qs[i];
      EXPECT_NEAR(m.damping_ratio[i], h[static_cast<std::size_t>(k)].zeta, 1e-7)
          << "mode " << k + 1 << " at q = " << qs[i];
      EXPECT_FALSE(m.overdamped[i]);
    }
  }
  // The aerodynamic damping is real: mode 1 at 0.8 q_D is well damped.
  EXPECT_GT(r.modes[0].damping_ratio.back(), 0.01);
  EXPECT_LT(Relative(r.q_divergence_Pa, qD), 1e-8);
  EXPECT_FALSE(std::isfinite(r.q_flutter_Pa));
}

TEST(Aeroelastic, MassAndForceAgreesWithAccelerations) {
  Problem p = OneLump();
  const BeamModel model(p);
  const TransientModel tm(p, model, SimulationSettings{});
  Eigen::VectorXd q(2), v(2);
  q << 1e-3, 2e-3;
  v << 0.05, -0.3;
  Eigen::MatrixXd M;
  Eigen::VectorXd f, a;
  tm.MassAndForce(0.0, q, v, &M, &f);
  tm.Accelerations(0.0, q, v, {0, 0}, &a);
  EXPECT_LT((M * a - f).norm(), 1e-9 * f.norm());
  // The C_N_alphadot term is in M: M_zz = m + q S (d / 2V) C_N_alphadot / (V cos alpha_p).
  EXPECT_LT(Relative(M(0, 0), kMass + 1e5 * S * D / (2 * V) * CNad / (V * std::cos(kAlphaP))),
            1e-12);
}

TEST(Aeroelastic, RayleighDampingAddsItsRatios) {
  // At q = 0 only the structure: C = a M + b K gives zeta = a / 2w + b w / 2.
  const auto c = BuildAeroContext(OneLump(), "aeroelastic");
  AeroelasticRequest req = Request({0.0, 0.3 * DivergenceClosedForm()});
  req.settings.damping.rayleigh_mass = 0.5;
  req.settings.damping.rayleigh_stiffness = 2e-4;
  const AeroelasticResult r = SolveAeroelastic(c.problem, *c.model, c.system, c.influence.C, req);
  Eigen::Matrix2d M0;
  const double Ista = kIcg + kMass * kDx * kDx;
  M0 << kMass, -kMass * kDx, -kMass * kDx, Ista;
  const Eigen::Matrix2d K = TipStiffness();
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix2d> es(K, M0);
  for (int k = 0; k < 2; ++k) {
    const double w = std::sqrt(es.eigenvalues()(k));
    EXPECT_NEAR(r.modes[static_cast<std::size_t>(k)].damping_ratio[0],
                0.5 / (2 * w) + 2e-4 * w / 2, 1e-9);
  }
  // With the aerodynamics: the hand solution with C_s = a M(theta = 0) + b K
  // (the transient's damping matrix uses the mass matrix at theta = 0).
  const std::vector<Pair> h = HandSolution(r.q_Pa[1], 0.5 * M0 + 2e-4 * K);
  for (int k = 0; k < 2; ++k) {
    EXPECT_LT(Relative(r.modes[static_cast<std::size_t>(k)].frequency_Hz[1],
                       h[static_cast<std::size_t>(k)].f_damped), 1e-6);
    EXPECT_NEAR(r.modes[static_cast<std::size_t>(k)].damping_ratio[1],
                h[static_cast<std::size_t>(k)].zeta, 1e-7);
  }
}

TEST(Aeroelastic, RotationWithoutInertiaDropsItsInfiniteRoots) {
  // A point mass (no pitch inertia, cg at the station): M = diag(m, 0).
  // Without rate terms on theta the theta row is static, and condensing it
  // leaves one damped oscillator in z.
  Problem p = OneLump(0.0, 0.0);
  AeroBody& b = p.aerodynamics->bodies[0];
  b.CN_alphadot = b.CN_q = b.Cm_alphadot = b.Cm_q = 0.0;
  const auto c = BuildAeroContext(p, "aeroelastic");
  const double q = 0.3 * DivergenceClosedForm();
  const AeroelasticResult r =
      SolveAeroelastic(c.problem, *c.model, c.system, c.influence.C, Request({q}));
  EXPECT_TRUE(r.generalized);
  EXPECT_EQ(r.finite_modes, 1);
  EXPECT_EQ(r.infinite_roots, 2);
  // theta row: (K21 - 0) z + (K22 - q S d Cma) theta + (q S d Cma / Vc) z' = 0
  // with K the tip stiffness; z row: m z'' + q S CNa / Vc z' + K11 z + (K12 -
  // q S CNa) theta = 0. Eliminating theta: m z'' + c z' + k z = 0 with
  //   k = K11 - (K12 - q S CNa) K21 / (K22 - q S d Cma),
  //   c = q S CNa / Vc - (K12 - q S CNa) (q S d Cma / Vc) / (K22 - q S d Cma).
  const Eigen::Matrix2d K = TipStiffness();
  const double Vc = V * std::cos(kAlphaP);
  const double g = K(1, 1) - q * S * D * Cma, h = K(0, 1) - q * S * CNa;
  const double k = K(0, 0) - h * K(1, 0) / g;
  const double cz = q * S * CNa / Vc - h * (q * S * D * Cma / Vc) / g;
  const double wn = std::sqrt(k / kMass), zeta = cz / (2 * std::sqrt(k * kMass));
  ASSERT_EQ(r.modes.size(), 1u);
  EXPECT_LT(Relative(r.modes[0].undamped_frequency_Hz[0], wn / (2 * kPi)), 1e-6);
  EXPECT_NEAR(r.modes[0].damping_ratio[0], zeta, 1e-7);
}

TEST(Aeroelastic, RotationWithoutInertiaButDampedIsAFirstOrderMode) {
  // The point mass again, with C_m_q: the theta row holds theta' and so is a
  // first-order equation: one oscillator and one real root, from the 3 x 3
  // state matrix of (z, z', theta) written by hand.
  Problem p = OneLump(0.0, 0.0);
  AeroBody& b = p.aerodynamics->bodies[0];
  b.CN_alphadot = b.CN_q = b.Cm_alphadot = 0.0;
  const auto c = BuildAeroContext(p, "aeroelastic");
  const double q = 0.3 * DivergenceClosedForm();
  const AeroelasticResult r =
      SolveAeroelastic(c.problem, *c.model, c.system, c.influence.C, Request({q}));
  EXPECT_EQ(r.finite_modes, 2);
  EXPECT_EQ(r.infinite_roots, 1);
  const Eigen::Matrix2d K = TipStiffness();
  const double Vc = V * std::cos(kAlphaP), k = D / (2 * V);
  // z row: m z'' = -K11 z - (K12 - q S CNa) theta - (q S CNa / Vc) z';
  // theta row: 0 = -K21 z - (K22 - q S d Cma) theta - (q S d Cma / Vc) z'
  //                + q S d k Cm_q theta'.
  const double e = q * S * D * k * Cmq;
  Eigen::Matrix3d A;
  A << 0, 1, 0,  //
      -K(0, 0) / kMass, -q * S * CNa / Vc / kMass, -(K(0, 1) - q * S * CNa) / kMass,  //
      K(1, 0) / e, q * S * D * Cma / Vc / e, (K(1, 1) - q * S * D * Cma) / e;
  const Eigen::EigenSolver<Eigen::Matrix3d> es(A);
  std::complex<double> pair, real;
  for (int i = 0; i < 3; ++i) {
    const auto l = es.eigenvalues()(i);
    if (l.imag() > 0) pair = l;
    if (l.imag() == 0) real = l;
  }
  ASSERT_GT(pair.imag(), 0.0);
  bool seen_pair = false, seen_real = false;
  for (const AeroelasticMode& m : r.modes) {
    if (m.frequency_Hz[0] > 0) {
      seen_pair = true;
      EXPECT_LT(Relative(m.frequency_Hz[0], pair.imag() / (2 * kPi)), 1e-6);
      EXPECT_NEAR(m.damping_ratio[0], -pair.real() / std::abs(pair), 1e-7);
    } else {
      seen_real = true;
      EXPECT_LT(Relative(m.real_part[0], real.real()), 1e-6);
      EXPECT_TRUE(std::isnan(m.damping_ratio[0]));
    }
  }
  EXPECT_TRUE(seen_pair && seen_real);
}

}  // namespace
}  // namespace sting

// Rayleigh's quotient (report Eq. 4) against closed forms and exact
// cantilever frequencies (Blevins, Formulas for Natural Frequency and Mode
// Shape, Table 8-1: (beta L)^2 = 3.5160 bare; tip-mass frequency equation).
#include "sting/beam/rayleigh.h"

#include <gtest/gtest.h>

#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <cmath>

#include "test_support.h"

namespace sting {
namespace {

using boost::math::quadrature::gauss_kronrod;
using test::Frustum;
using test::kPi;
using test::OneSection;
using test::Relative;

struct Uniform : test::UniformBeam {
  Uniform() : UniformBeam(2.0, 0.035) {}
};

// Lowest root of the cantilever-with-tip-mass frequency equation
// 1 + cos l cosh l + l m (cos l sinh l - sin l cosh l) = 0, m = M / (mu L).
double TipMassLambda(double mass_ratio) {
  auto f = [&](double l) {
    return 1 + std::cos(l) * std::cosh(l) +
           l * mass_ratio * (std::cos(l) * std::sinh(l) - std::sin(l) * std::cosh(l));
  };
  double lo = 0.1, hi = 1.8751;  // f(lo) > 0, f(hi) < 0 for any mass ratio >= 0
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) > 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

TEST(Rayleigh, UniformCantileverFromItsSelfWeightCurve) {
  Uniform u;
  const BeamModel model(u.problem);
  const RayleighResult r = RayleighFrequency(u.problem, model);
  // The static curve z = x^4 - 4 L^3 x + 3 L^4 gives omega^2 = (162/13) EI/(mu L^4).
  const double omega = std::sqrt(162.0 / 13.0) * std::sqrt(u.EI() / (u.mu() * std::pow(u.L, 4)));
  EXPECT_LT(Relative(2 * kPi * r.frequency_without_masses_Hz, omega), 1e-10);
  EXPECT_NEAR(std::sqrt(162.0 / 13.0), 3.5301, 5e-5);
  // 0.40 % above the exact (beta L)^2 = 3.51602 (Blevins).
  const double exact = 3.5160153 * std::sqrt(u.EI() / (u.mu() * std::pow(u.L, 4)));
  EXPECT_NEAR(2 * kPi * r.frequency_without_masses_Hz / exact - 1, 0.0040, 0.0001);
}

TEST(Rayleigh, TipMassIsAnUpperBoundAndMatchesTheQuotient) {
  Uniform u;
  const double ratio = 0.8;
  Mass m;
  m.name = "model";
  m.mass_kg = ratio * u.mu() * u.L;
  u.problem.masses.push_back(m);
  const BeamModel model(u.problem);
  const RayleighResult r = RayleighFrequency(u.problem, model);
  const double EI = u.EI(), L = u.L, q = u.mu() * kStandardGravity, W = m.mass_kg * kStandardGravity;
  // Independent quotient: closed-form static curve, adaptive quadrature.
  auto z = [&](double x) {
    return -q / (24 * EI) * (std::pow(x, 4) - 4 * L * L * L * x + 3 * std::pow(L, 4)) -
           W * (2 * L * L * L - 3 * L * L * x + x * x * x) / (6 * EI);
  };
  auto M = [&](double x) { return -q * x * x / 2 - W * x; };
  const double num = gauss_kronrod<double, 31>::integrate([&](double x) { return M(x) * M(x) / EI; }, 0, L);
  const double den = gauss_kronrod<double, 31>::integrate([&](double x) { return u.mu() * z(x) * z(x); }, 0, L) +
                     m.mass_kg * z(0) * z(0);
  EXPECT_LT(Relative(2 * kPi * r.frequency_Hz, std::sqrt(num / den)), 1e-10);
  const double lambda = TipMassLambda(ratio);
  const double exact = lambda * lambda * std::sqrt(EI / (u.mu() * std::pow(L, 4)));
  EXPECT_GT(2 * kPi * r.frequency_Hz, exact);
  EXPECT_LT(2 * kPi * r.frequency_Hz / exact - 1, 0.01);
  // The bare value ignores the mass.
  EXPECT_GT(r.frequency_without_masses_Hz, r.frequency_Hz);
}

TEST(Rayleigh, CgOffsetEqualsTheSameMassAtItsCentre) {
  // A mass at x = 0 with cg 0.3 ahead is the same rigid body as a point mass
  // at x = -0.3 with no offset.
  Uniform a, b;
  Mass offset;
  offset.name = "m";
  offset.mass_kg = 30.0;
  offset.cg_dx_m = -0.3;
  offset.inertia_cg_kgm2 = 0.4;
  a.problem.masses.push_back(offset);
  Mass centred = offset;
  centred.x_m = -0.3;
  centred.cg_dx_m = 0.0;
  b.problem.masses.push_back(centred);
  const double fa = RayleighFrequency(a.problem, BeamModel(a.problem)).frequency_Hz;
  const double fb = RayleighFrequency(b.problem, BeamModel(b.problem)).frequency_Hz;
  EXPECT_LT(Relative(fa, fb), 1e-12);
}

TEST(Rayleigh, RotaryInertiaLowersTheFrequency) {
  Uniform a, b;
  Mass m;
  m.name = "m";
  m.mass_kg = 30.0;
  a.problem.masses.push_back(m);
  m.inertia_cg_kgm2 = 2.0;
  b.problem.masses.push_back(m);
  EXPECT_GT(RayleighFrequency(a.problem, BeamModel(a.problem)).frequency_Hz,
            RayleighFrequency(b.problem, BeamModel(b.problem)).frequency_Hz);
}

TEST(Rayleigh, RootSpringAgainstIndependentQuotient) {
  Uniform u;
  const double kt = 4.0e5;
  u.problem.joints.push_back({u.L, kt, kInfinity});
  const BeamModel model(u.problem);
  const double EI = u.EI(), L = u.L, q = u.mu() * kStandardGravity;
  // Root rotation q L^3 / (2 kt) (nose-down) adds the rigid tilt to z.
  const double root_theta = -q * L * L / 2 * 1.0 / kt;
  auto z = [&](double x) {
    return -q / (24 * EI) * (std::pow(x, 4) - 4 * L * L * L * x + 3 * std::pow(L, 4)) +
           root_theta * (L - x);
  };
  const double num = gauss_kronrod<double, 31>::integrate(
                         [&](double x) { return std::pow(q * x * x / 2, 2) / EI; }, 0, L) +
                     std::pow(q * L * L / 2, 2) / kt;
  const double den = gauss_kronrod<double, 31>::integrate([&](double x) { return u.mu() * z(x) * z(x); }, 0, L);
  EXPECT_LT(Relative(2 * kPi * RayleighFrequency(u.problem, model).frequency_without_masses_Hz,
                     std::sqrt(num / den)),
            1e-10);
}

TEST(Rayleigh, MonoMaterialFrequencyScalesAsEq5) {
  // Mono-material scaling (report Eq. 5): omega scales as sqrt(E / w).
  Problem p;
  p.sections = {Frustum(1.2, 0.048, 0.058, 0.0127), Frustum(1.0, 0.058, 0.083, 0.0127)};
  const double f1 = RayleighFrequency(p, BeamModel(p)).frequency_without_masses_Hz;
  for (auto& s : p.sections) {
    s.material.youngs_modulus_Pa *= 3.0;
    s.material.density_kg_per_m3 *= 0.525 / 0.281;
  }
  const double f2 = RayleighFrequency(p, BeamModel(p)).frequency_without_masses_Hz;
  EXPECT_LT(Relative(f2 / f1, std::sqrt(3.0 * 0.281 / 0.525)), 1e-12);
}

}  // namespace
}  // namespace sting

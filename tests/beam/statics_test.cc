// Static deflection against closed forms (Roark, Table 8.1, cases 1a, 3a, 2a)
// and against independent adaptive quadrature for tapered hollow sections.
#include "sting/beam/statics.h"

#include <gtest/gtest.h>

#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <cmath>

#include "sting/beam/beam_model.h"
#include "test_support.h"

namespace sting {
namespace {

using test::Frustum;
using test::kPi;
using test::OneSection;
using test::Relative;

// Round-off of a sum of a few hundred positive terms: 1e-10 leaves ample room.
constexpr double kExact = 1e-10;

struct Uniform : test::UniformBeam {
  Uniform() : UniformBeam(2.5, 0.04) {}
};

TEST(Statics, UniformTipForce) {
  Uniform u;
  const BeamModel model(u.problem);
  const double P = 1200.0, L = u.L, EI = u.EI();
  Loads loads;
  loads.forces.push_back({0.0, P});
  std::vector<double> stations = {0.0, 0.3, 1.1, 2.0, L};
  const StaticResult r = SolveStatic(model, loads, stations);
  EXPECT_LT(Relative(r.tip_deflection_m, P * L * L * L / (3 * EI)), kExact);
  EXPECT_LT(Relative(r.tip_rotation_rad, P * L * L / (2 * EI)), kExact);
  for (const auto& s : r.stations) {
    const double x = s.x_m;
    if (x == L) {
      EXPECT_EQ(s.deflection_m, 0.0);
      continue;
    }
    EXPECT_LT(Relative(s.deflection_m, P * (2 * L * L * L - 3 * L * L * x + x * x * x) / (6 * EI)), kExact);
    EXPECT_LT(Relative(s.rotation_rad, P * (L * L - x * x) / (2 * EI)), kExact);
    EXPECT_DOUBLE_EQ(s.moment_Nm, P * x);
  }
  // Largest stress at the root: P L r / I.
  EXPECT_LT(Relative(r.max_stress.stress_Pa, P * L * u.r / (kPi * std::pow(u.r, 4) / 4)), 1e-12);
  EXPECT_NEAR(r.max_stress.x_m, L, 1e-9);
}

TEST(Statics, UniformTipMoment) {
  Uniform u;
  const BeamModel model(u.problem);
  const double M = 350.0, L = u.L, EI = u.EI();
  Loads loads;
  loads.moments.push_back({0.0, M});
  const StaticResult r = SolveStatic(model, loads, {0.0, 1.0, L});
  EXPECT_LT(Relative(r.tip_deflection_m, M * L * L / (2 * EI)), kExact);
  EXPECT_LT(Relative(r.tip_rotation_rad, M * L / EI), kExact);
  EXPECT_LT(Relative(r.stations[1].deflection_m, M * (L - 1) * (L - 1) / (2 * EI)), kExact);
}

TEST(Statics, UniformSelfWeight) {
  Uniform u;
  const BeamModel model(u.problem);
  const double q = u.q(), L = u.L, EI = u.EI();
  Loads loads;
  loads.self_weight_gravity_m_per_s2 = kStandardGravity;
  const StaticResult r = SolveStatic(model, loads, {0.0, 0.7, 1.9, L});
  EXPECT_LT(Relative(r.tip_deflection_m, -q * std::pow(L, 4) / (8 * EI)), kExact);
  EXPECT_LT(Relative(r.tip_rotation_rad, -q * std::pow(L, 3) / (6 * EI)), kExact);
  for (int i = 1; i <= 2; ++i) {
    const double x = r.stations[i].x_m;
    EXPECT_LT(Relative(r.stations[i].deflection_m,
                       -q / (24 * EI) * (std::pow(x, 4) - 4 * std::pow(L, 3) * x + 3 * std::pow(L, 4))),
              kExact);
    EXPECT_LT(Relative(r.stations[i].moment_Nm, -q * x * x / 2), 1e-12);
  }
}

TEST(Statics, TwoMaterialsInSeries) {
  // Carbide forward, steel aft: z_tip = P [a^3/(3 E1 I) + (L^3 - a^3)/(3 E2 I)].
  Material carbide = test::Steel();
  carbide.youngs_modulus_Pa *= 3.0;
  Problem p;
  const double a = 1.2, L = 3.0, r = 0.05;
  p.sections = {Frustum(a, r, r, 0.0, carbide), Frustum(L - a, r, r)};
  const BeamModel model(p);
  const double I = kPi * std::pow(r, 4) / 4, E2 = p.sections[1].material.youngs_modulus_Pa;
  Loads loads;
  loads.forces.push_back({0.0, 1.0});
  const StaticResult res = SolveStatic(model, loads, {0.0});
  EXPECT_LT(Relative(res.tip_deflection_m,
                     std::pow(a, 3) / (3 * 3 * E2 * I) + (std::pow(L, 3) - std::pow(a, 3)) / (3 * E2 * I)),
            kExact);
  EXPECT_LT(Relative(res.tip_rotation_rad, a * a / (2 * 3 * E2 * I) + (L * L - a * a) / (2 * E2 * I)),
            kExact);
}

TEST(Statics, TaperedHollowFrustumAgainstPartialFractions) {
  struct Case { double l, r0, r1, h; };
  // A sting-like taper, a steep one, a thin wall (h / r0 = 0.999) and a
  // frustum that narrows toward the root.
  for (const Case c : {Case{1.2, 0.038, 0.057, 0.0095}, Case{0.5, 0.01, 0.06, 0.004},
                       Case{1.0, 0.02, 0.03, 0.01998}, Case{0.8, 0.05, 0.03, 0.012},
                       Case{0.8, 0.05, 0.03, 0.03 * (1 - 1e-5)}}) {
    const Problem p = OneSection(Frustum(c.l, c.r0, c.r1, c.h));
    const double E = p.sections[0].material.youngs_modulus_Pa;
    const BeamModel model(p);
    Loads force, moment;
    force.forces.push_back({0.0, 1.0});
    moment.moments.push_back({0.0, 1.0});
    const StaticResult rf = SolveStatic(model, force, {0.0});
    const StaticResult rm = SolveStatic(model, moment, {0.0});
    const double ctf = static_cast<double>(test::HollowFrustumMoment(2, c.l, c.r0, c.r1, c.h, E));
    const double caf = static_cast<double>(test::HollowFrustumMoment(1, c.l, c.r0, c.r1, c.h, E));
    const double cam = static_cast<double>(test::HollowFrustumMoment(0, c.l, c.r0, c.r1, c.h, E));
    EXPECT_LT(Relative(rf.tip_deflection_m, ctf), 1e-10) << c.h / c.r0;
    EXPECT_LT(Relative(rf.tip_rotation_rad, caf), 1e-10);
    EXPECT_LT(Relative(rm.tip_deflection_m, caf), 1e-10);
    EXPECT_LT(Relative(rm.tip_rotation_rad, cam), 1e-10);
  }
}

TEST(Statics, TaperedSelfWeightAgainstAdaptiveQuadrature) {
  // Independent reference: M_w(x) = -g rho pi int_0^x (x - s)(r(s)^2 - h^2) ds
  // in closed form, then z_tip = int_0^L M_w x / EI by adaptive Gauss-Kronrod.
  const double l = 1.5, r0 = 0.03, r1 = 0.055, h = 0.008;
  const Problem p = OneSection(Frustum(l, r0, r1, h));
  const Material& m = p.sections[0].material;
  const BeamModel model(p);
  Loads loads;
  loads.self_weight_gravity_m_per_s2 = kStandardGravity;
  const StaticResult r = SolveStatic(model, loads, {0.0});
  const double s = (r1 - r0) / l;
  auto moment = [&](double x) {
    // int_0^x (x - t)((r0 + s t)^2 - h^2) dt, expanded.
    const double a = r0 * r0 - h * h, b = 2 * r0 * s, c = s * s;
    const double integral = a * x * x / 2 + b * x * x * x / 6 + c * std::pow(x, 4) / 12;
    return -kStandardGravity * m.density_kg_per_m3 * kPi * integral;
  };
  auto inv_ei = [&](double x) {
    const double rr = r0 + s * x;
    return 1.0 / (m.youngs_modulus_Pa * kPi / 4 * (std::pow(rr, 4) - std::pow(h, 4)));
  };
  using boost::math::quadrature::gauss_kronrod;
  const double z = gauss_kronrod<double, 61>::integrate(
      [&](double x) { return moment(x) * x * inv_ei(x); }, 0.0, l, 15, 1e-15);
  const double th = gauss_kronrod<double, 61>::integrate(
      [&](double x) { return moment(x) * inv_ei(x); }, 0.0, l, 15, 1e-15);
  EXPECT_LT(Relative(r.tip_deflection_m, z), 1e-12);
  EXPECT_LT(Relative(r.tip_rotation_rad, th), 1e-12);
}

TEST(Statics, InteriorStressMaximumOfASolidCone) {
  // sigma(x) = 4 P x / (pi r^3), r = r0 + s x: maximum at x* = r0 / (2 s),
  // inside the section, with value 4 P x* / (pi (1.5 r0)^3).
  const double r0 = 0.02, s = 0.01, L = 3.0, P = 500.0;
  const Problem p = OneSection(Frustum(L, r0, r0 + s * L));
  const BeamModel model(p);
  Loads loads;
  loads.forces.push_back({0.0, P});
  const StaticResult r = SolveStatic(model, loads, {0.0});
  const double x_star = r0 / (2 * s);
  EXPECT_NEAR(r.max_stress.x_m, x_star, 1e-6);
  EXPECT_LT(Relative(r.max_stress.stress_Pa, 4 * P * x_star / (kPi * std::pow(1.5 * r0, 3))), 1e-12);
  EXPECT_LT(Relative(r.max_stress.margin,
                     p.sections[0].material.yield_stress_Pa / r.max_stress.stress_Pa - 1), 1e-14);
}

TEST(Statics, MinimumMarginDiffersFromMaximumStressAcrossMaterials) {
  // A weak forward section carries less stress than the strong aft one but
  // governs the margin.
  Material weak = test::Steel();
  weak.yield_stress_Pa = 0.2e9;
  Problem p;
  p.sections = {Frustum(1.0, 0.03, 0.03, 0.0, weak), Frustum(1.0, 0.03, 0.03)};
  const BeamModel model(p);
  Loads loads;
  loads.forces.push_back({0.0, 1000.0});
  const StaticResult r = SolveStatic(model, loads, {0.0});
  const double c_over_I = 0.03 / (kPi * std::pow(0.03, 4) / 4);
  EXPECT_NEAR(r.max_stress.x_m, 2.0, 1e-9);
  EXPECT_EQ(r.max_stress.section, 1);
  EXPECT_EQ(r.min_margin.section, 0);
  EXPECT_NEAR(r.min_margin.x_m, 1.0, 1e-6);
  EXPECT_LT(Relative(r.min_margin.margin, 0.2e9 / (1000.0 * 1.0 * c_over_I) - 1), 1e-9);
}

TEST(Statics, MaximumStressMatchesDenseSampling) {
  // Independent check of the continuous search: 400001 samples of
  // |M| c / I with M written out from the free body ahead of x.
  Problem p;
  p.sections = {Frustum(1.2, 0.048, 0.058, 0.0127), Frustum(0.5, 0.058, 0.083, 0.0127),
                Frustum(1.5, 0.083, 0.083, 0.0127)};
  const BeamModel model(p);
  Loads loads;
  loads.forces.push_back({0.0, 1.0e5});
  loads.forces.push_back({0.9, -3.0e4});
  loads.moments.push_back({1.4, 2.0e4});
  const StaticResult r = SolveStatic(model, loads, {0.0});
  double best = 0.0, x_best = 0.0;
  const int n = 400000;
  for (int i = 0; i <= n; ++i) {
    const double x = model.length() * i / n;
    double M = 0.0;
    for (const auto& f : loads.forces) if (f.x_m < x) M += f.fz_N * (x - f.x_m);
    for (const auto& c : loads.moments) if (c.x_m < x) M += c.my_Nm;
    const auto sp = model.PropertiesAt(model.SectionAt(x), x);
    const double sigma = std::fabs(M) * sp.outer_radius_m / sp.second_moment_m4;
    if (sigma > best) { best = sigma; x_best = x; }
  }
  EXPECT_GE(r.max_stress.stress_Pa, best * (1 - 1e-12));
  EXPECT_LE(r.max_stress.stress_Pa, best * (1 + 1e-6));
  EXPECT_NEAR(r.max_stress.x_m, x_best, 2 * model.length() / n);
}

TEST(Statics, JointsAddTheirSpringCompliance) {
  Uniform u;
  const double kt = 2.0e6, kz = 5.0e7, xj = 1.5;
  u.problem.joints.push_back({xj, kt, kz});
  const BeamModel model(u.problem);
  const double P = 800.0, L = u.L, EI = u.EI();
  Loads loads;
  loads.forces.push_back({0.0, P});
  const StaticResult r = SolveStatic(model, loads, {0.0, 2.0});
  EXPECT_LT(Relative(r.tip_rotation_rad, P * L * L / (2 * EI) + P * xj / kt), kExact);
  EXPECT_LT(Relative(r.tip_deflection_m, P * L * L * L / (3 * EI) + P * xj * xj / kt + P / kz), kExact);
  // Root side of the joint: no spring contribution.
  EXPECT_LT(Relative(r.stations[1].deflection_m, P * (2 * L * L * L - 3 * L * L * 2 + 8) / (6 * EI)), kExact);
}

TEST(Statics, RigidExtensionAheadOfTheSting) {
  Uniform u;
  const BeamModel model(u.problem);
  const double P = 100.0, e = 0.3, L = u.L, EI = u.EI();
  Loads loads;
  loads.forces.push_back({-e, P});
  const StaticResult r = SolveStatic(model, loads, {-e, 0.0});
  const double z0 = P * L * L * L / (3 * EI) + P * e * L * L / (2 * EI);
  const double t0 = P * L * L / (2 * EI) + P * e * L / EI;
  EXPECT_LT(Relative(r.tip_deflection_m, z0), kExact);
  EXPECT_LT(Relative(r.tip_rotation_rad, t0), kExact);
  EXPECT_FALSE(r.stations[0].on_sting);
  EXPECT_LT(Relative(r.stations[0].deflection_m, z0 + e * t0), kExact);
  EXPECT_DOUBLE_EQ(r.stations[0].rotation_rad, r.stations[1].rotation_rad);
}

TEST(Statics, MassWeightWithCgOffset) {
  Uniform u;
  Mass m;
  m.name = "model";
  m.mass_kg = 40.0;
  m.cg_dx_m = -0.2;
  u.problem.masses.push_back(m);
  const BeamModel model(u.problem);
  LoadCase c{"gravity", true, {}, {}};
  const StaticResult r = SolveLoadCase(u.problem, model, c);
  const double W = m.mass_kg * kStandardGravity, d = 0.2, L = u.L, EI = u.EI();
  const double expected = -u.q() * std::pow(L, 4) / (8 * EI) - W * L * L * L / (3 * EI) -
                          W * d * L * L / (2 * EI);
  EXPECT_LT(Relative(r.tip_deflection_m, expected), kExact);
}

TEST(Statics, LoadCaseStationsIncludeSectionEndsLoadsMassesAndExtras) {
  Problem p;
  p.sections = {Frustum(1.0, 0.03, 0.04), Frustum(1.0, 0.04, 0.04)};
  Mass m;
  m.name = "clamp";
  m.x_m = 0.4;
  m.mass_kg = 1.0;
  p.masses.push_back(m);
  const BeamModel model(p);
  LoadCase c{"c", false, {{0.25, 10.0}}, {{-0.1, 5.0}}};
  StaticOptions o;
  o.extra_stations_m = {1.7};
  const StaticResult r = SolveLoadCase(p, model, c, o);
  std::vector<double> xs;
  for (const auto& s : r.stations) xs.push_back(s.x_m);
  EXPECT_EQ(xs, (std::vector<double>{-0.1, 0.0, 0.25, 0.4, 1.0, 1.7, 2.0}));
}

TEST(Statics, LoadsAndStationsSnapToSectionEndsDespiteRounding) {
  // 0.7 + 0.1 = 0.7999999999999999: a load "at 0.8" is at that section end,
  // and the station there reports the root-side section.
  Problem p;
  p.sections = {Frustum(0.7, 0.03, 0.03), Frustum(0.1, 0.03, 0.03), Frustum(0.2, 0.05, 0.05)};
  const BeamModel model(p);
  Loads loads;
  loads.forces.push_back({0.8, 1000.0});
  loads.moments.push_back({0.8, 5000.0});
  const StaticResult r = SolveStatic(model, loads, {0.0, 0.8});
  ASSERT_EQ(r.stations.size(), 2u);
  const StationResult& s = r.stations[1];
  EXPECT_NEAR(s.x_m, 0.8, 1e-15);
  EXPECT_DOUBLE_EQ(s.moment_Nm, 5000.0);
  EXPECT_DOUBLE_EQ(s.shear_N, 1000.0);
  EXPECT_EQ(s.section, 2);
  EXPECT_LT(Relative(s.stress_Pa, 5000.0 * 0.05 / (kPi * std::pow(0.05, 4) / 4)), 1e-12);
}

TEST(Statics, ARootMomentGoesIntoTheClamp) {
  Uniform u;
  const BeamModel model(u.problem);
  Loads loads;
  loads.moments.push_back({u.L, 1.0e4});
  const StaticResult r = SolveStatic(model, loads, {0.0, u.L});
  EXPECT_EQ(r.tip_deflection_m, 0.0);
  EXPECT_EQ(r.stations[1].moment_Nm, 0.0);
  EXPECT_EQ(r.max_stress.stress_Pa, 0.0);
}

TEST(Statics, StressPeakBesideAStation) {
  // A station 0.01 from the cone's analytic peak x* = r0/(2 s) must not hide it.
  const double r0 = 0.02, s = 0.01, L = 3.0, P = 500.0, x_star = r0 / (2 * s);
  const Problem p = OneSection(Frustum(L, r0, r0 + s * L));
  const BeamModel model(p);
  Loads loads;
  loads.forces.push_back({0.0, P});
  for (double offset : {1e-4, 1e-3, 1e-2}) {
    const StaticResult r = SolveStatic(model, loads, {x_star + offset});
    EXPECT_LT(Relative(r.max_stress.stress_Pa, 4 * P * x_star / (kPi * std::pow(1.5 * r0, 3))), 1e-12)
        << offset;
  }
}

TEST(Statics, RejectsLoadsBeyondTheRoot) {
  Uniform u;
  const BeamModel model(u.problem);
  Loads loads;
  loads.forces.push_back({u.L * 1.01, 1.0});
  EXPECT_THROW(SolveStatic(model, loads, {0.0}), std::invalid_argument);
}

}  // namespace
}  // namespace sting

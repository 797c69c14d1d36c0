// The Weibull failure probability of sting sections against closed forms
// (uniform solid and hollow cylinders under a tip force and a pure moment,
// volume and surface flaws, several moduli), against adaptive quadrature of
// the triple integral for a frustum (test-only code), the size-scaling law,
// independent links, and the stress envelope of a run.
#include "sting/beam/weibull.h"

#include <gtest/gtest.h>

#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <algorithm>
#include <cmath>
#include <functional>

#include "sting/beam/beam_model.h"
#include "sting/beam/influence.h"
#include "sting/beam/lumping.h"
#include "sting/beam/statics.h"
#include "sting/dynamics/transient.h"
#include "test_support.h"

namespace sting {
namespace {

using boost::math::quadrature::gauss_kronrod;
using test::Frustum;
using test::kPi;
using test::OneSection;
using test::Relative;

Material Brittle(double m, double sigma_theta, double size, bool surface = false,
                 const std::string& name = "carbide") {
  Material mat;
  mat.name = name;
  mat.youngs_modulus_Pa = 620e9;
  mat.density_kg_per_m3 = 14500.0;
  mat.yield_stress_Pa = 855e6;
  mat.brittle = true;
  WeibullStrength w;
  w.modulus = m;
  w.characteristic_strength_Pa = sigma_theta;
  w.flaws = surface ? WeibullStrength::Flaws::kSurface : WeibullStrength::Flaws::kVolume;
  w.effective_size = size;
  mat.weibull = w;
  return mat;
}

// S_m by the recursion S_0 = pi, S_1 = 2, S_m = (m - 1)/m S_(m-2).
double SineRecursion(int m) {
  double s = m % 2 == 0 ? kPi : 2.0;
  for (int k = m % 2 == 0 ? 2 : 3; k <= m; k += 2) s *= (k - 1.0) / k;
  return s;
}

// S_m independently of the program: the recursion for integer m, adaptive
// quadrature otherwise.
double Sine(double m) {
  if (m == std::floor(m)) return SineRecursion(static_cast<int>(m));
  return gauss_kronrod<double, 61>::integrate([m](double p) { return std::pow(std::sin(p), m); },
                                              0.0, kPi, 12, 1e-13);
}

TEST(Weibull, SinePowerIntegral) {
  for (int m = 0; m <= 40; ++m) EXPECT_LT(Relative(SinePowerIntegral(m), SineRecursion(m)), 1e-13) << m;
  for (double m : {0.5, 1.7, 7.3, 10.27, 33.3}) {
    const double q = gauss_kronrod<double, 61>::integrate(
        [m](double p) { return std::pow(std::sin(p), m); }, 0.0, kPi, 12, 1e-13);
    EXPECT_LT(Relative(SinePowerIntegral(m), q), 1e-10) << m;  // the quadrature's accuracy
  }
}

// A uniform cylinder of radius r, hole h and length L under a tip force
// (M = F x) or a pure moment (M = C): the effective size relative to the
// largest stress, in closed form (weibull.h):
//   volume: [L/(m+1) or L] S_m r^2 (1 - (h/r)^(m+2)) / (m+2),
//   surface: [L/(m+1) or L] S_m r.
struct CylinderCase {
  double r, h;
  bool surface, moment;
};

class CylinderClosedForm : public ::testing::TestWithParam<std::tuple<double, CylinderCase>> {};

TEST_P(CylinderClosedForm, EffectiveSizeAndProbability) {
  const auto [m, c] = GetParam();
  const double L = 1.2, sigma_theta = 900e6, size_s = c.surface ? 2e-5 : 3e-9;
  Problem p = OneSection(Frustum(L, c.r, c.r, c.h, Brittle(m, sigma_theta, size_s, c.surface)));
  const BeamModel model(p);
  const double I = kPi / 4 * (std::pow(c.r, 4) - std::pow(c.h, 4));
  Loads loads;
  // Loads that put the largest stress near sigma_theta / 2.
  const double sigma_max = 0.5 * sigma_theta;
  if (c.moment)
    loads.moments.push_back({0.0, sigma_max * I / c.r});
  else
    loads.forces.push_back({0.0, sigma_max * I / (c.r * L)});
  const StaticResult r = SolveStatic(model, loads, {0.0, L});
  ASSERT_TRUE(r.failure_probability);
  ASSERT_EQ(r.failure_probability->sections.size(), 1u);
  const SectionFailure& f = r.failure_probability->sections[0];
  const double along = c.moment ? L : L / (m + 1);
  const double across = c.surface ? Sine(m) * c.r
                                  : Sine(m) * c.r * c.r *
                                        (1 - std::pow(c.h / c.r, m + 2)) / (m + 2);
  const double expected = along * across;
  EXPECT_LT(Relative(f.max_stress_Pa, sigma_max), 1e-12);
  EXPECT_LT(Relative(f.effective_size, expected), 1e-12) << "m " << m;
  const double B = std::pow(sigma_max / sigma_theta, m) * expected / size_s;
  EXPECT_LT(Relative(f.probability, -std::expm1(-B)), 1e-11);
  EXPECT_LT(Relative(r.failure_probability->value, -std::expm1(-B)), 1e-11);
  EXPECT_LT(Relative(f.equivalent_strength_Pa, sigma_theta * std::pow(size_s / expected, 1 / m)),
            1e-12);
}

INSTANTIATE_TEST_SUITE_P(
    SolidAndHollow, CylinderClosedForm,
    ::testing::Combine(::testing::Values(1.0, 2.5, 5.0, 10.27, 20.0, 40.0),
                       ::testing::Values(CylinderCase{0.05, 0.0, false, false},
                                         CylinderCase{0.05, 0.0, false, true},
                                         CylinderCase{0.05, 0.02, false, false},
                                         CylinderCase{0.05, 0.02, false, true},
                                         CylinderCase{0.05, 0.0, true, false},
                                         CylinderCase{0.05, 0.02, true, true},
                                         CylinderCase{0.05, 0.0499, false, false})));

// The triple integral of (sigma / sigma_theta)^m over the tensile part of a
// hollow frustum, by nested adaptive Gauss-Kronrod quadrature over x, the
// radius and the angle (test-only code, none of the program's quadrature):
// sigma(x, rho, phi) = M(x) rho sin(phi) / I(x), counted where positive, phi
// over the whole circle; the surface form over the outer surface, r dphi ds.
double TripleIntegral(const std::function<double(double)>& M, double L, double r0, double r1,
                      double h, double m, double sigma_theta, bool surface,
                      const std::vector<double>& splits) {
  const double slope = (r1 - r0) / L;
  auto r_at = [&](double x) { return r0 + slope * x; };
  auto inner = [&](double x) {
    const double r = r_at(x), I = kPi / 4 * (std::pow(r, 4) - std::pow(h, 4));
    const double c = M(x) / (I * sigma_theta);
    auto ring = [&](double rho) {
      auto f = [&](double phi) {
        const double s = c * rho * std::sin(phi);
        return s > 0.0 ? std::pow(s, m) : 0.0;
      };
      return gauss_kronrod<double, 31>::integrate(f, 0.0, kPi, 10, 1e-12) +
             gauss_kronrod<double, 31>::integrate(f, kPi, 2 * kPi, 10, 1e-12);
    };
    if (surface) return ring(r) * r * std::sqrt(1 + slope * slope);
    return gauss_kronrod<double, 21>::integrate([&](double rho) { return ring(rho) * rho; }, h,
                                                r, 10, 1e-12);
  };
  double total = 0.0;
  std::vector<double> b = {0.0};
  b.insert(b.end(), splits.begin(), splits.end());
  b.push_back(L);
  for (std::size_t i = 0; i + 1 < b.size(); ++i)
    total += gauss_kronrod<double, 15>::integrate(inner, b[i], b[i + 1], 12, 1e-11);
  return total;
}

struct FrustumCase {
  double m;
  bool surface, self_weight;
};

class FrustumQuadrature : public ::testing::TestWithParam<FrustumCase> {};

// A hollow frustum under a tip force and an opposing tip moment, so that
// the moment changes sign along the sting (and, with self-weight, a quartic
// moment): the program's integral against the triple integral.
TEST_P(FrustumQuadrature, AgainstTripleIntegral) {
  const FrustumCase c = GetParam();
  const double L = 1.3, r0 = 0.03, r1 = 0.06, h = 0.012, sigma_theta = 700e6, size = 4e-9;
  const Material mat = Brittle(c.m, sigma_theta, size, c.surface);
  Problem p = OneSection(Frustum(L, r0, r1, h, mat));
  const BeamModel model(p);
  const double F = 20000.0, C = -9000.0;
  Loads loads;
  loads.forces.push_back({0.0, F});
  loads.moments.push_back({0.0, C});
  // The self-weight moment: -g int_0^x (x - s) mu(s) ds with mu = rho pi
  // (r(s)^2 - h^2) = a + b s + q s^2, so -g (a x^2/2 + b x^3/6 + q x^4/12).
  // A strong gravity, so that the self-weight moment turns M back: two roots.
  const double g = c.self_weight ? 400.0 : 0.0;
  loads.self_weight_gravity_m_per_s2 = g;
  const double rho = mat.density_kg_per_m3, sl = (r1 - r0) / L;
  const double a = rho * kPi * (r0 * r0 - h * h), b = rho * kPi * 2 * r0 * sl,
               q = rho * kPi * sl * sl;
  auto M = [&](double x) {
    return F * x + C - g * (a * x * x / 2 + b * x * x * x / 6 + q * x * x * x * x / 12);
  };
  // Where M changes sign (bisection in the test).
  std::vector<double> roots;
  for (int i = 0; i < 1000; ++i) {
    double lo = L * i / 1000, hi = L * (i + 1) / 1000;
    if ((M(lo) > 0) == (M(hi) > 0)) continue;
    for (int k = 0; k < 200; ++k) {
      const double mid = 0.5 * (lo + hi);
      ((M(mid) > 0) == (M(lo) > 0) ? lo : hi) = mid;
    }
    roots.push_back(0.5 * (lo + hi));
  }
  ASSERT_FALSE(roots.empty());
  const double expected = TripleIntegral(M, L, r0, r1, h, c.m, sigma_theta, c.surface, roots);
  const FailureProbability f = FailureProbabilityOfLoads(model, loads);
  ASSERT_EQ(f.sections.size(), 1u);
  EXPECT_LT(Relative(std::exp(f.log_risk), expected / size), 2e-10)
      << "m " << c.m << " roots " << roots.size();
  // The statics gives the same (its reference stress the continuous maximum).
  const StaticResult r = SolveStatic(model, loads, {0.0, L});
  EXPECT_LT(Relative(r.failure_probability->value, -std::expm1(-expected / size)), 2e-10);
}

INSTANTIATE_TEST_SUITE_P(
    Forms, FrustumQuadrature,
    ::testing::Values(FrustumCase{1.5, false, false}, FrustumCase{5.0, false, false},
                      FrustumCase{10.27, false, false}, FrustumCase{24.0, false, false},
                      FrustumCase{10.27, true, false}, FrustumCase{3.3, true, false},
                      FrustumCase{10.27, false, true}, FrustumCase{7.5, true, true}));

// Size scaling: a section of effective volume V fails with probability
// 1 - 1/e when its largest stress is sigma_theta (V_s / V)^(1/m); two
// geometries at their own such stresses both give 1 - 1/e, and the ratio of
// those stresses is (V_B / V_A)^(1/m).
TEST(Weibull, SizeScaling) {
  const double m = 11.0, sigma_theta = 1.6e9, V_s = 2.0e-9;
  struct Geometry {
    double L, r, h;
  } A{0.4, 0.02, 0.0}, B{2.5, 0.07, 0.03};
  double stress[2], volume[2];
  int i = 0;
  for (const Geometry& g : {A, B}) {
    Problem p = OneSection(Frustum(g.L, g.r, g.r, g.h, Brittle(m, sigma_theta, V_s)));
    const BeamModel model(p);
    volume[i] = g.L * Sine(m) * g.r * g.r * (1 - std::pow(g.h / g.r, m + 2)) / (m + 2);
    stress[i] = sigma_theta * std::pow(V_s / volume[i], 1 / m);
    const double I = kPi / 4 * (std::pow(g.r, 4) - std::pow(g.h, 4));
    Loads loads;
    loads.moments.push_back({0.0, stress[i] * I / g.r});
    const FailureProbability f = FailureProbabilityOfLoads(model, loads);
    EXPECT_LT(Relative(f.value, 1 - std::exp(-1.0)), 1e-12);
    EXPECT_LT(Relative(f.sections[0].equivalent_strength_Pa, stress[i]), 1e-12);
    ++i;
  }
  EXPECT_LT(Relative(stress[0] / stress[1], std::pow(volume[1] / volume[0], 1 / m)), 1e-12);
}

// Independent links: two brittle sections of different materials (and a
// ductile one, which adds nothing) under a pure moment: 1 - P_f is the
// product of the single-section survivals, each in closed form.
TEST(Weibull, SectionsAreIndependentLinks) {
  const double C = 3000.0;
  const Material a = Brittle(10.0, 1.2e9, 3e-9, false, "carbide");
  const Material b = Brittle(6.0, 0.5e9, 8e-5, true, "ceramic");
  Problem p;
  p.sections = {Frustum(0.6, 0.025, 0.025, 0.005, a), Frustum(0.3, 0.03, 0.03, 0.0, test::Steel()),
                Frustum(0.5, 0.028, 0.028, 0.01, b)};
  test::SetSegments(&p, 6);
  const BeamModel model(p);
  Loads loads;
  loads.moments.push_back({0.0, C});
  const StaticResult r = SolveStatic(model, loads, {0.0});
  ASSERT_TRUE(r.failure_probability);
  ASSERT_EQ(r.failure_probability->sections.size(), 2u);
  auto closed = [&](const Section& s, bool surface) {
    const WeibullStrength& w = *s.material.weibull;
    const double m = w.modulus, rr = s.r_start_m, hh = s.r_hole_m;
    const double I = kPi / 4 * (std::pow(rr, 4) - std::pow(hh, 4)), sigma = C * rr / I;
    const double size = surface ? s.length_m * Sine(m) * rr
                                : s.length_m * Sine(m) * rr * rr * (1 - std::pow(hh / rr, m + 2)) / (m + 2);
    return -std::expm1(-std::pow(sigma / w.characteristic_strength_Pa, m) * size / w.effective_size);
  };
  const double p1 = closed(p.sections[0], false), p2 = closed(p.sections[2], true);
  EXPECT_GT(p1, 1e-3);
  EXPECT_GT(p2, 1e-3);
  EXPECT_EQ(r.failure_probability->sections[0].section, 0);
  EXPECT_EQ(r.failure_probability->sections[1].section, 2);
  EXPECT_LT(Relative(r.failure_probability->sections[0].probability, p1), 1e-11);
  EXPECT_LT(Relative(r.failure_probability->sections[1].probability, p2), 1e-11);
  EXPECT_LT(Relative(1 - r.failure_probability->value, (1 - p1) * (1 - p2)), 1e-12);
}

TEST(Weibull, NoWeibullSectionNoResult) {
  Problem p = OneSection(Frustum(1.0, 0.03, 0.04, 0.01));
  const BeamModel model(p);
  Loads loads;
  loads.forces.push_back({0.0, 1000.0});
  EXPECT_FALSE(SolveStatic(model, loads, {0.0}).failure_probability);
  EXPECT_FALSE(HasWeibullSections(model));
}

// d ln B / dp at fixed loads against central differences of the integral
// itself, for a tapered hollow section (volume and surface flaws).
TEST(Weibull, LogRiskDerivativeAgainstDifferences) {
  for (const bool surface : {false, true}) {
    const double r0 = 0.03, r1 = 0.05, h = 0.01, L = 1.1;
    auto build = [&](double a, double b, double c) {
      return OneSection(Frustum(L, a, b, c, Brittle(9.0, 800e6, surface ? 1e-5 : 2e-9, surface)));
    };
    Loads loads;
    loads.forces.push_back({0.0, 15000.0});
    loads.moments.push_back({0.0, -2000.0});
    const Problem p = build(r0, r1, h);
    const BeamModel model(p);
    const std::vector<WeibullNode> nodes = WeibullNodesOfLoads(model, loads);
    const FailureProbability f = EvaluateFailure(model, nodes);
    for (int which = 0; which < 3; ++which) {
      const double d = LogRiskDerivative(model, nodes, f, [&](int, double x) {
        GeometryDerivative g;
        const double xi = x / L;
        if (which == 0) g = {1 - xi, 0.0, -1 / L};
        if (which == 1) g = {xi, 0.0, 1 / L};
        if (which == 2) g = {0.0, 1.0, 0.0};
        return g;
      });
      const double step = 1e-6;
      auto at = [&](double e) {
        const Problem q = build(r0 + (which == 0 ? e : 0), r1 + (which == 1 ? e : 0),
                                h + (which == 2 ? e : 0));
        return FailureProbabilityOfLoads(BeamModel(q), loads).log_risk;
      };
      const double fd = (at(step) - at(-step)) / (2 * step);
      EXPECT_LT(std::fabs(d - fd), 1e-6 * std::fabs(fd)) << surface << " " << which;
    }
  }
}

// A run's failure probability: two recorded samples with the tip force +F
// and -F on a two-lump cantilever. Each instant loads one half of the
// sections; the envelope loads both, B_env = 2 B(F).
TEST(Weibull, RunEnvelopeLoadsBothHalves) {
  const double L = 1.0, r = 0.03, F = 8000.0, m = 8.0;
  Problem p = OneSection(Frustum(L, r, r, 0.01, Brittle(m, 900e6, 3e-9)));
  const BeamModel model(p);
  std::vector<Lump> lumps(2);
  lumps[0].x_m = 0.0;
  lumps[1].x_m = 0.5;
  const std::vector<double> stations = {0.0, 0.5};
  const Eigen::MatrixXd C = FlexibilityMatrix(model, stations);
  const Eigen::MatrixXd K = C.inverse();
  StateSeries q;
  q.Reserve(4, 3);
  Eigen::VectorXd load = Eigen::VectorXd::Zero(4);
  for (const double sign : {1.0, -1.0, 0.5}) {
    load(0) = sign * F;
    q.Push(C * load);
  }
  const auto run = RunFailure(model, lumps, K, {0.0, 0.1, 0.2}, q);
  ASSERT_TRUE(run);
  Loads loads;
  loads.forces.push_back({0.0, F});
  const FailureProbability single = FailureProbabilityOfLoads(model, loads);
  EXPECT_LT(Relative(run->value, single.value), 1e-9);
  EXPECT_TRUE(run->time == 0.0 || run->time == 0.1);
  EXPECT_LT(Relative(run->envelope, -std::expm1(-2 * std::exp(single.log_risk))), 1e-9);
}

// The envelope of samples whose moments cross along an interval: its
// vertices are breakpoints, and the value equals the quadrature of the
// pointwise maximum computed here by adaptive quadrature.
TEST(Weibull, RunEnvelopeOfCrossingMoments) {
  const double L = 1.0, r = 0.03, h = 0.0, m = 6.0, sigma_theta = 900e6, size = 3e-9;
  Problem p = OneSection(Frustum(L, r, r, h, Brittle(m, sigma_theta, size)));
  const BeamModel model(p);
  std::vector<Lump> lumps(1);
  const std::vector<double> stations = {0.0};
  const Eigen::MatrixXd C = FlexibilityMatrix(model, stations);
  const Eigen::MatrixXd K = C.inverse();
  // Sample k: a tip force F_k and a tip moment C_k: M = F_k x + C_k.
  const std::vector<std::pair<double, double>> samples = {
      {6000.0, 0.0}, {1000.0, 3000.0}, {-2000.0, 4500.0}, {9000.0, -4000.0}};
  StateSeries q;
  q.Reserve(2, 4);
  for (const auto& [f, c] : samples) {
    Eigen::VectorXd load(2);
    load << f, c;
    q.Push(C * load);
  }
  const auto run = RunFailure(model, lumps, K, {0, 1, 2, 3}, q);
  ASSERT_TRUE(run);
  const double I = kPi / 4 * std::pow(r, 4);
  auto part = [&](double sign) {
    auto f = [&](double x) {
      double e = 0.0;
      for (const auto& [ff, c] : samples) e = std::max(e, sign * (ff * x + c));
      return std::pow(e * r / (I * sigma_theta), m) * Sine(m) * r * r / (m + 2);
    };
    // Split at every crossing of two lines so the quadrature is smooth.
    std::vector<double> b = {0.0, L};
    for (std::size_t i = 0; i < samples.size(); ++i)
      for (std::size_t j = 0; j < i; ++j) {
        const double x = (samples[j].second - samples[i].second) / (samples[i].first - samples[j].first);
        if (x > 0 && x < L) b.push_back(x);
      }
    std::sort(b.begin(), b.end());
    double total = 0.0;
    for (std::size_t i = 0; i + 1 < b.size(); ++i)
      total += gauss_kronrod<double, 31>::integrate(f, b[i], b[i + 1], 12, 1e-13);
    return total;
  };
  const double B = (part(1.0) + part(-1.0)) / size;
  EXPECT_LT(Relative(run->envelope, -std::expm1(-B)), 1e-9);
  EXPECT_GE(run->envelope, run->value);
}

}  // namespace
}  // namespace sting

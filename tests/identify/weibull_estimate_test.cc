// Weibull parameter estimation: the maximum-likelihood estimates against
// SciPy (tests/reference/weibull_mle.py, its outputs stored beside it), the
// unbiasing and the coverage of the confidence bounds by Monte Carlo, and
// the specimens' effective volumes and areas against numerical integration.
#include "sting/identify/weibull_estimate.h"

#include <gtest/gtest.h>

#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "test_support.h"

namespace sting {
namespace {

using boost::math::quadrature::gauss_kronrod;
using test::Relative;

nlohmann::json Reference() {
  std::ifstream in(std::string(STING_SOURCE_DIR) + "/tests/reference/weibull_mle.json");
  return nlohmann::json::parse(in);
}

TEST(WeibullFit, MatchesScipy) {
  const nlohmann::json ref = Reference();
  ASSERT_GE(ref["cases"].size(), 8u);
  for (const auto& c : ref["cases"]) {
    const auto x = c["strengths"].get<std::vector<double>>();
    const auto s = c["suspended"].get<std::vector<bool>>();
    const WeibullFit f = FitWeibull(x, s);
    SCOPED_TRACE(c["method"].get<std::string>() + ", n = " + std::to_string(x.size()));
    // SciPy's optimisers stop at about 1e-8 relative.
    EXPECT_LT(Relative(f.modulus, c["modulus"].get<double>()), 2e-7);
    EXPECT_LT(Relative(f.characteristic_strength, c["characteristic_strength"].get<double>()), 2e-8);
    EXPECT_EQ(f.failures, static_cast<int>(std::count(s.begin(), s.end(), false)));
  }
}

// The likelihood equation holds at the estimate to round-off.
TEST(WeibullFit, SolvesTheLikelihoodEquation) {
  const nlohmann::json ref = Reference();
  for (const auto& c : ref["cases"]) {
    const auto x = c["strengths"].get<std::vector<double>>();
    const auto s = c["suspended"].get<std::vector<bool>>();
    const WeibullFit f = FitWeibull(x, s);
    double s0 = 0, s1 = 0, lf = 0;
    int r = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double w = std::pow(x[i] / f.characteristic_strength, f.modulus);
      s0 += w;
      s1 += w * std::log(x[i]);
      if (!s[i]) {
        lf += std::log(x[i]);
        ++r;
      }
    }
    EXPECT_NEAR(s1 / s0 - 1 / f.modulus - lf / r, 0.0, 1e-12);
    EXPECT_NEAR(s0 / r, 1.0, 1e-12);  // s^m = sum x^m / r
  }
}

TEST(WeibullFit, RefusesWhatHasNoEstimate) {
  EXPECT_THROW(FitWeibull({100.0}), std::invalid_argument);
  EXPECT_THROW(FitWeibull({100.0, 100.0, 100.0}), std::invalid_argument);
  EXPECT_THROW(FitWeibull({100.0, -3.0, 120.0}), std::invalid_argument);
  EXPECT_THROW(FitWeibull({100.0, 110.0, 120.0}, {true, true, false}), std::invalid_argument);
  // Equal failures with a suspension above them do have an estimate.
  EXPECT_NO_THROW(FitWeibull({100.0, 100.0, 130.0}, {false, false, true}));
}

std::vector<double> Draw(std::mt19937_64& rng, int n, double m, double s) {
  std::vector<double> x(static_cast<std::size_t>(n));
  std::weibull_distribution<double> d(m, s);
  for (auto& v : x) v = d(rng);
  return x;
}

// Unbiasing and coverage by Monte Carlo: seeded samples of known m and
// sigma_theta, the pivots simulated once per size with another seed.
TEST(WeibullEstimate, UnbiasedAndBoundsCoverTheTruth) {
  const double m = 8.0, s = 300.0;
  std::mt19937_64 rng(4242);
  for (const int n : {10, 30}) {
    const PivotDistribution pivots = SimulatePivots(n, {}, 20000, 17);
    const int samples = 2000;
    double sum_unbiased = 0.0, sum_mle = 0.0;
    int cover_m = 0, cover_s = 0;
    for (int k = 0; k < samples; ++k) {
      const WeibullEstimate e = BoundEstimate(FitWeibull(Draw(rng, n, m, s)), pivots, 0.9);
      sum_unbiased += e.unbiased_modulus;
      sum_mle += e.fit.modulus;
      cover_m += e.modulus_lower <= m && m <= e.modulus_upper;
      cover_s += e.strength_lower <= s && s <= e.strength_upper;
    }
    SCOPED_TRACE(n);
    // The MLE is biased high (by about 15 % at n = 10); the unbiased
    // estimate's mean is m within a few standard errors (sd of m_hat/m
    // about 0.27 at n = 10: 0.006 over 2000 samples).
    EXPECT_GT(sum_mle / samples / m, 1.02);
    EXPECT_NEAR(sum_unbiased / samples / m, 1.0, 0.02);
    // 90 % bounds: binomial standard deviation 0.0067 over 2000 samples.
    EXPECT_NEAR(cover_m / static_cast<double>(samples), 0.9, 0.025);
    EXPECT_NEAR(cover_s / static_cast<double>(samples), 0.9, 0.025);
  }
}

// The pivot distribution is the same whatever m and s the samples come
// from: simulated at m = 3, s = 50 by the test, its quantiles match.
TEST(WeibullEstimate, PivotsDoNotDependOnTheParameters) {
  const int n = 12, reps = 20000;
  const PivotDistribution unit = SimulatePivots(n, {}, reps, 99);
  std::mt19937_64 rng(7);
  std::vector<double> ratio, pivot;
  for (int k = 0; k < reps; ++k) {
    const WeibullFit f = FitWeibull(Draw(rng, n, 3.0, 50.0));
    ratio.push_back(f.modulus / 3.0);
    pivot.push_back(f.modulus * std::log(f.characteristic_strength / 50.0));
  }
  std::sort(ratio.begin(), ratio.end());
  std::sort(pivot.begin(), pivot.end());
  for (const double p : {0.05, 0.5, 0.95}) {
    const auto i = static_cast<std::size_t>(p * (reps - 1));
    EXPECT_NEAR(unit.ModulusQuantile(p), ratio[i], 0.02) << p;
    EXPECT_NEAR(unit.StrengthQuantile(p), pivot[i], 0.03) << p;
  }
}

TEST(WeibullEstimate, SeededAndReproducible) {
  const PivotDistribution a = SimulatePivots(15, {}, 2000, 5), b = SimulatePivots(15, {}, 2000, 5);
  EXPECT_EQ(a.modulus_ratio, b.modulus_ratio);
  EXPECT_EQ(a.strength_pivot, b.strength_pivot);
  const PivotDistribution c = SimulatePivots(15, {}, 2000, 6);
  EXPECT_NE(a.modulus_ratio, c.modulus_ratio);
}

// Censored samples: the pivots with the suspensions held at their ranks
// give bounds that still cover about 90 % when the suspensions fall there.
TEST(WeibullEstimate, CensoredPatternCoverage) {
  const int n = 20;
  const std::vector<int> ranks = {15, 17, 19};  // the strongest specimens suspended
  const PivotDistribution pivots = SimulatePivots(n, ranks, 20000, 3);
  std::mt19937_64 rng(11);
  int cover_m = 0, cover_s = 0;
  const int samples = 2000;
  for (int k = 0; k < samples; ++k) {
    std::vector<double> x = Draw(rng, n, 6.0, 80.0);
    std::sort(x.begin(), x.end());
    std::vector<bool> s(static_cast<std::size_t>(n), false);
    for (int r : ranks) s[static_cast<std::size_t>(r)] = true;
    const WeibullEstimate e = BoundEstimate(FitWeibull(x, s), pivots, 0.9);
    cover_m += e.modulus_lower <= 6.0 && 6.0 <= e.modulus_upper;
    cover_s += e.strength_lower <= 80.0 && 80.0 <= e.strength_upper;
  }
  EXPECT_NEAR(cover_m / static_cast<double>(samples), 0.9, 0.025);
  EXPECT_NEAR(cover_s / static_cast<double>(samples), 0.9, 0.025);
  EXPECT_EQ(SuspendedRanks({5, 1, 4, 2}, {true, false, false, true}), (std::vector<int>{1, 3}));
}

// Effective volume and area of flexure specimens against numerical
// integration over the specimen (test-only): the moment M(x)/M_max
// rising over (L_o - L_i)/2 from each support and constant between the
// inner loads; across a rod in Cartesian coordinates (strips of height y,
// width 2 sqrt(R^2 - y^2)), across a bar over its tensile half.
double AlongSpan(double m, double Lo, double Li) {
  const double a = 0.5 * (Lo - Li);
  auto f = [&](double x) {
    const double u = x < a ? x / a : x > Lo - a ? (Lo - x) / a : 1.0;
    return std::pow(u, m);
  };
  double total = 0.0;
  for (const auto& [lo, hi] : {std::pair{0.0, a}, {a, Lo - a}, {Lo - a, Lo}})
    if (hi > lo) total += gauss_kronrod<double, 31>::integrate(f, lo, hi, 12, 1e-13);
  return total;
}

TEST(Specimens, RoundRodFourPointAgainstIntegration) {
  const double R = 0.003175, Lo = 0.04, Li = 0.02;
  for (const double m : {5.0, 10.27, 17.0}) {
    Specimen s;
    s.kind = SpecimenKind::kRound4pt;
    s.outer_span = Lo;
    s.inner_span = Li;
    s.radius = R;
    const double across = gauss_kronrod<double, 61>::integrate(
        [&](double y) { return std::pow(y / R, m) * 2 * std::sqrt(R * R - y * y); }, 0.0, R, 12,
        1e-13);
    const double surface = gauss_kronrod<double, 61>::integrate(
        [&](double phi) { return std::pow(std::sin(phi), m) * R; }, 0.0, test::kPi, 12, 1e-13);
    const double along = AlongSpan(m, Lo, Li);
    EXPECT_LT(Relative(EffectiveVolume(s, m), across * along), 1e-10) << m;
    EXPECT_LT(Relative(EffectiveArea(s, m), surface * along), 1e-10) << m;
    s.kind = SpecimenKind::kRound3pt;
    EXPECT_LT(Relative(EffectiveVolume(s, m), across * AlongSpan(m, Lo, 0.0)), 1e-10) << m;
  }
}

TEST(Specimens, RectangularBarsAgainstIntegration) {
  const double b = 0.004, d = 0.003, Lo = 0.04, Li = 0.02;
  for (const double m : {5.0, 10.27}) {
    Specimen s;
    s.kind = SpecimenKind::kRect4pt;
    s.outer_span = Lo;
    s.inner_span = Li;
    s.width = b;
    s.depth = d;
    const double half = gauss_kronrod<double, 31>::integrate(
        [&](double y) { return std::pow(2 * y / d, m); }, 0.0, d / 2, 12, 1e-13);
    const double along = AlongSpan(m, Lo, Li);
    EXPECT_LT(Relative(EffectiveVolume(s, m), b * half * along), 1e-10);
    // Surface: the bottom face (stress ratio 1 across its width) and the
    // tensile halves of the two side faces.
    EXPECT_LT(Relative(EffectiveArea(s, m), (b + 2 * half) * along), 1e-10);
    // ASTM C1683's three-point form b d L / (2 (m + 1)^2).
    s.kind = SpecimenKind::kRect3pt;
    EXPECT_LT(Relative(EffectiveVolume(s, m), b * d * Lo / (2 * (m + 1) * (m + 1))), 1e-14);
  }
}

TEST(Specimens, PlotPositions) {
  // Complete: (i - 0.5)/N in increasing strength.
  const auto p = PlotPositions({3.0, 1.0, 2.0}, {});
  ASSERT_EQ(p.size(), 3u);
  EXPECT_DOUBLE_EQ(p[0].strength, 1.0);
  EXPECT_DOUBLE_EQ(p[0].probability, 0.5 / 3);
  EXPECT_DOUBLE_EQ(p[2].probability, 2.5 / 3);
  // Johnson's adjusted ranks, the weakest specimen suspended (N = 4): the
  // failures' ranks 1 + 1/4, then + (5 - 1.25)/3, then + ... / 2.
  const auto q = PlotPositions({1.0, 2.0, 3.0, 4.0}, {true, false, false, false});
  ASSERT_EQ(q.size(), 3u);
  const double r1 = 5.0 / 4.0, r2 = r1 + (5.0 - r1) / 3.0, r3 = r2 + (5.0 - r2) / 2.0;
  EXPECT_DOUBLE_EQ(q[0].probability, (r1 - 0.5) / 4);
  EXPECT_DOUBLE_EQ(q[1].probability, (r2 - 0.5) / 4);
  EXPECT_DOUBLE_EQ(q[2].probability, (r3 - 0.5) / 4);
}

}  // namespace
}  // namespace sting

// Time histories: every representation's derivatives against central
// differences of its own values, the monotone cubic against SciPy's
// PchipInterpolator, the Fourier fit against known coefficients.
#include "sting/model/history.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace sting {
namespace {

// Central differences of the value (step h) and of the rate.
void ExpectDerivatives(const TimeHistory& f, double t, double h, double tol) {
  const HistorySample s = f.At(t);
  const double d1 = (f.Value(t + h) - f.Value(t - h)) / (2 * h);
  const double d2 = (f.At(t + h).rate - f.At(t - h).rate) / (2 * h);
  const double scale1 = std::max(1.0, std::fabs(s.rate));
  const double scale2 = std::max(1.0, std::fabs(s.acceleration));
  EXPECT_NEAR(s.rate, d1, tol * scale1) << f.Describe() << " at t = " << t;
  EXPECT_NEAR(s.acceleration, d2, tol * scale2) << f.Describe() << " at t = " << t;
}

TEST(History, ConstantHasNoRates) {
  const auto c = TimeHistory::Constant(3.5);
  EXPECT_EQ(c.At(10.0).value, 3.5);
  EXPECT_EQ(c.At(10.0).rate, 0.0);
  EXPECT_EQ(c.At(10.0).acceleration, 0.0);
}

TEST(History, LinearTableInterpolatesAndHoldsItsEnds) {
  const auto t = TimeHistory::Table({0.0, 1.0, 3.0}, {0.0, 2.0, 1.0}, Interpolation::kLinear);
  EXPECT_DOUBLE_EQ(t.Value(0.5), 1.0);
  EXPECT_DOUBLE_EQ(t.Value(2.0), 1.5);
  EXPECT_DOUBLE_EQ(t.At(2.0).rate, -0.5);
  EXPECT_DOUBLE_EQ(t.Value(-1.0), 0.0);
  EXPECT_DOUBLE_EQ(t.Value(5.0), 1.0);
  EXPECT_EQ(t.At(5.0).rate, 0.0);
  EXPECT_EQ(t.Span().first, 0.0);
  EXPECT_EQ(t.Span().second, 3.0);
  EXPECT_DOUBLE_EQ(t.MaxOver(-10, 10), 2.0);
  ExpectDerivatives(t, 0.4, 1e-6, 1e-7);
}

TEST(History, MonotoneCubicMatchesScipyPchip) {
  // scipy.interpolate.PchipInterpolator(t, y)(x, nu) for nu = 0, 1, 2.
  const auto p = TimeHistory::Table({0, 0.01, 0.03, 0.04, 0.07, 0.1}, {0, 2, 9, 9.5, 10, 8},
                                    Interpolation::kMonotoneCubic);
  const double ref[][4] = {
      {0.005, 0.8786764705882353, 200.73529411764707, 9705.882352941182},
      {0.02, 5.915723981900452, 443.04298642533945, -8314.47963800907},
      {0.035, 9.31687062937063, 47.989510489510465, -5349.6503496503465},
      {0.05, 9.75084175084175, 22.222222222222218, -707.0707070707072},
      {0.09, 9.0, -88.88888888888889, -2777.777777777779},
  };
  for (const auto& r : ref) {
    const HistorySample s = p.At(r[0]);
    EXPECT_NEAR(s.value, r[1], 1e-12 * std::fabs(r[1]) + 1e-14) << r[0];
    EXPECT_NEAR(s.rate, r[2], 1e-10 * std::fabs(r[2])) << r[0];
    EXPECT_NEAR(s.acceleration, r[3], 1e-9 * std::fabs(r[3])) << r[0];
    ExpectDerivatives(p, r[0], 1e-7, 1e-5);
  }
  // Monotone data stay monotone and never overshoot: the maximum is 10.
  double previous = -1.0;
  for (int i = 0; i <= 700; ++i) {
    const double v = p.Value(0.07 * i / 700.0);
    EXPECT_GE(v, previous - 1e-12);
    previous = v;
  }
  EXPECT_DOUBLE_EQ(p.MaxOver(0.0, 0.1), 10.0);
  // The clipped end slope (|m0| > 3 |d0| where the secants change sign) and
  // a zeroed end slope, against the same SciPy interpolant; the last knot
  // takes the last piece's slope.
  const auto c = TimeHistory::Table({0, 1, 2, 3}, {0, 1, -5, -5.5}, Interpolation::kMonotoneCubic);
  EXPECT_NEAR(c.Value(0.25), 0.578125, 1e-14);
  EXPECT_NEAR(c.At(0.25).rate, 1.6875, 1e-13);
  EXPECT_NEAR(c.Value(0.5), 0.875, 1e-14);
  EXPECT_NEAR(c.At(0.5).rate, 0.75, 1e-13);
  EXPECT_NEAR(c.Value(2.5), -5.365384615384615, 1e-14);
  EXPECT_NEAR(c.At(2.5).rate, -0.5192307692307692, 1e-13);
  EXPECT_NEAR(c.At(3.0).rate, 0.0, 1e-14);
  const auto lin = TimeHistory::Table({0, 1, 2}, {0, 1, 3}, Interpolation::kLinear);
  EXPECT_DOUBLE_EQ(lin.At(2.0).rate, 2.0);
  EXPECT_DOUBLE_EQ(lin.At(0.0).rate, 1.0);
}

TEST(History, FourierDerivativesAreExact) {
  const auto f = TimeHistory::Fourier(1.0, {0.5, -0.2, 0.1}, {0.3, 0.05, -0.4}, 0.02);
  for (double t : {0.0013, 0.007, 0.0191, 0.05}) ExpectDerivatives(f, t, 1e-8, 1e-5);
  // At t = 0 the value is a0 + sum a_k, the rate w sum k b_k.
  const double w = 2 * std::numbers::pi / 0.02;
  EXPECT_NEAR(f.Value(0.0), 1.4, 1e-15);
  EXPECT_NEAR(f.At(0.0).rate, w * (0.3 + 2 * 0.05 + 3 * -0.4), 1e-10);
  EXPECT_NEAR(f.At(0.0).acceleration, -w * w * (0.5 + 4 * -0.2 + 9 * 0.1), 1e-6);
}

TEST(History, PolynomialDerivativesAreExact) {
  // 2 + 3 u - u^2 + 0.5 u^3 with u = t - 1.
  const auto p = TimeHistory::Polynomial({2.0, 3.0, -1.0, 0.5}, 1.0);
  const double u = 1.5;
  const HistorySample s = p.At(1.0 + u);
  EXPECT_DOUBLE_EQ(s.value, 2 + 3 * u - u * u + 0.5 * u * u * u);
  EXPECT_DOUBLE_EQ(s.rate, 3 - 2 * u + 1.5 * u * u);
  EXPECT_DOUBLE_EQ(s.acceleration, -2 + 3 * u);
  ExpectDerivatives(p, 0.3, 1e-5, 1e-7);
}

TEST(History, StepAndRamp) {
  const auto s = TimeHistory::Step(1.0, 4.0, 0.2);
  EXPECT_EQ(s.Value(0.1999), 1.0);
  EXPECT_EQ(s.Value(0.2), 4.0);
  EXPECT_EQ(s.At(0.3).rate, 0.0);
  EXPECT_EQ(s.MaxOver(0.0, 0.1), 1.0);
  EXPECT_EQ(s.MaxOver(0.0, 1.0), 4.0);
  const auto r = TimeHistory::Ramp(2.0, 10.0, 0.1, 0.5);
  EXPECT_EQ(r.Value(0.0), 2.0);
  EXPECT_EQ(r.Value(1.0), 10.0);
  EXPECT_DOUBLE_EQ(r.Value(0.3), 6.0);  // smootherstep is odd about u = 1/2
  // s'(1/2) = 30/16: the steepest slope.
  EXPECT_DOUBLE_EQ(r.At(0.3).rate, 8.0 * 30.0 / 16.0 / 0.4);
  // C2 at both ends: rate and acceleration are continuous there (zero on
  // the flat side, and tending to zero on the ramp side).
  // rate ~ delta^2 and acceleration ~ delta a distance delta inside.
  EXPECT_NEAR(r.At(0.1 + 1e-6).rate / r.At(0.1 + 1e-7).rate, 100.0, 1e-3);
  EXPECT_NEAR(r.At(0.1 + 1e-6).acceleration / r.At(0.1 + 1e-7).acceleration, 10.0, 1e-4);
  EXPECT_NEAR(r.At(0.5 - 1e-6).acceleration / r.At(0.5 - 1e-7).acceleration, 10.0, 1e-4);
  EXPECT_EQ(r.At(0.1).acceleration, 0.0);
  EXPECT_EQ(r.At(0.5).rate, 0.0);
  for (double t : {0.12, 0.25, 0.41, 0.49}) ExpectDerivatives(r, t, 1e-6, 1e-6);
}

TEST(History, BadTablesAreRejected) {
  EXPECT_THROW(TimeHistory::Table({0.0, 0.0}, {1.0, 2.0}, Interpolation::kLinear),
               std::invalid_argument);
  EXPECT_THROW(TimeHistory::Table({0.0, 1.0, 0.5}, {1, 2, 3}, Interpolation::kLinear),
               std::invalid_argument);
  EXPECT_THROW(TimeHistory::Table({0.0}, {1.0}, Interpolation::kLinear), std::invalid_argument);
  EXPECT_THROW(TimeHistory::Table({}, {}, Interpolation::kLinear), std::invalid_argument);
  EXPECT_THROW(TimeHistory::Table({0.0, NAN}, {1, 2}, Interpolation::kLinear),
               std::invalid_argument);
  EXPECT_THROW(TimeHistory::Table({0.0, 1.0}, {1, NAN}, Interpolation::kLinear),
               std::invalid_argument);
  EXPECT_THROW(TimeHistory::Ramp(0, 1, 0.5, 0.5), std::invalid_argument);
  // Found by fuzzing: values near the largest double made the cubic
  // interpolation between them infinite; so would a slope over times too
  // close together.
  EXPECT_THROW(TimeHistory::Table({0, 1, 2, 6}, {1e300, -1e300, 1e308, 5}, Interpolation::kMonotoneCubic),
               std::invalid_argument);
  EXPECT_THROW(TimeHistory::Table({0, 1e-300}, {0, 1e10}, Interpolation::kLinear), std::invalid_argument);
  // Very uneven spacing: the end slope is finite (its product form was not).
  const TimeHistory uneven = TimeHistory::Table({0, 1e-8, 1000}, {0, 1e299, 1e299}, Interpolation::kMonotoneCubic);
  for (double t : {5e-9, 1.0, 999.0}) EXPECT_TRUE(std::isfinite(uneven.At(t).value)) << t;
  const TimeHistory big = TimeHistory::Table({0, 1, 2, 6}, {1e300, -1e300, 1e300, 5}, Interpolation::kMonotoneCubic);
  for (double t : {0.5, 1.5, 3.0, 5.9}) EXPECT_TRUE(std::isfinite(big.At(t).value)) << t;
  EXPECT_THROW(TimeHistory::Fourier(0, {1}, {}, 1.0), std::invalid_argument);
}

TEST(History, FourierFitRecoversKnownCoefficients) {
  // Exact data: the fit returns the coefficients and a zero residual.
  const double T = 0.4;
  const auto truth = TimeHistory::Fourier(0.7, {1.0, 0.0, -0.25}, {0.5, 0.3, 0.0}, T);
  std::vector<double> t, y;
  for (int i = 0; i < 200; ++i) {
    t.push_back(0.001 * i);  // 0.2 s: half a period
    y.push_back(truth.Value(t.back()));
  }
  const auto fit = FitFourier(t, y, 3, T);
  ASSERT_TRUE(fit.fit().has_value());
  EXPECT_LT(fit.fit()->rms, 1e-12);
  const std::vector<double> a = {1.0, 0.0, -0.25}, b = {0.5, 0.3, 0.0};
  ASSERT_EQ(fit.values().size(), 0u);  // coefficients are not table data
  for (double s : {0.013, 0.101, 0.187}) EXPECT_NEAR(fit.Value(s), truth.Value(s), 1e-11);
  // The coefficients themselves: a0 from the mean over a period of the fit,
  // a_k and b_k by projection on the basis (trapezoidal rule, exact for
  // trigonometric polynomials on a uniform periodic grid).
  for (int k = 0; k <= 3; ++k) {
    double ca = 0.0, cb = 0.0;
    const int M = 64;
    for (int j = 0; j < M; ++j) {
      const double tj = T * j / M, w = 2 * std::numbers::pi * k / T;
      ca += fit.Value(tj) * std::cos(w * tj) * (k == 0 ? 1.0 : 2.0) / M;
      cb += fit.Value(tj) * std::sin(w * tj) * 2.0 / M;
    }
    if (k == 0) {
      EXPECT_NEAR(ca, 0.7, 1e-11);
    } else {
      EXPECT_NEAR(ca, a[static_cast<std::size_t>(k - 1)], 1e-11) << k;
      EXPECT_NEAR(cb, b[static_cast<std::size_t>(k - 1)], 1e-11) << k;
    }
  }
  // With noise of standard deviation sigma, the residual's rms is close to
  // sigma sqrt((N - p)/N).
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.01);
  for (double& v : y) v += noise(rng);
  const auto noisy = FitFourier(t, y, 3, T);
  EXPECT_NEAR(noisy.fit()->rms, 0.01 * std::sqrt(193.0 / 200.0), 0.0015);
  EXPECT_EQ(noisy.fit()->samples, 200);
  // Too few samples for the terms.
  EXPECT_THROW(FitFourier({0, 1, 2}, {1, 2, 3}, 2, 4.0), std::invalid_argument);
}

TEST(History, FourierFitInBlocksIsTheLeastSquaresProjection) {
  // 5000 samples (about 20 blocks of rows): uniform over exactly one period,
  // t_i = i T / N, where the discrete basis is orthogonal, so that the
  // least-squares coefficients of any data are its discrete Fourier
  // projections a_k = (2/N) sum y_i cos(k w t_i), b_k likewise, a0 the
  // mean, and the residual is the data less that projection.
  constexpr int N = 5000, K = 12;
  const double T = 0.25, w = 2 * std::numbers::pi / T;
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<double> t(N), y(N);
  for (int i = 0; i < N; ++i) {
    t[static_cast<std::size_t>(i)] = T * i / N;
    y[static_cast<std::size_t>(i)] = 3.0 + 2.0 * std::sin(5 * w * t[static_cast<std::size_t>(i)]) +
                                     noise(rng);
  }
  const auto fit = FitFourier(t, y, K, T);
  double a0 = 0.0;
  for (double v : y) a0 += v / N;
  double worst = 0.0, rss = 0.0;
  std::vector<double> model(N, a0);
  for (int k = 1; k <= K; ++k) {
    double a = 0.0, b = 0.0;
    for (int i = 0; i < N; ++i) {
      a += 2.0 / N * y[static_cast<std::size_t>(i)] * std::cos(k * w * t[static_cast<std::size_t>(i)]);
      b += 2.0 / N * y[static_cast<std::size_t>(i)] * std::sin(k * w * t[static_cast<std::size_t>(i)]);
    }
    for (int i = 0; i < N; ++i)
      model[static_cast<std::size_t>(i)] += a * std::cos(k * w * t[static_cast<std::size_t>(i)]) +
                                            b * std::sin(k * w * t[static_cast<std::size_t>(i)]);
  }
  for (int i = 0; i < N; ++i) {
    const auto si = static_cast<std::size_t>(i);
    worst = std::max(worst, std::fabs(fit.Value(t[si]) - model[si]));
    rss += (y[si] - model[si]) * (y[si] - model[si]);
  }
  EXPECT_LT(worst, 1e-11);
  EXPECT_NEAR(fit.fit()->rms, std::sqrt(rss / N), 1e-12);
  EXPECT_EQ(fit.fit()->samples, N);
}

TEST(History, FourierFitRefusesWorkBeyondTheBound) {
  // 200 terms on a million samples: 401 columns, 1.61e11 = samples x 401^2
  // against the bound of 1e10. The design matrix alone was 3.2 GB and the
  // QR took minutes; the refusal comes before any of it.
  std::vector<double> t(1000000), y(t.size(), 1.0);
  for (std::size_t i = 0; i < t.size(); ++i) t[i] = 1e-6 * static_cast<double>(i);
  try {
    FitFourier(t, y, 200, 2.0);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("a fit of 200 terms to 1000000 samples is too large"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("= 1.61e+11, at most 1e+10"), std::string::npos) << e.what();
  }
  // Fewer samples (1e5 x 49^2 = 2.4e8 for 24 terms): a fit, over one period.
  t.resize(100000);
  y.resize(t.size());
  const auto fit = FitFourier(t, y, 24, 0.1);
  EXPECT_NEAR(fit.Value(0.05), 1.0, 1e-12);
}

}  // namespace
}  // namespace sting

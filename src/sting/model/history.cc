#include "sting/model/history.h"

#include <Eigen/Dense>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "sting/core/constants.h"

namespace sting {
namespace {

void RequireFinite(double v, const char* what) {
  if (!std::isfinite(v))
    throw std::invalid_argument(std::string(what) + " is not a finite number");
}

// PCHIP slopes (Fritsch and Carlson 1980; Moler, "Numerical Computing with
// MATLAB", Sec. 3.4): zero at a local extremum of the data, otherwise the
// weighted harmonic mean of the neighbouring secants; at the ends the
// three-point formula, clipped so that the interpolant keeps the data's shape.
std::vector<double> MonotoneSlopes(const std::vector<double>& t,
                                   const std::vector<double>& y) {
  const std::size_t n = t.size();
  std::vector<double> h(n - 1), d(n - 1), m(n, 0.0);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    h[k] = t[k + 1] - t[k];
    d[k] = (y[k + 1] - y[k]) / h[k];
  }
  if (n == 2) {
    m[0] = m[1] = d[0];
    return m;
  }
  for (std::size_t k = 1; k + 1 < n; ++k) {
    if (d[k - 1] == 0.0 || d[k] == 0.0 ||
        std::signbit(d[k - 1]) != std::signbit(d[k]))
      continue;
    const double w1 = 2.0 * h[k] + h[k - 1];
    const double w2 = h[k] + 2.0 * h[k - 1];
    m[k] = (w1 + w2) / (w1 / d[k - 1] + w2 / d[k]);
  }
  auto end_slope = [](double h0, double h1, double d0, double d1) {
    // ((2 h0 + h1) d0 - h0 d1) / (h0 + h1), written so that an uneven
    // spacing cannot overflow the product.
    double s = d0 + h0 * (d0 - d1) / (h0 + h1);
    if (s == 0.0 || d0 == 0.0 || std::signbit(s) != std::signbit(d0)) return 0.0;
    if (std::signbit(d0) != std::signbit(d1) && std::abs(s) > 3.0 * std::abs(d0))
      s = 3.0 * d0;
    return s;
  };
  m[0] = end_slope(h[0], h[1], d[0], d[1]);
  m[n - 1] = end_slope(h[n - 2], h[n - 3], d[n - 2], d[n - 3]);
  return m;
}

// The largest of f over [t0, t1] by dense sampling and golden-section search
// around the best sample.
template <typename F>
double SampledMax(F f, double t0, double t1) {
  constexpr int kSamples = 4096;
  const double step = (t1 - t0) / kSamples;
  int best = 0;
  double best_value = f(t0);
  for (int i = 1; i <= kSamples; ++i) {
    const double v = f(t0 + step * i);
    if (v > best_value) {
      best_value = v;
      best = i;
    }
  }
  if (best == 0 || best == kSamples || step <= 0.0) return best_value;
  double a = t0 + step * (best - 1), b = t0 + step * (best + 1);
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  double c = b - g * (b - a), d = a + g * (b - a);
  double fc = f(c), fd = f(d);
  for (int it = 0; it < 60; ++it) {
    if (fc > fd) {
      b = d, d = c, fd = fc;
      c = b - g * (b - a), fc = f(c);
    } else {
      a = c, c = d, fc = fd;
      d = a + g * (b - a), fd = f(d);
    }
  }
  return std::max({best_value, fc, fd});
}

}  // namespace

TimeHistory TimeHistory::Constant(double value) {
  RequireFinite(value, "the value");
  TimeHistory h;
  h.kind_ = Kind::kConstant;
  h.p_ = {value};
  return h;
}

TimeHistory TimeHistory::Table(std::vector<double> t, std::vector<double> value,
                               Interpolation interpolation) {
  if (t.size() != value.size())
    throw std::invalid_argument("the table has " + std::to_string(t.size()) +
                                " times but " + std::to_string(value.size()) +
                                " values");
  if (t.size() < 2)
    throw std::invalid_argument("a table needs at least two points, it has " +
                                std::to_string(t.size()));
  for (std::size_t i = 0; i < t.size(); ++i) {
    RequireFinite(t[i], "a time");
    RequireFinite(value[i], "a value");
    if (i > 0 && !(t[i] > t[i - 1]))
      throw std::invalid_argument("times must increase strictly: point " +
                                  std::to_string(i) + " does not");
    // The interpolation takes differences and slopes of the values: beyond
    // 1e300 (or over times too close for their difference) they overflow.
    if (std::fabs(value[i]) > 1e300)
      throw std::invalid_argument("value " + std::to_string(i) + " is beyond +-1e300");
    if (i > 0 && !std::isfinite((value[i] - value[i - 1]) / (t[i] - t[i - 1])))
      throw std::invalid_argument("the slope between points " + std::to_string(i - 1) + " and " +
                                  std::to_string(i) + " overflows");
  }
  TimeHistory h;
  h.kind_ = Kind::kTable;
  h.interpolation_ = interpolation;
  h.t_ = std::move(t);
  h.v_ = std::move(value);
  if (interpolation == Interpolation::kMonotoneCubic) {
    h.slope_ = MonotoneSlopes(h.t_, h.v_);
    for (std::size_t i = 0; i < h.slope_.size(); ++i)
      if (!std::isfinite(h.slope_[i]))
        throw std::invalid_argument("the interpolation slope at point " + std::to_string(i) + " overflows");
  }
  return h;
}

TimeHistory TimeHistory::Fourier(double a0, std::vector<double> a,
                                 std::vector<double> b, double period) {
  RequireFinite(a0, "a0");
  if (a.size() != b.size())
    throw std::invalid_argument("a and b must have as many terms");
  for (double v : a) RequireFinite(v, "a coefficient");
  for (double v : b) RequireFinite(v, "a coefficient");
  if (!(period > 0.0) || !std::isfinite(period))
    throw std::invalid_argument("the period must be positive");
  TimeHistory h;
  h.kind_ = Kind::kFourier;
  h.p_ = {a0, period};
  h.a_ = std::move(a);
  h.b_ = std::move(b);
  return h;
}

TimeHistory TimeHistory::Polynomial(std::vector<double> coefficients, double t0) {
  if (coefficients.empty())
    throw std::invalid_argument("a polynomial needs at least one coefficient");
  for (double v : coefficients) RequireFinite(v, "a coefficient");
  RequireFinite(t0, "t0");
  TimeHistory h;
  h.kind_ = Kind::kPolynomial;
  h.p_ = {t0};
  h.a_ = std::move(coefficients);
  return h;
}

TimeHistory TimeHistory::Step(double before, double after, double t_step) {
  RequireFinite(before, "before");
  RequireFinite(after, "after");
  RequireFinite(t_step, "the step time");
  TimeHistory h;
  h.kind_ = Kind::kStep;
  h.p_ = {before, after, t_step};
  return h;
}

TimeHistory TimeHistory::Ramp(double from, double to, double t_start,
                              double t_end) {
  RequireFinite(from, "from");
  RequireFinite(to, "to");
  RequireFinite(t_start, "t_start");
  RequireFinite(t_end, "t_end");
  if (!(t_end > t_start))
    throw std::invalid_argument("a ramp must end after it starts");
  TimeHistory h;
  h.kind_ = Kind::kRamp;
  h.p_ = {from, to, t_start, t_end};
  return h;
}

HistorySample TimeHistory::At(double t) const {
  HistorySample s;
  switch (kind_) {
    case Kind::kConstant:
      s.value = p_[0];
      return s;
    case Kind::kStep:
      s.value = t < p_[2] ? p_[0] : p_[1];
      return s;
    case Kind::kRamp: {
      const double span = p_[3] - p_[2];
      const double u = std::clamp((t - p_[2]) / span, 0.0, 1.0);
      const double rise = p_[1] - p_[0];
      s.value = p_[0] + rise * u * u * u * (10.0 + u * (-15.0 + 6.0 * u));
      s.rate = rise * 30.0 * u * u * (1.0 - u) * (1.0 - u) / span;
      s.acceleration =
          rise * 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u) / (span * span);
      return s;
    }
    case Kind::kFourier: {
      // cos and sin of k w t by the angle-addition recurrence from one
      // sincos (every right-hand side of a transient evaluates this); the
      // phase is reduced to one period first.
      const double w = kTwoPi / p_[1];
      const double phase = w * (t - p_[1] * std::floor(t / p_[1]));
      const double c1 = std::cos(phase), s1 = std::sin(phase);
      double c = c1, sn = s1;
      s.value = p_[0];
      for (std::size_t k = 0; k < a_.size(); ++k) {
        const double kw = static_cast<double>(k + 1) * w;
        s.value += a_[k] * c + b_[k] * sn;
        s.rate += kw * (-a_[k] * sn + b_[k] * c);
        s.acceleration -= kw * kw * (a_[k] * c + b_[k] * sn);
        const double next = c * c1 - sn * s1;
        sn = sn * c1 + c * s1;
        c = next;
      }
      return s;
    }
    case Kind::kPolynomial: {
      // Horner for the value and both derivatives.
      const double u = t - p_[0];
      for (std::size_t k = a_.size(); k-- > 0;) {
        s.acceleration = s.acceleration * u + 2.0 * s.rate;
        s.rate = s.rate * u + s.value;
        s.value = s.value * u + a_[k];
      }
      return s;
    }
    case Kind::kTable: {
      const std::size_t n = t_.size();
      // Outside the table its end values hold; at a knot the piece to the
      // right gives the rates (the last knot: the last piece).
      if (t < t_.front()) {
        s.value = v_.front();
        return s;
      }
      if (t > t_.back()) {
        s.value = v_.back();
        return s;
      }
      const std::size_t k = std::min<std::size_t>(
          static_cast<std::size_t>(std::upper_bound(t_.begin(), t_.end(), t) -
                                   t_.begin()) - 1,
          n - 2);
      const double h = t_[k + 1] - t_[k];
      const double u = (t - t_[k]) / h;
      const double y0 = v_[k], y1 = v_[k + 1];
      if (interpolation_ == Interpolation::kLinear) {
        s.value = y0 + (y1 - y0) * u;
        s.rate = (y1 - y0) / h;
        return s;
      }
      const double m0 = slope_[k] * h, m1 = slope_[k + 1] * h;
      const double u2 = u * u, u3 = u2 * u;
      s.value = (2 * u3 - 3 * u2 + 1) * y0 + (u3 - 2 * u2 + u) * m0 +
                (-2 * u3 + 3 * u2) * y1 + (u3 - u2) * m1;
      s.rate = ((6 * u2 - 6 * u) * y0 + (3 * u2 - 4 * u + 1) * m0 +
                (-6 * u2 + 6 * u) * y1 + (3 * u2 - 2 * u) * m1) / h;
      s.acceleration = ((12 * u - 6) * y0 + (6 * u - 4) * m0 +
                        (-12 * u + 6) * y1 + (6 * u - 2) * m1) / (h * h);
      return s;
    }
  }
  return s;
}

std::pair<double, double> TimeHistory::Span() const {
  if (kind_ == Kind::kTable) return {t_.front(), t_.back()};
  const double inf = std::numeric_limits<double>::infinity();
  return {-inf, inf};
}

double TimeHistory::MaxOver(double t0, double t1) const {
  if (t1 < t0) std::swap(t0, t1);
  switch (kind_) {
    case Kind::kConstant:
      return p_[0];
    case Kind::kStep:
      if (t1 < p_[2]) return p_[0];
      if (t0 >= p_[2]) return p_[1];
      return std::max(p_[0], p_[1]);
    case Kind::kRamp:  // monotone
      return std::max(Value(t0), Value(t1));
    case Kind::kTable: {
      // Linear and monotone-cubic pieces never leave the range of their end
      // values, so the largest value is at a data point or a window end.
      double best = std::max(Value(t0), Value(t1));
      for (std::size_t i = 0; i < t_.size(); ++i)
        if (t_[i] >= t0 && t_[i] <= t1) best = std::max(best, v_[i]);
      return best;
    }
    case Kind::kFourier:
    case Kind::kPolynomial:
      return SampledMax([this](double t) { return Value(t); }, t0, t1);
  }
  return p_[0];
}

std::string TimeHistory::Describe() const {
  switch (kind_) {
    case Kind::kConstant: return "constant";
    case Kind::kTable:
      return "table of " + std::to_string(t_.size()) + " points (" +
             (interpolation_ == Interpolation::kLinear ? "linear" : "monotone cubic") +
             ")";
    case Kind::kFourier:
      return "Fourier series of " + std::to_string(a_.size()) + " terms";
    case Kind::kPolynomial:
      return "polynomial of degree " + std::to_string(a_.size() - 1);
    case Kind::kStep: return "step";
    case Kind::kRamp: return "smooth ramp";
  }
  return "";
}

namespace {

// A sum of squares kept as scale^2 * ssq (LAPACK's dlassq), so that the
// squares of data near the largest double do not overflow.
class SumOfSquares {
 public:
  void Add(double v) {
    const double a = std::fabs(v);
    if (a == 0.0) return;
    if (a > scale_) {
      ssq_ = 1.0 + ssq_ * (scale_ / a) * (scale_ / a);
      scale_ = a;
    } else {
      ssq_ += (a / scale_) * (a / scale_);
    }
  }
  double Norm() const { return scale_ * std::sqrt(ssq_); }

 private:
  double scale_ = 0.0, ssq_ = 0.0;
};

// Row i of the design matrix: 1, cos(w t), sin(w t), ..., cos(K w t),
// sin(K w t).
template <typename Row>
void DesignRow(double t, double w, int terms, Row&& row) {
  row(0) = 1.0;
  for (int k = 1; k <= terms; ++k) {
    row(2 * k - 1) = std::cos(k * w * t);
    row(2 * k) = std::sin(k * w * t);
  }
}

}  // namespace

TimeHistory FitFourier(const std::vector<double>& t,
                       const std::vector<double>& y, int terms, double period) {
  if (t.size() != y.size())
    throw std::invalid_argument("times and values differ in number");
  if (terms < 0) throw std::invalid_argument("the number of terms is negative");
  const auto columns = static_cast<Eigen::Index>(2 * terms + 1);
  if (static_cast<Eigen::Index>(t.size()) < columns)
    throw std::invalid_argument(
        "a fit of " + std::to_string(terms) + " terms needs at least " +
        std::to_string(columns) + " samples, there are " +
        std::to_string(t.size()));
  if (!(period > 0.0) || !std::isfinite(period))
    throw std::invalid_argument("the period must be positive");
  const auto rows = static_cast<Eigen::Index>(t.size());
  // The QR below costs about 2.5 rows columns^2 operations.
  const double work = static_cast<double>(rows) * static_cast<double>(columns) *
                      static_cast<double>(columns);
  if (work > kMaxFourierFitWork)
    throw std::invalid_argument(fmt::format(
        "a fit of {} terms to {} samples is too large: samples x (2 terms + 1)^2 = {:.3g}, "
        "at most {:.3g}; use fewer terms or fewer samples",
        terms, rows, work, kMaxFourierFitWork));
  for (std::size_t i = 0; i < t.size(); ++i) {
    RequireFinite(t[i], "a time");
    RequireFinite(y[i], "a value");
  }
  const double w = kTwoPi / period;
  // Least squares min |X c - y| by QR in blocks of rows, so that the
  // (rows x columns) design matrix X is never formed: with X = [X_1; X_2;
  // ...], after block j the triangular R_j and d_j = (Q^T y) head satisfy
  // [R_j; X_{j+1}] = Q' R_{j+1} with (d_{j+1}, e) = Q'^T (d_j, y_{j+1}); the
  // discarded tail e is orthogonal to the column space, so R c = d of the
  // last block is the least-squares system of the whole X (R^T R = X^T X,
  // R^T d = X^T y) with the condition of X, not its square. Memory
  // O(columns^2 + block columns).
  const Eigen::Index block = std::max<Eigen::Index>(4 * columns, 256);
  Eigen::MatrixXd stack(columns + block, columns);
  Eigen::VectorXd rhs(columns + block);
  Eigen::MatrixXd R = Eigen::MatrixXd::Zero(columns, columns);
  Eigen::VectorXd d = Eigen::VectorXd::Zero(columns);
  Eigen::HouseholderQR<Eigen::MatrixXd> qr;
  for (Eigen::Index first = 0; first < rows; first += block) {
    const Eigen::Index nb = std::min(block, rows - first);
    stack.topRows(columns) = R;
    rhs.head(columns) = d;
    for (Eigen::Index i = 0; i < nb; ++i) {
      const auto si = static_cast<std::size_t>(first + i);
      DesignRow(t[si], w, terms, [&](Eigen::Index j) -> double& { return stack(columns + i, j); });
      rhs(columns + i) = y[si];
    }
    qr.compute(stack.topRows(columns + nb));
    R = qr.matrixQR().topRows(columns).triangularView<Eigen::Upper>();
    d = (qr.householderQ().adjoint() * rhs.head(columns + nb)).head(columns);
  }
  // R has the singular values of X: its column-pivoted QR tells the rank
  // as that of X would (the same column norms, the same pivots).
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> rank_qr(R);
  if (rank_qr.rank() < columns)
    throw std::invalid_argument(
        "the samples cannot determine " + std::to_string(terms) +
        " terms with this period (the design matrix has rank " +
        std::to_string(rank_qr.rank()) + " of " + std::to_string(columns) +
        "): use fewer terms or a longer period");
  const Eigen::VectorXd c = rank_qr.solve(d);
  if (!c.allFinite())
    throw std::invalid_argument("the fit overflows: the data are too large");
  std::vector<double> a(static_cast<std::size_t>(terms)), b(a.size());
  for (int k = 1; k <= terms; ++k) {
    a[static_cast<std::size_t>(k - 1)] = c(2 * k - 1);
    b[static_cast<std::size_t>(k - 1)] = c(2 * k);
  }
  TimeHistory h = TimeHistory::Fourier(c(0), std::move(a), std::move(b), period);
  // The residual, a row at a time.
  SumOfSquares residual, data;
  double max_abs = 0.0;
  Eigen::VectorXd row(columns);
  for (Eigen::Index i = 0; i < rows; ++i) {
    const auto si = static_cast<std::size_t>(i);
    DesignRow(t[si], w, terms, [&](Eigen::Index j) -> double& { return row(j); });
    const double r = row.dot(c) - y[si];
    residual.Add(r);
    data.Add(y[si]);
    max_abs = std::max(max_abs, std::fabs(r));
  }
  FitResidual fit;
  fit.samples = static_cast<int>(rows);
  const double root_n = std::sqrt(static_cast<double>(rows));
  fit.rms = residual.Norm() / root_n;
  fit.max_abs = max_abs;
  fit.data_rms = data.Norm() / root_n;
  if (!std::isfinite(fit.rms) || !std::isfinite(fit.max_abs))
    throw std::invalid_argument("the fit overflows: the data are too large");
  h.set_fit(fit);
  return h;
}

}  // namespace sting

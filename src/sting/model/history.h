// Time histories: q(t), V(t), alpha_p(t), x_o(t), z_o(t), N_T1(t), M_T1(t).
//
// Every representation gives its value and its first and second time
// derivatives exactly (not by differencing), because the equations of motion
// need alpha_p-dot, alpha_p-ddot, z_o-ddot and V-dot (report Eqs. 29, 30):
//
//   constant     f = c
//   table        piecewise linear, or monotone cubic (Fritsch-Carlson slopes
//                with the shape-preserving end rule, as PCHIP); outside its
//                time range a table holds its end value (rates zero) and says
//                so through Span()
//   fourier      f = a0 + sum_k [a_k cos(k w t) + b_k sin(k w t)], w = 2 pi / T
//   polynomial   f = sum_k c_k (t - t0)^k
//   step         f = before for t < t_step, after from t_step on; the
//                derivatives are zero away from the jump (the impulse at the
//                jump is not represented)
//   ramp         f = from + (to - from) s(u), u = (t - t0)/(t1 - t0) in [0, 1],
//                s = 10u^3 - 15u^4 + 6u^5 (smootherstep: s', s'' vanish at
//                both ends, so the ramp is C2)
//
// A least-squares Fourier fit of sampled data (FitFourier) keeps its residual.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace sting {

struct HistorySample {
  double value = 0.0;
  double rate = 0.0;          // d/dt
  double acceleration = 0.0;  // d2/dt2
};

enum class Interpolation { kLinear, kMonotoneCubic };

// The quality of a least-squares fit to samples.
struct FitResidual {
  int samples = 0;
  double rms = 0.0;      // root mean square of (fit - data)
  double max_abs = 0.0;  // largest |fit - data|
  double data_rms = 0.0; // root mean square of the data, for scale
};

class TimeHistory {
 public:
  enum class Kind { kConstant, kTable, kFourier, kPolynomial, kStep, kRamp };

  TimeHistory() = default;  // the constant 0
  static TimeHistory Constant(double value);
  // t strictly increasing, at least two points, t and value of equal size.
  // Throws std::invalid_argument otherwise.
  static TimeHistory Table(std::vector<double> t, std::vector<double> value,
                           Interpolation interpolation);
  static TimeHistory Fourier(double a0, std::vector<double> a,
                             std::vector<double> b, double period);
  static TimeHistory Polynomial(std::vector<double> coefficients, double t0);
  static TimeHistory Step(double before, double after, double t_step);
  static TimeHistory Ramp(double from, double to, double t_start, double t_end);

  Kind kind() const { return kind_; }
  HistorySample At(double t) const;
  double Value(double t) const { return At(t).value; }

  // Where the history is defined by data: a table's time range; (-inf, inf)
  // for the analytic forms.
  std::pair<double, double> Span() const;
  bool IsBounded() const { return kind_ == Kind::kTable; }

  // The largest value over [t0, t1] (exact for every kind but fourier and
  // polynomial, which are sampled at 4096 points and refined).
  double MaxOver(double t0, double t1) const;

  // A few words: "table of 12 points (monotone cubic)", "step at 0.01 s".
  std::string Describe() const;

  const std::optional<FitResidual>& fit() const { return fit_; }
  void set_fit(const FitResidual& fit) { fit_ = fit; }

  // The raw data (tables) and coefficients (fourier, polynomial).
  const std::vector<double>& times() const { return t_; }
  const std::vector<double>& values() const { return v_; }

 private:
  Kind kind_ = Kind::kConstant;
  Interpolation interpolation_ = Interpolation::kLinear;
  // constant: c = p_[0]; step: before, after, t_step; ramp: from, to, t0, t1;
  // fourier: a0, period; polynomial: t0.
  std::vector<double> p_{0.0};
  std::vector<double> t_, v_, slope_;  // table data and cubic slopes
  std::vector<double> a_, b_;          // fourier cos / sin, or polynomial c_k
  std::optional<FitResidual> fit_;
};

// The largest samples x (2 terms + 1)^2 of a Fourier fit: its time is about
// 2.5 times that many floating-point operations (a few seconds at 1e10).
inline constexpr double kMaxFourierFitWork = 1e10;

// Least-squares fit f(t) = a0 + sum_{k=1..terms} [a_k cos + b_k sin](k w t),
// w = 2 pi / period, to the samples (t_i, y_i). Requires at least
// 2 terms + 1 samples, finite data, a positive period and at most
// kMaxFourierFitWork; solved by a QR of the (samples x (2 terms + 1)) design
// matrix taken in blocks of rows (memory O(samples + terms^2)), the rank
// told by a column-pivoted QR of its triangle. The residual is kept in the
// result's fit(). Throws std::invalid_argument.
TimeHistory FitFourier(const std::vector<double>& t,
                       const std::vector<double>& y, int terms, double period);

}  // namespace sting

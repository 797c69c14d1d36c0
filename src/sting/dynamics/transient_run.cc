// The integration loop of TransientModel::Simulate: Dormand-Prince 5(4) with
// dense output (Boost.Odeint) or the report's fixed-step Runge-Kutta 4 with
// cubic Hermite dense output; friction modes switched at located events;
// output at the requested rate; stop on divergence; the summary statistics.
#include <fmt/format.h>

#include <algorithm>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <numbers>

#include "sting/aero/static_aeroelastic.h"
#include "sting/core/errors.h"
#include "sting/dynamics/transient.h"

namespace sting {
namespace {

namespace odeint = boost::numeric::odeint;
using State = std::vector<double>;
using System = std::function<void(const State&, State&, double)>;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDeg = std::numbers::pi / 180.0;

class Stepper {
 public:
  virtual ~Stepper() = default;
  virtual void Initialize(const State& y, double t, double dt) = 0;
  virtual std::pair<double, double> Step(const System& sys) = 0;
  virtual void StateAt(double t, State& y) = 0;  // within the last step
  virtual double Dt() const = 0;
};

// The step is capped: a motion that friction has brought to rest has no
// error to control, and its step would grow without bound.
class DopriStepper : public Stepper {
 public:
  DopriStepper(double abs_tol, double rel_tol, double max_dt)
      : dense_(odeint::make_dense_output(abs_tol, rel_tol, max_dt,
                                         odeint::runge_kutta_dopri5<State>())) {}
  void Initialize(const State& y, double t, double dt) override { dense_.initialize(y, t, dt); }
  std::pair<double, double> Step(const System& sys) override { return dense_.do_step(sys); }
  void StateAt(double t, State& y) override { dense_.calc_state(t, y); }
  double Dt() const override { return dense_.current_time_step(); }

 private:
  odeint::result_of::make_dense_output<odeint::runge_kutta_dopri5<State>>::type dense_;
};

// Classical Runge-Kutta 4 at a fixed step, with the cubic Hermite
// interpolant of the step's end values and derivatives as dense output.
class Rk4Stepper : public Stepper {
 public:
  explicit Rk4Stepper(double h) : h_(h) {}
  void Initialize(const State& y, double t, double) override {
    y1_ = y;
    t1_ = t;
    have_f_ = false;
  }
  std::pair<double, double> Step(const System& sys) override {
    const std::size_t m = y1_.size();
    if (!have_f_) {
      f1_.resize(m);
      sys(y1_, f1_, t1_);
    }
    y0_ = y1_;
    f0_ = f1_;
    t0_ = t1_;
    State k2(m), k3(m), k4(m), tmp(m);
    for (std::size_t i = 0; i < m; ++i) tmp[i] = y0_[i] + 0.5 * h_ * f0_[i];
    sys(tmp, k2, t0_ + 0.5 * h_);
    for (std::size_t i = 0; i < m; ++i) tmp[i] = y0_[i] + 0.5 * h_ * k2[i];
    sys(tmp, k3, t0_ + 0.5 * h_);
    for (std::size_t i = 0; i < m; ++i) tmp[i] = y0_[i] + h_ * k3[i];
    sys(tmp, k4, t0_ + h_);
    y1_.resize(m);
    for (std::size_t i = 0; i < m; ++i)
      y1_[i] = y0_[i] + h_ / 6.0 * (f0_[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    t1_ = t0_ + h_;
    sys(y1_, f1_, t1_);
    have_f_ = true;
    return {t0_, t1_};
  }
  void StateAt(double t, State& y) override {
    const double h = t1_ - t0_, u = (t - t0_) / h;
    const double h00 = (1 + 2 * u) * (1 - u) * (1 - u), h10 = u * (1 - u) * (1 - u);
    const double h01 = u * u * (3 - 2 * u), h11 = u * u * (u - 1);
    y.resize(y1_.size());
    for (std::size_t i = 0; i < y.size(); ++i)
      y[i] = h00 * y0_[i] + h10 * h * f0_[i] + h01 * y1_[i] + h11 * h * f1_[i];
  }
  double Dt() const override { return h_; }

 private:
  double h_;
  State y0_, y1_, f0_, f1_;
  double t0_ = 0, t1_ = 0;
  bool have_f_ = false;
};

// Least-squares line a + b t through (t_i, x_i).
std::pair<double, double> Trend(const std::vector<double>& t, const std::vector<double>& x) {
  const double n = static_cast<double>(t.size());
  double st = 0, sx = 0, stt = 0, stx = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    st += t[i];
    sx += x[i];
    stt += t[i] * t[i];
    stx += t[i] * x[i];
  }
  const double den = n * stt - st * st;
  const double b = den > 0 ? (n * stx - st * sx) / den : 0.0;
  return {(sx - b * st) / n, b};
}

SeriesSummary Summarise(const std::vector<double>& t, const std::vector<double>& x,
                        std::pair<double, double> window, double settling_amplitude) {
  SeriesSummary s;
  if (t.empty()) return s;
  std::size_t ipeak = 0;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (std::fabs(x[i]) > std::fabs(x[ipeak])) ipeak = i;
  s.peak = x[ipeak];
  s.time_of_peak = t[ipeak];
  std::vector<double> tw, xw;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= window.first - 1e-12 && t[i] <= window.second + 1e-12) {
      tw.push_back(t[i]);
      xw.push_back(x[i]);
    }
  if (tw.empty()) {
    s.mean = s.oscillation_amplitude = s.frequency_hz = s.settling_time = kNaN;
    s.window_worst_deviation = kNaN;
    return s;
  }
  double sum = 0;
  for (double v : xw) sum += v;
  s.mean = sum / static_cast<double>(xw.size());
  const auto [a, b] = Trend(tw, xw);
  double lo = 0, hi = 0, worst = 0;
  std::vector<double> d(xw.size());
  for (std::size_t i = 0; i < xw.size(); ++i) {
    d[i] = xw[i] - (a + b * tw[i]);
    lo = std::min(lo, d[i]);
    hi = std::max(hi, d[i]);
    worst = std::max(worst, std::fabs(xw[i] - s.mean));
  }
  s.oscillation_amplitude = 0.5 * (hi - lo);
  s.window_worst_deviation = worst;
  const WindowFrequency wf = EstimateFrequency(tw, xw);
  s.frequency_hz = wf.frequency_hz;
  s.window_cycles = wf.cycles;
  if (!std::isfinite(wf.frequency_hz)) {
    // Less than two full cycles: neither a period nor a peak-to-peak
    // amplitude of the oscillation can be read from the window.
    s.oscillation_amplitude = kNaN;
    const std::string held =
        std::isfinite(wf.cycles)
            ? fmt::format("{:.2f} cycles", wf.cycles)
            : fmt::format("less than one period ({} zero crossing{})", wf.crossings,
                          wf.crossings == 1 ? "" : "s");
    s.oscillation_note = fmt::format(
        "no frequency or oscillation amplitude: the window {:g} to {:g} s holds {} of the "
        "detrended signal, and they need two full cycles",
        window.first, window.second, held);
  }
  s.settling_time = t.front();
  for (std::size_t i = 0; i < t.size(); ++i)
    if (std::fabs(x[i] - s.mean) > settling_amplitude) s.settling_time = t[i];
  if (std::fabs(x.back() - s.mean) > settling_amplitude) s.settling_time = kNaN;
  return s;
}

}  // namespace

double OscillationAmplitude(const std::vector<double>& t, const std::vector<double>& x) {
  if (t.empty()) return 0.0;
  const auto [a, b] = Trend(t, x);
  double lo = 0, hi = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    lo = std::min(lo, x[i] - (a + b * t[i]));
    hi = std::max(hi, x[i] - (a + b * t[i]));
  }
  return 0.5 * (hi - lo);
}

namespace {

// The zero crossings of d(t) by linear interpolation: their count, and the
// median interval between upward ones (robust against a stretch where the
// motion has stopped, stuck by friction, or a stray crossing); NaN with
// fewer than two upward crossings.
std::pair<int, double> Crossings(const std::vector<double>& t, const std::vector<double>& d) {
  std::vector<double> up;
  int count = 0;
  for (std::size_t i = 1; i < d.size(); ++i) {
    if ((d[i - 1] < 0.0) == (d[i] < 0.0)) continue;
    ++count;
    if (d[i - 1] < 0.0)
      up.push_back(t[i - 1] + (t[i] - t[i - 1]) * d[i - 1] / (d[i - 1] - d[i]));
  }
  if (up.size() < 2) return {count, kNaN};
  std::vector<double> periods;
  for (std::size_t i = 1; i < up.size(); ++i) periods.push_back(up[i] - up[i - 1]);
  std::sort(periods.begin(), periods.end());
  const std::size_t h = periods.size() / 2;
  return {count, periods.size() % 2 ? periods[h] : 0.5 * (periods[h - 1] + periods[h])};
}

}  // namespace

// The frequency is that of the decaying sinusoid plus line fitted to the
// window by least squares,
//   x ~ a + b tau + e^(-s tau) (1 + c tau) (A cos w t' + B sin w t'),
// t' the time from the window's middle and tau = t' over the window length:
// a, b, A, B by linear least squares for each (w, s, c) (variable
// projection), (w, s, c) by Levenberg-Marquardt from w of the zero
// crossings and s = c = 0. It is exact for a clean, a viscously damped
// (c = 0) or a friction-damped (linear decay, s = 0) oscillation on a
// linear trend, whole cycles or not, and weighs the oscillation by its
// amplitude, so that a small ripple left where a heavily damped motion has
// died does not set it. One envelope for both quadratures: separate ones
// would trade a frequency error for a drifting phase. (A median of the crossing intervals of the signal less its
// least-squares line, the earlier estimate, is biased where the window
// holds a partial cycle: the line takes a slope from it, +0.5 % on a clean
// sine; and is taken over by such a ripple.) A frequency is reported when
// the window spans at least two of its periods.
WindowFrequency EstimateFrequency(const std::vector<double>& t, const std::vector<double>& x) {
  WindowFrequency out;
  const auto rows = static_cast<Eigen::Index>(t.size());
  if (rows < 8) return out;
  const auto [a0, b0] = Trend(t, x);
  std::vector<double> d(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) d[i] = x[i] - (a0 + b0 * t[i]);
  const auto [count, period0] = Crossings(t, d);
  out.crossings = count;
  if (!std::isfinite(period0)) return out;
  const double mid = 0.5 * (t.front() + t.back()), span = t.back() - t.front();
  Eigen::VectorXd y(rows);
  for (Eigen::Index i = 0; i < rows; ++i) y(i) = x[static_cast<std::size_t>(i)];
  Eigen::MatrixXd A(rows, 4);
  // Evenly spaced samples (the transient's outputs) take cos, sin and exp
  // by recurrence (a rotation and a ratio per sample: 1e-12 after 1e4).
  bool even = true;
  const double dt = span / static_cast<double>(rows - 1);
  for (Eigen::Index i = 1; i < rows && even; ++i)
    even = std::fabs(t[static_cast<std::size_t>(i)] - t[0] - static_cast<double>(i) * dt) <=
           1e-9 * span;
  // The residual vector of the best linear part at p = (w, s, c).
  auto residual = [&](const Eigen::Vector3d& q, Eigen::VectorXd* r) {
    const double t0 = t[0] - mid, cr = std::cos(q(0) * dt), sr = std::sin(q(0) * dt);
    const double er = std::exp(-q(1) * dt / span);
    double c = std::cos(q(0) * t0), s = std::sin(q(0) * t0), e = std::exp(-q(1) * t0 / span);
    for (Eigen::Index i = 0; i < rows; ++i) {
      const double ti = t[static_cast<std::size_t>(i)] - mid, tau = ti / span;
      if (!even) {
        c = std::cos(q(0) * ti);
        s = std::sin(q(0) * ti);
        e = std::exp(-q(1) * tau);
      }
      const double env = e * (1.0 + q(2) * tau);
      A.row(i) << 1.0, tau, env * c, env * s;
      const double cn = c * cr - s * sr;
      s = s * cr + c * sr;
      c = cn;
      e *= er;
    }
    // Normal equations: four well-scaled columns (|tau| <= 1/2).
    *r = A * (A.transpose() * A).ldlt().solve(A.transpose() * y) - y;
  };
  const double w0 = 2.0 * std::numbers::pi / period0;
  Eigen::Vector3d p(w0, 0.0, 0.0);
  const Eigen::Vector3d h(1e-6 * w0, 1e-6, 1e-6);
  Eigen::VectorXd r, rp, rm;
  residual(p, &r);
  double cost = r.squaredNorm(), lambda = 1e-3;
  Eigen::MatrixXd J(rows, 3);
  for (int it = 0; it < 100; ++it) {
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d e = Eigen::Vector3d::Zero();
      e(k) = h(k);
      residual(p + e, &rp);
      residual(p - e, &rm);
      J.col(k) = (rp - rm) / (2.0 * h(k));
    }
    const Eigen::Matrix3d H = J.transpose() * J;
    const Eigen::Vector3d g = J.transpose() * r;
    bool improved = false;
    Eigen::Vector3d step = Eigen::Vector3d::Zero();
    for (int tries = 0; tries < 20 && !improved; ++tries) {
      Eigen::Matrix3d Hl = H;
      Hl.diagonal() *= 1.0 + lambda;
      Hl.diagonal().array() += 1e-300;
      step = -Hl.ldlt().solve(g);
      const Eigen::Vector3d trial = p + step;
      // Decays beyond e^(+-20) over the window, or an envelope that passes
      // zero inside it, are no oscillation.
      if (!(trial(0) > 0.0) || std::fabs(trial(1)) > 20.0 || std::fabs(trial(2)) >= 2.0) {
        lambda *= 10.0;
        continue;
      }
      residual(trial, &rp);
      const double c = rp.squaredNorm();
      if (c <= cost) {
        p = trial;
        r = rp;
        cost = c;
        lambda = std::max(lambda / 10.0, 1e-12);
        improved = true;
      } else {
        lambda *= 10.0;
      }
    }
    if (!improved || std::fabs(step(0)) <= 1e-13 * p(0)) break;
  }
  // A fit that wandered to another component than the crossings' keeps the
  // crossings' frequency.
  const double w = p(0) > 0.8 * w0 && p(0) < 1.25 * w0 ? p(0) : w0;
  const double period = 2.0 * std::numbers::pi / w;
  out.cycles = span / period;
  if (out.cycles >= 2.0) out.frequency_hz = 1.0 / period;
  return out;
}

TransientResult TransientModel::Simulate() const {
  TransientResult result;
  Simulate(&result);
  return result;
}

void TransientResult::Reset() {
  std::vector<std::vector<double>*> series = {&t, &alpha_T1, &alpha_plunge1, &z_nose,
                                              &root_moment, &max_stress, &max_stress_x};
  std::vector<std::vector<double>> keep(series.size());
  for (std::size_t i = 0; i < series.size(); ++i) {
    series[i]->clear();
    keep[i].swap(*series[i]);
  }
  StateSeries kq = std::move(q), kv = std::move(v);
  *this = TransientResult{};
  for (std::size_t i = 0; i < series.size(); ++i) series[i]->swap(keep[i]);
  q = std::move(kq);
  v = std::move(kv);
}

void TransientModel::Simulate(TransientResult* out) const {
  const int n = n_, N = 2 * n;
  const SimulationSettings& S = settings_;
  const double L = length_;
  if (massless_refusal_)
    throw InputError(problem_.file, massless_refusal_->first, massless_refusal_->second);
  out->Reset();
  TransientResult& res = *out;
  res.n = n;
  // The state y = (coordinates, rates), scaled: in the full model
  // (z/L, theta); in a reduced one the modal coordinates eta over
  // sqrt(total mass) L (so both are of the size of a rotation).
  const bool red = reduced_;
  const int m = red ? static_cast<int>(basis_.cols()) : N;
  const double eta_scale = std::sqrt(M0_.diagonal().head(n).sum()) * L;
  auto scale_of = [&](int k) { return red ? eta_scale : (k < n ? L : 1.0); };
  Eigen::VectorXd c_unpack(m), r_unpack(m);
  std::vector<int> modes(static_cast<std::size_t>(N), 1);
  auto unpack = [&](double t, const State& y, Eigen::VectorXd& q, Eigen::VectorXd& v) {
    Eigen::VectorXd& c = c_unpack;
    Eigen::VectorXd& r = r_unpack;
    for (int k = 0; k < m; ++k) {
      c(k) = y[static_cast<std::size_t>(k)] * scale_of(k);
      r(k) = y[static_cast<std::size_t>(m + k)] * scale_of(k);
    }
    q.resize(N);
    v.resize(N);
    if (red) {
      ModalState(t, c, r, modes, &q, &v);
    } else {
      q = c;
      v = r;
    }
  };
  // Generalized accelerations (modal or physical) and the holding forces.
  Eigen::VectorXd c_acc(m), r_acc(m), q_acc(N), v_acc(N);
  auto accelerations = [&](double t, const State& y, const std::vector<int>& md,
                           Eigen::VectorXd* a, Eigen::VectorXd* reaction) {
    if (red) {
      for (int k = 0; k < m; ++k) {
        c_acc(k) = y[static_cast<std::size_t>(k)] * eta_scale;
        r_acc(k) = y[static_cast<std::size_t>(m + k)] * eta_scale;
      }
      ModalAccelerations(t, c_acc, r_acc, md, a, reaction);
    } else {
      for (int k = 0; k < N; ++k) {
        q_acc(k) = y[static_cast<std::size_t>(k)] * scale_of(k);
        v_acc(k) = y[static_cast<std::size_t>(N + k)] * scale_of(k);
      }
      Accelerations(t, q_acc, v_acc, md, a, reaction);
    }
  };
  std::vector<bool> held_anyway(static_cast<std::size_t>(N), false);
  bool any_friction = false;
  for (int k = 0; k < N; ++k) any_friction = any_friction || HasFriction(k);
  long rhs = 0;
  Eigen::VectorXd a_sys;
  const System sys = [&](const State& y, State& dydt, double t) {
    Eigen::VectorXd& a = a_sys;
    accelerations(t, y, modes, &a, nullptr);
    ++rhs;
    dydt.resize(y.size());
    for (int k = 0; k < m; ++k) {
      dydt[static_cast<std::size_t>(k)] = y[static_cast<std::size_t>(m + k)];
      dydt[static_cast<std::size_t>(m + k)] = a(k) / scale_of(k);
    }
  };
  // Initial state.
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(N), v0 = Eigen::VectorXd::Zero(N);
  if (S.initial == SimulationSettings::Initial::kGiven) {
    for (const auto* given : {&S.initial_z, &S.initial_theta}) {
      if (given->values.empty()) continue;
      if (static_cast<int>(given->values.size()) != n)
        throw InputError(problem_.file, given->pointer,
                         fmt::format("{} values for {} lumps", given->values.size(), n));
      for (int i = 0; i < n; ++i) {
        const int k = (given == &S.initial_z ? 0 : n) + i;
        const double value = given->values[static_cast<std::size_t>(i)];
        if (value != 0.0 && std::find(massless_.begin(), massless_.end(), k) != massless_.end())
          throw InputError(problem_.file, given->pointer,
                           fmt::format("lump {} ({}) has no {} inertia: its initial value "
                                       "follows from the others by statics (give 0)",
                                       i + 1, lumps_[static_cast<std::size_t>(i)].label,
                                       k < n ? "translational" : "pitch"));
        q0(k) = value;
      }
    }
  } else if (S.initial == SimulationSettings::Initial::kStatic) {
    if (problem_.aerodynamics && !aero_.bodies.empty()) {
      TrimRequest r;
      r.q_inf_Pa = problem_.aerodynamics->flow.q.Value(S.t_start_s);
      r.alpha_p_rad = problem_.aerodynamics->flow.alpha_p.Value(S.t_start_s);
      r.self_weight = S.self_weight;
      q0 = SolveTrim(problem_, model_, aero_, C_, r).x;
    } else if (S.self_weight) {
      // Gravity alone: q = C Q_g with the lumps' weights at theta = 0.
      const double alpha = problem_.aerodynamics
                               ? problem_.aerodynamics->flow.alpha_p.Value(S.t_start_s)
                               : 0.0;
      Eigen::VectorXd Qg(N);
      for (int i = 0; i < n; ++i) {
        const Lump& l = lumps_[static_cast<std::size_t>(i)];
        const double w = l.mass_kg * kStandardGravity;
        Qg(i) = -w * std::cos(alpha);
        Qg(n + i) = w * (l.cg_dz_m * std::sin(alpha) + l.cg_dx_m * std::cos(alpha));
      }
      q0 = C_ * Qg;
    }
  }
  State y(static_cast<std::size_t>(2 * m));
  {
    // The reduced model starts from the mass-orthogonal projection of q0.
    const Eigen::VectorXd c0 = red ? Eigen::VectorXd(basis_.transpose() * (M0_ * q0)) : q0;
    const Eigen::VectorXd r0 = red ? Eigen::VectorXd(basis_.transpose() * (M0_ * v0)) : v0;
    for (int k = 0; k < m; ++k) {
      y[static_cast<std::size_t>(k)] = c0(k) / scale_of(k);
      y[static_cast<std::size_t>(m + k)] = r0(k) / scale_of(k);
    }
  }
  // Initial friction modes: stuck where the holding force is within reach.
  auto settle_modes = [&](double t, const State& ys, const std::vector<int>& which) {
    Eigen::VectorXd q, v, a, r;
    unpack(t, ys, q, v);
    std::vector<int> trial = modes;
    for (int k : which) trial[static_cast<std::size_t>(k)] = 0;
    accelerations(t, ys, trial, &a, &r);
    for (int k : which) {
      const double cap = FrictionCapacity(k, q);
      modes[static_cast<std::size_t>(k)] =
          std::fabs(r(k)) <= cap ? 0 : (r(k) > 0 ? -1 : 1);
    }
  };
  // A DOF released while the other held DOFs still fix it (a reduced model
  // has fewer modes than held DOFs) would not move: it stays held until the
  // set of held DOFs changes. Returns whether the release stands.
  auto check_release = [&](double t, const State& ys_now, int k) {
    Eigen::VectorXd a;
    accelerations(t, ys_now, modes, &a, nullptr);
    const double ak = red ? basis_.row(k).dot(a) : a(k);
    if (ak * modes[static_cast<std::size_t>(k)] > 0.0) return true;
    modes[static_cast<std::size_t>(k)] = 0;
    held_anyway[static_cast<std::size_t>(k)] = true;
    return false;
  };
  {
    std::vector<int> at_rest;
    for (int k = 0; k < N; ++k) {
      if (!HasFriction(k)) continue;
      if (v0(k) != 0.0)
        modes[static_cast<std::size_t>(k)] = v0(k) > 0 ? 1 : -1;
      else
        at_rest.push_back(k);
    }
    if (!at_rest.empty()) settle_modes(S.t_start_s, y, at_rest);
  }
  std::unique_ptr<Stepper> stepper;
  double dt0 = 0.01 / std::max(f_retained_, 1e-6);
  if (S.integrator == SimulationSettings::Integrator::kRk4) {
    const double h = S.rk4_step_s > 0 ? S.rk4_step_s : 1.0 / (20.0 * f_retained_);
    stepper = std::make_unique<Rk4Stepper>(h);
  } else {
    stepper = std::make_unique<DopriStepper>(1e-3 * S.tolerance, S.tolerance,
                                             0.05 / std::max(f_min_, 1e-6));
  }
  // The least number of steps the run can take, known before it starts: a
  // fixed step's count, or for Dormand-Prince the stability bound of an
  // explicit method, h omega_max <= 3.5 (its region reaches about 3.3 on
  // the imaginary axis), so that a model too stiff for max_steps fails at
  // once instead of after hours.
  {
    const double span = S.t_end_s - S.t_start_s;
    const bool rk4 = S.integrator == SimulationSettings::Integrator::kRk4;
    const double least =
        rk4 ? span / stepper->Dt() : span * 2.0 * std::numbers::pi * f_retained_ / 3.5;
    if (least > static_cast<double>(S.max_steps))
      throw NumericalError(fmt::format(
          "the run needs at least {:.3g} steps, more than simulation.max_steps = {}: {}; use a "
          "modal reduction (simulation.reduction), or a larger max_steps",
          least, S.max_steps,
          rk4 ? fmt::format("the fixed step is {:.3g} s", stepper->Dt())
              : fmt::format("the highest retained lumped mode, {:.4g} Hz, holds an explicit "
                            "integrator's step below 3.5 / omega = {:.3g} s",
                            f_retained_, 3.5 / (2.0 * std::numbers::pi * f_retained_))));
  }
  stepper->Initialize(y, S.t_start_s, dt0);
  res.window = S.window_s.value_or(std::make_pair(0.5 * (S.t_start_s + S.t_end_s), S.t_end_s));
  // Output.
  const double dt_out = 1.0 / S.output_rate_Hz;
  const long samples = static_cast<long>(std::floor((S.t_end_s - S.t_start_s) / dt_out + 1e-9)) + 1;
  for (auto* v : {&res.t, &res.alpha_T1, &res.alpha_plunge1, &res.z_nose, &res.root_moment,
                  &res.max_stress, &res.max_stress_x})
    v->reserve(static_cast<std::size_t>(samples));
  res.q.Reserve(N, samples);
  res.v.Reserve(N, samples);
  long next = 0;
  Eigen::VectorXd q_rec(N), v_rec(N);
  // The recorded rates of loaded DOFs without inertia: their static
  // correction moves with t, q and v, so the rate is the derivative of q_m
  // along the motion, by second-order differences of the state expanded
  // from y(t) by its Taylor terms (y'' of the coordinates is y' of the
  // rates); forward ones at the start, where t - h is outside the run.
  State y_dot, y_h;
  Eigen::VectorXd q_h, v_h, q_2h;
  auto MasslessRates = [&](double t, const State& ys, const Eigen::VectorXd& q,
                           Eigen::VectorXd& v) {
    sys(ys, y_dot, t);
    const double h = 1e-3 / f_retained_;
    auto expand = [&](double dt, Eigen::VectorXd& qh) {
      y_h = ys;
      for (int k = 0; k < m; ++k) {
        const auto i = static_cast<std::size_t>(k), j = static_cast<std::size_t>(m + k);
        y_h[i] += dt * y_dot[i] + 0.5 * dt * dt * y_dot[j];
        y_h[j] += dt * y_dot[j];
      }
      unpack(t + dt, y_h, qh, v_h);
    };
    expand(h, q_h);
    if (t - h >= S.t_start_s) {
      expand(-h, q_2h);
      for (int k : massless_) v(k) = (q_h(k) - q_2h(k)) / (2.0 * h);
    } else {
      expand(2.0 * h, q_2h);
      for (int k : massless_) v(k) = (-3.0 * q(k) + 4.0 * q_h(k) - q_2h(k)) / (2.0 * h);
    }
  };
  auto record = [&](double t, const State& ys) -> bool {
    Eigen::VectorXd& q = q_rec;
    Eigen::VectorXd& v = v_rec;
    unpack(t, ys, q, v);
    if (massless_loaded_) MasslessRates(t, ys, q, v);
    if (!q.allFinite() || !v.allFinite()) {
      res.diverged = true;
      res.message = fmt::format("the state became non-finite at t = {:.6g} s", t);
      return false;
    }
    double plunge = 0.0;
    StressScan scan;
    ScanStress(q, &scan);
    const double sigma = scan.max_stress, x = scan.max_x;
    const int section = scan.max_section;
    res.t.push_back(t);
    res.q.Push(q);
    res.v.Push(v);
    res.alpha_T1.push_back(AlphaT(0, t, q, v, &plunge));
    res.alpha_plunge1.push_back(plunge);
    res.z_nose.push_back(S.nose_x_m ? q(0) - (*S.nose_x_m - lumps_[0].x_m) * q(n) : q(0));
    res.root_moment.push_back(RootMoment(q));
    res.max_stress.push_back(sigma);
    res.max_stress_x.push_back(x);
    if (sigma > res.peak_stress || res.t.size() == 1) {
      res.peak_stress = sigma;
      res.peak_stress_time = t;
      res.peak_stress_x = x;
      res.peak_stress_section = section;
    }
    if (scan.min_margin < res.min_margin) {
      res.min_margin = scan.min_margin;
      res.min_margin_time = t;
      res.min_margin_x = scan.margin_x;
      res.min_margin_section = scan.margin_section;
    }
    for (int i = 0; i < n; ++i)
      if (std::fabs(q(n + i)) > S.stop_rotation_rad) {
        res.diverged = true;
        res.message = fmt::format(
            "the sting diverged: theta_{} = {:.4g} deg at t = {:.6g} s passes the {:.4g} deg "
            "bound of the small-deflection model",
            i + 1, q(n + i) / kDeg, t, S.stop_rotation_rad / kDeg);
        return false;
      }
    const double yield = model_.section(section).material.yield_stress_Pa;
    if (sigma > S.stop_stress_factor * yield) {
      res.diverged = true;
      res.message = fmt::format(
          "the sting would have broken: the stress {:.4g} MPa at x = {:.4g} m, t = {:.6g} s, "
          "passes {:g} x the yield stress of {}",
          sigma / 1e6, x, t, S.stop_stress_factor, model_.section(section).material.name);
      return false;
    }
    return true;
  };
  bool running = record(S.t_start_s, y);
  next = 1;
  State ys(y.size());
  long consecutive_zero = 0;
  while (running && next < samples) {
    if (res.steps >= S.max_steps)
      throw NumericalError(fmt::format(
          "{} steps (simulation.max_steps) reach only t = {:.6g} s of the run to {:.6g} s: the "
          "model is too stiff for its steps (high lumped frequencies or a large damping); use a "
          "modal reduction (simulation.reduction), a smaller damping, or a larger max_steps",
          S.max_steps, res.t.back(), S.t_end_s));
    const auto [ta, tb] = stepper->Step(sys);
    ++res.steps;
    // The earliest friction event in (ta, tb].
    double te = tb;
    int event_dof = -1;
    auto g = [&](int k, double t) {
      stepper->StateAt(t, ys);
      Eigen::VectorXd q, v;
      unpack(t, ys, q, v);
      const int mode = modes[static_cast<std::size_t>(k)];
      if (mode != 0) return mode * v(k);  // <= 0: the velocity reversed
      Eigen::VectorXd a, r;
      accelerations(t, ys, modes, &a, &r);
      return FrictionCapacity(k, q) - std::fabs(r(k));  // < 0: breaks away
    };
    // All event functions at the step's end from one evaluation; only the
    // DOFs whose function changed sign are located, the earliest first
    // (a located time bounds the search of the others).
    std::vector<int> candidates;
    if (any_friction) {
      stepper->StateAt(tb, ys);
      Eigen::VectorXd q, v, a, r;
      unpack(tb, ys, q, v);
      bool any_stuck = false;
      for (int k = 0; k < N; ++k)
        any_stuck = any_stuck || (HasFriction(k) && modes[static_cast<std::size_t>(k)] == 0);
      if (any_stuck) accelerations(tb, ys, modes, &a, &r);
      for (int k = 0; k < N; ++k) {
        if (!HasFriction(k)) continue;
        const int mode = modes[static_cast<std::size_t>(k)];
        if (mode == 0 && held_anyway[static_cast<std::size_t>(k)]) continue;
        const bool fired = mode != 0 ? mode * v(k) <= 0.0
                                     : FrictionCapacity(k, q) - std::fabs(r(k)) < 0.0;
        if (fired) candidates.push_back(k);
      }
    }
    for (int k : candidates) {
      const int mode = modes[static_cast<std::size_t>(k)];
      double lo = ta, hi = te;
      if (hi < tb) {  // is it before the earliest so far?
        const double gh = g(k, hi);
        if (!(mode != 0 ? gh <= 0.0 : gh < 0.0)) continue;
      }
      for (int it = 0; it < 60 && hi - lo > 1e-11 * std::max(1.0, std::fabs(hi)); ++it) {
        const double mid = 0.5 * (lo + hi);
        const double gm = g(k, mid);
        ((mode != 0 ? gm <= 0.0 : gm < 0.0) ? hi : lo) = mid;
      }
      if (hi < te || event_dof < 0) {
        te = hi;
        event_dof = k;
      }
    }
    // Outputs up to the event (or the step's end).
    while (running && next < samples) {
      const double to = S.t_start_s + static_cast<double>(next) * dt_out;
      if (to > te + 1e-12 * std::max(1.0, std::fabs(te))) break;
      stepper->StateAt(std::min(to, te), ys);
      running = record(to, ys);
      ++next;
    }
    if (!running) break;
    if (event_dof >= 0) {
      ++res.friction_events;
      consecutive_zero = te - ta <= 1e-14 * std::max(1.0, std::fabs(te)) ? consecutive_zero + 1 : 0;
      if (res.friction_events > 1000000 || consecutive_zero > 1000)
        throw NumericalError(fmt::format(
            "friction events accumulate at t = {:.9g} s (stick-slip chatter); loosen the "
            "friction or the tolerance",
            te));
      stepper->StateAt(te, ys);
      const auto k = static_cast<std::size_t>(event_dof);
      if (modes[k] != 0) {
        // The DOF stops: its velocity exactly 0. In a reduced model the
        // modal rates are projected on the null space of the rows of every
        // DOF that is now held (the smallest change in the kinetic metric,
        // which the mass-normalised modes make the identity), so that the
        // DOFs held before stay held.
        if (red) {
          std::vector<int> held = {event_dof};
          for (int j = 0; j < N; ++j)
            if (j != event_dof && HasFriction(j) && modes[static_cast<std::size_t>(j)] == 0)
              held.push_back(j);
          Eigen::MatrixXd Gt(static_cast<Eigen::Index>(held.size()), m);
          for (std::size_t j = 0; j < held.size(); ++j)
            Gt.row(static_cast<Eigen::Index>(j)) = basis_.row(held[j]);
          const Eigen::MatrixXd Z = NullSpace(Gt);
          Eigen::VectorXd rate(m);
          for (int j = 0; j < m; ++j) rate(j) = ys[static_cast<std::size_t>(m + j)];
          rate = Z * (Z.transpose() * rate);
          for (int j = 0; j < m; ++j) ys[static_cast<std::size_t>(m + j)] = rate(j);
        } else {
          ys[static_cast<std::size_t>(N) + k] = 0.0;
        }
        settle_modes(te, ys, {event_dof});
        std::fill(held_anyway.begin(), held_anyway.end(), false);
        if (modes[k] != 0) check_release(te, ys, event_dof);
      } else {
        Eigen::VectorXd a, r;
        accelerations(te, ys, modes, &a, &r);
        modes[k] = r(event_dof) > 0 ? -1 : 1;
        if (check_release(te, ys, event_dof))
          std::fill(held_anyway.begin(), held_anyway.end(), false);
      }
      stepper->Initialize(ys, te, std::max(stepper->Dt(), 1e-9 / std::max(f_retained_, 1.0)));
    }
  }
  res.rhs_evaluations = rhs;
  // Summaries.
  std::vector<double> th, z;
  for (std::size_t k = 0; k < res.q.size(); ++k) {
    th.push_back(res.q[k](n));
    z.push_back(res.q[k](0));
  }
  res.settling_amplitude_rad = S.settling_amplitude_rad.value_or(0.05 * kDeg);
  res.theta_1 = Summarise(res.t, th, res.window, res.settling_amplitude_rad);
  double z_amp = 0.02 * std::fabs(res.theta_1.mean);
  {
    // The z settling amplitude: the same fraction of z_1's mean as the
    // theta amplitude is of theta_1's, or 2 % of the mean.
    const SeriesSummary zs = Summarise(res.t, z, res.window, 0.0);
    const double ratio = std::fabs(res.theta_1.mean) > 0
                             ? res.settling_amplitude_rad / std::fabs(res.theta_1.mean)
                             : 0.02;
    z_amp = std::max(ratio * std::fabs(zs.mean), 1e-12);
  }
  res.z_1 = Summarise(res.t, z, res.window, z_amp);
  res.peak_stress_margin = model_.AllowableStress(res.peak_stress_section) / res.peak_stress - 1.0;
  res.failure_probability = RunFailure(model_, lumps_, K_, res.t, res.q);
  if (!res.diverged) res.message = "completed";
}

}  // namespace sting

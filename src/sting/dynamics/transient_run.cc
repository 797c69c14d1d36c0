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
#include <optional>
#include <stdexcept>
#include <string>

#include "sting/aero/static_aeroelastic.h"
#include "sting/core/constants.h"
#include "sting/core/errors.h"
#include "sting/core/progress.h"
#include "sting/core/hermite.h"
#include "sting/dynamics/friction_events.h"
#include "sting/dynamics/transient.h"

namespace sting {

// The steppers' interface, in a named namespace: TransientModel::Run holds
// one, and a type with internal linkage may not be part of it.
namespace transient_steps {

using State = std::vector<double>;
using System = std::function<void(const State&, State&, double)>;

class Stepper {
 public:
  virtual ~Stepper() = default;
  virtual void Initialize(const State& y, double t, double dt) = 0;
  virtual std::pair<double, double> Step(const System& sys) = 0;
  virtual void StateAt(double t, State& y) = 0;  // within the last step
  virtual double Dt() const = 0;
};

}  // namespace transient_steps

namespace {

namespace odeint = boost::numeric::odeint;
using transient_steps::State;
using transient_steps::Stepper;
using transient_steps::System;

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
    const double h = t1_ - t0_;
    const HermiteWeights w((t - t0_) / h, h);
    y.resize(y1_.size());
    for (std::size_t i = 0; i < y.size(); ++i) y[i] = w(y0_[i], f0_[i], y1_[i], f1_[i]);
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

SeriesSummary SummariseSeries(const std::vector<double>& t, const std::vector<double>& x,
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

// One run of the model: the state, the friction modes, the stepper and the
// result being recorded. Simulate is Execute on a fresh Run, whose
// workspace belongs to it, so that runs of one model do not share scratch
// space. The steps of Execute, in order: the initial state (InitialState)
// and friction modes (InitialModes); the stepper and its least step count
// (MakeStepper); then per step the earliest friction event (NextEvent,
// friction_events.h), the outputs up to it (Record) and the switch of modes
// at it (ApplyEvent); last the summaries (Summarise).
class TransientModel::Run {
 public:
  Run(const TransientModel& model, TransientResult* out)
      : tm_(model),
        S_(model.settings_),
        res_(*out),
        n_(model.n_),
        N_(2 * model.n_),
        red_(model.reduced_),
        m_(model.reduced_ ? static_cast<int>(model.basis_.cols()) : 2 * model.n_),
        // The state y = (coordinates, rates), scaled: in the full model
        // (z/L, theta); in a reduced one the modal coordinates eta over
        // sqrt(total mass) L (so both are of the size of a rotation).
        eta_scale_(std::sqrt(model.M0_.diagonal().head(model.n_).sum()) * model.length_),
        modes_(static_cast<std::size_t>(2 * model.n_), 1),
        held_anyway_(static_cast<std::size_t>(2 * model.n_), false),
        sys_([this](const State& y, State& dydt, double t) { Derivative(y, dydt, t); }) {}

  void Execute();

 private:
  double Scale(int k) const { return red_ ? eta_scale_ : (k < n_ ? tm_.length_ : 1.0); }
  void Unpack(double t, const State& y, Eigen::VectorXd& q, Eigen::VectorXd& v);
  void Accelerate(double t, const State& y, const std::vector<int>& md, Eigen::VectorXd* a,
                  Eigen::VectorXd* reaction);
  void Derivative(const State& y, State& dydt, double t);
  Eigen::VectorXd InitialCoordinates() const;
  void InitialState();
  void InitialModes();
  void SettleModes(double t, const State& ys, const std::vector<int>& which);
  bool CheckRelease(double t, const State& ys, int k);
  void MakeStepper();
  void MasslessRates(double t, const State& ys, const Eigen::VectorXd& q, Eigen::VectorXd& v);
  bool Record(double t, const State& ys);
  std::optional<std::string> StopReason(double t, const Eigen::VectorXd& q, double sigma,
                                        double x, int section) const;
  FrictionEvent NextEvent(double ta, double tb);
  double EventFunction(int k, double t);
  void ApplyEvent(const FrictionEvent& e, double ta);
  void Summarise();

  const TransientModel& tm_;
  const SimulationSettings& S_;
  TransientResult& res_;
  const int n_, N_;
  const bool red_;
  const int m_;
  const double eta_scale_;
  TransientWorkspace w_;
  std::vector<int> modes_;
  std::vector<bool> held_anyway_;
  bool any_friction_ = false;
  long rhs_ = 0;
  const System sys_;
  State y_, ys_;
  Eigen::VectorXd v0_;
  std::unique_ptr<Stepper> stepper_;
  long consecutive_zero_ = 0;
  // Buffers: of Unpack, Accelerate, Derivative, Record and MasslessRates.
  Eigen::VectorXd c_unpack_, r_unpack_, c_acc_, r_acc_, q_acc_, v_acc_, a_sys_, q_rec_, v_rec_;
  State y_dot_, y_h_;
  Eigen::VectorXd q_h_, v_h_, q_2h_;
};

void TransientModel::Run::Unpack(double t, const State& y, Eigen::VectorXd& q,
                                 Eigen::VectorXd& v) {
  Eigen::VectorXd& c = c_unpack_;
  Eigen::VectorXd& r = r_unpack_;
  c.resize(m_);
  r.resize(m_);
  for (int k = 0; k < m_; ++k) {
    c(k) = y[static_cast<std::size_t>(k)] * Scale(k);
    r(k) = y[static_cast<std::size_t>(m_ + k)] * Scale(k);
  }
  q.resize(N_);
  v.resize(N_);
  if (red_) {
    tm_.ModalState(w_, t, c, r, modes_, &q, &v);
  } else {
    q = c;
    v = r;
  }
}

// Generalized accelerations (modal or physical) and the holding forces.
void TransientModel::Run::Accelerate(double t, const State& y, const std::vector<int>& md,
                                     Eigen::VectorXd* a, Eigen::VectorXd* reaction) {
  if (red_) {
    c_acc_.resize(m_);
    r_acc_.resize(m_);
    for (int k = 0; k < m_; ++k) {
      c_acc_(k) = y[static_cast<std::size_t>(k)] * eta_scale_;
      r_acc_(k) = y[static_cast<std::size_t>(m_ + k)] * eta_scale_;
    }
    tm_.ModalAccelerations(w_, t, c_acc_, r_acc_, md, a, reaction);
  } else {
    q_acc_.resize(N_);
    v_acc_.resize(N_);
    for (int k = 0; k < N_; ++k) {
      q_acc_(k) = y[static_cast<std::size_t>(k)] * Scale(k);
      v_acc_(k) = y[static_cast<std::size_t>(N_ + k)] * Scale(k);
    }
    tm_.Accelerations(w_, t, q_acc_, v_acc_, md, a, reaction);
  }
}

// The first-order system the stepper integrates: y' = (rates, accelerations).
void TransientModel::Run::Derivative(const State& y, State& dydt, double t) {
  Eigen::VectorXd& a = a_sys_;
  Accelerate(t, y, modes_, &a, nullptr);
  ++rhs_;
  dydt.resize(y.size());
  for (int k = 0; k < m_; ++k) {
    dydt[static_cast<std::size_t>(k)] = y[static_cast<std::size_t>(m_ + k)];  // Eq. 40a
    dydt[static_cast<std::size_t>(m_ + k)] = a(k) / Scale(k);  // Eq. 40b
  }
}

// q at the start: given, the static trim, the static deflection under
// gravity, or zero.
Eigen::VectorXd TransientModel::Run::InitialCoordinates() const {
  const Problem& problem = tm_.problem_;
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(N_);
  if (S_.initial == SimulationSettings::Initial::kGiven) {
    for (const auto* given : {&S_.initial_z, &S_.initial_theta}) {
      if (given->values.empty()) continue;
      if (static_cast<int>(given->values.size()) != n_)  // refused by the reader (CheckPerLump)
        throw std::invalid_argument(
            fmt::format("{}: {} values for {} lumps", given->pointer, given->values.size(), n_));
      for (int i = 0; i < n_; ++i) {
        const int k = (given == &S_.initial_z ? 0 : n_) + i;
        const double value = given->values[static_cast<std::size_t>(i)];
        if (value != 0.0 &&
            std::find(tm_.massless_.begin(), tm_.massless_.end(), k) != tm_.massless_.end())
          throw InputError(problem.file, given->pointer,
                           fmt::format("lump {} ({}) has no {} inertia: its initial value "
                                       "follows from the others by statics (give 0)",
                                       i + 1, tm_.lumps_[static_cast<std::size_t>(i)].label,
                                       k < n_ ? "translational" : "pitch"));
        q0(k) = value;
      }
    }
  } else if (S_.initial == SimulationSettings::Initial::kStatic) {
    if (problem.aerodynamics && !tm_.aero_.bodies.empty()) {
      TrimRequest r;
      r.q_inf_Pa = problem.aerodynamics->flow.q.Value(S_.t_start_s);
      r.alpha_p_rad = problem.aerodynamics->flow.alpha_p.Value(S_.t_start_s);
      r.self_weight = S_.self_weight;
      q0 = SolveTrim(problem, tm_.model_, tm_.aero_, tm_.C_, r).x;
    } else if (S_.self_weight) {
      // Gravity alone: q = C Q_g with the lumps' weights at theta = 0.
      const double alpha = problem.aerodynamics
                               ? problem.aerodynamics->flow.alpha_p.Value(S_.t_start_s)
                               : 0.0;
      Eigen::VectorXd Qg(N_);
      for (int i = 0; i < n_; ++i) {
        const Lump& l = tm_.lumps_[static_cast<std::size_t>(i)];
        const double w = l.mass_kg * kStandardGravity;
        Qg(i) = -w * std::cos(alpha);
        Qg(n_ + i) = w * (l.cg_dz_m * std::sin(alpha) + l.cg_dx_m * std::cos(alpha));
      }
      q0 = tm_.C_ * Qg;  // Eq. 6: q = C Q
    }
  }
  return q0;
}

void TransientModel::Run::InitialState() {
  const Eigen::VectorXd q0 = InitialCoordinates();
  v0_ = Eigen::VectorXd::Zero(N_);
  y_.assign(static_cast<std::size_t>(2 * m_), 0.0);
  // The reduced model starts from the mass-orthogonal projection of q0.
  const Eigen::MatrixXd& Phi = tm_.basis_;
  const Eigen::VectorXd c0 = red_ ? Eigen::VectorXd(Phi.transpose() * (tm_.M0_ * q0)) : q0;
  const Eigen::VectorXd r0 = red_ ? Eigen::VectorXd(Phi.transpose() * (tm_.M0_ * v0_)) : v0_;
  for (int k = 0; k < m_; ++k) {
    y_[static_cast<std::size_t>(k)] = c0(k) / Scale(k);  // Eq. 40c: q(t_0)
    y_[static_cast<std::size_t>(m_ + k)] = r0(k) / Scale(k);  // Eq. 40c: q'(t_0)
  }
}

// Initial friction modes: slipping with a given velocity, else stuck where
// the holding force is within reach.
void TransientModel::Run::InitialModes() {
  std::vector<int> at_rest;
  for (int k = 0; k < N_; ++k) {
    any_friction_ = any_friction_ || tm_.HasFriction(k);
    if (!tm_.HasFriction(k)) continue;
    if (v0_(k) != 0.0)
      modes_[static_cast<std::size_t>(k)] = v0_(k) > 0 ? 1 : -1;
    else
      at_rest.push_back(k);
  }
  if (!at_rest.empty()) SettleModes(S_.t_start_s, y_, at_rest);
}

// The modes of the DOFs `which`, at rest at (t, ys): held where the friction
// can hold them with the others as they are.
void TransientModel::Run::SettleModes(double t, const State& ys, const std::vector<int>& which) {
  Eigen::VectorXd q, v, a, r;
  Unpack(t, ys, q, v);
  std::vector<int> trial = modes_;
  for (int k : which) trial[static_cast<std::size_t>(k)] = 0;
  Accelerate(t, ys, trial, &a, &r);
  for (int k : which)
    modes_[static_cast<std::size_t>(k)] = ModeAtRest(r(k), tm_.FrictionCapacity(k, q));
}

// A DOF released while the other held DOFs still fix it (a reduced model
// has fewer modes than held DOFs) would not move: it stays held until the
// set of held DOFs changes. Returns whether the release stands.
bool TransientModel::Run::CheckRelease(double t, const State& ys, int k) {
  Eigen::VectorXd a;
  Accelerate(t, ys, modes_, &a, nullptr);
  const double ak = red_ ? tm_.basis_.row(k).dot(a) : a(k);
  if (ak * modes_[static_cast<std::size_t>(k)] > 0.0) return true;
  modes_[static_cast<std::size_t>(k)] = 0;
  held_anyway_[static_cast<std::size_t>(k)] = true;
  return false;
}

// The stepper, after the least number of steps the run can take, known
// before it starts: a fixed step's count, or for Dormand-Prince the
// stability bound of an explicit method, h omega_max <= 3.5 (its region
// reaches about 3.3 on the imaginary axis), so that a model too stiff for
// max_steps fails at once instead of after hours.
void TransientModel::Run::MakeStepper() {
  const double f_retained = tm_.f_retained_;
  const bool rk4 = S_.integrator == SimulationSettings::Integrator::kRk4;
  if (rk4) {
    const double h = S_.rk4_step_s > 0 ? S_.rk4_step_s : 1.0 / (20.0 * f_retained);
    stepper_ = std::make_unique<Rk4Stepper>(h);
  } else {
    stepper_ = std::make_unique<DopriStepper>(1e-3 * S_.tolerance, S_.tolerance,
                                              0.05 / std::max(tm_.f_min_, 1e-6));
  }
  const double span = S_.t_end_s - S_.t_start_s;
  const double least =
      rk4 ? span / stepper_->Dt() : span * 2.0 * std::numbers::pi * f_retained / 3.5;
  if (least > static_cast<double>(S_.max_steps))
    throw NumericalError(fmt::format(
        "the run needs at least {:.3g} steps, more than simulation.max_steps = {}: {}; use a "
        "modal reduction (simulation.reduction), or a larger max_steps",
        least, S_.max_steps,
        rk4 ? fmt::format("the fixed step is {:.3g} s", stepper_->Dt())
            : fmt::format("the highest retained lumped mode, {:.4g} Hz, holds an explicit "
                          "integrator's step below 3.5 / omega = {:.3g} s",
                          f_retained, 3.5 / (2.0 * std::numbers::pi * f_retained))));
  stepper_->Initialize(y_, S_.t_start_s, 0.01 / std::max(f_retained, 1e-6));
}

// The recorded rates of loaded DOFs without inertia: their static
// correction moves with t, q and v, so the rate is the derivative of q_m
// along the motion, by second-order differences of the state expanded from
// y(t) by its Taylor terms (y'' of the coordinates is y' of the rates);
// forward ones at the start, where t - h is outside the run.
void TransientModel::Run::MasslessRates(double t, const State& ys, const Eigen::VectorXd& q,
                                        Eigen::VectorXd& v) {
  sys_(ys, y_dot_, t);
  const double h = 1e-3 / tm_.f_retained_;
  auto expand = [&](double dt, Eigen::VectorXd& qh) {
    y_h_ = ys;
    for (int k = 0; k < m_; ++k) {
      const auto i = static_cast<std::size_t>(k), j = static_cast<std::size_t>(m_ + k);
      y_h_[i] += dt * y_dot_[i] + 0.5 * dt * dt * y_dot_[j];
      y_h_[j] += dt * y_dot_[j];
    }
    Unpack(t + dt, y_h_, qh, v_h_);
  };
  expand(h, q_h_);
  if (t - h >= S_.t_start_s) {
    expand(-h, q_2h_);
    for (int k : tm_.massless_) v(k) = (q_h_(k) - q_2h_(k)) / (2.0 * h);
  } else {
    expand(2.0 * h, q_2h_);
    for (int k : tm_.massless_) v(k) = (-3.0 * q(k) + 4.0 * q_h_(k) - q_2h_(k)) / (2.0 * h);
  }
}

// Why the run must stop at this sample, if it must: a rotation past the
// small-deflection bound, or a stress past stop_stress_factor x yield.
std::optional<std::string> TransientModel::Run::StopReason(double t, const Eigen::VectorXd& q,
                                                           double sigma, double x,
                                                           int section) const {
  for (int i = 0; i < n_; ++i)
    if (std::fabs(q(n_ + i)) > S_.stop_rotation_rad)
      return fmt::format(
          "the sting diverged: theta_{} = {:.4g} deg at t = {:.6g} s passes the {:.4g} deg "
          "bound of the small-deflection model",
          i + 1, q(n_ + i) / kDeg, t, S_.stop_rotation_rad / kDeg);
  const Material& material = tm_.model_.section(section).material;
  if (sigma > S_.stop_stress_factor * material.yield_stress_Pa)
    return fmt::format(
        "the sting would have broken: the stress {:.4g} MPa at x = {:.4g} m, t = {:.6g} s, "
        "passes {:g} x the yield stress of {}",
        sigma / 1e6, x, t, S_.stop_stress_factor, material.name);
  return std::nullopt;
}

// One output sample; false when the run must stop (a non-finite state, a
// divergence or a broken sting).
bool TransientModel::Run::Record(double t, const State& ys) {
  Eigen::VectorXd& q = q_rec_;
  Eigen::VectorXd& v = v_rec_;
  Unpack(t, ys, q, v);
  if (tm_.massless_loaded_) MasslessRates(t, ys, q, v);
  if (!q.allFinite() || !v.allFinite()) {
    res_.diverged = true;
    res_.message = fmt::format("the state became non-finite at t = {:.6g} s", t);
    return false;
  }
  double plunge = 0.0;
  StressScan scan;
  tm_.ScanStress(w_, q, &scan);
  const double sigma = scan.max_stress, x = scan.max_x;
  const int section = scan.max_section;
  res_.t.push_back(t);
  res_.q.Push(q);
  res_.v.Push(v);
  res_.alpha_T1.push_back(tm_.AlphaT(0, t, q, v, &plunge));  // Eq. 43
  res_.alpha_plunge1.push_back(plunge);
  res_.z_nose.push_back(S_.nose_x_m ? q(0) - (*S_.nose_x_m - tm_.lumps_[0].x_m) * q(n_) : q(0));
  res_.root_moment.push_back(tm_.RootMoment(q));
  res_.max_stress.push_back(sigma);
  res_.max_stress_x.push_back(x);
  if (sigma > res_.peak_stress || res_.t.size() == 1) {
    res_.peak_stress = sigma;
    res_.peak_stress_time = t;
    res_.peak_stress_x = x;
    res_.peak_stress_section = section;
  }
  if (scan.min_margin < res_.min_margin) {
    res_.min_margin = scan.min_margin;
    res_.min_margin_time = t;
    res_.min_margin_x = scan.margin_x;
    res_.min_margin_section = scan.margin_section;
  }
  if (auto reason = StopReason(t, q, sigma, x, section)) {
    res_.diverged = true;
    res_.message = std::move(*reason);
    return false;
  }
  return true;
}

// The event function of DOF k at t in the last step (friction_events.h).
double TransientModel::Run::EventFunction(int k, double t) {
  stepper_->StateAt(t, ys_);
  Eigen::VectorXd q, v;
  Unpack(t, ys_, q, v);
  const int mode = modes_[static_cast<std::size_t>(k)];
  if (mode != 0) return mode * v(k);  // <= 0: the velocity reversed
  Eigen::VectorXd a, r;
  Accelerate(t, ys_, modes_, &a, &r);
  return tm_.FrictionCapacity(k, q) - std::fabs(r(k));  // < 0: breaks away
}

// The earliest friction event in (ta, tb]. All event functions at the
// step's end come from one evaluation; only the DOFs whose function fired
// are located.
FrictionEvent TransientModel::Run::NextEvent(double ta, double tb) {
  std::vector<int> candidates;
  if (any_friction_) {
    stepper_->StateAt(tb, ys_);
    Eigen::VectorXd q, v, a, r;
    Unpack(tb, ys_, q, v);
    bool any_stuck = false;
    for (int k = 0; k < N_; ++k)
      any_stuck = any_stuck || (tm_.HasFriction(k) && modes_[static_cast<std::size_t>(k)] == 0);
    if (any_stuck) Accelerate(tb, ys_, modes_, &a, &r);
    for (int k = 0; k < N_; ++k) {
      if (!tm_.HasFriction(k)) continue;
      const int mode = modes_[static_cast<std::size_t>(k)];
      if (mode == 0 && held_anyway_[static_cast<std::size_t>(k)]) continue;
      const double g = mode != 0 ? mode * v(k) : tm_.FrictionCapacity(k, q) - std::fabs(r(k));
      if (EventFired(mode, g)) candidates.push_back(k);
    }
  }
  return EarliestEvent(ta, tb, candidates, [&](int k, double t) {
    return EventFired(modes_[static_cast<std::size_t>(k)], EventFunction(k, t));
  });
}

// The switch of friction modes at event e (found in the step from ta) and
// the stepper's restart there.
void TransientModel::Run::ApplyEvent(const FrictionEvent& e, double ta) {
  const double te = e.t;
  ++res_.friction_events;
  consecutive_zero_ = te - ta <= 1e-14 * std::max(1.0, std::fabs(te)) ? consecutive_zero_ + 1 : 0;
  if (res_.friction_events > 1000000 || consecutive_zero_ > 1000)
    throw NumericalError(fmt::format(
        "friction events accumulate at t = {:.9g} s (stick-slip chatter); loosen the "
        "friction or the tolerance",
        te));
  stepper_->StateAt(te, ys_);
  const auto k = static_cast<std::size_t>(e.dof);
  if (modes_[k] != 0) {
    // The DOF stops: its velocity exactly 0. In a reduced model the modal
    // rates are projected on the null space of the rows of every DOF that
    // is now held (HeldRates), so that the DOFs held before stay held.
    if (red_) {
      std::vector<int> held = {e.dof};
      for (int j = 0; j < N_; ++j)
        if (j != e.dof && tm_.HasFriction(j) && modes_[static_cast<std::size_t>(j)] == 0)
          held.push_back(j);
      Eigen::MatrixXd Gt(static_cast<Eigen::Index>(held.size()), m_);
      for (std::size_t j = 0; j < held.size(); ++j)
        Gt.row(static_cast<Eigen::Index>(j)) = tm_.basis_.row(held[j]);
      Eigen::VectorXd rate(m_);
      for (int j = 0; j < m_; ++j) rate(j) = ys_[static_cast<std::size_t>(m_ + j)];
      rate = HeldRates(Gt, rate);
      for (int j = 0; j < m_; ++j) ys_[static_cast<std::size_t>(m_ + j)] = rate(j);
    } else {
      ys_[static_cast<std::size_t>(N_) + k] = 0.0;
    }
    SettleModes(te, ys_, {e.dof});
    std::fill(held_anyway_.begin(), held_anyway_.end(), false);
    if (modes_[k] != 0) CheckRelease(te, ys_, e.dof);
  } else {
    Eigen::VectorXd a, r;
    Accelerate(te, ys_, modes_, &a, &r);
    modes_[k] = SlipDirection(r(e.dof));
    if (CheckRelease(te, ys_, e.dof)) std::fill(held_anyway_.begin(), held_anyway_.end(), false);
  }
  stepper_->Initialize(ys_,
                       te, std::max(stepper_->Dt(), 1e-9 / std::max(tm_.f_retained_, 1.0)));
}

// The summaries of theta_1 and z_1 over the window, the peak stress's
// margin, the failure probability and the closing message.
void TransientModel::Run::Summarise() {
  res_.rhs_evaluations = rhs_;
  std::vector<double> th, z;
  for (std::size_t k = 0; k < res_.q.size(); ++k) {
    th.push_back(res_.q[k](n_));
    z.push_back(res_.q[k](0));
  }
  res_.settling_amplitude_rad = S_.settling_amplitude_rad.value_or(0.05 * kDeg);
  res_.theta_1 = SummariseSeries(res_.t, th, res_.window, res_.settling_amplitude_rad);
  // The z settling amplitude: the same fraction of z_1's mean as the theta
  // amplitude is of theta_1's, or 2 % of the mean.
  const SeriesSummary zs = SummariseSeries(res_.t, z, res_.window, 0.0);
  const double ratio = std::fabs(res_.theta_1.mean) > 0
                           ? res_.settling_amplitude_rad / std::fabs(res_.theta_1.mean)
                           : 0.02;
  const double z_amp = std::max(ratio * std::fabs(zs.mean), 1e-12);
  res_.z_1 = SummariseSeries(res_.t, z, res_.window, z_amp);
  res_.peak_stress_margin =
      tm_.model_.AllowableStress(res_.peak_stress_section) / res_.peak_stress - 1.0;
  res_.failure_probability = RunFailure(tm_.model_, tm_.lumps_, tm_.K_, res_.t, res_.q);
  if (!res_.diverged) res_.message = "completed";
}

void TransientModel::Run::Execute() {
  res_.n = n_;
  InitialState();
  InitialModes();
  MakeStepper();
  res_.window =
      S_.window_s.value_or(std::make_pair(0.5 * (S_.t_start_s + S_.t_end_s), S_.t_end_s));
  const double dt_out = 1.0 / S_.output_rate_Hz;
  const long samples =
      static_cast<long>(std::floor((S_.t_end_s - S_.t_start_s) / dt_out + 1e-9)) + 1;
  for (auto* v : {&res_.t, &res_.alpha_T1, &res_.alpha_plunge1, &res_.z_nose,
                  &res_.root_moment, &res_.max_stress, &res_.max_stress_x})
    v->reserve(static_cast<std::size_t>(samples));
  res_.q.Reserve(N_, samples);
  res_.v.Reserve(N_, samples);
  bool running = Record(S_.t_start_s, y_);
  long next = 1;
  ys_.resize(y_.size());
  while (running && next < samples) {
    // Ctrl-C in `sting simulate` from Python (an InterruptibleScope on this
    // thread): the run stops within 256 steps instead of finishing.
    if ((res_.steps & 255) == 0) {
      if (InterruptedHere()) throw InterruptedError();
      // `sting simulate --progress` (progress.h): simulated time and steps.
      if (ProgressWanted())
        ReportProgress("simulate", [&] {
          return fmt::format("t = {:.4g} of {:.4g} s, {} steps", res_.t.back(), S_.t_end_s, res_.steps);
        });
    }
    if (res_.steps >= S_.max_steps)
      throw NumericalError(fmt::format(
          "{} steps (simulation.max_steps) reach only t = {:.6g} s of the run to {:.6g} s: the "
          "model is too stiff for its steps (high lumped frequencies or a large damping); use a "
          "modal reduction (simulation.reduction), a smaller damping, or a larger max_steps",
          S_.max_steps, res_.t.back(), S_.t_end_s));
    const auto [ta, tb] = stepper_->Step(sys_);
    ++res_.steps;
    const FrictionEvent event = NextEvent(ta, tb);
    // Outputs up to the event (or the step's end).
    const double te = event.t;
    while (running && next < samples) {
      const double to = S_.t_start_s + static_cast<double>(next) * dt_out;
      if (to > te + 1e-12 * std::max(1.0, std::fabs(te))) break;
      stepper_->StateAt(std::min(to, te), ys_);
      running = Record(to, ys_);
      ++next;
    }
    if (!running) break;
    if (event.dof >= 0) ApplyEvent(event, ta);
  }
  Summarise();
}

void TransientModel::Simulate(TransientResult* out) const {
  if (massless_refusal_)
    throw InputError(problem_.file, massless_refusal_->first, massless_refusal_->second);
  out->Reset();
  Run(*this, out).Execute();
}

}  // namespace sting

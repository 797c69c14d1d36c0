#include "sting/identify/identify.h"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <functional>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <numeric>
#include <stdexcept>

#include "sting/beam/beam_model.h"
#include "sting/beam/lumping.h"
#include "sting/beam/modes.h"
#include "sting/beam/statics.h"
#include "sting/core/constants.h"
#include "sting/core/errors.h"
#include "sting/core/progress.h"
#include "sting/core/hermite.h"
#include "sting/core/parallel.h"
#include "sting/core/random.h"
#include "sting/dynamics/transient.h"
#include "sting/optimize/nlopt_solve.h"
#include "sting/optimize/optimizer.h"

namespace sting {
namespace {

double ToValue(const IdentifyParameter& p, double u) {
  u = std::clamp(u, 0.0, 1.0);
  if (p.log_scale) return std::exp(std::log(p.lower) + u * (std::log(p.upper) - std::log(p.lower)));
  return p.lower + u * (p.upper - p.lower);
}

double ToU(const IdentifyParameter& p, double value) {
  value = std::clamp(value, p.lower, p.upper);
  if (p.log_scale) return (std::log(value) - std::log(p.lower)) / (std::log(p.upper) - std::log(p.lower));
  return (value - p.lower) / (p.upper - p.lower);
}

// dp/du at u.
double Jacobian(const IdentifyParameter& p, double u) {
  if (p.log_scale) return ToValue(p, u) * (std::log(p.upper) - std::log(p.lower));
  return p.upper - p.lower;
}

void SetPerLump(PerLump* field, const std::vector<int>& which, double value, int lumps) {
  if (which.empty()) {
    field->values = {value};
    return;
  }
  if (field->values.size() != static_cast<std::size_t>(lumps))
    field->values.assign(static_cast<std::size_t>(lumps), field->values.empty() ? 0.0 : field->values.front());
  for (int lump : which) field->values[static_cast<std::size_t>(lump)] = value;
}

double Mean(const std::vector<double>& x) {
  return std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(x.size());
}

// Everything one residual evaluation needs; one per thread.
class ResidualModel {
 public:
  ResidualModel(const Problem& problem, bool traces, bool statics)
      : base_(problem), s_(*problem.identify), traces_(traces), statics_(statics) {
    lumps_ = static_cast<int>(BuildLumps(base_, BeamModel(base_)).size());
    for (const IdentifyRun& run : s_.runs) {
      Problem p = base_;
      if (p.aerodynamics) {
        Aerodynamics& a = *p.aerodynamics;
        if (run.q) a.flow.q = *run.q;
        if (run.V) a.flow.V = *run.V;
        if (run.alpha_p) a.flow.alpha_p = *run.alpha_p;
        if (run.x_o) a.flow.x_o = *run.x_o;
        if (run.z_o) a.flow.z_o = *run.z_o;
        if (run.measured_normal) a.measured_normal = *run.measured_normal;
        if (run.measured_moment) a.measured_moment = *run.measured_moment;
      }
      SimulationSettings& set = *p.simulation;
      set.t_end_s = run.t_end_s;
      set.window_s = std::make_pair(std::max(run.window.first, set.t_start_s),
                                    std::min(run.window.second, set.t_end_s));
      runs_.push_back(std::move(p));
    }
    // The reader has set every scale (given, or the measured deviation).
    for (const IdentifyRun& run : s_.runs)
      for (const TraceSignal& sig : run.signals) scales_.push_back(sig.scale);
    rows_ = Rows();
  }

  int lumps() const { return lumps_; }
  int rows() const { return rows_; }
  const std::vector<double>& scales() const { return scales_; }

  int Rows() const {
    int n = 0;
    if (traces_)
      for (const IdentifyRun& run : s_.runs)
        for (const TraceSignal& sig : run.signals) n += static_cast<int>(sig.t.size());
    if (statics_) {
      for (const CalibrationPoint& c : s_.calibration)
        n += (c.deflection_m ? 1 : 0) + (c.rotation_rad ? 1 : 0);
      n += static_cast<int>(s_.frequencies.size());
    }
    return n;
  }

  // False (with the reason) when a simulation failed or diverged.
  bool Evaluate(const std::vector<double>& values, Eigen::VectorXd* r, IdentifyResult* details,
                double* max_force = nullptr, double* max_moment = nullptr) {
    r->resize(rows_);
    int row = 0;
    std::size_t signal_index = 0;
    if (details) details->signals.clear();
    if (traces_)
      for (std::size_t k = 0; k < s_.runs.size(); ++k)
        if (!EvaluateRun(k, values, r, row, signal_index, details, max_force, max_moment)) return false;
    if (statics_ && (!s_.calibration.empty() || !s_.frequencies.empty())) EvaluateStatics(values, r, row, details);
    if (!r->allFinite()) {
      error_ = "the residual is not finite";
      return false;
    }
    return true;
  }

  const std::string& error() const { return error_; }

 private:
  // The value of parameter kind `kind` that belongs to run k (and signal
  // si), or 0 when none is fitted.
  double RunValue(const std::vector<double>& values, IdentifyKind kind, std::size_t k, int si = -1) const {
    double value = 0.0;
    for (std::size_t j = 0; j < s_.parameters.size(); ++j)
      if (s_.parameters[j].kind == kind && s_.parameters[j].run == static_cast<int>(k) &&
          (si < 0 || s_.parameters[j].signal == si))
        value = values[j];
    return value;
  }

  // Simulates run k and writes its residual rows from `row` on.
  bool EvaluateRun(std::size_t k, const std::vector<double>& values, Eigen::VectorXd* r, int& row,
                   std::size_t& signal_index, IdentifyResult* details, double* max_force, double* max_moment) {
    const IdentifyRun& run = s_.runs[k];
    Problem p = runs_[k];
    ApplyIdentified(s_, values, lumps_, &p);
    const double shift = RunValue(values, IdentifyKind::kTimeShift, k);
    try {
      const BeamModel model(p);
      const TransientModel system(p, model, *p.simulation);
      system.Simulate(&result_);
      if (result_.diverged) {
        error_ = fmt::format("{}: {}", run.name, result_.message);
        return false;
      }
      if (max_force || max_moment) {
        const int n = system.lumps();
        for (std::size_t o = 0; o < result_.q.size(); ++o) {
          const Eigen::VectorXd kq = system.K() * result_.q[o];  // Eq. 8: the elastic forces
          for (int i = 0; i < n; ++i) {
            if (max_force) *max_force = std::max(*max_force, std::fabs(kq(i)));
            if (max_moment) *max_moment = std::max(*max_moment, std::fabs(kq(n + i)));
          }
        }
      }
      const double d = p.simulation->nose_x_m ? *p.simulation->nose_x_m - system.lump_list()[0].x_m : 0.0;
      for (std::size_t si = 0; si < run.signals.size(); ++si, ++signal_index) {
        const double offset = RunValue(values, IdentifyKind::kOffset, k, static_cast<int>(si));
        if (!FitSignal(k, si, system.lumps(), d, shift, offset, scales_[signal_index], r, row, details))
          return false;
      }
    } catch (const NumericalError& e) {
      error_ = fmt::format("{}: {}", run.name, e.what());
      return false;
    }
    return true;
  }

  // One signal's residuals: the prediction between outputs is the cubic
  // Hermite interpolant of the recorded values and rates, at the trace's
  // time plus the run's shift, plus the signal's offset; `d` is the nose's
  // distance ahead of the first lump.
  bool FitSignal(std::size_t k, std::size_t si, int n, double d, double shift, double offset, double scale,
                 Eigen::VectorXd* r, int& row, IdentifyResult* details) {
    const IdentifyRun& run = s_.runs[k];
    const TraceSignal& sig = run.signals[si];
    auto y = [&](std::size_t o, double* rate) {
      const auto q = result_.q[o];
      const auto v = result_.v[o];
      switch (sig.quantity) {
        case TraceQuantity::kTheta1: *rate = v(n); return q(n);
        case TraceQuantity::kZ1: *rate = v(0); return q(0);
        case TraceQuantity::kZNose: *rate = v(0) - d * v(n); return q(0) - d * q(n);
      }
      return 0.0;
    };
    SignalFit fit;
    fit.run = static_cast<int>(k);
    fit.signal = static_cast<int>(si);
    fit.quantity = sig.quantity;
    fit.scale = scale;
    const std::vector<double>& T = result_.t;
    std::size_t o = 0;
    double ss = 0.0;
    for (std::size_t j = 0; j < sig.t.size(); ++j) {
      const double tm = sig.t[j] + shift;
      while (o + 2 < T.size() && T[o + 1] < tm) ++o;
      if (T.size() < 2 || tm < T.front() - 1e-12 || tm > T.back() + 1e-9) {
        error_ = fmt::format("{}: the simulation ended at {} s, before the trace's {} s", run.name,
                             T.empty() ? 0.0 : T.back(), tm);
        return false;
      }
      double v0 = 0, v1 = 0;
      const double y0 = y(o, &v0), y1 = y(o + 1, &v1);
      const double h = T[o + 1] - T[o];
      const double pred = HermiteWeights(std::clamp((tm - T[o]) / h, 0.0, 1.0), h)(y0, v0, y1, v1) + offset;
      const double e = pred - sig.value[j];
      ss += e * e;
      (*r)(row++) = sig.weight * e / fit.scale;
      if (details) {
        fit.t.push_back(sig.t[j]);
        fit.measured.push_back(sig.value[j]);
        fit.fitted.push_back(pred);
      }
    }
    if (details) {
      fit.residual_rms = std::sqrt(ss / static_cast<double>(sig.t.size()));
      fit.measured_mean = Mean(fit.measured);
      fit.fitted_mean = Mean(fit.fitted);
      fit.measured_amplitude = OscillationAmplitude(fit.t, fit.measured);
      fit.fitted_amplitude = OscillationAmplitude(fit.t, fit.fitted);
      details->signals.push_back(std::move(fit));
    }
    return true;
  }

  // The calibration points' and frequencies' residual rows.
  void EvaluateStatics(const std::vector<double>& values, Eigen::VectorXd* r, int& row, IdentifyResult* details) {
    Problem p = base_;
    ApplyIdentified(s_, values, lumps_, &p);
    const BeamModel model(p);
    if (details) details->calibration.clear();
    for (const CalibrationPoint& c : s_.calibration) {
      Loads loads;
      if (c.fz_N != 0.0) loads.forces.push_back({c.x_m, c.fz_N});
      if (c.my_Nm != 0.0) loads.moments.push_back({c.x_m, c.my_Nm});
      const StaticResult st = SolveStatic(model, loads, {c.x_m});
      const StationResult* at = &st.stations.front();
      for (const StationResult& sr : st.stations)
        if (std::fabs(sr.x_m - c.x_m) < std::fabs(at->x_m - c.x_m)) at = &sr;
      CalibrationFit fit;
      if (c.deflection_m) {
        (*r)(row++) = c.weight * (at->deflection_m - *c.deflection_m) / (c.tolerance * std::fabs(*c.deflection_m));
        fit.deflection_measured = *c.deflection_m;
        fit.deflection_fitted = at->deflection_m;
      }
      if (c.rotation_rad) {
        (*r)(row++) = c.weight * (at->rotation_rad - *c.rotation_rad) / (c.tolerance * std::fabs(*c.rotation_rad));
        fit.rotation_measured = *c.rotation_rad;
        fit.rotation_fitted = at->rotation_rad;
      }
      if (details) details->calibration.push_back(fit);
    }
    if (s_.frequencies.empty()) return;
    int count = 0;
    for (const MeasuredFrequency& f : s_.frequencies) count = std::max(count, f.mode);
    const ModalResult modes = LumpedModes(p, model, count);
    if (details) details->frequencies.clear();
    for (const MeasuredFrequency& f : s_.frequencies) {
      const double fh = modes.frequencies_Hz.at(static_cast<std::size_t>(f.mode - 1));
      (*r)(row++) = f.weight * (fh - f.hz) / (f.tolerance * f.hz);
      if (details) details->frequencies.push_back({f.mode, f.hz, fh});
    }
  }

  const Problem& base_;
  const IdentifySettings& s_;
  bool traces_, statics_;
  int lumps_ = 0, rows_ = 0;
  std::vector<Problem> runs_;
  std::vector<double> scales_;
  TransientResult result_;
  std::string error_;
};

// One stage: the `free` parameters fitted, the others held at `values`.
struct StageOutcome {
  std::vector<double> values;
  double objective = kNaN;
  SolveTermination end;  // NLopt's status; the simulation's error where none could be evaluated
  long evaluations = 0;
};

// The best point of a solve: NLopt ends where it ends, and a diverging or
// failed simulation on the way is worse than anything seen.
struct BestPoint {
  std::vector<double> values;
  double objective = std::numeric_limits<double>::infinity();
  double worst = 0.0;
  long evaluations = 0;
};

// `label` names the start in the progress line (`sting identify --progress`).
StageOutcome FitFrom(ResidualModel* model, const IdentifySettings& s, const std::vector<int>& free,
                     const std::vector<double>& values, const std::vector<double>& u0,
                     const std::function<std::string()>& label) {
  const std::size_t n = free.size();
  std::vector<double> trial = values;
  Eigen::VectorXd r;
  BestPoint best;
  NloptProblem problem;
  problem.algorithm = s.algorithm;
  problem.dimension = static_cast<unsigned>(n);
  problem.objective = [&](const double* u, double*) {
    for (std::size_t i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(free[i]);
      trial[k] = ToValue(s.parameters[k], u[i]);
    }
    ++best.evaluations;
    if (!model->Evaluate(trial, &r, nullptr)) return best.worst > 0 ? 10.0 * best.worst : 1e30;
    const double f = r.squaredNorm();
    best.worst = std::max(best.worst, f);
    if (f < best.objective) {
      best.objective = f;
      best.values = trial;
    }
    if (ProgressWanted())
      ReportProgress("identify", [&] {
        return fmt::format("{}: evaluation {}, residual sum of squares {:.6g} (best {:.6g})", label(),
                           best.evaluations, f, best.objective);
      });
    return f;
  };
  problem.stop_on_interrupt = true;
  problem.xtol_rel = s.tolerance;
  problem.xtol_abs.assign(n, 0.1 * s.tolerance);
  problem.ftol_rel = 1e-14;
  problem.max_evaluations = s.max_evaluations;
  problem.initial_step.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    problem.initial_step[i] = std::min(0.1, std::max(0.02, 0.5 * std::max(u0[i], 1.0 - u0[i]) * 0.2));
  std::vector<double> u = u0;
  StageOutcome out;
  out.end = SolveNlopt(problem, u);
  out.evaluations = best.evaluations;
  if (best.values.empty()) {
    out.end.converged = false;
    if (out.end.error.empty()) out.end.error = model->error();
    return out;
  }
  out.values = best.values;
  out.objective = best.objective;
  return out;
}

// `starts` solves of the free parameters, in threads; the best wins.
StageOutcome FitStage(const Problem& problem, const IdentifySettings& s, const std::vector<int>& free,
                      const std::vector<double>& values, bool traces, bool statics, int starts,
                      long* evaluations) {
  const std::size_t m = free.size();
  std::vector<std::vector<double>> u0(static_cast<std::size_t>(starts), std::vector<double>(m));
  for (std::size_t i = 0; i < m; ++i)
    u0[0][i] = ToU(s.parameters[static_cast<std::size_t>(free[i])], values[static_cast<std::size_t>(free[i])]);
  if (starts > 1) {  // the other starts: a Latin hypercube in the scaled box
    Random random(s.seed);
    const auto points = LatinHypercube(static_cast<std::size_t>(starts - 1), m, &random);
    for (std::size_t j = 0; j < points.size(); ++j) u0[j + 1] = points[j];
  }
  std::vector<StageOutcome> outcomes(static_cast<std::size_t>(starts));
  std::atomic<int> finished{0};
  RunParallel(outcomes.size(), s.threads, [&](std::size_t j) {
    ResidualModel model(problem, traces, statics);
    outcomes[j] = FitFrom(&model, s, free, values, u0[j], [&, j] {
      return fmt::format("start {} of {} ({} finished)", j + 1, starts, finished.load());
    });
    ++finished;
  });
  std::size_t best = outcomes.size();
  for (std::size_t j = 0; j < outcomes.size(); ++j) {
    *evaluations += outcomes[j].evaluations;
    if (outcomes[j].values.empty()) continue;
    if (best == outcomes.size() || outcomes[j].objective < outcomes[best].objective) best = j;
  }
  if (best == outcomes.size()) {
    if (InterruptRequested()) throw InterruptedError();
    std::string why;
    for (const auto& o : outcomes)
      if (!o.end.error.empty()) why = o.end.error;
    throw NumericalError(fmt::format("no start of the fit could be evaluated: {}", why));
  }
  return outcomes[best];
}

ParameterEstimate Estimate(const IdentifyParameter& p, double value, double start) {
  ParameterEstimate e;
  e.name = p.name;
  e.kind = p.kind;
  e.value = value;
  e.start = start;
  e.lower = p.lower;
  e.upper = p.upper;
  const double tol = 1e-6 * (p.upper - p.lower);
  e.at_bound = value <= p.lower + tol || value >= p.upper - tol;
  return e;
}

// Gauss-Newton covariance and the identifiability warnings at `values`.
// The residual's sensitivity to each parameter: central differences of
// step 1e-3 in the search variable u (one-sided at a bound), divided by
// dp/du. A column whose simulation failed is zero, with its reason in
// `errors`.
Eigen::MatrixXd ResidualJacobian(const Problem& problem, const IdentifySettings& s,
                                 const std::vector<double>& values, Eigen::Index N,
                                 std::vector<std::string>& errors) {
  const std::size_t P = s.parameters.size();
  std::vector<Eigen::VectorXd> columns(P);
  errors.assign(P, "");
  RunParallel(P, s.threads, [&](std::size_t k) {
    ResidualModel m(problem, true, true);
    const IdentifyParameter& p = s.parameters[k];
    const double u = ToU(p, values[k]);
    const double h = 1e-3;
    const double up = std::min(1.0, u + h), dn = std::max(0.0, u - h);
    std::vector<double> v = values;
    Eigen::VectorXd rp, rm;
    v[k] = ToValue(p, up);
    const bool okp = m.Evaluate(v, &rp, nullptr);
    v[k] = ToValue(p, dn);
    const bool okm = m.Evaluate(v, &rm, nullptr);
    if (!okp || !okm) {
      errors[k] = m.error();
      columns[k] = Eigen::VectorXd::Zero(N);
      return;
    }
    // d r / d p = (d r / d u) / (d p / d u).
    columns[k] = (rp - rm) / ((up - dn) * Jacobian(p, u));
  });
  Eigen::MatrixXd J(N, static_cast<Eigen::Index>(P));
  for (std::size_t k = 0; k < P; ++k) J.col(static_cast<Eigen::Index>(k)) = columns[k];
  return J;
}

// The parameters that do not act: a failed column (said already) or an
// effect below 1e-9 of the largest (said here).
std::vector<bool> DeadParameters(const Eigen::VectorXd& norms, const IdentifySettings& s,
                                 const std::vector<double>& values, const std::vector<std::string>& errors,
                                 IdentifyResult* result) {
  const std::size_t P = s.parameters.size();
  auto effect = [&](std::size_t k) {
    return norms(static_cast<Eigen::Index>(k)) * Jacobian(s.parameters[k], ToU(s.parameters[k], values[k]));
  };
  double largest_effect = 0.0;
  for (std::size_t k = 0; k < P; ++k) largest_effect = std::max(largest_effect, effect(k));
  std::vector<bool> dead(P, false);
  for (std::size_t k = 0; k < P; ++k) {
    if (!errors[k].empty()) {
      dead[k] = true;
    } else if (!(effect(k) > 1e-9 * largest_effect) || effect(k) == 0.0) {
      dead[k] = true;
      result->warnings.push_back(fmt::format(
          "{} has no measurable effect on the data: it is not identifiable from them", s.parameters[k].name));
    }
  }
  return dead;
}

// The condition number of the normal matrix restricted to the parameters
// that act (a dead one is said apart); infinite when none acts.
double LiveCondition(const Eigen::MatrixXd& A, const std::vector<bool>& dead) {
  std::vector<Eigen::Index> live;
  for (std::size_t k = 0; k < dead.size(); ++k)
    if (!dead[k]) live.push_back(static_cast<Eigen::Index>(k));
  if (live.empty()) return std::numeric_limits<double>::infinity();
  Eigen::MatrixXd Al(static_cast<Eigen::Index>(live.size()), static_cast<Eigen::Index>(live.size()));
  for (std::size_t a = 0; a < live.size(); ++a)
    for (std::size_t b = 0; b < live.size(); ++b)
      Al(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) = A(live[a], live[b]);
  const Eigen::VectorXd l = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Al, Eigen::EigenvaluesOnly).eigenvalues();
  return l.minCoeff() > 0.0 ? l.maxCoeff() / l.minCoeff() : std::numeric_limits<double>::infinity();
}

// Standard errors and correlations from the covariance s2 (Js^T Js)^+ of
// the unit-norm columns Js, by the pseudo-inverse: a parameter with a share
// in a singular direction has no finite variance (reported as NaN).
void SetCovariance(const Eigen::MatrixXd& A, const Eigen::VectorXd& norms, const std::vector<bool>& dead,
                   double s2, IdentifyResult* result) {
  const auto P = static_cast<std::size_t>(A.rows());
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(A);
  const double lmax = eig.eigenvalues().maxCoeff();
  Eigen::MatrixXd cov_scaled = Eigen::MatrixXd::Zero(A.rows(), A.rows());
  std::vector<bool> unbounded(P, false);
  for (Eigen::Index i = 0; i < eig.eigenvalues().size(); ++i) {
    const double l = eig.eigenvalues()(i);
    if (l > 1e-12 * lmax) {
      cov_scaled += eig.eigenvectors().col(i) * eig.eigenvectors().col(i).transpose() / l;
    } else {
      for (std::size_t k = 0; k < P; ++k)
        if (std::fabs(eig.eigenvectors()(static_cast<Eigen::Index>(k), i)) > 1e-6) unbounded[k] = true;
    }
  }
  result->correlation = Eigen::MatrixXd::Identity(A.rows(), A.rows());
  for (std::size_t k = 0; k < P; ++k) {
    const auto c = static_cast<Eigen::Index>(k);
    ParameterEstimate& e = result->parameters[k];
    if (dead[k] || unbounded[k]) {
      e.standard_error = e.uncertainty = kNaN;
    } else {
      e.standard_error = std::sqrt(s2 * cov_scaled(c, c)) / norms(c);
      e.uncertainty = 1.96 * e.standard_error;
    }
    for (std::size_t l = 0; l < P; ++l) {
      const auto d = static_cast<Eigen::Index>(l);
      if (k != l && cov_scaled(c, c) > 0 && cov_scaled(d, d) > 0)
        result->correlation(c, d) = cov_scaled(c, d) / std::sqrt(cov_scaled(c, c) * cov_scaled(d, d));
    }
  }
}

// What an engineer should know of the estimates: trade-offs, a
// near-singular fit, poorly determined values, values on a bound.
void UncertaintyWarnings(const IdentifySettings& s, IdentifyResult* result) {
  const std::size_t P = s.parameters.size();
  for (std::size_t k = 0; k < P; ++k)
    for (std::size_t l = k + 1; l < P; ++l) {
      const double rho = result->correlation(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(l));
      if (std::fabs(rho) > 0.95)
        result->warnings.push_back(fmt::format(
            "{} and {} trade off (correlation {:+.3f}): the data fix a combination of the two, "
            "not each",
            s.parameters[k].name, s.parameters[l].name, rho));
    }
  if (result->condition > 1e8)
    result->warnings.push_back(fmt::format(
        "the fit is near-singular (condition number {:.3g} of the scaled normal matrix): some "
        "parameters are not identifiable from these data",
        result->condition));
  for (const ParameterEstimate& e : result->parameters) {
    if (std::isfinite(e.uncertainty) && e.uncertainty > std::fabs(e.value))
      result->warnings.push_back(fmt::format("{} is poorly determined: its 95 % uncertainty exceeds "
                                             "its value",
                                             e.name));
    if (e.at_bound) result->warnings.push_back(fmt::format("{} ends on a bound of its range", e.name));
  }
}

void Uncertainty(const Problem& problem, const IdentifySettings& s, const std::vector<double>& values,
                 IdentifyResult* result) {
  ResidualModel model(problem, true, true);
  const std::size_t P = s.parameters.size();
  Eigen::VectorXd r0;
  if (!model.Evaluate(values, &r0, result)) throw NumericalError(fmt::format("the fitted parameters "
                                                                             "fail: {}", model.error()));
  const auto N = r0.size();
  std::vector<std::string> errors;
  const Eigen::MatrixXd J = ResidualJacobian(problem, s, values, N, errors);
  result->evaluations += 2 * static_cast<long>(P) + 1;
  for (std::size_t k = 0; k < P; ++k)
    if (!errors[k].empty())
      result->warnings.push_back(fmt::format("the sensitivity to {} could not be computed: {}",
                                             s.parameters[k].name, errors[k]));
  const double S = r0.squaredNorm();
  const double dof = static_cast<double>(N) - static_cast<double>(P);
  const double s2 = S / dof;
  // Scale columns to unit norm for the conditioning (the units differ).
  Eigen::VectorXd norms(static_cast<Eigen::Index>(P));
  for (std::size_t k = 0; k < P; ++k) norms(static_cast<Eigen::Index>(k)) = J.col(static_cast<Eigen::Index>(k)).norm();
  const std::vector<bool> dead = DeadParameters(norms, s, values, errors, result);
  Eigen::MatrixXd Js = J;
  for (std::size_t k = 0; k < P; ++k) {
    const auto c = static_cast<Eigen::Index>(k);
    Js.col(c) = dead[k] ? Eigen::VectorXd::Zero(N) : Eigen::VectorXd(J.col(c) / norms(c));
  }
  const Eigen::MatrixXd A = Js.transpose() * Js;
  result->condition = LiveCondition(A, dead);
  SetCovariance(A, norms, dead, s2, result);
  UncertaintyWarnings(s, result);
  result->objective = S;
  result->rows = static_cast<int>(N);
  result->residual_rms = std::sqrt(S / static_cast<double>(N));
}

// The damping parameters of a law, with ranges: the main fit's where it
// fitted the same kind for every lump, else the defaults.
std::vector<IdentifyParameter> LawParameters(DampingLaw law, const IdentifySettings& s,
                                             double max_force, double max_moment) {
  auto make = [&](IdentifyKind kind, double lo, double hi) {
    IdentifyParameter p;
    p.kind = kind;
    p.name = ToString(kind);
    p.lower = lo;
    p.upper = hi;
    for (const IdentifyParameter& q : s.parameters)
      if (q.kind == kind && q.lumps.empty()) {
        p.lower = q.lower;
        p.upper = q.upper;
        p.name = q.name;
      }
    return p;
  };
  switch (law) {
    case DampingLaw::kCoulombLike:
      return {make(IdentifyKind::kFcof, 0.0, 0.5), make(IdentifyKind::kFcom, 0.0, 0.5)};
    case DampingLaw::kCoulomb:
      return {make(IdentifyKind::kCoulombForce, 0.0, std::max(max_force, 1e-6)),
              make(IdentifyKind::kCoulombMoment, 0.0, std::max(max_moment, 1e-6))};
    case DampingLaw::kViscous:
      return {make(IdentifyKind::kViscousRatio, 0.0, 0.3)};
  }
  return {};
}

// Whether the main fit fitted exactly this law (its parameters for every
// lump, and no other damping in the problem).
bool MainFitIsLaw(DampingLaw law, const IdentifySettings& s, const Problem& problem) {
  std::vector<IdentifyKind> want;
  for (const IdentifyParameter& p : LawParameters(law, s, 1.0, 1.0)) want.push_back(p.kind);
  std::vector<IdentifyKind> have;
  for (const IdentifyParameter& p : s.parameters)
    if (IsDamping(p.kind)) {
      if (!p.lumps.empty()) return false;
      have.push_back(p.kind);
    }
  std::sort(want.begin(), want.end());
  std::sort(have.begin(), have.end());
  if (want != have) return false;
  const DampingSettings& d = problem.simulation->damping;
  auto other = [&](IdentifyKind kind, bool active) {
    return active && std::find(want.begin(), want.end(), kind) == want.end();
  };
  return !(other(IdentifyKind::kFcof, d.fcof.Any()) || other(IdentifyKind::kFcom, d.fcom.Any()) ||
           other(IdentifyKind::kCoulombForce, d.coulomb_force.Any()) ||
           other(IdentifyKind::kCoulombMoment, d.coulomb_moment.Any()) ||
           other(IdentifyKind::kViscousRatio,
                 std::any_of(d.modal_ratios.begin(), d.modal_ratios.end(), [](double z) { return z != 0.0; })) ||
           d.rayleigh_mass != 0.0 || d.rayleigh_stiffness != 0.0);
}

}  // namespace

void ApplyIdentified(const IdentifySettings& s, const std::vector<double>& values, int lumps,
                     Problem* p) {
  // The stiffness scale first, so that a fitted joint spring is the spring
  // used whatever the order of the parameters.
  for (std::size_t k = 0; k < s.parameters.size(); ++k)
    if (s.parameters[k].kind == IdentifyKind::kStiffnessScale) {
      for (Section& sec : p->sections) sec.material.youngs_modulus_Pa *= values[k];
      for (Joint& j : p->joints) {
        if (std::isfinite(j.k_theta_Nm_per_rad)) j.k_theta_Nm_per_rad *= values[k];
        if (std::isfinite(j.k_z_N_per_m)) j.k_z_N_per_m *= values[k];
      }
    }
  for (std::size_t k = 0; k < s.parameters.size(); ++k) {
    const IdentifyParameter& q = s.parameters[k];
    const double v = values[k];
    DampingSettings* d = p->simulation ? &p->simulation->damping : nullptr;
    switch (q.kind) {
      case IdentifyKind::kFcof: if (d) SetPerLump(&d->fcof, q.lumps, v, lumps); break;
      case IdentifyKind::kFcom: if (d) SetPerLump(&d->fcom, q.lumps, v, lumps); break;
      case IdentifyKind::kCoulombForce: if (d) SetPerLump(&d->coulomb_force, q.lumps, v, lumps); break;
      case IdentifyKind::kCoulombMoment: if (d) SetPerLump(&d->coulomb_moment, q.lumps, v, lumps); break;
      case IdentifyKind::kViscousRatio: if (d) d->modal_ratios = {v}; break;
      case IdentifyKind::kRayleighMass: if (d) d->rayleigh_mass = v; break;
      case IdentifyKind::kRayleighStiffness: if (d) d->rayleigh_stiffness = v; break;
      case IdentifyKind::kStiffnessScale:  // above
        break;
      case IdentifyKind::kJointKTheta: p->joints[static_cast<std::size_t>(q.joint)].k_theta_Nm_per_rad = v; break;
      case IdentifyKind::kJointKz: p->joints[static_cast<std::size_t>(q.joint)].k_z_N_per_m = v; break;
      case IdentifyKind::kTimeShift:
      case IdentifyKind::kOffset:
        break;
    }
  }
}

bool IdentifyResiduals(const Problem& problem, const std::vector<double>& values,
                       Eigen::VectorXd* residuals, IdentifyResult* details) {
  if (!problem.identify || values.size() != problem.identify->parameters.size())
    throw std::invalid_argument("IdentifyResiduals: the problem's identify block and one value per parameter");
  ResidualModel model(problem, true, true);
  return model.Evaluate(values, residuals, details);
}

namespace {

// The starting values: given, else the problem's own, clamped to the range.
std::vector<double> StartingValues(const Problem& problem, const IdentifySettings& s) {
  std::vector<double> values(s.parameters.size());
  const DampingSettings* d = problem.simulation ? &problem.simulation->damping : nullptr;
  for (std::size_t k = 0; k < s.parameters.size(); ++k) {
    const IdentifyParameter& p = s.parameters[k];
    double v = 0.5 * (p.lower + p.upper);
    if (p.log_scale) v = std::sqrt(p.lower * p.upper);
    auto lump_value = [&](const PerLump& f) {
      if (f.values.empty()) return 0.0;
      return f.values.size() == 1 || p.lumps.empty() ? f.values.front()
                                                     : f.values.at(static_cast<std::size_t>(p.lumps.front()));
    };
    switch (p.kind) {
      case IdentifyKind::kFcof: if (d) v = lump_value(d->fcof); break;
      case IdentifyKind::kFcom: if (d) v = lump_value(d->fcom); break;
      case IdentifyKind::kCoulombForce: if (d) v = lump_value(d->coulomb_force); break;
      case IdentifyKind::kCoulombMoment: if (d) v = lump_value(d->coulomb_moment); break;
      case IdentifyKind::kViscousRatio: if (d) v = d->modal_ratios.empty() ? 0.0 : d->modal_ratios.front(); break;
      case IdentifyKind::kRayleighMass: if (d) v = d->rayleigh_mass; break;
      case IdentifyKind::kRayleighStiffness: if (d) v = d->rayleigh_stiffness; break;
      case IdentifyKind::kStiffnessScale: v = 1.0; break;
      case IdentifyKind::kJointKTheta: v = problem.joints[static_cast<std::size_t>(p.joint)].k_theta_Nm_per_rad; break;
      case IdentifyKind::kJointKz: v = problem.joints[static_cast<std::size_t>(p.joint)].k_z_N_per_m; break;
      case IdentifyKind::kTimeShift:
      case IdentifyKind::kOffset: v = 0.0; break;
    }
    if (!std::isfinite(v)) v = p.upper;
    values[k] = std::clamp(p.start.value_or(v), p.lower, p.upper);
  }
  return values;
}

// The main fit: all parameters to all data, or staged (stiffness to the
// calibration and frequencies, then the rest to the runs).
StageOutcome MainFit(const Problem& problem, const IdentifySettings& s, std::vector<double>& values,
                     IdentifyResult& result) {
  const std::size_t P = s.parameters.size();
  std::vector<int> stiffness, rest, all(P);
  std::iota(all.begin(), all.end(), 0);
  for (std::size_t k = 0; k < P; ++k) (IsStiffness(s.parameters[k].kind) ? stiffness : rest).push_back(static_cast<int>(k));
  StageOutcome last;
  if (s.staged) {
    last = FitStage(problem, s, stiffness, values, false, true, s.starts, &result.evaluations);
    result.stages.push_back(fmt::format("stiffness to the calibration and frequencies: {}", last.end.status));
    values = last.values;
    if (!rest.empty() && !InterruptRequested()) {
      last = FitStage(problem, s, rest, values, true, true, s.starts, &result.evaluations);
      result.stages.push_back(fmt::format("the rest to the runs: {}", last.end.status));
      values = last.values;
    }
  } else {
    last = FitStage(problem, s, all, values, true, true, s.starts, &result.evaluations);
    result.stages.push_back(fmt::format("all parameters to all data: {}", last.end.status));
    values = last.values;
  }
  return last;
}

// One damping law fitted alone to the traces, with the other parameters
// held at the main fit's values (time shifts and offsets free); the largest
// internal force and moment of the main fit scale its Coulomb levels.
LawFit FitLaw(DampingLaw law, const Problem& problem, const IdentifySettings& s, const std::vector<double>& values,
              double max_force, double max_moment, IdentifyResult& result) {
  const std::size_t P = s.parameters.size();
  IdentifySettings ls = s;
  ls.parameters.clear();
  std::vector<double> lv;
  for (std::size_t k = 0; k < P; ++k)
    if (!IsDamping(s.parameters[k].kind)) {
      ls.parameters.push_back(s.parameters[k]);
      lv.push_back(values[k]);
    }
  const std::size_t first_law = ls.parameters.size();
  for (IdentifyParameter& p : LawParameters(law, s, max_force, max_moment)) {
    // Start from the main fit's value of the same parameter, if any.
    double v = 0.5 * (p.lower + p.upper);
    for (std::size_t k = 0; k < P; ++k)
      if (s.parameters[k].kind == p.kind && s.parameters[k].lumps.empty()) v = values[k];
    ls.parameters.push_back(p);
    lv.push_back(v);
  }
  Problem lp = problem;
  if (lp.simulation) lp.simulation->damping = DampingSettings{};
  lp.identify = ls;
  std::vector<int> free;
  for (std::size_t k = first_law; k < ls.parameters.size(); ++k) free.push_back(static_cast<int>(k));
  for (std::size_t k = 0; k < first_law; ++k)
    if (ls.parameters[k].kind == IdentifyKind::kTimeShift || ls.parameters[k].kind == IdentifyKind::kOffset)
      free.push_back(static_cast<int>(k));
  LawFit fit;
  fit.law = law;
  if (MainFitIsLaw(law, s, problem)) {
    // The main fit is this law's fit: its residual over the trace rows.
    ResidualModel m(problem, true, false);
    Eigen::VectorXd r;
    if (m.Evaluate(values, &r, nullptr)) {
      ++result.evaluations;
      fit.status = result.status;
      for (std::size_t k = 0; k < P; ++k)
        if (IsDamping(s.parameters[k].kind)) fit.parameters.push_back(result.parameters[k]);
      fit.residual_rms = std::sqrt(r.squaredNorm() / static_cast<double>(r.size()));
      return fit;
    }
  }
  try {
    const StageOutcome o = FitStage(lp, *lp.identify, free, lv, true, false, s.starts, &result.evaluations);
    fit.status = o.end.status;
    for (std::size_t k = first_law; k < ls.parameters.size(); ++k)
      fit.parameters.push_back(Estimate(ls.parameters[k], o.values[k], lv[k]));
    int rows = ResidualModel(lp, true, false).rows();
    fit.residual_rms = std::sqrt(o.objective / rows);
  } catch (const NumericalError& e) {
    fit.status = e.what();
    fit.residual_rms = kNaN;
  }
  return fit;
}

// The damping laws compared, each fitted alone; the best is marked.
void CompareLaws(const Problem& problem, const IdentifySettings& s, const std::vector<double>& values,
                 IdentifyResult& result) {
  double max_force = 0.0, max_moment = 0.0;
  {
    ResidualModel m(problem, true, false);
    Eigen::VectorXd r;
    m.Evaluate(values, &r, nullptr, &max_force, &max_moment);
  }
  for (DampingLaw law : s.compare_laws) {
    if (InterruptRequested()) break;
    result.laws.push_back(FitLaw(law, problem, s, values, max_force, max_moment, result));
  }
  std::size_t best = result.laws.size();
  for (std::size_t i = 0; i < result.laws.size(); ++i)
    if (std::isfinite(result.laws[i].residual_rms) &&
        (best == result.laws.size() || result.laws[i].residual_rms < result.laws[best].residual_rms))
      best = i;
  if (best < result.laws.size()) result.laws[best].best = true;
}

}  // namespace

IdentifyResult Identify(const Problem& problem) {
  const auto started = std::chrono::steady_clock::now();
  if (!problem.identify) throw std::invalid_argument("Identify: the problem has no identify block");
  const IdentifySettings& s = *problem.identify;
  IdentifyResult result;
  const std::size_t P = s.parameters.size();
  std::vector<double> values = StartingValues(problem, s);
  const std::vector<double> starts = values;
  const StageOutcome last = MainFit(problem, s, values, result);
  result.status = last.end.status;
  result.converged = last.end.IsSolutionUsable();
  result.interrupted = InterruptRequested();
  for (std::size_t k = 0; k < P; ++k) result.parameters.push_back(Estimate(s.parameters[k], values[k], starts[k]));
  Uncertainty(problem, s, values, &result);
  if (!s.compare_laws.empty() && !result.interrupted) CompareLaws(problem, s, values, result);
  result.interrupted = InterruptRequested();
  if (!result.converged)
    result.warnings.push_back(fmt::format("the fit did not converge ({})", result.status));
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return result;
}

}  // namespace sting

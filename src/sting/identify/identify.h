// `sting identify`: damping and stiffness constants fitted to measured
// traces, static calibration points and measured frequencies.
//
// The fit. Every parameter p_k is searched in u_k in [0, 1], p = lower +
// u (upper - lower) (joint springs: log p linear in u). The residual vector
// stacks, for every run and signal, one row per measured sample t_j in the
// window,
//   r_j = w (y(t_j + tau) + c - y_j) / s,
// with y the transient's prediction (cubic Hermite between outputs, from the
// state and its rate), tau the run's time shift, c the signal's offset (both
// zero unless fitted), w the signal's weight and s its scale (default the
// measured standard deviation about the mean in the window); then a row per
// measured calibration deflection or rotation, w (pred - meas) / (tol |meas|),
// and per measured frequency, w (f - f_m) / (tol f_m). The objective is
// S = sum r^2, minimised by a derivative-free NLopt algorithm (the Coulomb
// law makes S non-smooth) from `starts` points: the given starts (or the
// problem's own values, clamped), then a seeded Latin hypercube; the best
// end point wins. A staged fit first fits the stiffness parameters to the
// calibration and frequency rows (no transient), then the rest to all rows
// with the stiffness held.
//
// Uncertainty (Gauss-Newton at the optimum). J = dr/dp by central
// differences (1e-3 of each range in u; one-sided at a bound), N rows,
// P parameters, s^2 = S / (N - P), Cov = s^2 (J^T J)^-1. `standard_error` is
// sqrt(Cov_kk); `uncertainty` the 95 % half-width 1.96 standard errors. The
// warnings come from the same matrix: a parameter with no effect on the
// residual (zero column), a correlation |rho_kl| > 0.95 (the data fix a
// combination of the two, not each), a condition number of the
// column-scaled J^T J above 1e8, an uncertainty larger than the value, an
// optimum on a bound.
//
// The damping laws compared: the report's Coulomb-like law (FCOF, FCOM for
// every lump), plain Coulomb friction (one force and one moment for every
// lump) and viscous modal damping (one ratio for every mode), each fitted
// alone with the stiffness of the main fit held and its time shifts and
// offsets refitted, reported by their residual RMS over the trace rows.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "sting/model/identify.h"
#include "sting/model/problem.h"

namespace sting {

struct SignalFit {
  int run = 0, signal = 0;
  TraceQuantity quantity = TraceQuantity::kTheta1;
  std::vector<double> t, measured, fitted;  // SI; fitted includes the offset
  double scale = 0.0;         // the residual's divisor, SI
  double residual_rms = 0.0;  // SI
  double measured_mean = 0.0, fitted_mean = 0.0;
  // Half the peak-to-peak of the signal less its least-squares line (the
  // report's Figs. 15c, d).
  double measured_amplitude = 0.0, fitted_amplitude = 0.0;
};

struct CalibrationFit {
  std::optional<double> deflection_measured, deflection_fitted;
  std::optional<double> rotation_measured, rotation_fitted;
};

struct FrequencyFit {
  int mode = 1;
  double measured_hz = 0.0, fitted_hz = 0.0;
};

struct ParameterEstimate {
  std::string name;
  IdentifyKind kind = IdentifyKind::kFcof;
  double value = 0.0, start = 0.0, lower = 0.0, upper = 0.0;
  double standard_error = 0.0;  // NaN when J^T J is singular
  double uncertainty = 0.0;     // 1.96 standard errors
  bool at_bound = false;
};

struct LawFit {
  DampingLaw law = DampingLaw::kCoulombLike;
  std::vector<ParameterEstimate> parameters;  // the law's own (no uncertainty)
  double residual_rms = 0.0;
  bool best = false;
  std::string status;
};

struct IdentifyResult {
  std::vector<ParameterEstimate> parameters;
  double objective = 0.0;      // S
  double residual_rms = 0.0;   // sqrt(S / N)
  int rows = 0;                // N
  std::vector<SignalFit> signals;
  std::vector<CalibrationFit> calibration;
  std::vector<FrequencyFit> frequencies;
  Eigen::MatrixXd correlation;  // of the parameters
  double condition = 0.0;       // of the column-scaled J^T J
  std::vector<std::string> warnings;
  std::vector<LawFit> laws;
  std::vector<std::string> stages;  // "stiffness: NLOPT_XTOL_REACHED", ...
  std::string status;               // the solver's words for the final stage
  bool converged = false;
  bool interrupted = false;
  long evaluations = 0;  // residual evaluations (each simulates every run)
  double seconds = 0.0;
};

// problem.identify must exist. Throws NumericalError when no start could be
// evaluated (every simulation diverged or failed), InterruptedError when an
// interrupt came before any start finished.
IdentifyResult Identify(const Problem& problem);

// The problem with the parameter values applied: damping into its
// simulation block, the stiffness scale into every section's E and every
// finite joint spring, joint springs into its joints. Time shifts and
// offsets belong to the traces and change nothing here.
void ApplyIdentified(const IdentifySettings& settings, const std::vector<double>& values,
                     int lumps, Problem* problem);

// The residual vector and the fitted signals at the given parameter values
// (for tests and the synthetic-data examples). False when a simulation
// failed or diverged.
bool IdentifyResiduals(const Problem& problem, const std::vector<double>& values,
                       Eigen::VectorXd* residuals, IdentifyResult* details = nullptr);

}  // namespace sting

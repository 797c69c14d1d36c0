// One NLopt solve on the unit box, as `optimize` and `identify` run it
// (both scale their variables to [0, 1]^n): the algorithm by name, the
// objective and the constraint sets as functions, and one classification of
// how the solve ended. NLopt itself stays inside nlopt_solve.cc.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace sting {

struct NloptProblem {
  // NLopt's name of the algorithm: LD_SLSQP, LD_MMA, LD_CCSAQ, LN_COBYLA,
  // GN_ISRES, LN_BOBYQA (Subplex in one dimension, where BOBYQA's
  // quadratic model needs two), LN_NELDERMEAD, LN_SBPLX.
  std::string algorithm;
  unsigned dimension = 0;
  // f(u, grad): grad (dimension values) is null for a derivative-free
  // algorithm. A callback reports a failure by throwing.
  std::function<double(const double* u, double* grad)> objective;
  // A set of m constraints c(u) <= 0 (or = 0): fills result[m] and, when
  // grad is not null, grad[m x dimension] by rows.
  struct ConstraintSet {
    unsigned m = 0;
    std::function<void(double* result, const double* u, double* grad)> values;
  };
  std::optional<ConstraintSet> inequality, equality;
  double constraint_tolerance = 1e-9;
  double xtol_rel = 0.0, ftol_rel = 0.0;
  std::vector<double> xtol_abs, initial_step;  // empty: NLopt's
  int max_evaluations = 0;
  std::optional<unsigned long> seed;  // for a stochastic algorithm
  // Stop at the next evaluation once the interrupt flag is set (errors.h).
  bool stop_on_interrupt = false;
  // The reason of a callback's failure, when it keeps one (NLopt's C++
  // wrapper reports any exception as a bare "nlopt failure").
  std::function<std::string()> callback_error;
};

// How a solve ended: NLopt's status name (NLOPT_FTOL_REACHED, ...;
// "NLOPT_FORCED_STOP (interrupted)"; "NLOPT_FAILURE" when a callback
// threw), the callback's error, and whether the point it ends at is a
// solution: a positive status other than an exhausted budget, or a
// roundoff-limited end (NLopt: the result is still useful).
struct SolveTermination {
  std::string status;
  std::string error;
  bool converged = false;
  bool IsSolutionUsable() const { return converged; }
};

// Minimises from u (updated to the last point) within [0, 1]^dimension.
// Throws std::invalid_argument for an algorithm it does not know.
SolveTermination SolveNlopt(const NloptProblem& problem, std::vector<double>& u);

// NLopt's name of a result code.
std::string NloptStatus(int result);

}  // namespace sting

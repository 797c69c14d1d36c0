#include "sting/optimize/nlopt_solve.h"

#include <fmt/format.h>

#include <exception>
#include <nlopt.hpp>
#include <stdexcept>

#include "sting/core/errors.h"

namespace sting {
namespace {

nlopt::algorithm Algorithm(const std::string& name, unsigned dimension) {
  if (name == "LD_SLSQP") return nlopt::LD_SLSQP;
  if (name == "LD_MMA") return nlopt::LD_MMA;
  if (name == "LD_CCSAQ") return nlopt::LD_CCSAQ;
  if (name == "LN_COBYLA") return nlopt::LN_COBYLA;
  if (name == "GN_ISRES") return nlopt::GN_ISRES;
  if (name == "LN_BOBYQA") return dimension >= 2 ? nlopt::LN_BOBYQA : nlopt::LN_SBPLX;
  if (name == "LN_NELDERMEAD") return nlopt::LN_NELDERMEAD;
  if (name == "LN_SBPLX") return nlopt::LN_SBPLX;
  throw std::invalid_argument("unknown NLopt algorithm " + name);
}

struct Callbacks {
  const NloptProblem* problem;
  const NloptProblem::ConstraintSet* set;
  std::exception_ptr* defect;
};

// Runs a callback for NLopt: an Error (a failed analysis) goes on to NLopt,
// which ends the solve as a failure; anything else is a defect of the
// program, kept to be thrown again once NLopt has returned (its wrapper
// would report it as a bare failure).
template <class F>
auto Guarded(const Callbacks* c, F&& f) {
  try {
    return f();
  } catch (const Error&) {
    throw;
  } catch (const nlopt::forced_stop&) {
    throw;
  } catch (...) {
    if (!*c->defect) *c->defect = std::current_exception();
    throw nlopt::forced_stop();
  }
}

double Objective(unsigned, const double* u, double* grad, void* data) {
  const auto* c = static_cast<const Callbacks*>(data);
  if (c->problem->stop_on_interrupt && InterruptRequested()) throw nlopt::forced_stop();
  return Guarded(c, [&] { return c->problem->objective(u, grad); });
}

void Constraints(unsigned, double* result, unsigned, const double* u, double* grad, void* data) {
  const auto* c = static_cast<const Callbacks*>(data);
  Guarded(c, [&] { c->set->values(result, u, grad); });
}

}  // namespace

SolveTermination SolveNlopt(const NloptProblem& p, std::vector<double>& u) {
  const unsigned n = p.dimension;
  nlopt::opt opt(Algorithm(p.algorithm, n), n);
  opt.set_lower_bounds(std::vector<double>(n, 0.0));
  opt.set_upper_bounds(std::vector<double>(n, 1.0));
  std::exception_ptr defect;
  Callbacks objective{&p, nullptr, &defect};
  opt.set_min_objective(Objective, &objective);
  Callbacks inequality{&p, p.inequality ? &*p.inequality : nullptr, &defect};
  Callbacks equality{&p, p.equality ? &*p.equality : nullptr, &defect};
  if (p.inequality && p.inequality->m > 0)
    opt.add_inequality_mconstraint(Constraints, &inequality,
                                   std::vector<double>(p.inequality->m, p.constraint_tolerance));
  if (p.equality && p.equality->m > 0)
    opt.add_equality_mconstraint(Constraints, &equality,
                                 std::vector<double>(p.equality->m, p.constraint_tolerance));
  opt.set_xtol_rel(p.xtol_rel);
  if (!p.xtol_abs.empty()) opt.set_xtol_abs(p.xtol_abs);
  opt.set_ftol_rel(p.ftol_rel);
  opt.set_maxeval(p.max_evaluations);
  if (!p.initial_step.empty()) opt.set_initial_step(p.initial_step);
  if (p.seed) nlopt::srand(*p.seed);
  SolveTermination out;
  double f = 0.0;
  try {
    const nlopt::result r = opt.optimize(u, f);
    out.status = NloptStatus(r);
    out.converged = r > 0 && r != nlopt::MAXEVAL_REACHED && r != nlopt::MAXTIME_REACHED;
  } catch (const nlopt::forced_stop&) {
    out.status = "NLOPT_FORCED_STOP (interrupted)";
  } catch (const nlopt::roundoff_limited&) {
    out.status = "NLOPT_ROUNDOFF_LIMITED";
    out.converged = true;  // NLopt: the result is still useful
  } catch (const std::exception& ex) {
    out.status = InterruptRequested() ? "NLOPT_FORCED_STOP (interrupted)" : "NLOPT_FAILURE";
    const std::string kept = p.callback_error ? p.callback_error() : std::string();
    out.error = kept.empty() ? ex.what() : kept;
  }
  if (defect) std::rethrow_exception(defect);
  return out;
}

std::string NloptStatus(int result) {
  const auto r = static_cast<nlopt::result>(result);
  switch (r) {
    case nlopt::SUCCESS: return "NLOPT_SUCCESS";
    case nlopt::STOPVAL_REACHED: return "NLOPT_STOPVAL_REACHED";
    case nlopt::FTOL_REACHED: return "NLOPT_FTOL_REACHED";
    case nlopt::XTOL_REACHED: return "NLOPT_XTOL_REACHED";
    case nlopt::MAXEVAL_REACHED: return "NLOPT_MAXEVAL_REACHED";
    case nlopt::MAXTIME_REACHED: return "NLOPT_MAXTIME_REACHED";
    case nlopt::FAILURE: return "NLOPT_FAILURE";
    case nlopt::INVALID_ARGS: return "NLOPT_INVALID_ARGS";
    case nlopt::OUT_OF_MEMORY: return "NLOPT_OUT_OF_MEMORY";
    case nlopt::ROUNDOFF_LIMITED: return "NLOPT_ROUNDOFF_LIMITED";
    case nlopt::FORCED_STOP: return "NLOPT_FORCED_STOP";
    default: return fmt::format("NLOPT_RESULT_{}", static_cast<int>(r));
  }
}

}  // namespace sting

#include "sting/optimize/optimizer.h"

#include <IpIpoptApplication.hpp>
#include <exception>
#include <IpTNLP.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <functional>

#include "sting/core/errors.h"
#include "sting/core/parallel.h"
#include "sting/core/random.h"
#include "sting/optimize/nlopt_solve.h"

namespace sting {
namespace {

constexpr double kActiveTolerance = 1e-4;

// The solvers' view: u in [0, 1]^n; values and gradients cached per point
// (NLopt and Ipopt ask for the objective and the constraints separately).
class ScaledProblem {
 public:
  explicit ScaledProblem(Evaluator* ev) : ev_(ev), space_(ev->space()) {
    range_ = space_.upper() - space_.lower();
  }
  int n() const { return space_.size(); }
  Eigen::VectorXd ToX(const double* u) const {
    Eigen::VectorXd x(n());
    for (int i = 0; i < n(); ++i)
      x(i) = std::clamp(space_.lower()(i) + u[i] * range_(i), space_.lower()(i), space_.upper()(i));
    return x;
  }
  Eigen::VectorXd ToU(const Eigen::VectorXd& x) const {
    return ((x - space_.lower()).array() / range_.array()).matrix();
  }
  const Evaluation& At(const double* u) {
    const Eigen::VectorXd x = ToX(u);
    if (!have_ || x != x_) {
      x_ = x;
      e_ = ev_->Evaluate(x);
      have_ = true;
      have_grad_ = false;
      if (e_.ok) trace_.push_back(e_.objective);
    }
    if (!e_.ok) Fail("an analysis failed: " + e_.error);
    return e_;
  }
  // Gradients with respect to u.
  void Grad(const double* u, Eigen::VectorXd* g, Eigen::MatrixXd* J) {
    At(u);
    if (!have_grad_) {
      try {
        ev_->Gradients(x_, e_, &g_, &J_);
      } catch (const Error& ex) {
        Fail(ex.what());
      }
      g_ = (g_.array() * range_.array()).matrix();
      for (Eigen::Index j = 0; j < J_.rows(); ++j)
        J_.row(j) = (J_.row(j).array() * range_.transpose().array()).matrix();
      have_grad_ = true;
    }
    *g = g_;
    *J = J_;
  }
  std::vector<double>& trace() { return trace_; }
  // The reason of the last failure inside a callback (NLopt's C++ wrapper
  // turns any exception into a bare "nlopt failure").
  const std::string& last_error() const { return last_error_; }
  [[noreturn]] void Fail(const std::string& why) {
    last_error_ = why;
    throw NumericalError(why);
  }

 private:
  Evaluator* ev_;
  const DesignSpace& space_;
  Eigen::VectorXd range_, x_, g_;
  Eigen::MatrixXd J_;
  Evaluation e_;
  bool have_ = false, have_grad_ = false;
  std::vector<double> trace_;
  std::string last_error_;
};

struct SolveOutcome {
  Eigen::VectorXd x;
  SolveTermination end;  // NLopt's or Ipopt's status, the callbacks' error
  std::vector<double> multipliers;
};

// ---- NLopt ----------------------------------------------------------------

SolveOutcome RunNlopt(ScaledProblem& sp, const Evaluation& e0, const OptimizerSettings& s,
                      const Eigen::VectorXd& u0, unsigned long seed) {
  const auto n = static_cast<unsigned>(sp.n());
  NloptProblem problem;
  problem.algorithm = s.algorithm;
  problem.dimension = n;
  problem.objective = [&sp, n](const double* u, double* grad) {
    const double f = sp.At(u).objective;
    if (grad) {
      Eigen::VectorXd g;
      Eigen::MatrixXd J;
      sp.Grad(u, &g, &J);
      for (unsigned i = 0; i < n; ++i) grad[i] = g(i);
    }
    return f;
  };
  // The constraint rows of the inequality and of the equality set.
  std::vector<int> ineq, eq;
  for (std::size_t j = 0; j < e0.constraints.size(); ++j)
    (e0.constraints[j].equality ? eq : ineq).push_back(static_cast<int>(j));
  auto set = [&sp, n](const std::vector<int>& rows) {
    return NloptProblem::ConstraintSet{
        static_cast<unsigned>(rows.size()), [&sp, n, &rows](double* result, const double* u,
                                                            double* grad) {
          const Evaluation& e = sp.At(u);
          const std::size_t m = rows.size();
          for (std::size_t j = 0; j < m; ++j)
            result[j] = e.constraints[static_cast<std::size_t>(rows[j])].value;
          if (grad) {
            Eigen::VectorXd g;
            Eigen::MatrixXd J;
            sp.Grad(u, &g, &J);
            for (std::size_t j = 0; j < m; ++j)
              for (unsigned i = 0; i < n; ++i) grad[j * n + i] = J(rows[j], i);
          }
        }};
  };
  if (!ineq.empty()) problem.inequality = set(ineq);
  if (!eq.empty()) problem.equality = set(eq);
  problem.xtol_rel = s.tolerance;
  problem.ftol_rel = s.tolerance;
  problem.max_evaluations = s.max_evaluations;
  if (s.algorithm == "GN_ISRES") problem.seed = seed;
  problem.callback_error = [&sp] { return sp.last_error(); };
  std::vector<double> u(u0.data(), u0.data() + u0.size());
  SolveOutcome out;
  out.end = SolveNlopt(problem, u);
  out.x = sp.ToX(u.data());
  return out;
}

// ---- Ipopt ----------------------------------------------------------------

class StingTnlp : public Ipopt::TNLP {
 public:
  StingTnlp(ScaledProblem* sp, const Evaluation& e0, Eigen::VectorXd u0)
      : sp_(sp), e0_(e0), u0_(std::move(u0)) {}
  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g,
                    Ipopt::Index& nnz_h_lag, IndexStyleEnum& index_style) override {
    n = sp_->n();
    m = static_cast<Ipopt::Index>(e0_.constraints.size());
    nnz_jac_g = n * m;
    nnz_h_lag = 0;
    index_style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m,
                       Ipopt::Number* g_l, Ipopt::Number* g_u) override {
    for (Ipopt::Index i = 0; i < n; ++i) x_l[i] = 0.0, x_u[i] = 1.0;
    for (Ipopt::Index j = 0; j < m; ++j) {
      g_l[j] = e0_.constraints[static_cast<std::size_t>(j)].equality ? 0.0 : -1e19;
      g_u[j] = 0.0;
    }
    return true;
  }
  bool get_starting_point(Ipopt::Index n, bool, Ipopt::Number* x, bool, Ipopt::Number*,
                          Ipopt::Number*, Ipopt::Index, bool, Ipopt::Number*) override {
    for (Ipopt::Index i = 0; i < n; ++i) x[i] = u0_(i);
    return true;
  }
  bool eval_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number& f) override {
    return Guard([&] { f = sp_->At(x).objective; });
  }
  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number* g) override {
    return Guard([&] {
      Eigen::VectorXd gr;
      Eigen::MatrixXd J;
      sp_->Grad(x, &gr, &J);
      for (Ipopt::Index i = 0; i < n; ++i) g[i] = gr(i);
    });
  }
  bool eval_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index m,
              Ipopt::Number* g) override {
    return Guard([&] {
      const Evaluation& e = sp_->At(x);
      for (Ipopt::Index j = 0; j < m; ++j) g[j] = e.constraints[static_cast<std::size_t>(j)].value;
    });
  }
  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Index m, Ipopt::Index,
                  Ipopt::Index* row, Ipopt::Index* col, Ipopt::Number* values) override {
    if (!values) {
      for (Ipopt::Index j = 0; j < m; ++j)
        for (Ipopt::Index i = 0; i < n; ++i) row[j * n + i] = j, col[j * n + i] = i;
      return true;
    }
    return Guard([&] {
      Eigen::VectorXd gr;
      Eigen::MatrixXd J;
      sp_->Grad(x, &gr, &J);
      for (Ipopt::Index j = 0; j < m; ++j)
        for (Ipopt::Index i = 0; i < n; ++i) values[j * n + i] = J(j, i);
    });
  }
  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* x,
                         const Ipopt::Number*, const Ipopt::Number*, Ipopt::Index m,
                         const Ipopt::Number*, const Ipopt::Number* lambda, Ipopt::Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    u_.assign(x, x + n);
    lambda_.assign(lambda, lambda + m);
  }
  const std::vector<double>& u() const { return u_; }
  const std::vector<double>& lambda() const { return lambda_; }
  const std::string& error() const { return error_; }
  // Throws what a callback threw that was not an Error (a defect).
  void RethrowDefect() const {
    if (defect_) std::rethrow_exception(defect_);
  }

 private:
  template <class F>
  bool Guard(F&& f) {
    try {
      f();
      return true;
    } catch (const Error& ex) {
      error_ = ex.what();
      return false;
    } catch (...) {
      // A defect of the program: Ipopt stops, and it is thrown again after.
      if (!defect_) defect_ = std::current_exception();
      return false;
    }
  }
  ScaledProblem* sp_;
  const Evaluation& e0_;
  Eigen::VectorXd u0_;
  std::vector<double> u_, lambda_;
  std::string error_;
  std::exception_ptr defect_;
};

std::string IpoptStatus(Ipopt::ApplicationReturnStatus s) {
  using namespace Ipopt;
  switch (s) {
    case Solve_Succeeded: return "Solve_Succeeded";
    case Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Diverging_Iterates: return "Diverging_Iterates";
    case User_Requested_Stop: return "User_Requested_Stop";
    case Feasible_Point_Found: return "Feasible_Point_Found";
    case Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Restoration_Failed: return "Restoration_Failed";
    case Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Invalid_Option: return "Invalid_Option";
    case Invalid_Number_Detected: return "Invalid_Number_Detected";
    default: return fmt::format("Ipopt_Status_{}", static_cast<int>(s));
  }
}

// Ipopt with the sequential MUMPS is not reentrant: one solve at a time.
std::mutex& IpoptMutex() {
  static std::mutex m;
  return m;
}

SolveOutcome RunIpopt(ScaledProblem& sp, const Evaluation& e0, const OptimizerSettings& s,
                      const Eigen::VectorXd& u0) {
  std::lock_guard<std::mutex> lock(IpoptMutex());
  Ipopt::SmartPtr<StingTnlp> nlp = new StingTnlp(&sp, e0, u0);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  SolveOutcome out;
  // No options file: the block's settings alone (an ipopt.opt in the
  // working folder would otherwise be read). The options are set after
  // the initialisation, which resets them.
  std::istringstream no_options;
  Ipopt::ApplicationReturnStatus status = app->Initialize(no_options);
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetStringValue("hessian_approximation", "limited-memory");
  app->Options()->SetNumericValue("tol", s.tolerance);
  app->Options()->SetNumericValue("constr_viol_tol", 1e-9);
  app->Options()->SetNumericValue("acceptable_constr_viol_tol", 1e-9);
  app->Options()->SetNumericValue("acceptable_tol", std::max(s.tolerance, 1e-8));
  app->Options()->SetIntegerValue("max_iter", std::max(1, s.max_evaluations));
  if (status == Ipopt::Solve_Succeeded) status = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(nlp)));
  nlp->RethrowDefect();
  out.end.status = IpoptStatus(status);
  out.end.converged = status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level;
  out.end.error = nlp->error();
  if (!nlp->u().empty()) {
    out.x = sp.ToX(nlp->u().data());
    out.multipliers = nlp->lambda();
  } else {
    out.x = sp.ToX(u0.data());
  }
  return out;
}

bool Better(const CandidateResult& a, const CandidateResult& b) {
  if (a.evaluation.ok != b.evaluation.ok) return a.evaluation.ok;
  if (a.feasible != b.feasible) return a.feasible;
  if (a.feasible) return a.evaluation.objective < b.evaluation.objective;
  return a.evaluation.max_violation < b.evaluation.max_violation;
}

GradientCheck CheckGradients(const Problem& problem, const std::vector<int>& materials,
                             const std::vector<double>& scales) {
  const DesignSpace space(problem, materials);
  Evaluator ev(space, scales);
  const Eigen::VectorXd x = space.initial();
  const Evaluation e = ev.Evaluate(x);
  if (!e.ok) throw NumericalError("the gradient check could not analyse the initial design: " + e.error);
  Eigen::VectorXd g;
  Eigen::MatrixXd J;
  ev.Gradients(x, e, &g, &J);
  // Rows in the scaled variables (d/du = range d/dx): the objective, then
  // each constraint; the reference by the fourth-order stencil.
  const auto m = static_cast<Eigen::Index>(e.constraints.size());
  const int n = space.size();
  Eigen::MatrixXd used(m + 1, n), reference(m + 1, n);
  used.setZero();
  reference.setZero();
  std::vector<bool> checked(static_cast<std::size_t>(n), false);
  for (int i = 0; i < n; ++i) {
    const double range = space.upper()(i) - space.lower()(i);
    const double h = 1e-3 * range;
    if (x(i) - 2 * h < space.lower()(i) || x(i) + 2 * h > space.upper()(i)) continue;
    std::vector<Evaluation> at;
    for (double k : {-2.0, -1.0, 1.0, 2.0}) {
      Eigen::VectorXd xk = x;
      xk(i) += k * h;
      at.push_back(ev.Evaluate(xk));
      if (!at.back().ok) throw NumericalError("the gradient check: " + at.back().error);
    }
    auto stencil = [&](auto value) {
      return (value(at[0]) - 8 * value(at[1]) + 8 * value(at[2]) - value(at[3])) / (12 * h);
    };
    checked[static_cast<std::size_t>(i)] = true;
    used(0, i) = g(i) * range;
    reference(0, i) = stencil([](const Evaluation& ee) { return ee.objective; }) * range;
    for (Eigen::Index j = 0; j < m; ++j) {
      used(j + 1, i) = J(j, i) * range;
      reference(j + 1, i) =
          stencil([j](const Evaluation& ee) { return ee.constraints[static_cast<std::size_t>(j)].value; }) *
          range;
    }
  }
  // Each entry's difference relative to its row's largest entry.
  GradientCheck out;
  const OptimizeSettings& o = *problem.optimize;
  for (Eigen::Index j = 0; j <= m; ++j) {
    const double row = std::max(reference.row(j).cwiseAbs().maxCoeff(), 1e-12);
    for (int i = 0; i < n; ++i) {
      if (!checked[static_cast<std::size_t>(i)]) continue;
      const double d = std::fabs(used(j, i) - reference(j, i)) / row;
      if (d > out.max_relative_difference) {
        const auto& v = o.variables[static_cast<std::size_t>(i)];
        out.max_relative_difference = d;
        out.worst = fmt::format("{} / {}[section {}]",
                                j == 0 ? "objective" : e.constraints[static_cast<std::size_t>(j - 1)].name,
                                ToString(v.field), v.section);
      }
    }
  }
  return out;
}

}  // namespace

std::vector<std::string> ActiveConstraints(const Evaluation& e) {
  std::vector<std::string> names;
  for (const auto& c : e.constraints)
    if (c.equality || std::fabs(c.value) <= kActiveTolerance) names.push_back(c.name);
  return names;
}

CandidateResult SolveCandidate(const Problem& problem, const std::vector<int>& materials,
                               const std::vector<double>& scales) {
  const OptimizerSettings& s = problem.optimize->solver;
  const DesignSpace space(problem, materials);
  Evaluator ev(space, scales);
  CandidateResult c;
  c.materials = materials;
  c.material_names = space.MaterialNames();
  if (InterruptRequested()) {
    c.status = "not run (interrupted)";
    c.interrupted = true;
    c.evaluation.ok = false;
    c.x = space.initial();
    return c;
  }
  const Evaluation e0 = ev.Evaluate(space.initial());
  if (!e0.ok) {
    c.status = "not solved";
    c.error = "the initial design could not be analysed: " + e0.error;
    c.x = space.initial();
    c.evaluation = e0;
    c.evaluations = ev.evaluations();
    return c;
  }
  ScaledProblem sp(&ev);
  std::vector<Eigen::VectorXd> starts = {sp.ToU(space.initial())};
  // Random starts: reproducible from the seed and the assignment.
  Random random(s.seed);
  for (int m : materials) random.Mix(static_cast<std::uint64_t>(m));
  for (int k = 0; k < s.multistart; ++k) {
    Eigen::VectorXd u(space.size());
    for (int i = 0; i < space.size(); ++i) u(i) = random.Uniform();
    starts.push_back(u);
  }
  bool first = true;
  for (const Eigen::VectorXd& u0 : starts) {
    SolveOutcome out = s.library == OptimizerLibrary::kIpopt ? RunIpopt(sp, e0, s, u0)
                                                             : RunNlopt(sp, e0, s, u0, static_cast<unsigned>(random.Next() >> 32));
    if (InterruptRequested()) {
      // Keep what was found: the best feasible point analysed, else the
      // start; no further analysis.
      c.interrupted = true;
      c.solver_success = false;
      if (ev.best_feasible() &&
          (first || !c.feasible || ev.best_feasible_objective() < c.evaluation.objective)) {
        c.x = *ev.best_feasible();
        c.evaluation = ev.best_feasible_evaluation();
        c.feasible = true;
        c.status = "interrupted (the best feasible point seen kept)";
      } else if (first) {
        c.x = space.initial();
        c.evaluation = e0;
        c.feasible = e0.max_violation <= ev.feasibility_tolerance();
        c.status = "interrupted before a feasible point (the initial design kept)";
      } else {
        c.status += " (interrupted in a later start)";
      }
      c.history = sp.trace();
      c.starts = static_cast<int>(starts.size());
      c.evaluations = ev.evaluations();
      return c;
    }
    if (s.algorithm == "GN_ISRES" && s.library == OptimizerLibrary::kNlopt && out.end.error.empty()) {
      // A stochastic global search ends near, not at, a constrained optimum
      // (an equality it never meets exactly): SLSQP polishes its result.
      OptimizerSettings polish = s;
      polish.algorithm = "LD_SLSQP";
      const SolveOutcome local = RunNlopt(sp, e0, polish, sp.ToU(out.x), 0);
      if (local.end.error.empty()) {
        out.x = local.x;
        out.end.status = "GN_ISRES, then LD_SLSQP: " + local.end.status;
        out.end.converged = local.end.converged;
      }
    }
    CandidateResult trial = c;
    trial.status = out.end.status;
    trial.solver_success = out.end.IsSolutionUsable();
    trial.error = out.end.error;
    trial.x = out.x;
    trial.multipliers = out.multipliers;
    trial.evaluation = ev.Evaluate(out.x);
    trial.feasible = trial.evaluation.ok && trial.evaluation.max_violation <= ev.feasibility_tolerance();
    if (first || Better(trial, c)) {
      const std::vector<double> keep = c.history;
      c = trial;
      c.history = keep;
    }
    first = false;
  }
  // The best feasible analysis seen replaces the solver's last point when
  // that is infeasible, or when it is better by more than 1e-3 of the
  // objective (a solver stopped by its evaluation limit): a point that only
  // uses the 1e-6 feasibility tolerance would otherwise always win.
  if (ev.best_feasible() &&
      (!c.feasible ||
       ev.best_feasible_objective() < c.evaluation.objective - 1e-3 * std::fabs(c.evaluation.objective))) {
    c.status += c.feasible ? fmt::format(" (a better feasible point seen kept: {:.6g} against {:.6g})",
                                         ev.best_feasible_objective(), c.evaluation.objective)
                           : fmt::format(" (the last point violates by {:.3g}: the best feasible "
                                         "point seen kept)",
                                         c.evaluation.max_violation);
    c.x = *ev.best_feasible();
    c.evaluation = ev.best_feasible_evaluation();
    c.feasible = true;
    c.multipliers.clear();
  }
  c.history = sp.trace();
  c.starts = static_cast<int>(starts.size());
  c.evaluations = ev.evaluations();
  return c;
}

OptimizeResult Optimize(const Problem& problem) {
  const auto t0 = std::chrono::steady_clock::now();
  const OptimizeSettings& o = *problem.optimize;
  OptimizeResult result;
  const std::vector<int> own = OwnMaterials(problem);
  const std::vector<double> scales = ObjectiveScales(problem);
  result.scales = scales;
  long total = 1;
  for (const auto& c : o.materials)
    total = std::min(total * static_cast<long>(c.candidates.size()), 1L << 40);
  if (o.solver.gradient_check) result.gradient_check = CheckGradients(problem, own, scales);
  auto decode = [&](long index) {
    std::vector<int> m(o.materials.size());
    for (std::size_t k = 0; k < o.materials.size(); ++k) {
      const auto size = static_cast<long>(o.materials[k].candidates.size());
      m[k] = static_cast<int>(index % size);
      index /= size;
    }
    return m;
  };
  if (total <= o.solver.max_enumeration) {
    result.method = "enumeration";
    result.candidates.resize(static_cast<std::size_t>(total));
    RunParallel(static_cast<std::size_t>(total), o.solver.threads, [&](std::size_t i) {
      result.candidates[i] = SolveCandidate(problem, decode(static_cast<long>(i)), scales);
    });
  } else {
    result.method = "coordinate descent";
    result.candidates.push_back(SolveCandidate(problem, own, scales));
    std::vector<int> current = own;
    std::size_t best = 0;
    for (bool changed = true; changed && !InterruptRequested();) {
      changed = false;
      for (std::size_t k = 0; k < o.materials.size(); ++k) {
        std::vector<std::vector<int>> trials;
        for (std::size_t j = 0; j < o.materials[k].candidates.size(); ++j) {
          if (static_cast<int>(j) == current[k]) continue;
          std::vector<int> t = current;
          t[k] = static_cast<int>(j);
          const bool seen = std::any_of(result.candidates.begin(), result.candidates.end(),
                                        [&](const CandidateResult& c) { return c.materials == t; });
          if (!seen) trials.push_back(t);
        }
        std::vector<CandidateResult> solved(trials.size());
        RunParallel(trials.size(), o.solver.threads,
                    [&](std::size_t i) { solved[i] = SolveCandidate(problem, trials[i], scales); });
        for (auto& c : solved) {
          if (c.material_names.empty()) continue;  // not run (interrupted)
          result.candidates.push_back(std::move(c));
          if (Better(result.candidates.back(), result.candidates[best])) {
            best = result.candidates.size() - 1;
            current = result.candidates[best].materials;
            changed = true;
          }
        }
      }
    }
  }
  result.interrupted = InterruptRequested();
  for (std::size_t i = 0; i < result.candidates.size(); ++i) {
    if (result.candidates[i].material_names.empty()) {
      // Never started (interrupted first).
      result.candidates[i].status = "not run (interrupted)";
      result.candidates[i].interrupted = true;
      result.candidates[i].evaluation.ok = false;
      const DesignSpace space(problem, decode(static_cast<long>(i)));
      result.candidates[i].materials = space.materials();
      result.candidates[i].material_names = space.MaterialNames();
      result.candidates[i].x = space.initial();
    }
    result.evaluations += result.candidates[i].evaluations;
    if (!result.candidates[i].evaluation.ok) continue;
    if (result.winner < 0 ||
        Better(result.candidates[i], result.candidates[static_cast<std::size_t>(result.winner)]))
      result.winner = static_cast<int>(i);
  }
  if (result.winner < 0) {
    if (result.interrupted) throw InterruptedError();
    throw NumericalError(fmt::format("no design could be analysed: {}",
                                     result.candidates.front().error));
  }
  result.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace sting

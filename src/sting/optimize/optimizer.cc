#include "sting/optimize/optimizer.h"

#include <dlfcn.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "sting/core/errors.h"
#include "sting/core/parallel.h"
#include "sting/core/random.h"
#include "sting/optimize/ipopt_adapter.h"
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

// The file the code of this library was loaded from: the program, or the
// Python extension (from /proc/self/maps, as dladdr names the program only
// by its argv[0]).
std::filesystem::path LoadedFrom() {
  const auto address = reinterpret_cast<std::uintptr_t>(&LoadedFrom);
  std::ifstream maps("/proc/self/maps");
  for (std::string line; std::getline(maps, line);) {
    std::istringstream fields(line);
    std::string range, perms, offset, device, inode, path;
    fields >> range >> perms >> offset >> device >> inode;
    std::getline(fields >> std::ws, path);
    const std::size_t dash = range.find('-');
    if (dash == std::string::npos || path.empty() || path.front() != '/') continue;
    const std::uintptr_t start = std::stoull(range.substr(0, dash), nullptr, 16);
    const std::uintptr_t end = std::stoull(range.substr(dash + 1), nullptr, 16);
    if (address >= start && address < end) return path;
  }
  std::error_code ec;
  return std::filesystem::read_symlink("/proc/self/exe", ec);
}

// Where the module sting_ipopt.so may be (ipopt_adapter.h): only
// $STING_IPOPT_MODULE when it is set; else beside the file this code was
// loaded from (the program in its build folder, the Python extension in its
// package), where an installed program has it (BINDIR/../lib/sting under
// any prefix), where it was built, and where it is installed under the
// configured prefix.
std::vector<std::string> IpoptModuleCandidates() {
  if (const char* env = std::getenv("STING_IPOPT_MODULE")) return {env};
  std::vector<std::string> candidates;
  const std::filesystem::path self = LoadedFrom();
  if (!self.empty()) {
    const std::filesystem::path dir = self.parent_path();
    candidates.push_back((dir / "sting_ipopt.so").string());
    candidates.push_back((dir / STING_IPOPT_MODULE_FROM_BINDIR / "sting_ipopt.so").lexically_normal().string());
  }
  candidates.emplace_back(STING_IPOPT_MODULE_BUILT);
  candidates.emplace_back(STING_IPOPT_MODULE_INSTALLED);
  std::vector<std::string> unique;
  for (const std::string& c : candidates)
    if (std::find(unique.begin(), unique.end(), c) == unique.end()) unique.push_back(c);
  return unique;
}

// The module's entry point, or "" and why not in `why`. A module of
// another version of the interface (another build's) has no entry point
// of this one's name and size check, and is passed over. Found once; a
// failure is looked for again at the next call (STING_IPOPT_MODULE may
// have been set meanwhile, from Python).
IpoptSolveFunction* FindIpopt(std::string* why) {
  static std::mutex mutex;
  static IpoptSolveFunction* solve = nullptr;
  const std::lock_guard<std::mutex> lock(mutex);
  if (solve != nullptr) return solve;
  std::string tried;
  for (const std::string& path : IpoptModuleCandidates()) {
    const std::string sep = tried.empty() ? "" : ", ";
    if (::access(path.c_str(), R_OK) != 0) {
      tried += sep + path;
      continue;
    }
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr) {
      tried += fmt::format("{}{} ({})", sep, path, dlerror());
      continue;
    }
    auto* found = reinterpret_cast<IpoptSolveFunction*>(dlsym(handle, kIpoptEntryPoint));
    auto* sizes = reinterpret_cast<IpoptInterfaceSizes*>(dlsym(handle, kIpoptSizesEntryPoint));
    if (found != nullptr && sizes != nullptr && sizes() == IpoptInterfaceSize()) {
      solve = found;
      return solve;
    }
    tried += fmt::format("{}{} (another version of the interface)", sep, path);
    dlclose(handle);
  }
  *why = "Ipopt is not available: its module sting_ipopt.so is in none of " + tried +
         (std::getenv("STING_IPOPT_MODULE") != nullptr ? " (STING_IPOPT_MODULE)" : " (set STING_IPOPT_MODULE to its path)") +
         "; or choose the library nlopt";
  return nullptr;
}

// Ipopt with the sequential MUMPS is not reentrant: one solve at a time.
std::mutex& IpoptMutex() {
  static std::mutex m;
  return m;
}

SolveOutcome RunIpopt(ScaledProblem& sp, const Evaluation& e0, const OptimizerSettings& s,
                      const Eigen::VectorXd& u0) {
  std::string why;
  IpoptSolveFunction* solve = FindIpopt(&why);
  if (solve == nullptr) throw InputError("", "/optimize/solver/library", why);
  std::lock_guard<std::mutex> lock(IpoptMutex());
  // Every callback keeps what it threw: an Error ends the solve with its
  // message; anything else is a defect of the program, thrown again after.
  std::string error;
  std::exception_ptr defect;
  auto guard = [&](auto&& f) {
    try {
      f();
      return true;
    } catch (const Error& ex) {
      error = ex.what();
    } catch (...) {
      if (!defect) defect = std::current_exception();
    }
    return false;
  };
  const int n = sp.n();
  IpoptNlp nlp;
  nlp.n = n;
  for (const auto& c : e0.constraints) nlp.equality.push_back(c.equality ? 1 : 0);
  nlp.start.assign(u0.data(), u0.data() + n);
  nlp.tolerance = s.tolerance;
  nlp.max_iterations = s.max_evaluations;
  nlp.objective = [&](const double* u, double* f) { return guard([&] { *f = sp.At(u).objective; }); };
  nlp.objective_gradient = [&](const double* u, double* g) {
    return guard([&] {
      Eigen::VectorXd gr;
      Eigen::MatrixXd J;
      sp.Grad(u, &gr, &J);
      for (int i = 0; i < n; ++i) g[i] = gr(i);
    });
  };
  nlp.constraints = [&](const double* u, double* g) {
    return guard([&] {
      const Evaluation& e = sp.At(u);
      for (std::size_t j = 0; j < e.constraints.size(); ++j) g[j] = e.constraints[j].value;
    });
  };
  nlp.constraint_jacobian = [&](const double* u, double* values) {
    return guard([&] {
      Eigen::VectorXd gr;
      Eigen::MatrixXd J;
      sp.Grad(u, &gr, &J);
      for (Eigen::Index j = 0; j < J.rows(); ++j)
        for (int i = 0; i < n; ++i) values[j * n + i] = J(j, i);
    });
  };
  IpoptOutcome result;
  solve(nlp, &result);
  if (defect) std::rethrow_exception(defect);
  SolveOutcome out;
  out.end.status = result.status;
  out.end.converged = result.converged;
  out.end.error = error;
  if (!result.u.empty()) {
    out.x = sp.ToX(result.u.data());
    out.multipliers = result.multipliers;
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

bool IpoptAvailable(std::string* why) { return FindIpopt(why) != nullptr; }

}  // namespace sting

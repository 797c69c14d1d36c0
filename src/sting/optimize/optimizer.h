// `sting optimize`: the continuous solves (NLopt or Ipopt) of every material
// assignment, and the choice among them.
//
// Scaling: the solvers see u in [0, 1]^n, x = lower + u (upper - lower),
// an objective normalised by its value at the initial design (evaluator.h)
// and dimensionless constraints g(u) <= 0 (and h(u) = 0 for a total length).
//
// Material choice: the assignments are the product of the per-section
// candidate lists. Up to `max_enumeration` of them are all solved (in
// parallel threads, each with its own analyses); beyond, a coordinate
// descent starts from the problem's own materials and, section by section,
// tries every candidate with the others held, keeping a change when it
// improves the best feasible objective, until a full round changes nothing
// (a local optimum in the discrete space, reported as such).
//
// Honesty: each solve keeps the best feasible point it saw (the evaluator
// records every analysis), and its result is re-evaluated exactly; a
// candidate is feasible when the largest violation is at most 1e-6.
#pragma once

#include <Eigen/Dense>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "sting/model/problem.h"
#include "sting/optimize/evaluator.h"

namespace sting {

struct CandidateResult {
  std::vector<int> materials;              // index into each choice's candidates
  std::vector<std::string> material_names;  // per section
  std::string status;  // the solver's own words (e.g. "NLOPT_XTOL_REACHED", "Solve_Succeeded")
  bool solver_success = false;
  bool feasible = false;
  Eigen::VectorXd x;
  Evaluation evaluation;  // at x
  // Lagrange multipliers of the constraints (Ipopt; empty for NLopt).
  std::vector<double> multipliers;
  long evaluations = 0;  // analyses, finite-difference ones included
  int starts = 1;
  std::vector<double> history;  // objective of each solver iterate
  std::string error;            // an analysis or solver failure
  bool interrupted = false;     // Ctrl-C: stopped early (or never run)
};

struct GradientCheck {
  // The gradients the solvers get (analytic where they exist, else central
  // differences at 1e-6 of the range) against Richardson's fourth-order
  // stencil at 1e-3 of the range, at the initial design of the problem's own
  // materials, in the scaled variables: each entry's difference relative to
  // the largest entry of its row (objective, each constraint).
  double max_relative_difference = 0.0;
  std::string worst;  // "objective / r_end[section 0]" ...
};

struct OptimizeResult {
  std::vector<CandidateResult> candidates;
  int winner = -1;  // the best feasible, else the least infeasible
  std::string method;  // "enumeration" or "coordinate descent"
  std::optional<GradientCheck> gradient_check;
  long evaluations = 0;
  double seconds = 0.0;
  // One per objective term, in the term's SI unit: the objective minimised
  // is the sum of weight * term / scale (ObjectiveScales).
  std::vector<double> scales;
  bool interrupted = false;  // Ctrl-C: the finished candidates and the best so far
};

// `problem` must hold an optimize block (the solver settings are read from
// it). Throws NumericalError when no candidate could be analysed at all, and
// InterruptedError when an interrupt came before any was. After an
// interrupt (InterruptRequested()) it returns what it has: the finished
// candidates, the best point of the interrupted ones, the rest marked not
// run.
OptimizeResult Optimize(const Problem& problem);

// Whether Ipopt's module can be loaded (ipopt_adapter.h); why not in `why`.
bool IpoptAvailable(std::string* why);

// One continuous solve for one material assignment (for tests and the
// enumeration).
CandidateResult SolveCandidate(const Problem& problem, const std::vector<int>& materials,
                               const std::vector<double>& scales);

// The active constraints of an evaluation: |g| <= 1e-4 or an equality.
std::vector<std::string> ActiveConstraints(const Evaluation& e);

}  // namespace sting

// The analyses that an optimisation of a sting calls: a design vector x
// (the values of the `optimize` block's variables, SI) with a material
// assignment becomes a Problem; its objective and constraints are computed by
// the exact analyses of the other commands:
//   tip deflection / rotation   statics (SolveLoadCase), |z(0)|, |theta(0)|;
//   first frequency             lumped modes (C^-1 and the lumped masses) or
//                               the converged finite-element reference;
//   mass                        the sting's own mass (integral of rho A);
//   stress                      the largest outer-fibre stress of each
//                               section over its whole length (the statics'
//                               continuous search: every sampled piece
//                               refined by golden section), per load case;
//   divergence                  q_D of the lumped system (SolveDivergence at
//                               the flow's alpha_p at t = 0, q_max);
//   run time                    the transient of the simulation block.
// Every constraint is g(x) <= 0 in a dimensionless form (docs/commands/optimize.md lists
// them): stress/allowable - 1, 1 - f/f_min, m/m_max - 1, r/r_max - 1,
// 1 - wall/wall_min, margin_min - margin (divergence), and so on; the total
// length is an equality h(x) = L/L_target - 1 = 0.
//
// Gradients are central finite differences of these exact analyses with a
// step of 1e-6 of each variable's range (the responses are smooth in the
// radii and lengths between changes of the stress maximum's location; a
// forward difference is used where the central stencil would leave the
// bounds).
#pragma once

#include <Eigen/Dense>
#include <optional>
#include <string>
#include <vector>

#include "sting/model/problem.h"

namespace sting {

// The families of design constraints. Each is made by one piece of
// Evaluator::AnalyseProblem (evaluator.cc) and differentiated by one case of
// Evaluator::AnalyticGradients (sensitivities.cc); a switch over this enum
// dispatches both, so that the compiler names a family one of them misses.
enum class ConstraintKind {
  kWall,                // the hole's wall: r_hole + t_min <= r_min
  kEnvelope,            // the radius envelope at a node
  kLength,              // the total length
  kStress,              // a load case's stress in a section
  kFailureProbability,  // a load case's Weibull failure probability
  kFrequency,           // the first frequency
  kMass,                // the sting's mass
  kDivergence,          // the divergence margin
  kSettling,            // the transient settles before its window
  kTransientStress,     // the transient's least stress margin
  kTipDeflection,       // a load case's |z| at the tip
  kTipRotation,         // a load case's |theta| at the tip
};
const char* ToString(ConstraintKind k);

struct ConstraintValue {
  std::string name;   // "stress[condition 7, section 1]", "divergence_margin", ...
  double value = 0.0;  // g <= 0 feasible (h = 0 for an equality)
  bool equality = false;
  // The quantity and its limit, SI (for the report).
  double quantity = 0.0, limit = 0.0;
  ConstraintKind kind = ConstraintKind::kStress;
  // Where it binds (stress: the maximum; envelope: the worst point), and the
  // section (stress, envelope, wall; -1 for the others).
  double at_x_m = 0.0;
  int section = -1;
  // wall: whether r_start (else r_end) is the smaller radius.
  bool start_is_min = true;
  std::string load_case;  // stress
};

struct Evaluation {
  double objective = 0.0;              // the minimised weighted sum
  std::vector<double> terms;           // each term's value (SI; frequency as f)
  std::vector<ConstraintValue> constraints;
  double max_violation = 0.0;          // max(0, g) and |h|
  bool ok = true;                      // false: an analysis failed (see error)
  std::string error;
  // Responses for the report.
  double mass_kg = 0.0, frequency_Hz = 0.0, tip_deflection_m = 0.0, tip_rotation_rad = 0.0;
  std::optional<double> q_divergence_Pa;
};

class DesignSpace {
 public:
  // `base` must hold an optimize block. `materials`: one index per
  // MaterialChoice (into its candidates).
  DesignSpace(const Problem& base, std::vector<int> materials);

  int size() const { return static_cast<int>(lower_.size()); }
  const Eigen::VectorXd& lower() const { return lower_; }
  const Eigen::VectorXd& upper() const { return upper_; }
  // The problem's own values, clamped into the bounds.
  const Eigen::VectorXd& initial() const { return initial_; }
  // The problem at x: variables set, links resolved, materials assigned,
  // brittle safety factors applied, lumping boundaries scaled with the length.
  Problem Apply(const Eigen::VectorXd& x) const;
  const Problem& base() const { return base_; }
  const std::vector<int>& materials() const { return materials_; }
  std::vector<std::string> MaterialNames() const;  // per section
  // The (section, field) pairs that variable i sets: its own and, through
  // the links, those that follow it.
  const std::vector<std::pair<int, DesignField>>& driven(int i) const {
    return driven_[static_cast<std::size_t>(i)];
  }

 private:
  const Problem& base_;
  std::vector<int> materials_;
  Eigen::VectorXd lower_, upper_, initial_;
  std::vector<std::vector<std::pair<int, DesignField>>> driven_;
};

// The optimize block's brittle_safety_factor on the brittle materials: the
// larger of it and the factor they have (their own, else the problem's).
void ApplyBrittleFactor(Problem* p);

// The problem's own material for each choice (else the choice's first).
std::vector<int> OwnMaterials(const Problem& problem);

// The scale of each objective term: the block's, else the term's magnitude
// at the problem's own design (its values clamped into the bounds, its own
// materials), else 1.
std::vector<double> ObjectiveScales(const Problem& problem);

class Evaluator {
 public:
  // `scales`: one per objective term (ObjectiveScales), the same for every
  // material assignment so that their objectives compare.
  Evaluator(const DesignSpace& space, std::vector<double> scales);

  // The exact analyses at x (never throws for a failed analysis: ok = false;
  // throws InterruptedError once an interrupt is requested).
  Evaluation Evaluate(const Eigen::VectorXd& x);
  // The same analyses of a whole problem as given (the re-check of a
  // written design); the constraints are those of this space's block.
  Evaluation AnalyseProblem(Problem p) const;
  // Objective gradient and constraint Jacobian (rows in the order of
  // Evaluation::constraints): the analytic sensitivities where they exist
  // (and the solver settings ask for them), central differences for the rest.
  void Gradients(const Eigen::VectorXd& x, const Evaluation& at_x, Eigen::VectorXd* grad,
                 Eigen::MatrixXd* jacobian);
  // Central differences only (the reference of the gradient check).
  void FiniteDifferenceGradients(const Eigen::VectorXd& x, const Evaluation& at_x,
                                 Eigen::VectorXd* grad, Eigen::MatrixXd* jacobian);
  // The analytic sensitivities (sensitivities.cc): fills the entries it can
  // derive and marks them in done[i][0] (objective) and done[i][1 + j]
  // (constraint j) for variable i.
  void AnalyticGradients(const Eigen::VectorXd& x, const Evaluation& at_x, Eigen::VectorXd* grad,
                         Eigen::MatrixXd* jacobian, std::vector<std::vector<char>>* done) const;
  long evaluations() const { return evaluations_; }
  const DesignSpace& space() const { return space_; }
  // The best feasible design seen (max violation <= tol), if any.
  const std::optional<Eigen::VectorXd>& best_feasible() const { return best_x_; }
  double best_feasible_objective() const { return best_f_; }
  const Evaluation& best_feasible_evaluation() const { return best_e_; }
  double feasibility_tolerance() const { return tol_; }

 private:
  Evaluation Analyse(const Eigen::VectorXd& x) const;
  // The gradients with the analytic sensitivities or without them: the
  // entries these do not give by central differences.
  void Gradients(const Eigen::VectorXd& x, const Evaluation& at_x, Eigen::VectorXd* grad,
                 Eigen::MatrixXd* jacobian, bool analytic);
  // The weighted objective, the largest violation, and whether every value
  // is finite (ok = false with the reason when one is not).
  void Summarize(Evaluation& e) const;
  // Column i of the gradients by a central difference (one-sided at a bound).
  void Difference(const Eigen::VectorXd& x, const Evaluation& at_x, Eigen::Index i,
                  Eigen::VectorXd* grad, Eigen::MatrixXd* jacobian);
  const DesignSpace& space_;
  std::vector<double> scales_;
  long evaluations_ = 0;
  std::optional<Eigen::VectorXd> best_x_;
  double best_f_ = 0.0;
  Evaluation best_e_;
  double tol_ = 1e-6;
};

}  // namespace sting

// The optimiser's "max_failure_probability" constraint, value and gradient
// together (docs/commands/optimize.md).
//
// One row per load case, "failure_probability[CASE]". With B the total risk
// of rupture (P_f = 1 - exp(-B), beam/weibull.h) and B_max = -ln(1 - P_max),
//   g = (B / B_max)^(1/m) - 1 <= 0,
// m the smallest Weibull modulus of the design's sections: B is the m-th
// power of the stresses, so g + 1 scales like a stress ratio (like the stress
// constraint's sigma/allowable), smooth and well scaled however small P_max.
// Its derivative by a design parameter p is
//   dg/dp = (g + 1)/m * d ln B/dp,
// and at a fixed moment field (the loads of a case without self-weight do not
// depend on the radii: the cantilever is statically determinate) d ln B/dp is
// the share-weighted integrand derivative of weibull.h, with the radius
// r(x) = r_s + (r_e - r_s) xi, xi = (x - x_0)/length, moved by
//   dr/dr_s = 1 - xi, dr/dr_e = xi, dr'/dr_s = -1/length, dr'/dr_e = 1/length,
// and the hole by dr_h/dr_h = 1 (and, through links, every field a variable
// drives). A length variable (which moves every station) and a load case
// with self-weight (whose moment follows the radii) are left to central
// differences, as for the stress constraint.
#pragma once

#include <utility>
#include <vector>

#include "sting/beam/beam_model.h"
#include "sting/model/problem.h"
#include "sting/optimize/evaluator.h"

namespace sting {

struct FailureConstraintRow {
  ConstraintValue value;
  // With `driven`: dg/dx_i per variable, and whether it is analytic (else
  // central differences decide).
  std::vector<double> gradient;
  std::vector<char> analytic;
};

// The rows of max_failure_probability of `oc` (none without it), for the
// design `p` and its beam. `driven` (DesignSpace::driven of each variable), when given,
// asks for the gradient.
std::vector<FailureConstraintRow> FailureProbabilityConstraint(
    const Problem& p, const BeamModel& model, const OptimizeConstraints& oc,
    const std::vector<std::vector<std::pair<int, DesignField>>>* driven = nullptr);

}  // namespace sting

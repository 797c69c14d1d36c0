// Weibull weakest-link failure probability of the brittle sections of a
// sting (two-parameter Weibull, tensile bending stress only), integrated
// exactly over the annular cross-section and along the piecewise geometry.
//
// Weakest link. A material whose specimens of effective volume V_s fail with
// probability 1 - 1/e at the stress sigma_theta (material.h,
// WeibullStrength) gives a body under the tensile stress field sigma the
// survival probability exp(-B), with the risk of rupture
//   B = (1/V_s) int_{sigma > 0} (sigma / sigma_theta)^m dV,
// and surface flaws the same with the specimens' effective area A_s and an
// integral over the surface. Independent links multiply their survivals, so
// the risks of the sections add: P_f = 1 - exp(-sum_k B_k).
//
// The cross-section. The beam stress at height z of the section at x is
// sigma = M(x) z / I(x). In polar coordinates (rho, phi) with z = rho sin phi
// the tensile half is 0 < phi < pi (M > 0; the other half when M < 0), so
// over the annulus r_h < rho < r(x)
//   int (sigma/sigma_theta)^m dA
//     = (|M|/(I sigma_theta))^m int_0^pi sin^m phi dphi int_{r_h}^r rho^(m+1) drho
//     = (sigma_max(x)/sigma_theta)^m S_m r^2 (1 - (r_h/r)^(m+2)) / (m + 2),
// with sigma_max(x) = |M| r / I the outer-fibre stress and
//   S_m = int_0^pi sin^m phi dphi = sqrt(pi) Gamma((m+1)/2) / Gamma(m/2 + 1)
// (a Beta function; S_0 = pi, S_1 = 2, S_m = (m-1)/m S_{m-2}). On the outer
// surface sigma = sigma_max(x) sin phi, and the slanted surface element of a
// frustum is r dphi ds with ds = sqrt(1 + r'^2) dx:
//   int (sigma/sigma_theta)^m dS = (sigma_max(x)/sigma_theta)^m S_m r sqrt(1 + r'^2) dx.
// (The hole's surface and the end faces are not counted: the ends are in
// the balance and the support, the hole is less stressed than the outside.)
//
// Along x. What remains is int g(x) |M(x)|^m dx with g smooth on every
// quadrature piece of the statics (beam_model.h: its grading keeps every
// piece within its distance to the nearest pole, here where r = r_h or r =
// 0, of I^-m and of the powers of r). |M|^m is smooth except where M
// vanishes, where it behaves as |x - x0|^m, a branch point for non-integer m
// that Gauss-Legendre resolves only algebraically. Every piece is therefore
// split at the roots of M (sign changes between its nodes, located by the
// Illinois method on the closed-form moment), and each part is graded
// geometrically toward an end where |M| is small (below half its largest
// sampled value, so the root of M's continuation lies within the part's
// length): parts [c + h 2^-(k+1), c + h 2^-k], k = 0..K-1, are each as long
// as their distance from c, which a 16-point rule integrates to round-off
// (Bernstein ellipse parameter 3 + sqrt 8), and the last part [c, c + h 2^-K]
// holds 2^-K(m+1) of the part's integral, below 1e-16 for K(m + 1) >= 52.
// The same holds for the positive part max(M, 0)^m (a stress envelope).
//
// Scaling. Each section's integral is formed relative to its largest
// sampled stress sigma_ref, J = int (sigma/sigma_ref)^m dV (a volume, the
// effective volume), and B = exp(m ln(sigma_ref/sigma_theta) + ln(J/V_s)),
// so that no power leaves double range however large the stresses.
#pragma once

#include <functional>
#include <limits>
#include <vector>

#include "sting/beam/beam_model.h"

namespace sting {

struct Loads;

// S_m = int_0^pi sin^m phi dphi = sqrt(pi) Gamma((m+1)/2) / Gamma(m/2 + 1).
double SinePowerIntegral(double m);

// The bending moment along the sting: M(x); at a load point, with
// root_side the value just root-side of x (the load counted), else the
// value just tip-side.
using MomentFunction = std::function<double(double x, bool root_side)>;

// Which fibres a moment field loads: those in tension under M of either sign
// (the static stress, |M|), or only those in tension under positive M (the
// upper fibres' stress envelope of a run, max(M, 0)).
enum class MomentPart { kMagnitude, kPositive };

// A quadrature node of a brittle section: int g |M|^m dx ~ sum weight g(x) moment^m.
struct WeibullNode {
  int section = 0;
  double x = 0.0;
  double weight = 0.0;
  double moment = 0.0;  // |M| (or max(M, 0)) at x, >= 0
};

// Every section with a Weibull strength.
bool HasWeibullSections(const BeamModel& model);

// Appends the nodes of every Weibull section's pieces of `d` (whose
// breakpoints must hold every point where M or M' jumps: the load points).
void AppendWeibullNodes(const BeamModel& model, const Discretization& d,
                        const MomentFunction& moment, MomentPart part,
                        std::vector<WeibullNode>* nodes);

struct SectionFailure {
  int section = 0;
  double probability = 0.0;  // 1 - exp(-risk) of this section alone
  double log_risk = -std::numeric_limits<double>::infinity();  // ln B_k
  // The reference stress: the section's largest (tensile) stress.
  double max_stress_Pa = 0.0;
  // int (sigma / max_stress)^m over the tensile part, m^3 (volume flaws) or
  // m^2 (surface flaws); 0 when the section carries no stress.
  double effective_size = 0.0;
  // sigma_theta (V_s / effective_size)^(1/m): the largest stress at which
  // the section fails with probability 1 - 1/e (infinite without stress).
  double equivalent_strength_Pa = std::numeric_limits<double>::infinity();
};

struct FailureProbability {
  double value = 0.0;  // 1 - exp(-sum B_k)
  double log_risk = -std::numeric_limits<double>::infinity();  // ln sum B_k
  std::vector<SectionFailure> sections;  // the Weibull sections, in order
};

// The failure probability of the nodes' field. `section_max_stress` (per
// section, when known exactly: the statics' continuous maximum) sets each
// section's reference stress; otherwise the largest sampled stress does.
FailureProbability EvaluateFailure(const BeamModel& model, const std::vector<WeibullNode>& nodes,
                                   const std::vector<double>* section_max_stress = nullptr);

// How a parameter p moves the geometry at a station of a section: dr(x)/dp
// (outer radius), dr_h/dp and dr'/dp (the slope of the radius).
struct GeometryDerivative {
  double radius = 0.0, hole = 0.0, slope = 0.0;
};

// d ln B / dp at a fixed moment field (the nodes), B the total risk of
// `at` = EvaluateFailure(model, nodes): per node the integrand's
// logarithmic derivatives (docs/commands/optimize.md, "max_failure_probability")
//   volume:  d ln f/dr = (m+2) / (r (1 - rho^(m+2))) - m pi r^3 / I,
//            d ln f/dr_h = -(m+2) rho^(m+1) / (r (1 - rho^(m+2))) + m pi r_h^3 / I,
//   surface: d ln f/dr = (m+1)/r - m pi r^3 / I, d ln f/dr_h = m pi r_h^3 / I,
//            d ln f/dr' = r' / (1 + r'^2),
// (rho = r_h / r, I = pi/4 (r^4 - r_h^4)), weighted by each node's share of B.
double LogRiskDerivative(const BeamModel& model, const std::vector<WeibullNode>& nodes,
                         const FailureProbability& at,
                         const std::function<GeometryDerivative(int section, double x)>& field);

// The quadrature of a load set (the statics' closed-form moment; the
// breakpoints at the load points).
std::vector<WeibullNode> WeibullNodesOfLoads(const BeamModel& model, const Loads& loads);
// Its failure probability (reference stresses sampled).
FailureProbability FailureProbabilityOfLoads(const BeamModel& model, const Loads& loads);

}  // namespace sting

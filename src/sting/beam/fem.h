// A converged continuous-beam reference for the natural frequencies: a
// beam finite-element model refined until it no longer changes.
//
// Stiffness. Each element's stiffness is the inverse of its exact
// flexibility (the unit-load integrals of statics.h, clamped at its root end:
// f = int [[u^2, u], [u, 1]]/EI du, plus int 1/(kappa G A) on the deflection
// for Timoshenko theory), mapped to the four nodal DOFs by the rigid-body
// transformation. For a uniform element this is the familiar cubic Hermite
// stiffness; for a frustum it is exact rather than interpolated, so the same
// numbers come out of the statics and of this model.
//
// Mass. Consistent with the cubic Hermite shape functions (Przemieniecki,
// Theory of Matrix Structural Analysis, Ch. 11): on an element of length l
// with xi = (x - a)/l, w = N1 w_a + N2 s_a + N3 w_b + N4 s_b (s = dw/dx =
// -theta), N1 = 1 - 3xi^2 + 2xi^3, N2 = l (xi - 2xi^2 + xi^3), N3 = 3xi^2 -
// 2xi^3, N4 = l (xi^3 - xi^2), and
//   m_e = int rho A N N^T dx [+ int rho I N' N'^T dx],
// the bracket being the cross-sections' rotary inertia (the "Rayleigh beam";
// the lumps carry it too, so it is on by default). rho A is a quadratic on a
// frustum, so 6-point Gauss integrates it exactly.
//
// Nodes sit at every section end, mass station and joint; a joint splits its
// node into a model side and a root side tied by its springs (strain energy
// 1/2 k_z (w_m - w_r)^2 + 1/2 k_theta (s_m - s_r)^2). A mass at station x
// (model side of a joint; at x < 0 moved rigidly to x = 0) adds
// [[m, m dx], [m dx, Iy]] on (w, s), from z_cg = w + dx s. The root node is
// clamped (a joint at x = L makes it elastic).
//
// Timoshenko theory adds shear deformation: w and the cross-section rotation
// psi are independent, U = 1/2 int [EI psi'^2 + kappa G A (w' - psi)^2] dx and
// T = 1/2 int [rho A wdot^2 + rho I psidot^2] dx. Each element interpolates
// w and psi with the exact homogeneous static solution for its midpoint
// properties (w cubic, psi quadratic, constant shear strain: Reddy's
// interdependent interpolation element, free of shear locking) for its
// consistent mass, integrated with the true varying properties; it reduces
// to the Hermite one as kappa G A grows. G = E / (2 (1 + nu)); kappa for a hollow circle is Cowper's (J.
// Appl. Mech. 33, 1966): 6 (1 + nu)(1 + m^2)^2 / [(7 + 6 nu)(1 + m^2)^2 +
// (20 + 12 nu) m^2], m = r_hole / r.
//
// The first modes of K phi = omega^2 M phi come from subspace iteration
// (Bathe, Finite Element Procedures, 11.6) on a sparse Cholesky factorisation
// of K. The mesh is refined by halving every element until each requested
// frequency changes by less than the tolerance; Hermite elements converge as
// h^4 in frequency, so the last change over-estimates the remaining error
// about fifteen-fold (Timoshenko's mass interpolation converges as h^2 for
// the higher modes, so it needs more elements). Round-off limits the
// attainable agreement (about 1e-7 relative at 256 elements, growing some
// 16-fold per halving), so the refinement also stops, unconverged, at the
// best mesh when the change grows again.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "sting/beam/beam_model.h"
#include "sting/model/analysis.h"
#include "sting/model/problem.h"

namespace sting {

// Cowper's shear coefficient of a hollow circle (hole ratio m = r_hole / r).
double CowperShearCoefficient(double poisson_ratio, double hole_ratio);

struct FiniteElementSolution {
  std::vector<double> frequencies_Hz;
  int elements = 0;
  int dofs = 0;
  std::vector<double> node_x_m;           // model side of each node
  Eigen::MatrixXd z_shapes, theta_shapes;  // nodes x modes, mass-normalised
  std::vector<double> participation;
  std::vector<double> effective_mass_kg;
  double total_mass_kg = 0.0;  // of the free DOFs, in a unit translation
};

// One mesh: every interval between nodes divided into equal elements no
// longer than max_element_length_m. Throws NumericalError when K is not
// positive definite or the subspace iteration fails.
FiniteElementSolution SolveFiniteElement(const Problem& problem, const BeamModel& model,
                                         double max_element_length_m, int count,
                                         BeamTheory theory, double ritz_tolerance = 1e-11);

struct ReferenceOptions {
  int count = 6;              // modes to converge
  double tolerance = 1e-6;    // relative change of every requested frequency
  BeamTheory theory = BeamTheory::kRayleigh;
  int initial_elements = 8;   // over the whole length
  int max_elements = 8192;
  // The frequencies only, extrapolated (Richardson) from the last two
  // meshes, their error taken as c h^extrapolation_order; the meshes are
  // then nested (each refinement halves every element) and the tolerance
  // applies to the change of the extrapolated values. The mode shapes stay
  // those of the finest mesh.
  bool extrapolate = false;
  double extrapolation_order = 2.0;
};

struct ReferenceModes {
  FiniteElementSolution solution;
  bool converged = false;
  double relative_change = 0.0;  // largest, at the last refinement
  int refinements = 0;
  BeamTheory theory = BeamTheory::kRayleigh;
  bool extrapolated = false;  // solution.frequencies_Hz extrapolated (ReferenceOptions)
};

ReferenceModes ConvergedReference(const Problem& problem, const BeamModel& model,
                                  const ReferenceOptions& options = {});

}  // namespace sting

// A converged continuous-beam reference for the natural frequencies: an
// Euler-Bernoulli finite-element model with cubic Hermite elements and
// consistent mass (Przemieniecki, Theory of Matrix Structural Analysis,
// Ch. 5 and 11).
//
// On an element of length l with xi = (x - a)/l, the deflection is
// w = N1 w_a + N2 s_a + N3 w_b + N4 s_b (s = dw/dx = -theta), with
// N1 = 1 - 3xi^2 + 2xi^3, N2 = l (xi - 2xi^2 + xi^3), N3 = 3xi^2 - 2xi^3,
// N4 = l (xi^3 - xi^2). Then
//   k_e = int EI N'' N''^T dx,   m_e = int rho A N N^T dx [+ int rho I N' N'^T dx],
// the bracket being the cross-sections' rotary inertia (the "Rayleigh beam";
// the lumps carry it too, so it is on by default). EI is a quartic and rho A
// a quadratic on a frustum, so 6-point Gauss integrates every element matrix
// exactly. Nodes sit at every section end, mass station and joint; a joint
// splits its node into a model side and a root side tied by its springs
// (strain energy 1/2 k_z (w_m - w_r)^2 + 1/2 k_theta (s_m - s_r)^2). A mass at
// station x (model side of a joint; at x < 0 moved rigidly to x = 0) adds
// [[m, m dx], [m dx, Iy]] on (w, s), from z_cg = w + dx s. The root node is
// clamped (a joint at x = L makes it elastic).
//
// The first modes of K phi = omega^2 M phi come from subspace iteration
// (Bathe, Finite Element Procedures, 11.6) on a sparse Cholesky factorisation
// of K. The mesh is refined by halving every element until each requested
// frequency changes by less than the tolerance; Hermite elements converge as
// h^4 in frequency, so the last change over-estimates the remaining error
// about fifteen-fold.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "sting/beam/beam_model.h"
#include "sting/model/problem.h"

namespace sting {

enum class BeamTheory {
  kEulerBernoulli,  // bending only, no cross-section rotary inertia
  kRayleigh,        // bending with the cross-sections' rotary inertia rho I
};
std::string ToString(BeamTheory theory);
// Throws std::invalid_argument listing the valid spellings.
BeamTheory BeamTheoryFromString(const std::string& text);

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
// longer than max_element_length_m.
FiniteElementSolution SolveFiniteElement(const Problem& problem, const BeamModel& model,
                                         double max_element_length_m, int count,
                                         BeamTheory theory);

struct ReferenceOptions {
  int count = 6;              // modes to converge
  double tolerance = 1e-6;    // relative change of every requested frequency
  BeamTheory theory = BeamTheory::kRayleigh;
  int initial_elements = 8;   // over the whole length
  int max_elements = 16384;
};

struct ReferenceModes {
  FiniteElementSolution solution;
  bool converged = false;
  double relative_change = 0.0;  // largest, at the last refinement
  int refinements = 0;
  BeamTheory theory = BeamTheory::kRayleigh;
};

ReferenceModes ConvergedReference(const Problem& problem, const BeamModel& model,
                                  const ReferenceOptions& options = {});

}  // namespace sting

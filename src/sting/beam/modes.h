// Natural frequencies and mode shapes of the lumped sting-model system
// (report Section 2.4; MATVEC).
//
// Lumped 2n-DOF model. The generalised coordinates are z_i and theta_i at
// each lump station (the order of C: z_1..z_n, theta_1..theta_n). A lump of
// mass m with its mass centre offset (dx, dz) from the station and pitch
// inertia Iy about the station moves its mass centre by z - dx theta
// vertically and dz theta axially (small rotation, theta nose-up), so its
// kinetic energy is
//   T = 1/2 [ m zdot^2 - 2 m dx zdot thetadot + Iy thetadot^2 ],
// the 2 x 2 mass block [[m, -m dx], [-m dx, Iy]] (the coupling m_i xbar_i of
// the report's Eq. 17, with xbar = -dx measured positive toward the nose).
// With K = C^-1 the free vibrations satisfy K phi = omega^2 M phi, that is
// C M phi = lambda phi with lambda = 1/omega^2. M may be singular (a point
// mass without inertia leaves its rotation massless): massless directions
// give lambda = 0 and are not modes. With C = F F^T (pivoted LDL^T) and
// phi = F y the problem is F^T M F y = lambda y, symmetric; K is never
// formed, so nearly coincident stations (C nearly singular) cost nothing.
//
// Translational model (the report's Eq. 11): z DOFs only, every lump a point
// mass at its mass centre, [CTF_ij m_j] z = Lambda z with Lambda = 1/omega^2,
// solved in the symmetric form M^1/2 CTF M^1/2 y = Lambda y.
//
// Shapes are mass-normalised (phi^T M phi = 1) and signed so that the largest
// |z| component is positive. Participation in a unit translation r of the
// whole sting (z = 1 at every lump, theta = 0): Gamma_k = phi_k^T M r; the
// effective mass Gamma_k^2 summed over all modes is the total lumped mass.
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "sting/beam/beam_model.h"
#include "sting/beam/lumping.h"
#include "sting/model/problem.h"

namespace sting {

struct ModalResult {
  std::vector<double> frequencies_Hz;  // ascending
  Eigen::MatrixXd shapes;               // one column per mode
  std::vector<double> participation;    // Gamma_k
  std::vector<double> effective_mass_kg;
  double total_mass_kg = 0.0;
  std::vector<double> stations_m;  // where the DOFs are
};

// The 2n x 2n lumped mass matrix, in the DOF order of C.
Eigen::MatrixXd LumpedMassMatrix(const std::vector<Lump>& lumps);

// The first `count` modes of C M phi = phi / omega^2 (C the flexibility
// matrix). Throws NumericalError if C is not positive semi-definite.
ModalResult SolveLumpedModes(const Eigen::MatrixXd& C, const Eigen::MatrixXd& M,
                             const std::vector<double>& stations_m, int count);

// Lumps and stiffness from the problem, then SolveLumpedModes.
ModalResult LumpedModes(const Problem& problem, const BeamModel& model, int count);

// The point masses of the translational model: each lump at its mass centre;
// all of the rigid extension's mass in one point at its combined centre.
struct PointMass {
  double x_m = 0.0;
  double mass_kg = 0.0;
};
std::vector<PointMass> TranslationalMasses(const std::vector<Lump>& lumps,
                                           double length_m);

// The report's Eq. (11) form.
ModalResult TranslationalModes(const Problem& problem, const BeamModel& model,
                               int count);

}  // namespace sting

// Rayleigh's first natural frequency (report Eq. 4) from the static
// self-weight deflection curve, with and without the concentrated masses.
//
// With the static deflection z(x) under gravity as the trial shape, Rayleigh's
// quotient is omega^2 = 2 U / (2 T / omega^2):
//   omega^2 = [ int_0^L M^2/EI dx + sum_J (M_J^2/k_theta + V_J^2/k_z) ]
//           / [ int_0^L z^2 mu dx
//               + sum_i (m_i z_i^2 - 2 m_i dx_i z_i theta_i + Iy_i theta_i^2) ],
// M the bending moment of the gravity loads. The first numerator term and the
// z^2 terms are the report's Eq. 4. Two additions, both exact consequences of
// the same quotient: the strain energy of joint springs, and the kinetic
// energy of each mass as a rigid body attached at its station (z_i, theta_i
// the station's deflection and rotation, dx_i its cg offset, Iy_i its pitch
// inertia about the station); a point mass at its cg with Iy_cg = 0 reduces
// to the report's m_i z_cg^2. Rayleigh's quotient is an upper bound of the
// exact first frequency of the same system; the report found it about 6 %
// high against the lumped eigen-solution (Section 2.2, Fig. 4).
//
// z at the quadrature nodes comes from the Gauss integration matrices
// (quadrature.h): exact for the degree-15 interpolant of M/EI on each piece.
#pragma once

#include "sting/beam/beam_model.h"
#include "sting/model/problem.h"

namespace sting {

struct RayleighResult {
  double frequency_Hz = 0.0;                 // with the masses
  double frequency_without_masses_Hz = 0.0;  // the bare sting
};

RayleighResult RayleighFrequency(const Problem& problem, const BeamModel& model);

// Rayleigh's quotient (omega^2, rad^2/s^2) of the gravity deflection curve,
// with or without the masses.
double RayleighOmegaSquared(const Problem& problem, const BeamModel& model,
                            bool include_masses);

}  // namespace sting

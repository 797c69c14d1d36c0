// Flexibility influence coefficients C (report Eqs. 6 and 7) and the
// stiffness matrix K = C^-1 (Eqs. 8 and 9) at a set of stations.
//
// Rows and columns are ordered z_1..z_n, theta_1..theta_n (theta in rad):
//   C = [ CTF  CTM ]   CTF_ij: z at i per unit force at j,
//       [ CAF  CAM ]   CTM_ij: z at i per unit moment at j,
//                      CAF_ij: theta at i per unit force at j,
//                      CAM_ij: theta at i per unit moment at j.
// By the unit-load theorem (see statics.h), with m = max(a_i, a_j),
//   CTF_ij = int_m^L (x - a_i)(x - a_j)/EI dx,  CTM_ij = int_m^L (x - a_i)/EI,
//   CAF_ij = int_m^L (x - a_j)/EI,              CAM_ij = int_m^L 1/EI,
// plus, for each joint at x_J >= m, (x_J - a_i)(x_J - a_j)/k_theta + 1/k_z,
// (x_J - a_i)/k_theta, (x_J - a_j)/k_theta and 1/k_theta respectively.
// Each integral is summed piece by piece from local moments
// mu_p = int_piece (x - x_k)^p / EI (x_k the piece's tip-side end) as
//   mu_2 + (d_i + d_j) mu_1 + d_i d_j mu_0,   d = x_k - a >= 0,
// a sum of non-negative terms (no cancellation), and the expressions are
// symmetric in (i, j) operation by operation, so C is symmetric exactly: the
// report had to symmetrise its round-off (Section 2.3); we need not.
#pragma once

#include <Eigen/Dense>
#include <functional>
#include <vector>

#include "sting/beam/beam_model.h"

namespace sting {

struct InfluenceResult {
  std::vector<double> stations_m;
  Eigen::MatrixXd C;  // SI: m/N, 1/N, rad/N, rad/(N m)
  Eigen::MatrixXd K;  // C^-1
  // max |C - C^T| / max |C|.
  double symmetry_error = 0.0;
  // max |K - K^T| / max |K|.
  double stiffness_symmetry_error = 0.0;
  // max |C K - I|.
  double identity_error = 0.0;
  // Reciprocal condition number estimate of C (1-norm, from its Cholesky
  // factorisation).
  double rcond = 0.0;
};

// Checks that the stations give a non-singular C: each at or ahead of the
// root, distinct, at most one on the rigid extension x <= 0 (one rigid body),
// and none at a clamped root. Throws std::invalid_argument with the reason.
void CheckInfluenceStations(const BeamModel& model,
                            const std::vector<double>& stations_m);

// The flexibility matrix alone (no inversion).
Eigen::MatrixXd FlexibilityMatrix(const BeamModel& model,
                                  const std::vector<double>& stations_m);

// The same integrals of the unit-load moments, m_i m_j w(x) dx, with w(x)
// = weight(section, x, 1/EI(x)) in place of 1/EI and without the joints'
// springs. C is linear in 1/EI, so with w = d(1/EI)/dp this is dC/dp for
// any parameter p of the sections' shapes (the optimiser's sensitivities).
Eigen::MatrixXd WeightedFlexibility(
    const BeamModel& model, const std::vector<double>& stations_m,
    const std::function<double(int section, double x, double inv_EI)>& weight);

// Rotations at arbitrary points per unit load at the stations: row p,
// column j is theta(points[p]) per unit force at station j, column n + j per
// unit moment there (the CAF and CAM of a point that is no station). A point
// on the rigid extension (x < 0) rotates as x = 0.
Eigen::MatrixXd RotationInfluence(const BeamModel& model,
                                  const std::vector<double>& stations_m,
                                  const std::vector<double>& points_m);

// C, K and the checks. Throws NumericalError if C is not positive definite.
InfluenceResult ComputeInfluence(const BeamModel& model,
                                 const std::vector<double>& stations_m);

}  // namespace sting

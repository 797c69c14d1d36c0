// Quasi-steady aerodynamic loads on the lumped sting-model system, as
// generalized forces Q on the coordinates q = (z_1..z_n, theta_1..theta_n)
// of the lumps (report Section 2.5.4.1).
//
// Derivation (static part, used by divergence and trim; the rate terms of
// Eqs. 23, 27, 29 and 30 are added by the transient).
//
//  * A body on mass b whose station x_b belongs to lump i (x_b = x_i, or
//    on the rigid extension where the lump stands at x_i) sees
//      alpha_T = alpha_p + theta_i                                (Eq. 29)
//    and carries N = q S C_N(alpha_T) at x_b and M = q S d C_m(alpha_T)
//    nose-up (Eqs. 22 to 28). Moved to the lump's station (a rigid
//    transfer), they are Q_{z_i} += N, Q_{theta_i} += M + N (x_i - x_b): an
//    upward force ahead of the station pitches nose-up.
//
//  * Sting airloads (Eq. 41c): lump j of the sting carries C_j N_T1 at its
//    station, N_T1 the normal force of bodies[0] (the model), no moment.
//
//  * Axial force AF = q S C_A (Eq. 32) acts aft along the body's axis: in
//    the sting frame F = AF (1, -theta_i). Its virtual work is
//      dW = AF du - AF theta_i dz_b,   z_b = z_i - (x_b - x_i) theta_i,
//    with u the aft displacement of the body's point, which is the beam's
//    shortening between it and the root, u = 1/2 int_{x_b}^{L} theta(x)^2 dx
//    (theta on the rigid extension is theta at x = 0). Between lumps the
//    rotation field is that of the lumped loads that hold the system at q,
//    theta(x) = r(x)^T K q (r the rotation influence row of x), so
//      u = 1/2 q^T G q,   G = K H K,   H = int r r^T dx,
//    and the generalized force is
//      Q_AF = AF [G q - theta_i (e_{z_i} - (x_b - x_i) e_{theta_i})].
//    The first term (the beam-column effect) destabilises, the second (the
//    follower's transverse component) stabilises; on a cantilever's first
//    mode the sum is q^T Q = AF int theta (theta - theta_1) dx <= 0 when
//    theta peaks at the model, which is the report's "stabilizing
//    influence" of the axial-force moment AF [x_i theta_1 - (z_1 - z_i)]
//    (Eq. 25, Fig. 7). The tests check the whole against the closed form of
//    a cantilever under a tip follower force (a beam-column).
//
// All static forces are q_inf times a function of (alpha_p, q); their
// Jacobian at fixed q_inf is q_inf A(alpha_p, q), A the aerodynamic
// stiffness matrix of the divergence problem K x = q_D A x.
#pragma once

#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

#include "sting/beam/beam_model.h"
#include "sting/beam/lumping.h"
#include "sting/core/errors.h"
#include "sting/model/problem.h"

namespace sting {

// An angle of attack outside a coefficient table.
class TableRangeError : public NumericalError {
 public:
  using NumericalError::NumericalError;
};

// C(alpha) and dC/dalpha. Throws TableRangeError (naming the table's JSON
// pointer and `what`) when alpha lies outside a table.
struct CurvePoint {
  double value = 0.0;
  double slope = 0.0;
};
// `body` and `coefficient` only name the curve in the error (no string is
// built on the way: this runs in every right-hand side of the transient).
CurvePoint EvaluateCurve(const CoefficientCurve& curve, double alpha_rad,
                         const std::string& body, const char* coefficient);

struct BodyOnLump {
  int body = 0;      // index in aerodynamics.bodies
  int lump = 0;      // 0-based lump index
  double x_b = 0.0;  // the body's station
  double offset_m = 0.0;  // x_i - x_b
};

// What a lumped system reads of the problem's aerodynamics, copied so that
// the system outlives, and moves apart from, the problem it came from (the
// flow and the measured histories, which may be long, stay in the problem).
struct AeroBodies {
  std::vector<AeroBody> bodies;  // bodies[0] is the model
  StingAirloads sting;
};

struct AeroSystem {
  int n = 0;  // lumps
  std::vector<double> stations_m;
  std::shared_ptr<const AeroBodies> aero;  // null without an aerodynamics block
  std::vector<BodyOnLump> bodies;
  // Sting airload coefficient C_j of each lump (0 where none) and the
  // exposed planform area each was estimated from or distributed by (0 when
  // given).
  std::vector<double> sting_C;
  std::vector<double> sting_planform_m2;
  double sum_C = 0.0;
  // u = 1/2 q^T G q for each body with C_A != 0 (empty otherwise).
  std::vector<Eigen::MatrixXd> shortening;
};

// The sting airload coefficients C_j of the lumps (aerodynamics.h,
// StingAirloads) and the exposed planform area each comes from (0 when
// given). Throws InputError when an estimate finds the model's C_N at the
// reference angle not positive.
struct StingLoadCoefficients {
  std::vector<double> C;
  std::vector<double> planform_m2;
  double sum = 0.0;
};
StingLoadCoefficients StingAirloadCoefficients(const Problem& problem, const BeamModel& model,
                                               const std::vector<Lump>& lumps);

// Maps the bodies onto the lumps, sets the sting airload coefficients and,
// for bodies with an axial force, the shortening matrices. K is the lumped
// stiffness (ComputeInfluence(...).K at the lump stations). Throws
// InputError for a body whose mass is no lump and when an estimate needs the
// model's C_N at the reference angle and finds it not positive.
AeroSystem BuildAeroSystem(const Problem& problem, const BeamModel& model,
                           const std::vector<Lump>& lumps, const Eigen::MatrixXd& K);

struct BodyLoads {
  double alpha_T_rad = 0.0;
  double normal_N = 0.0;   // N_T at the body's station
  double moment_Nm = 0.0;  // M_T about it, nose-up
  double axial_N = 0.0;    // AF, aft
};

struct StaticAeroForces {
  Eigen::VectorXd Q;     // generalized forces, 2n
  Eigen::MatrixXd dQdq;  // Jacobian at fixed q_inf and alpha_p
  Eigen::VectorXd dQdalpha;  // derivative by alpha_p
  std::vector<BodyLoads> bodies;
  std::vector<double> sting_normal_N;  // per lump
};

// The static (rate-free) loads at dynamic pressure q_inf, sting pitch alpha_p
// and lump state x.
StaticAeroForces EvaluateStaticAero(const AeroSystem& system, double q_inf,
                                    double alpha_p, const Eigen::VectorXd& x);

}  // namespace sting

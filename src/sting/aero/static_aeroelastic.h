// Static aeroelasticity of the lumped sting-model system: divergence and
// trim (the report's Section 3.1: "in order to initially set alpha_p before
// the run, theta_1 must be computed").
//
// Equilibrium. With lumped stiffness K = C^-1 and the static aerodynamic
// forces Q(x; q_inf, alpha_p) of aero_system.h, the deflection x satisfies
//   K x = Q(x) + K x_g   <=>   F(x) = x - C Q(x) - x_g = 0,
// x_g the deflection under gravity (exact, from the continuous statics) when
// weight is included. The flexibility form needs no K and is well scaled.
// Newton's method on F with the exact Jacobian I - C dQ/dx; one step solves
// the linear case.
//
// Divergence. Linearised about the undeflected state at a given alpha_p,
// dQ/dx = q_inf A, and the deflection grows without bound when
// K - q_inf A is singular: K x = q_D A x, i.e. C A x = mu x with
// q_D = 1 / mu for the largest real positive eigenvalue mu of C A (complex
// pairs are no static divergence). A has non-zero columns only at the
// rotations of the aerodynamic bodies (plus the axial-force shortening term,
// which fills it): when r << 2n columns are non-zero, the non-zero
// eigenvalues of C A are those of its r x r block on those columns, and
// x = C A_J v / mu recovers the shape. The single-body case is the closed form
//   q_D = 1 / [S C_N_alpha (C_thetaF + e C_thetaM)],
// e = d C_m_alpha / C_N_alpha the centre of pressure ahead of the station.
#pragma once

#include <Eigen/Dense>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "sting/aero/aero_system.h"
#include "sting/beam/influence.h"
#include "sting/beam/lumping.h"
#include "sting/beam/statics.h"
#include "sting/core/enum_names.h"
#include "sting/model/units.h"

namespace sting {

// The divergence root under refinement (SolveDivergenceRefined). Without an
// axial force the lumped root is exact for the loads at their stations (C is
// the continuous beam's flexibility, A acts at the stations only). With one,
// the shortening term integrates the rotation field between stations as the
// static shapes of loads at the stations, while the beam-column's own shape
// is cos kx, sin kx (k^2 = AF / EI): the root depends on the station spacing
// h and is meaningless once k h is large. Each interval between stations
// (and the last one to the root) is split into f = 2, 4, 8, 16 equal parts by
// stations that carry no mass or load, and the root is accepted when two
// successive levels agree within `tolerance` (or both have none).
struct DivergenceRefinement {
  enum class Status {
    kExact,         // no axial force: nothing to refine
    kConverged,     // two successive levels agree
    kNotConverged,  // no two successive levels agree up to f = 16
    kUnchecked,     // too many stations to refine
  };
  Status status = Status::kExact;
  double tolerance = 1e-3;
  struct Level {
    int factor = 1;     // every interval split in `factor`
    int stations = 0;
    double q_Pa = 0.0;  // the root; infinite when none
    // k L = int sqrt(AF(x) / EI(x)) dx from the body to the root at that
    // root (the beam-column's phase; 0 when none).
    double kL = 0.0;
  };
  std::vector<Level> levels;   // levels[0]: the lumped model itself
  double relative_change = 0.0;  // of the last two levels' roots (inf if one has none)
};

inline constexpr EnumName<DivergenceRefinement::Status> kRefinementStatusNames[] = {
    {DivergenceRefinement::Status::kExact, "exact"},
    {DivergenceRefinement::Status::kConverged, "converged"},
    {DivergenceRefinement::Status::kNotConverged, "not_converged"},
    {DivergenceRefinement::Status::kUnchecked, "unchecked"}};
const char* ToString(DivergenceRefinement::Status status);

struct DivergenceResult {
  bool diverges = false;  // a real positive eigenvalue exists
  double q_divergence_Pa = 0.0;  // infinite when none
  double q_max_Pa = 0.0;
  double margin = 0.0;  // q_D / q_max - 1 (infinite when none)
  double alpha_p_rad = 0.0;  // where A was linearised
  Eigen::VectorXd shape;  // largest |theta| = 1 deg, positive
  int reduced_size = 0;   // r of the reduced problem (2n: full)
  double residual = 0.0;  // |K x - q_D A x| / |K x|
  // The largest real part of a complex pair of C A (-inf when none): the
  // follower force can make the loads non-conservative, and above
  // 1 / complex_real_part a static analysis no longer tells the whole story.
  double complex_real_part = -std::numeric_limits<double>::infinity();
  Eigen::MatrixXd A;      // per unit q_inf
  DivergenceRefinement refinement;  // from SolveDivergenceRefined
};

// `full` forces the 2n x 2n eigenproblem (for checking the reduction).
DivergenceResult SolveDivergence(const AeroSystem& system, const Eigen::MatrixXd& C,
                                 const Eigen::MatrixXd& K, double alpha_p_rad,
                                 double q_max_Pa, bool full = false);

// SolveDivergence with the root checked under refinement
// (DivergenceRefinement). Converged: the finest level's root, its shape at
// the lumps' stations and residual; not converged: no divergence (diverges
// false, the levels' roots in `refinement`); exact or unchecked: the lumped
// result. `influence` is ComputeInfluence at the lumps' stations.
DivergenceResult SolveDivergenceRefined(const Problem& problem, const BeamModel& model,
                                        const std::vector<Lump>& lumps,
                                        const AeroSystem& system,
                                        const InfluenceResult& influence, double alpha_p_rad,
                                        double q_max_Pa, bool full = false);

struct TrimRequest {
  double q_inf_Pa = 0.0;
  // Exactly one of the two.
  std::optional<double> alpha_p_rad;
  std::optional<double> target_alpha_T_rad;  // for bodies[0], the model
  bool self_weight = false;  // add gravity (the sting pitched by alpha_p)
};

struct TrimResult {
  double q_inf_Pa = 0.0;
  double alpha_p_rad = 0.0;
  Eigen::VectorXd x;  // lump deflections z_1..z_n, theta_1..theta_n
  StaticAeroForces forces;
  int iterations = 0;       // Newton steps of the last equilibrium
  int outer_iterations = 0; // alpha_p iterations of an inverse trim
  double residual = 0.0;    // |F(x)| / max(|x|, tiny)
  // The largest real eigenvalue of C dQ/dx at the equilibrium: below 1 the
  // equilibrium is statically stable. And the largest real part of a
  // complex pair (non-conservative; -inf when none).
  double stability = 0.0;
  double complex_real_part = -std::numeric_limits<double>::infinity();
  StaticResult structure;  // stresses along the sting under the trim loads
  // Why no trim was found, empty when one was: Newton's method failed or
  // met a singular system, the inverse trim's preset angle left (-90, 90)
  // deg or did not converge, the equilibrium is statically unstable (q_inf
  // at or past divergence) or rotates past the small-deflection bound, or
  // alpha_T left a coefficient table. The other fields then hold what was
  // reached.
  std::string failure;
};

// The trim, a failure to find one being an outcome (`failure`, which also
// names a coefficient table that alpha_T left). Throws NumericalError when
// an eigenvalue solver breaks down, std::invalid_argument for a bad
// request.
TrimResult TrySolveTrim(const Problem& problem, const BeamModel& model,
                        const AeroSystem& system, const Eigen::MatrixXd& C,
                        const TrimRequest& request);
// The angle of attack alpha_T at which the model, bodies[0], carries the
// normal force `normal_N` at dynamic pressure q > 0: the root of
// q S C_N(alpha_T) = N nearest zero, in the coefficient table's range or
// (-90, 90) deg for the linear form (exact there: N / (q S C_N_alpha)). A
// static trim's alpha_T is alpha_p + theta_1 and the model's force depends
// on it alone, so a trim to this alpha_T carries exactly that force.
// Throws NumericalError when no angle gives it.
// `units` names the force and the pressure in the message.
double AlphaForNormalForce(const AeroBody& model, double q_Pa, double normal_N, UnitSystem units);

// TrySolveTrim, with a failure thrown as NumericalError (its message).
TrimResult SolveTrim(const Problem& problem, const BeamModel& model,
                     const AeroSystem& system, const Eigen::MatrixXd& C,
                     const TrimRequest& request);

}  // namespace sting

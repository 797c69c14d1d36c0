// Static deflection, rotation, bending moment, stress and strain of the
// clamped cantilever sting (report Section 2.2, Eqs. 1 to 3), computed exactly
// for the piecewise geometry.
//
// Derivation. The root x = L is clamped; x runs from the model end (x = 0).
// Cutting the beam at x and taking moments of everything ahead of the cut,
//   M(x) = sum_{x_j < x} F_j (x - x_j) + sum_{x_j < x} my_j
//          + integral_0^x w(s) (x - s) ds,            V(x) = dM/dx,
// with F_j up, my_j nose-up and w = -g mu(s) the self-weight per length.
// Then EI z'' = M (Eq. 1, interface sign) and theta = -z'. The unit-load
// (virtual work) theorem gives, for a station a <= L,
//   theta(a) = int_a^L M/EI dx + sum_joints M(x_J+)/k_theta,
//   z(a)     = int_a^L M (x - a)/EI dx
//              + sum_joints [M(x_J+)(x_J - a)/k_theta + V(x_J+)/k_z],
// the sums over joints at x_J >= a (a spring lies just root-side of its
// station). Ahead of x = 0 the extension is rigid: z(a) = z(0) - a theta(0).
// The integrals are accumulated from the root, piece by piece:
//   theta(a) = theta(b) + int_a^b M/EI,
//   z(a)     = z(b) + (b - a) theta(b) + int_a^b M (x - a)/EI,
// each by a graded 16-point Gauss rule (beam_model.h), so the result is exact
// to round-off for cylinders and frustums alike. The self-weight moment is a
// polynomial in x on each section and is evaluated in closed form.
//
// Stress and strain are the outer-fibre magnitudes sigma = |M| c / I (Eq. 2)
// and sigma / E (Eq. 3). Their maximum over the whole length is found by
// sampling every piece at its nodes and ends (one-sided limits at load
// points) and refining the best sample by golden-section search.
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "sting/beam/beam_model.h"
#include "sting/beam/weibull.h"
#include "sting/model/problem.h"

namespace sting {

// Applied loads in SI, all positive up / nose-up.
struct Loads {
  std::vector<PointForce> forces;
  std::vector<PointMoment> moments;
  // Gravitational acceleration acting on the sting's own mass (0: none).
  double self_weight_gravity_m_per_s2 = 0.0;
};

// The loads of a load case: its forces and moments, and, when the case has
// self_weight, the sting's weight and each mass's weight (a force -m g at its
// station and the moment m g dx of its cg offset).
Loads LoadsOf(const Problem& problem, const LoadCase& load_case);
// The gravity loads only: the sting's weight, and the masses' weights when
// include_masses.
Loads GravityLoads(const Problem& problem, bool include_masses);

struct StationResult {
  double x_m = 0.0;
  double deflection_m = 0.0;
  double rotation_rad = 0.0;
  // Values just root-side of the station (loads at the station included;
  // at the root, loads there go straight into the clamp and are not).
  double moment_Nm = 0.0;
  double shear_N = 0.0;
  // Null (on_sting false) on the rigid extension x < 0.
  bool on_sting = true;
  int section = -1;
  double stress_Pa = 0.0;
  double strain = 0.0;
  double allowable_Pa = 0.0;
};

// Margin to the allowable: allowable / stress - 1, infinite at zero stress.
inline double Margin(double allowable_Pa, double stress_Pa) {
  return stress_Pa > 0.0 ? allowable_Pa / stress_Pa - 1.0
                         : std::numeric_limits<double>::infinity();
}

struct StressExtreme {
  double stress_Pa = 0.0;
  double x_m = 0.0;
  int section = 0;
  double allowable_Pa = 0.0;
  // allowable / stress - 1 (infinite where the stress is zero).
  double margin = 0.0;
};

struct StaticResult {
  std::string name;
  double tip_deflection_m = 0.0;  // at x = 0
  double tip_rotation_rad = 0.0;
  std::vector<StationResult> stations;  // ascending x
  StressExtreme max_stress;  // largest stress anywhere on the sting
  StressExtreme min_margin;  // smallest margin anywhere on the sting
  // The largest stress of each section over its whole length (a section
  // without stress reports 0 at its start).
  std::vector<StressExtreme> section_max;
  // The Weibull failure probability of the brittle sections (weibull.h),
  // each section's reference stress its maximum above; empty when no
  // section has a Weibull strength.
  std::optional<FailureProbability> failure_probability;
};

struct StaticOptions {
  // Stations to report besides the section ends, load points and mass
  // stations (which are always reported). Must lie at or ahead of the root.
  std::vector<double> extra_stations_m;
  // Whether the stations of the largest stress and of the smallest margin
  // are reported too (`sting static`: the governing point is always in the
  // table), at the cost of a second solve when they are not among them.
  bool governing_stations = false;
};

// Throws std::invalid_argument if a load or station lies beyond the root.
StaticResult SolveStatic(const BeamModel& model, const Loads& loads,
                         const std::vector<double>& stations_m);

// Static solution for one load case of a problem, with the stations that
// docs/commands/static.md promises (section ends, load points, mass stations, joints and
// the extra ones).
StaticResult SolveLoadCase(const Problem& problem, const BeamModel& model,
                           const LoadCase& load_case,
                           const StaticOptions& options = {});

// M(x) of a load set, in the closed form of the statics (loads ahead of
// x, the self-weight moment a polynomial per section), for the Weibull
// integration. The function keeps its own copy of the loads.
MomentFunction MomentOf(const BeamModel& model, const Loads& loads);

// The deflection field on a discretisation, for Rayleigh's quotient and for
// tests: values at every breakpoint and at every quadrature node.
struct DeflectionField {
  Discretization discretization;
  Loads loads;  // the loads, their stations snapped to the breakpoints
  std::vector<double> z_breakpoint, theta_breakpoint;  // per breakpoint
  std::vector<double> moment_plus, shear_plus;          // just root-side
  std::vector<std::vector<double>> z_node, theta_node, moment_node;  // per piece
};
DeflectionField ComputeDeflectionField(const BeamModel& model,
                                       const Loads& loads,
                                       const std::vector<double>& stations_m);

// Deflection and rotation at any x <= L from a field (x < 0: rigid extension;
// 0 <= x <= L must be a breakpoint).
void EvaluateAt(const DeflectionField& field, double length, double x,
                double* z, double* theta);

}  // namespace sting

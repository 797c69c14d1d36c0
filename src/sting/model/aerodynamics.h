// The aerodynamic part of a problem (the `aerodynamics` block): the flow's
// time histories, the quasi-steady coefficients of each aerodynamically
// loaded mass (report Eqs. 22 to 32), the sting's own airloads (Eq. 41) and
// measured model loads. Plain data in SI (Pa, m, m/s, rad, N, N m).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sting/core/enum_names.h"
#include "sting/model/history.h"

namespace sting {

// A static coefficient C(alpha_T): linear (C = slope alpha_T) or a table of
// alpha_T (rad) interpolated linearly or by monotone cubic. A table is not
// extrapolated: evaluation outside it is an error naming `pointer`.
struct CoefficientCurve {
  double slope_per_rad = 0.0;  // linear form
  std::vector<double> alpha_rad;
  std::vector<double> value;
  Interpolation interpolation = Interpolation::kLinear;
  std::string pointer;  // JSON pointer of the table, for messages

  bool IsTable() const { return !alpha_rad.empty(); }
  // The table's interpolant, built on first use (tables are set once).
  const TimeHistory& Interpolant() const {
    if (!interpolant_ || interpolant_->times() != alpha_rad || interpolant_->values() != value)
      interpolant_ = std::make_shared<const TimeHistory>(
          TimeHistory::Table(alpha_rad, value, interpolation));
    return *interpolant_;
  }

 private:
  mutable std::shared_ptr<const TimeHistory> interpolant_;
};

// The flow and the prescribed rigid-body motion of the sting.
struct FlowHistories {
  TimeHistory q;        // dynamic pressure, Pa
  TimeHistory V;        // free-stream velocity, m/s
  TimeHistory alpha_p;  // sting pitch (preset and sweep), rad
  TimeHistory x_o;      // support translation along the tunnel axis, m
  TimeHistory z_o;      // support translation normal to it, m
};

// Quasi-steady aerodynamics of one mass (its `mass` entry of `masses`):
//   N_T = q S C_NT,   C_NT = C_N(alpha_T) + C_N_alphadot alphadot d/(2V)
//                            + C_N_q q_r d/(2V)                   (Eqs. 22-24)
//   M_T = q S d C_mT, likewise with C_m, C_m_alphadot, C_m_q       (Eqs. 26-28)
//   AF  = q S C_A along the body axis, aft                         (Eq. 32)
// N_T acts at the mass's station, M_T is nose-up about it.
struct AeroBody {
  std::string mass;   // the name in `masses`
  int mass_index = 0;
  double area_m2 = 0.0;          // S
  double length_m = 0.0;         // d
  CoefficientCurve normal;       // C_N(alpha_T)
  CoefficientCurve pitching;     // C_m(alpha_T)
  double CN_alphadot = 0.0;      // per rad
  double CN_q = 0.0;
  double Cm_alphadot = 0.0;
  double Cm_q = 0.0;
  double CA = 0.0;               // axial-force coefficient, positive aft
  std::string pointer;           // of the body, for messages
};

// Loads on the sting's own lumps, N_T_i = C_i N_T_1 (Eq. 41c), acting at the
// lump's station with no moment. C_i comes in one of three ways:
// - given per lumping segment;
// - estimated: for a cylindrical segment C_i = (A_P_i / A_P_1)
//   (C_N_cyl / C_N_1) (Eq. 41a), for a frustum C_i = A_P_i / A_P_1 (Eq. 41b),
//   with A_P the planform areas, C_N_1 = N_T_1 / (q A_P_1) the model's normal
//   force coefficient on its planform at the reference angle, and
//   C_N_cyl = (2/3) Cp_max sin^2 alpha_ref the Newtonian normal-force
//   coefficient of a circular cylinder on its planform area 2 r l;
// - by planform: Eq. 41's form with the total sum C_i given (the report's
//   Eq. 42) in place of the model's planform and C_N: C_i = sum_C E_i / sum E,
//   E_i the segment's exposed planform with its cylindrical part weighted by
//   cylinder_factor (the C_N_cyl / C_N_1 of Eq. 41a). Equivalent to the
//   estimate with A_P_1 = sum E / sum_C.
// The part of the sting ahead of shielded_to (inside the model, or in its
// wake) carries none: a segment's planform counts only from shielded_to on.
struct StingAirloads {
  enum class Mode { kNone, kGiven, kEstimated, kPlanform };
  Mode mode = Mode::kNone;
  std::vector<double> given;  // per lumping segment, from the model end
  double model_planform_m2 = 0.0;
  double alpha_ref_rad = 0.0;
  double cp_max = 2.0;  // 2 is Newton's value; modified Newtonian uses less
  double shielded_to_m = 0.0;
  double sum_C = 0.0;            // by planform: the total
  double cylinder_factor = 1.0;  // by planform: C_N_cyl / C_N_1
};
inline constexpr EnumName<StingAirloads::Mode> kStingLoadsModeNames[] = {
    {StingAirloads::Mode::kNone, "none"},
    {StingAirloads::Mode::kGiven, "given"},
    {StingAirloads::Mode::kEstimated, "estimated"},
    {StingAirloads::Mode::kPlanform, "planform"}};

// The plunge angle of a body point moving with normal velocity w = z_b' -
// s_b alpha_p' in the pitched sting frame, the support moving with z_o'
// normal to the tunnel axis:
//   kReport  -w / (V cos alpha_p) - z_o' / V                     (Eq. 29)
//   kExact   -(z_o' + w cos alpha_p - z_b alpha_p' sin alpha_p) / V,
// the body point's velocity normal to the free stream over V: exact at any
// pitch, to first order in that velocity over V (the report's form is the
// small-pitch one; it has 1/cos^2 alpha_p more plunge damping).
enum class PlungeKinematics { kReport, kExact };
inline constexpr EnumName<PlungeKinematics> kPlungeNames[] = {{PlungeKinematics::kReport, "report"},
                                                              {PlungeKinematics::kExact, "exact"}};

struct Aerodynamics {
  FlowHistories flow;
  PlungeKinematics plunge = PlungeKinematics::kReport;
  // Largest dynamic pressure of the run: given, or the largest of q(t).
  double q_max_Pa = 0.0;
  std::vector<AeroBody> bodies;  // bodies[0] is the model: N_T_1 is its force
  StingAirloads sting;
  // Measured model loads, forcing functions of the transient (report 3.2).
  std::optional<TimeHistory> measured_normal;  // N_T1(t), N
  std::optional<TimeHistory> measured_moment;  // M_T1(t), N m
};

}  // namespace sting

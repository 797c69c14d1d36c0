// The validated `identify` block (docs/commands/identify.md): measured
// traces with the forcing of each run, static calibration points, measured
// frequencies, the parameters to fit and the fit's settings. Plain data in
// SI units; io/identify_reader.h builds it.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sting/core/enum_names.h"
#include "sting/model/history.h"

namespace sting {

// A measured quantity of the transient: the model lump's rotation, its
// translation, or the translation at the simulation's nose_x.
enum class TraceQuantity { kTheta1, kZ1, kZNose };

struct TraceSignal {
  TraceQuantity quantity = TraceQuantity::kTheta1;
  std::string column;        // as named in the CSV
  std::vector<double> t, value;  // the samples inside the run's window (SI)
  std::vector<int> lines;    // their CSV lines
  double weight = 1.0;
  // The residual's divisor (SI); 0: the measured standard deviation about
  // the mean in the window.
  double scale = 0.0;
  std::string pointer;
};

// One measured run: its trace and its forcing. A history given here
// replaces the problem's aerodynamics histories of the same name.
struct IdentifyRun {
  std::string name;
  std::string file;  // the CSV (resolved path)
  std::string pointer;
  std::vector<TraceSignal> signals;
  std::pair<double, double> window{0.0, 0.0};  // compared samples, s
  double t_end_s = 0.0;                        // the simulated run's end
  std::optional<TimeHistory> q, V, alpha_p, x_o, z_o, measured_normal, measured_moment;
};

// A static calibration point: a force and a moment at station x, the
// measured deflection and/or rotation there.
struct CalibrationPoint {
  double x_m = 0.0;
  double fz_N = 0.0, my_Nm = 0.0;
  std::optional<double> deflection_m, rotation_rad;
  double weight = 1.0;
  double tolerance = 0.01;  // relative: the residual is error / (tolerance |measured|)
  std::string pointer;
};

// A measured natural frequency of the lumped system's mode `mode` (1-based).
struct MeasuredFrequency {
  int mode = 1;
  double hz = 0.0;
  double weight = 1.0;
  double tolerance = 0.01;  // relative
  std::string pointer;
};

enum class IdentifyKind {
  kFcof,           // the report's FCOF (Eq. 34): every lump, one, or those at a joint
  kFcom,           // FCOM
  kCoulombForce,   // plain Coulomb force, N
  kCoulombMoment,  // plain Coulomb moment, N m
  kViscousRatio,   // modal viscous damping ratio (all modes)
  kRayleighMass,   // a of C = a M + b K, 1/s
  kRayleighStiffness,  // b, s
  kStiffnessScale, // multiplies every section's E and every finite joint spring
  kJointKTheta,    // a joint's rotational spring, N m/rad
  kJointKz,        // a joint's translational spring, N/m
  kTimeShift,      // the model's time is the trace's plus this, s
  kOffset,         // measured = predicted + offset, of one signal of one run
};

bool IsDamping(IdentifyKind kind);
bool IsStiffness(IdentifyKind kind);

struct IdentifyParameter {
  std::string name;  // unique; the result key
  IdentifyKind kind = IdentifyKind::kFcof;
  int lump = -1;   // 0-based; -1: every lump (or the lumps of a joint)
  int joint = -1;  // 0-based index into /sting/joints (springs, or friction at a joint)
  // The lumps a friction parameter acts on (0-based); empty: every lump.
  std::vector<int> lumps;
  int run = -1;    // 0-based (time shift, offset)
  int signal = -1; // index into the run's signals (offset)
  double lower = 0.0, upper = 0.0;
  std::optional<double> start;
  bool log_scale = false;  // joint springs: searched in log(k)
  std::string pointer;
};

// The damping laws compared by their residuals.
enum class DampingLaw { kCoulombLike, kCoulomb, kViscous };
inline constexpr EnumName<TraceQuantity> kTraceQuantityNames[] = {
    {TraceQuantity::kTheta1, "theta_1"}, {TraceQuantity::kZ1, "z_1"}, {TraceQuantity::kZNose, "z_nose"}};
inline constexpr EnumName<DampingLaw> kDampingLawNames[] = {
    {DampingLaw::kCoulombLike, "coulomb_like"}, {DampingLaw::kCoulomb, "coulomb"}, {DampingLaw::kViscous, "viscous"}};

// The names the problem file gives them: "theta_1", "z_1", "z_nose"; "fcof",
// "fcom", ...; "coulomb_like", "coulomb", "viscous".
std::string ToString(TraceQuantity quantity);
std::string ToString(IdentifyKind kind);
std::string ToString(DampingLaw law);

struct IdentifySettings {
  std::vector<IdentifyRun> runs;
  std::vector<CalibrationPoint> calibration;
  std::vector<MeasuredFrequency> frequencies;
  std::vector<IdentifyParameter> parameters;
  std::string algorithm = "LN_BOBYQA";  // LN_BOBYQA, LN_NELDERMEAD, LN_COBYLA
  int starts = 4;        // the initial point, then seeded Latin-hypercube points
  unsigned seed = 1;
  double tolerance = 1e-4;  // change of the scaled parameters (each in [0, 1])
  int max_evaluations = 2000;  // per start
  bool staged = false;
  int threads = 0;  // 0: every core
  std::vector<DampingLaw> compare_laws{DampingLaw::kCoulombLike, DampingLaw::kCoulomb,
                                       DampingLaw::kViscous};
  std::string pointer = "/identify";
};

}  // namespace sting

// Units: the dimension of each kind of quantity, the two unit systems of a
// problem file (US: in, lbf, s; SI: m, N, s) and a parser for values that
// carry their own unit ("48.5 in", "30e6 psi", "0.525 lbf/in^3", "8 deg").
// Everything inside the program is SI (m, kg, s, N, Pa, rad); the unit system
// of a file exists only for reading it and for reporting results.
#pragma once

#include <array>
#include <string>
#include <optional>
#include <map>
#include <string_view>

namespace sting {

// Exponents of mass, length, time and plane angle.
struct Dimension {
  std::array<int, 4> exponent{0, 0, 0, 0};
  friend bool operator==(const Dimension&, const Dimension&) = default;
};

enum class QuantityKind {
  kDimensionless,
  kLength,
  kArea,
  kVolume,
  kForce,
  kMoment,
  kStress,          // also modulus, pressure
  kSpecificWeight,  // force per volume
  kDensity,         // mass per volume
  kMass,
  kMassInertia,     // mass moment of inertia
  kAngle,
  kFrequency,
  kRotationalStiffness,     // moment per angle
  kTranslationalStiffness,  // force per length
  kAcceleration,
  kTime,
  kVelocity,
  kPerAngle,  // a slope such as C_N_alpha: per radian unless a unit says
  // A dynamic pressure in the results (its own display unit, psi where the
  // stresses are ksi); inputs read pressures as kStress.
  kPressure,
};

enum class UnitSystem { kUS, kSI };

std::string ToString(UnitSystem system);
// Throws std::invalid_argument listing the valid spellings.
UnitSystem UnitSystemFromString(std::string_view text);

Dimension DimensionOf(QuantityKind kind);
// Readable name of a kind ("length", "stress").
std::string KindName(QuantityKind kind);

// The unit a bare number of this kind has in the given system, as a factor to
// SI and a label ("in", "psi", "lbf*in/rad"). Angles are degrees in both.
struct UnitInfo {
  double to_si = 1.0;
  std::string label;
};
UnitInfo SystemUnit(UnitSystem system, QuantityKind kind);

// A parsed unit expression: its dimension and factor to SI.
struct ParsedUnit {
  Dimension dimension;
  double to_si = 1.0;
};

// Parses a unit expression such as "lbf*s^2/in^4", "N·m", "kg m^2",
// "lbf/in^3", "deg", "1/deg" (a leading "1/" is a pure reciprocal). Throws std::invalid_argument with a readable reason.
ParsedUnit ParseUnit(std::string_view text);

// Parses "<number> <unit>" and returns the value in SI after checking the
// dimension against the kind. A string with no unit is a number in the given
// system's unit. Throws std::invalid_argument with a readable reason.
double ParseQuantity(std::string_view text, QuantityKind kind,
                     UnitSystem system);

// The units the results are shown in (a problem's "output_units", a
// command's --units): a unit system, and over it units chosen kind by kind
// for length, force, moment, stress, pressure and mass. Kinds made of these
// follow them (area and volume the length, inertia the mass and length,
// stiffness the force and length); a dynamic pressure stays in the system's
// pressure unit unless chosen itself. Inputs are never affected.
struct DisplayUnits {
  UnitSystem system = UnitSystem::kSI;
  std::map<QuantityKind, UnitInfo> chosen;
  std::string name;  // the spec ("US-ksi", "SI,length=mm"), "" for the system alone

  UnitInfo Of(QuantityKind kind) const;
};

// The system's own units.
DisplayUnits DisplayOf(UnitSystem system);

// "US", "SI", "US-ksi" (stresses in ksi), "SI-mm" (mm, N*mm, MPa, kPa), or
// any of them followed by choices, "US-ksi,length=ft", or choices alone
// over `file` ("stress=MPa,length=mm"). Each unit must have its kind's
// dimension. Throws std::invalid_argument naming what is wrong.
DisplayUnits ParseDisplayUnits(std::string_view spec, UnitSystem file);

// The kinds a display unit may be chosen for, by their names in
// output_units and --units: length, force, moment, stress, pressure, mass.
std::optional<QuantityKind> DisplayKind(std::string_view name);

// Standard gravity, m/s^2 (the conventional value that relates lbf to lbm).
inline constexpr double kStandardGravity = 9.80665;

}  // namespace sting

#include "sting/model/units.h"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <stdexcept>
#include <string>

#include "sting/core/errors.h"

namespace sting {
namespace {

constexpr double kInch = 0.0254;
constexpr double kFoot = 0.3048;
constexpr double kPoundForce = 4.4482216152605;  // lbm * g_n, exact
constexpr double kPoundMass = 0.45359237;
constexpr double kDegree = std::numbers::pi / 180.0;

Dimension Dim(int mass, int length, int time, int angle) {
  return Dimension{{mass, length, time, angle}};
}

Dimension Multiply(Dimension a, const Dimension& b, int power) {
  for (int i = 0; i < 4; ++i) a.exponent[i] += power * b.exponent[i];
  return a;
}

struct NamedUnit {
  std::string_view name;
  Dimension dimension;
  double to_si;
};

const NamedUnit* FindUnit(std::string_view name) {
  static const NamedUnit kUnits[] = {
      // length
      {"m", Dim(0, 1, 0, 0), 1.0},
      {"mm", Dim(0, 1, 0, 0), 1e-3},
      {"cm", Dim(0, 1, 0, 0), 1e-2},
      {"in", Dim(0, 1, 0, 0), kInch},
      {"ft", Dim(0, 1, 0, 0), kFoot},
      // mass
      {"kg", Dim(1, 0, 0, 0), 1.0},
      {"g", Dim(1, 0, 0, 0), 1e-3},
      {"lbm", Dim(1, 0, 0, 0), kPoundMass},
      {"slug", Dim(1, 0, 0, 0), kPoundForce / kFoot},
      {"slinch", Dim(1, 0, 0, 0), kPoundForce / kInch},
      // time
      {"s", Dim(0, 0, 1, 0), 1.0},
      {"ms", Dim(0, 0, 1, 0), 1e-3},
      // force ("lb" is force, as in the report)
      {"N", Dim(1, 1, -2, 0), 1.0},
      {"kN", Dim(1, 1, -2, 0), 1e3},
      {"MN", Dim(1, 1, -2, 0), 1e6},
      {"lbf", Dim(1, 1, -2, 0), kPoundForce},
      {"lb", Dim(1, 1, -2, 0), kPoundForce},
      {"kip", Dim(1, 1, -2, 0), 1e3 * kPoundForce},
      // stress
      {"Pa", Dim(1, -1, -2, 0), 1.0},
      {"kPa", Dim(1, -1, -2, 0), 1e3},
      {"MPa", Dim(1, -1, -2, 0), 1e6},
      {"GPa", Dim(1, -1, -2, 0), 1e9},
      {"psi", Dim(1, -1, -2, 0), kPoundForce / (kInch * kInch)},
      {"ksi", Dim(1, -1, -2, 0), 1e3 * kPoundForce / (kInch * kInch)},
      {"Msi", Dim(1, -1, -2, 0), 1e6 * kPoundForce / (kInch * kInch)},
      {"psf", Dim(1, -1, -2, 0), kPoundForce / (kFoot * kFoot)},
      // angle
      {"rad", Dim(0, 0, 0, 1), 1.0},
      {"deg", Dim(0, 0, 0, 1), kDegree},
      // frequency
      {"Hz", Dim(0, 0, -1, 0), 1.0},
  };
  for (const auto& unit : kUnits) {
    if (unit.name == name) return &unit;
  }
  return nullptr;
}

std::string KnownUnitList() {
  return "m, mm, cm, in, ft, kg, g, lbm, slug, slinch, s, ms, N, kN, MN, lbf, "
         "lb, kip, Pa, kPa, MPa, GPa, psi, ksi, Msi, psf, rad, deg, Hz";
}

std::string DescribeDimension(const Dimension& d) {
  static const char* kBase[] = {"kg", "m", "s", "rad"};
  std::string text;
  for (int i = 0; i < 4; ++i) {
    if (d.exponent[i] == 0) continue;
    if (!text.empty()) text += "*";
    text += kBase[i];
    if (d.exponent[i] != 1) text += "^" + std::to_string(d.exponent[i]);
  }
  return text.empty() ? "dimensionless" : text;
}

std::string_view Trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front())))
    s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back())))
    s.remove_suffix(1);
  return s;
}

}  // namespace

std::string ToString(UnitSystem system) {
  return system == UnitSystem::kUS ? "US" : "SI";
}

UnitSystem UnitSystemFromString(std::string_view text) {
  if (text == "US") return UnitSystem::kUS;
  if (text == "SI") return UnitSystem::kSI;
  throw std::invalid_argument("unknown unit system '" + EchoInput(text) +
                              "' (valid: \"US\", \"SI\")");
}

Dimension DimensionOf(QuantityKind kind) {
  switch (kind) {
    case QuantityKind::kDimensionless: return Dim(0, 0, 0, 0);
    case QuantityKind::kLength: return Dim(0, 1, 0, 0);
    case QuantityKind::kArea: return Dim(0, 2, 0, 0);
    case QuantityKind::kVolume: return Dim(0, 3, 0, 0);
    case QuantityKind::kForce: return Dim(1, 1, -2, 0);
    case QuantityKind::kMoment: return Dim(1, 2, -2, 0);
    case QuantityKind::kStress: return Dim(1, -1, -2, 0);
    case QuantityKind::kSpecificWeight: return Dim(1, -2, -2, 0);
    case QuantityKind::kDensity: return Dim(1, -3, 0, 0);
    case QuantityKind::kMass: return Dim(1, 0, 0, 0);
    case QuantityKind::kMassInertia: return Dim(1, 2, 0, 0);
    case QuantityKind::kAngle: return Dim(0, 0, 0, 1);
    case QuantityKind::kFrequency: return Dim(0, 0, -1, 0);
    case QuantityKind::kRotationalStiffness: return Dim(1, 2, -2, -1);
    case QuantityKind::kTranslationalStiffness: return Dim(1, 0, -2, 0);
    case QuantityKind::kAcceleration: return Dim(0, 1, -2, 0);
    case QuantityKind::kTime: return Dim(0, 0, 1, 0);
    case QuantityKind::kVelocity: return Dim(0, 1, -1, 0);
    case QuantityKind::kPerAngle: return Dim(0, 0, 0, -1);
    case QuantityKind::kPressure: return Dim(1, -1, -2, 0);
  }
  return Dim(0, 0, 0, 0);
}

std::string KindName(QuantityKind kind) {
  switch (kind) {
    case QuantityKind::kDimensionless: return "dimensionless number";
    case QuantityKind::kLength: return "length";
    case QuantityKind::kArea: return "area";
    case QuantityKind::kVolume: return "volume";
    case QuantityKind::kForce: return "force";
    case QuantityKind::kMoment: return "moment";
    case QuantityKind::kStress: return "stress";
    case QuantityKind::kSpecificWeight: return "specific weight";
    case QuantityKind::kDensity: return "density";
    case QuantityKind::kMass: return "mass";
    case QuantityKind::kMassInertia: return "mass moment of inertia";
    case QuantityKind::kAngle: return "angle";
    case QuantityKind::kFrequency: return "frequency";
    case QuantityKind::kRotationalStiffness: return "rotational stiffness";
    case QuantityKind::kTranslationalStiffness:
      return "translational stiffness";
    case QuantityKind::kAcceleration: return "acceleration";
    case QuantityKind::kTime: return "time";
    case QuantityKind::kVelocity: return "velocity";
    case QuantityKind::kPerAngle: return "slope per angle";
    case QuantityKind::kPressure: return "pressure";
  }
  return "quantity";
}

UnitInfo SystemUnit(UnitSystem system, QuantityKind kind) {
  const bool us = system == UnitSystem::kUS;
  const double L = us ? kInch : 1.0;
  const double F = us ? kPoundForce : 1.0;
  const double M = F / L;  // lbf*s^2/in or kg
  switch (kind) {
    case QuantityKind::kDimensionless: return {1.0, "1"};
    case QuantityKind::kLength: return {L, us ? "in" : "m"};
    case QuantityKind::kArea: return {L * L, us ? "in^2" : "m^2"};
    case QuantityKind::kVolume: return {L * L * L, us ? "in^3" : "m^3"};
    case QuantityKind::kForce: return {F, us ? "lbf" : "N"};
    case QuantityKind::kMoment: return {F * L, us ? "lbf*in" : "N*m"};
    case QuantityKind::kStress: return {F / (L * L), us ? "psi" : "Pa"};
    case QuantityKind::kSpecificWeight:
      return {F / (L * L * L), us ? "lbf/in^3" : "N/m^3"};
    case QuantityKind::kDensity:
      return {M / (L * L * L), us ? "lbf*s^2/in^4" : "kg/m^3"};
    case QuantityKind::kMass: return {M, us ? "lbf*s^2/in" : "kg"};
    case QuantityKind::kMassInertia:
      return {M * L * L, us ? "lbf*in*s^2" : "kg*m^2"};
    case QuantityKind::kAngle: return {kDegree, "deg"};
    case QuantityKind::kFrequency: return {1.0, "Hz"};
    case QuantityKind::kRotationalStiffness:
      return {F * L, us ? "lbf*in/rad" : "N*m/rad"};
    case QuantityKind::kTranslationalStiffness:
      return {F / L, us ? "lbf/in" : "N/m"};
    case QuantityKind::kAcceleration: return {L, us ? "in/s^2" : "m/s^2"};
    case QuantityKind::kTime: return {1.0, "s"};
    case QuantityKind::kVelocity: return {L, us ? "in/s" : "m/s"};
    // Slopes are per radian in both systems ("0.1 1/deg" to say otherwise).
    case QuantityKind::kPerAngle: return {1.0, "1/rad"};
    case QuantityKind::kPressure: return {F / (L * L), us ? "psi" : "Pa"};
  }
  return {1.0, ""};
}

ParsedUnit ParseUnit(std::string_view text) {
  ParsedUnit result;
  text = Trim(text);
  if (text.empty()) throw std::invalid_argument("empty unit");
  int sign = 1;  // +1 numerator, -1 after '/'
  std::size_t i = 0;
  bool expect_term = true;
  // "1/deg": a reciprocal with nothing in the numerator.
  if (text.size() > 2 && text[0] == '1' && Trim(text.substr(1)).front() == '/') {
    i = text.find('/') + 1;
    sign = -1;
  }
  while (i < text.size()) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (std::isspace(c) || c == '*') {
      ++i;
      continue;
    }
    // U+00B7 middle dot, UTF-8 0xC2 0xB7.
    if (c == 0xC2 && i + 1 < text.size() &&
        static_cast<unsigned char>(text[i + 1]) == 0xB7) {
      i += 2;
      continue;
    }
    if (c == '/') {
      if (expect_term && i == 0)
        throw std::invalid_argument("unit '" + EchoInput(text) +
                                    "' starts with '/'");
      sign = -1;
      expect_term = true;
      ++i;
      continue;
    }
    if (!std::isalpha(c))
      throw std::invalid_argument("unexpected character '" +
                                  EchoInput(std::string(1, static_cast<char>(c))) +
                                  "' in unit '" + EchoInput(text) + "'");
    std::size_t start = i;
    while (i < text.size() &&
           std::isalpha(static_cast<unsigned char>(text[i])))
      ++i;
    const std::string_view name = text.substr(start, i - start);
    const NamedUnit* unit = FindUnit(name);
    if (unit == nullptr)
      throw std::invalid_argument("unknown unit '" + EchoInput(name) +
                                  "' (known: " + KnownUnitList() + ")");
    int power = 1;
    if (i < text.size() && text[i] == '^') {
      ++i;
      std::size_t pstart = i;
      if (i < text.size() && (text[i] == '-' || text[i] == '+')) ++i;
      while (i < text.size() &&
             std::isdigit(static_cast<unsigned char>(text[i])))
        ++i;
      const std::string digits(text.substr(pstart, i - pstart));
      if (digits.empty() || digits == "-" || digits == "+" ||
          digits.size() > 3)
        throw std::invalid_argument("bad exponent in unit '" +
                                    EchoInput(text) + "'");
      power = std::stoi(digits);
    }
    result.dimension = Multiply(result.dimension, unit->dimension, sign * power);
    result.to_si *= std::pow(unit->to_si, sign * power);
    sign = 1;
    expect_term = false;
  }
  if (expect_term)
    throw std::invalid_argument("unit '" + EchoInput(text) +
                                "' ends with '/'");
  return result;
}

double ParseQuantity(std::string_view text, QuantityKind kind,
                     UnitSystem system) {
  const std::string buffer(Trim(text));
  if (buffer.empty()) throw std::invalid_argument("empty value");
  const char* begin = buffer.c_str();
  // A decimal number only: strtod would also take hexadecimal, "inf", "nan".
  std::size_t digits = 0;
  while (digits < buffer.size() &&
         (std::isdigit(static_cast<unsigned char>(buffer[digits])) ||
          std::string_view("+-.eE").find(buffer[digits]) != std::string_view::npos))
    ++digits;
  char* end = nullptr;
  const double number = std::strtod(begin, &end);
  if (end == begin || static_cast<std::size_t>(end - begin) > digits ||
      (!std::isdigit(static_cast<unsigned char>(*(end - 1))) && *(end - 1) != '.'))
    throw std::invalid_argument("'" + EchoInput(buffer) +
                                "' does not start with a decimal number");
  if (!std::isfinite(number))
    throw std::invalid_argument("'" + EchoInput(buffer) + "' is not a finite number");
  const std::string_view rest = Trim(std::string_view(end));
  if (rest.empty()) return number * SystemUnit(system, kind).to_si;
  const ParsedUnit unit = ParseUnit(rest);
  if (!(unit.dimension == DimensionOf(kind))) {
    throw std::invalid_argument(
        "unit '" + EchoInput(rest) + "' is " +
        DescribeDimension(unit.dimension) + ", but a " + KindName(kind) +
        " is expected (" + DescribeDimension(DimensionOf(kind)) + ", e.g. '" +
        SystemUnit(system, kind).label + "')");
  }
  const double value = number * unit.to_si;
  if (!std::isfinite(value))
    throw std::invalid_argument("'" + EchoInput(buffer) + "' overflows");
  return value;
}

}  // namespace sting

namespace sting {
namespace {

// A unit of `kind` from its text: the factor ParseUnit gives, the text as
// the label. Throws std::invalid_argument for another dimension.
UnitInfo DisplayUnit(std::string_view text, QuantityKind kind) {
  const ParsedUnit u = ParseUnit(text);
  if (!(u.dimension == DimensionOf(kind)))
    throw std::invalid_argument("'" + EchoInput(text) + "' is no unit of " + KindName(kind));
  return {u.to_si, std::string(Trim(text))};
}

// a * b^power, with the labels joined ("mm^2", "kg*mm^2", "N/mm").
UnitInfo Compose(const UnitInfo& a, const UnitInfo& b, int power) {
  const std::string b_label = power == 1 || power == -1 ? b.label : b.label + "^" + std::to_string(std::abs(power));
  const double factor = std::pow(b.to_si, power);
  if (a.label.empty()) return {factor, power > 0 ? b_label : "1/" + b_label};
  return {a.to_si * factor, a.label + (power > 0 ? "*" : "/") + b_label};
}

}  // namespace

std::optional<QuantityKind> DisplayKind(std::string_view name) {
  if (name == "length") return QuantityKind::kLength;
  if (name == "force") return QuantityKind::kForce;
  if (name == "moment") return QuantityKind::kMoment;
  if (name == "stress") return QuantityKind::kStress;
  if (name == "pressure") return QuantityKind::kPressure;
  if (name == "mass") return QuantityKind::kMass;
  return std::nullopt;
}

DisplayUnits DisplayOf(UnitSystem system) {
  DisplayUnits d;
  d.system = system;
  return d;
}

UnitInfo DisplayUnits::Of(QuantityKind kind) const {
  if (const auto it = chosen.find(kind); it != chosen.end()) return it->second;
  const bool length = chosen.count(QuantityKind::kLength) > 0, force = chosen.count(QuantityKind::kForce) > 0,
             mass = chosen.count(QuantityKind::kMass) > 0;
  // The base kinds, chosen or the system's (never derived: no recursion).
  auto base = [&](QuantityKind k) {
    const auto it = chosen.find(k);
    return it != chosen.end() ? it->second : SystemUnit(system, k);
  };
  const UnitInfo L = base(QuantityKind::kLength), F = base(QuantityKind::kForce), M = base(QuantityKind::kMass);
  const UnitInfo s{1.0, "s"}, none{1.0, ""};
  switch (kind) {
    case QuantityKind::kMoment:
      // Force x length unless chosen: K and C stay one matrix in one set of units.
      if (length || force) return Compose(F, L, 1);
      break;
    case QuantityKind::kArea:
      if (length) return Compose(none, L, 2);
      break;
    case QuantityKind::kVolume:
      if (length) return Compose(none, L, 3);
      break;
    case QuantityKind::kVelocity:
      if (length) return Compose(L, s, -1);
      break;
    case QuantityKind::kAcceleration:
      if (length) return Compose(L, s, -2);
      break;
    case QuantityKind::kMassInertia:
      if (length || mass) return Compose(M, L, 2);
      break;
    case QuantityKind::kTranslationalStiffness:
      if (length || force) return Compose(F, L, -1);
      break;
    case QuantityKind::kRotationalStiffness:
      if (chosen.count(QuantityKind::kMoment) > 0 || length || force)
        return Compose(Of(QuantityKind::kMoment), UnitInfo{1.0, "rad"}, -1);
      break;
    case QuantityKind::kSpecificWeight:
      if (length || force) return Compose(F, L, -3);
      break;
    case QuantityKind::kDensity:
      if (length || mass) return Compose(M, L, -3);
      break;
    default: break;
  }
  return SystemUnit(system, kind);
}

DisplayUnits ParseDisplayUnits(std::string_view spec, UnitSystem file) {
  DisplayUnits d = DisplayOf(file);
  d.name = std::string(Trim(spec));
  std::string_view rest = Trim(spec);
  if (rest.empty()) throw std::invalid_argument("no units given");
  bool first = true;
  for (bool more = true; more;) {
    const std::size_t comma = rest.find(',');
    const std::string_view item = Trim(rest.substr(0, comma));
    more = comma != std::string_view::npos;
    rest = more ? rest.substr(comma + 1) : std::string_view();
    if (item.empty()) throw std::invalid_argument("'" + EchoInput(spec) + "' has an empty item between commas");
    const std::size_t eq = item.find('=');
    if (eq == std::string_view::npos) {
      // A system or a preset, first only.
      if (!first) throw std::invalid_argument("'" + EchoInput(item) + "': a unit system comes first");
      if (item == "US" || item == "SI") {
        d.system = UnitSystemFromString(item);
      } else if (item == "US-ksi") {
        d.system = UnitSystem::kUS;
        d.chosen[QuantityKind::kStress] = DisplayUnit("ksi", QuantityKind::kStress);
      } else if (item == "SI-mm") {
        d.system = UnitSystem::kSI;
        d.chosen[QuantityKind::kLength] = DisplayUnit("mm", QuantityKind::kLength);
        d.chosen[QuantityKind::kMoment] = DisplayUnit("N*mm", QuantityKind::kMoment);
        d.chosen[QuantityKind::kStress] = DisplayUnit("MPa", QuantityKind::kStress);
        d.chosen[QuantityKind::kPressure] = DisplayUnit("kPa", QuantityKind::kPressure);
      } else {
        throw std::invalid_argument("unknown units '" + EchoInput(item) +
                                    "' (US, SI, US-ksi, SI-mm, or KIND=UNIT with KIND length, force, "
                                    "moment, stress, pressure or mass)");
      }
    } else {
      const std::string_view name = Trim(item.substr(0, eq));
      const auto kind = DisplayKind(name);
      if (!kind)
        throw std::invalid_argument("'" + EchoInput(name) +
                                    "' is no kind of display unit (length, force, moment, stress, pressure, mass)");
      d.chosen[*kind] = DisplayUnit(Trim(item.substr(eq + 1)), *kind);
    }
    first = false;
  }
  return d;
}

}  // namespace sting

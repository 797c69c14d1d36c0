#include "sting/model/study.h"

#include <fmt/format.h>

#include <cstdlib>
#include <stdexcept>

namespace sting {

std::string StudyConstraint::Describe(const std::string& name) const {
  if (min && max) return fmt::format("{} <= {} <= {}", *min, name, *max);
  if (min) return fmt::format("{} >= {}", name, *min);
  return fmt::format("{} <= {}", name, *max);
}

std::optional<double> FactorNumber(const StudyFactor& f, const nlohmann::json& v, UnitSystem units) {
  if (f.unit.empty()) {
    if (v.is_number()) return v.get<double>();
    return std::nullopt;
  }
  // In the factor's unit: a number is in the file's unit of the kind.
  try {
    if (f.unit_kind && v.is_number())
      return v.get<double>() * SystemUnit(units, *f.unit_kind).to_si / f.unit_to_si;
    if (f.unit_kind && v.is_string())
      return ParseQuantity(v.get<std::string>(), *f.unit_kind, units) / f.unit_to_si;
  } catch (const std::invalid_argument&) {
    return std::nullopt;
  }
  if (v.is_string()) {  // a unit of no kind the problem knows: its own range values
    const std::string s = v.get<std::string>();
    if (s.size() > f.unit.size() + 1 && s.compare(s.size() - f.unit.size(), f.unit.size(), f.unit) == 0) {
      char* end = nullptr;
      const double x = std::strtod(s.c_str(), &end);
      if (end == s.c_str() + (s.size() - f.unit.size() - 1)) return x;
    }
  }
  return std::nullopt;
}

}  // namespace sting

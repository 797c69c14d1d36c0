#include "sting/model/optimize.h"

namespace sting {

std::string ToString(DesignField field) {
  for (const auto& [name, f] : kDesignFields)
    if (f == field) return name;
  return "unknown";
}

std::optional<DesignField> DesignFieldFromString(std::string_view text) {
  for (const auto& [name, f] : kDesignFields)
    if (text == name) return f;
  return std::nullopt;
}

}  // namespace sting

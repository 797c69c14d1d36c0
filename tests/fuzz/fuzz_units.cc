// libFuzzer target: arbitrary text as a value with a unit, for every kind.
// Only std::invalid_argument may come out; a parsed value must be finite.
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "sting/model/units.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace sting;
  const std::string text(reinterpret_cast<const char*>(data), size);
  for (int k = 0; k <= static_cast<int>(QuantityKind::kPerAngle); ++k) {
    try {
      const double v = ParseQuantity(text, static_cast<QuantityKind>(k), UnitSystem::kUS);
      if (!std::isfinite(v)) __builtin_trap();
    } catch (const std::invalid_argument&) {
    }
  }
  try {
    ParseUnit(text);
  } catch (const std::invalid_argument&) {
  }
  return 0;
}

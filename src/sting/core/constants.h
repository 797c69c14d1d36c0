// Constants written once: pi, the angle conversions and a quiet NaN.
#pragma once

#include <limits>
#include <numbers>

namespace sting {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kTwoPi = 2.0 * std::numbers::pi;
inline constexpr double kDeg = std::numbers::pi / 180.0;       // one degree, in radians
inline constexpr double kRadToDeg = 180.0 / std::numbers::pi;  // degrees per radian
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace sting

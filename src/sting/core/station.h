// The one tolerance on stations along the sting. Stations are sums and
// differences of section lengths and positions given in the file, so two
// that a drawing gives as one station may differ in their last bits; 1e-12
// of the sting's length is far above that rounding (about 1e-16 of it per
// operation) and far below any dimension a drawing gives.
#pragma once

#include <cmath>

namespace sting {

inline constexpr double kStationTolerance = 1e-12;  // of the sting's length

// The distance below which two stations of a sting of this length are one.
inline double StationTolerance(double length) { return kStationTolerance * length; }

inline bool SameStation(double a, double b, double length) {
  return std::fabs(a - b) <= kStationTolerance * length;
}

}  // namespace sting

// Helpers for building problems in code (SI units) in the tests.
#pragma once

#include <cmath>
#include <numbers>
#include <string>

#include "sting/model/problem.h"

namespace sting::test {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kInch = 0.0254;
inline constexpr double kPoundForce = 4.4482216152605;

inline Material Steel() {
  Material m;
  m.name = "steel";
  m.youngs_modulus_Pa = 206.8e9;
  m.density_kg_per_m3 = 7850.0;
  m.yield_stress_Pa = 1.0e9;
  return m;
}

inline Section Frustum(double length, double r_start, double r_end,
                       double r_hole = 0.0, Material material = Steel()) {
  Section s;
  s.length_m = length;
  s.r_start_m = r_start;
  s.r_end_m = r_end;
  s.r_hole_m = r_hole;
  s.material = material;
  return s;
}

inline Problem OneSection(const Section& s, int segments = 10) {
  Problem p;
  p.name = "test";
  p.sections = {s};
  for (int i = 0; i <= segments; ++i)
    p.lump_boundaries_m.push_back(s.length_m * i / segments);
  return p;
}

inline void SetSegments(Problem* p, int segments) {
  p->lump_boundaries_m.clear();
  const double L = p->Length();
  for (int i = 0; i <= segments; ++i) p->lump_boundaries_m.push_back(L * i / segments);
  p->lump_boundaries_m.back() = L;
}

inline double Relative(double a, double b) { return std::fabs(a - b) / std::fabs(b); }

}  // namespace sting::test

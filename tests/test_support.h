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

// A uniform solid steel cantilever of length L and radius r, with the
// section constants its closed forms need.
struct UniformBeam {
  UniformBeam(double length, double radius)
      : L(length), r(radius), problem(OneSection(Frustum(length, radius, radius))) {}
  double L, r;
  Problem problem;
  double EI() const { return problem.sections[0].material.youngs_modulus_Pa * kPi * std::pow(r, 4) / 4; }
  double mu() const { return problem.sections[0].material.density_kg_per_m3 * kPi * r * r; }
  double q() const { return mu() * kStandardGravity; }  // weight per length
  // Omega = omega L^2 sqrt(mu / EI).
  double Omega(double f_hz) const { return 2 * kPi * f_hz * L * L * std::sqrt(mu() / EI()); }
};

// A steel cantilever (2 m, r = 5 cm unless given) with a model of `mass` kg
// at x = 0, of pitch inertia `inertia_cg` about its cg, the cg `cg_dx` from
// the station; `segments` 0 is a massless sting (n = 1).
inline Problem ModelOnSting(int segments, double mass, double inertia_cg, double cg_dx,
                            double length = 2.0, double radius = 0.05) {
  UniformBeam u(length, radius);
  Problem p = u.problem;
  if (segments == 0)
    p.lump_boundaries_m.clear();
  else
    SetSegments(&p, segments);
  Mass m;
  m.name = "model";
  m.x_m = 0.0;
  m.mass_kg = mass;
  m.inertia_cg_kgm2 = inertia_cg;
  m.cg_dx_m = cg_dx;
  p.masses = {m};
  return p;
}

inline double Relative(double a, double b) { return std::fabs(a - b) / std::fabs(b); }

// int_{r0}^{r1} r^m / (r^4 - h^4) dr by partial fractions, for m = 0, 1, 2
// (1/(r^4 - h^4) = [1/(r^2 - h^2) - 1/(r^2 + h^2)] / (2 h^2)).
inline long double PartialFractions(int m, long double r0, long double r1, long double h) {
  auto F = [&](long double r) -> long double {
    const long double lg = std::log((r - h) / (r + h));
    const long double at = std::atan(r / h);
    if (m == 0) return (lg / (2 * h) - at / h) / (2 * h * h);
    if (m == 1) return std::log((r * r - h * h) / (r * r + h * h)) / (4 * h * h);
    return 0.5L * (lg / (2 * h) + at / h);
  };
  return F(r1) - F(r0);
}

// Tip flexibilities of a single hollow frustum: int_0^l x^k / (E I) dx.
inline long double HollowFrustumMoment(int k, double l, double r0, double r1, double h, double E) {
  const long double s = (static_cast<long double>(r1) - r0) / l;
  // x = (r - r0)/s: x^k = s^-k sum_m C(k,m) r^m (-r0)^(k-m).
  long double total = 0;
  const long double binom[3][3] = {{1, 0, 0}, {1, 1, 0}, {1, 2, 1}};
  for (int m = 0; m <= k; ++m)
    total += binom[k][m] * std::pow(-static_cast<long double>(r0), k - m) *
             PartialFractions(m, r0, r1, h);
  return total / std::pow(s, k + 1) * 4 / (E * std::numbers::pi_v<long double>);
}



}  // namespace sting::test

// A tapered hollow steel sting built in code, its tip flexibility checked
// against the partial-fraction closed form, its influence matrix and its
// Rayleigh frequency printed.
//
// Problem: one 1.5 m frustum, outer radius 30 mm -> 55 mm, 8 mm wire hole,
// E = 206.8 GPa, rho = 7800 kg/m^3, a 2 kN tip force.
// Known answer: z_tip = P int_0^l x^2/(E I) dx in closed form (below).
// Exit status 0 when the computed tip deflection matches it to 1e-10.
#include <cmath>
#include <cstdio>
#include <numbers>

#include "sting/beam/influence.h"
#include "sting/beam/lumping.h"
#include "sting/beam/rayleigh.h"
#include "sting/beam/statics.h"

int main() {
  using namespace sting;
  const double l = 1.5, r0 = 0.030, r1 = 0.055, h = 0.008, E = 206.8e9, P = 2000.0;
  Problem problem;
  problem.name = "tapered hollow steel sting";
  Section s;
  s.length_m = l;
  s.r_start_m = r0;
  s.r_end_m = r1;
  s.r_hole_m = h;
  s.material = Material{"steel", E, 7800.0, 1.7e9, 0.3, false, std::nullopt, "example", std::nullopt};
  problem.sections = {s};
  for (int i = 0; i <= 6; ++i) problem.lump_boundaries_m.push_back(l * i / 6);
  const BeamModel model(problem);

  Loads loads;
  loads.forces.push_back({0.0, P});
  const StaticResult result = SolveStatic(model, loads, {0.0, 0.5, 1.0});

  // Closed form: with r = r0 + t x, int x^2/(r^4 - h^4) dx by partial
  // fractions of 1/(r^4 - h^4) = [1/(r^2 - h^2) - 1/(r^2 + h^2)]/(2 h^2).
  const double t = (r1 - r0) / l;
  auto F = [&](double r) {
    const double lg = std::log((r - h) / (r + h)), at = std::atan(r / h);
    const double f0 = (lg / (2 * h) - at / h) / (2 * h * h);
    const double f1 = std::log((r * r - h * h) / (r * r + h * h)) / (4 * h * h);
    const double f2 = 0.5 * (lg / (2 * h) + at / h);
    return f2 - 2 * r0 * f1 + r0 * r0 * f0;  // int (r - r0)^2 / (r^4 - h^4) dr
  };
  const double exact = P * 4 / (E * std::numbers::pi) * (F(r1) - F(r0)) / (t * t * t);
  const double error = std::fabs(result.tip_deflection_m - exact) / exact;
  std::printf("tip deflection %.12g m (closed form %.12g m, relative error %.1e)\n",
              result.tip_deflection_m, exact, error);
  std::printf("tip rotation %.6g deg; max stress %.6g MPa at x = %.4g m\n",
              result.tip_rotation_rad * 180 / std::numbers::pi, result.max_stress.stress_Pa / 1e6,
              result.max_stress.x_m);

  std::vector<double> stations;
  for (const auto& lump : BuildLumps(problem, model)) stations.push_back(lump.x_m);
  const InfluenceResult influence = ComputeInfluence(model, stations);
  std::printf("influence at %zu lumps: symmetry error %.1e, max|CK - I| %.1e\n", stations.size(),
              influence.symmetry_error, influence.identity_error);
  std::printf("Rayleigh first frequency %.6g Hz\n",
              RayleighFrequency(problem, model).frequency_without_masses_Hz);
  return error < 1e-10 && influence.identity_error < 1e-9 ? 0 : 1;
}

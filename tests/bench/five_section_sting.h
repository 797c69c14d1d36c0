// The stings of the benchmarks. The 5-section carbide-steel sting of the
// beam and Weibull benchmarks:
// cylinder, two frustums (carbide), then frustum, cylinder, frustum (steel),
// 127.5 in long with a 0.5 in hole, a 180 kg model at the tip and 14 lump
// segments; test condition 7 (24,000 lbf at the tip with self-weight) and
// 15 stations.
#pragma once

#include <optional>
#include <vector>

#include "sting/beam/statics.h"
#include "sting/model/problem.h"

namespace sting {

// A section of the benchmarks' stings: lengths and radii in inches, a
// 0.5 in hole.
inline Section InchSection(double l, double r0, double r1, const Material& m) {
  const double in = 0.0254;
  Section s;
  s.length_m = l * in;
  s.r_start_m = r0 * in;
  s.r_end_m = r1 * in;
  s.r_hole_m = 0.5 * in;
  s.material = m;
  return s;
}

// The 180 kg model at the tip and 14 lump segments.
inline void AddModelAndLumps(Problem* p) {
  Mass model;
  model.name = "model";
  model.mass_kg = 180.0;
  model.cg_dx_m = -0.15;
  model.inertia_cg_kgm2 = 14.0;
  p->masses = {model};
  const double L = p->Length();
  for (int i = 0; i <= 14; ++i) p->lump_boundaries_m.push_back(L * i / 14);
}

inline Material BenchSteel() {
  return {"steel", 206.8e9, 7778.0, 1.72e9, 0.3, false, std::nullopt, "", std::nullopt};
}

// `carbide_weibull`: the carbide's Weibull strength, if any.
inline Problem FiveSectionSting(std::optional<WeibullStrength> carbide_weibull = std::nullopt) {
  const Material steel = BenchSteel();
  Material carbide{"carbide", 620.5e9, 14532.0, 0.855e9, 0.22, true, std::nullopt, "", std::nullopt};
  carbide.weibull = carbide_weibull;
  Problem p;
  p.sections = {InchSection(10, 1.9, 1.9, carbide), InchSection(38.5, 1.9, 2.3, carbide),
                InchSection(19, 2.3, 3.25, steel), InchSection(40, 3.25, 3.25, steel),
                InchSection(20, 3.25, 3.5, steel)};
  AddModelAndLumps(&p);
  return p;
}

inline std::vector<double> FifteenStations(double L) {
  std::vector<double> x;
  for (int i = 0; i < 15; ++i) x.push_back(L * i / 15.0);
  return x;
}

inline Loads Condition7() {
  Loads loads;
  loads.forces.push_back({0.0, 106757.0});  // 24,000 lbf
  loads.self_weight_gravity_m_per_s2 = kStandardGravity;
  return loads;
}

}  // namespace sting

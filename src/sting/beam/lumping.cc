#include "sting/beam/lumping.h"

#include <algorithm>
#include <cmath>

#include "sting/beam/quadrature.h"

namespace sting {
namespace {

template <typename F>
double Integrate(const BeamModel& model, double a, double b, F integrand) {
  const GaussRule& g = GaussLegendre(4);
  double total = 0.0;
  for (int k = 0; k < model.section_count(); ++k) {
    const double lo = std::max(a, model.section_start(k));
    const double hi = std::min(b, model.section_start(k + 1));
    if (hi <= lo) continue;
    for (int q = 0; q < g.n; ++q) {
      const double x = 0.5 * (lo + hi) + 0.5 * (hi - lo) * g.nodes[q];
      total += 0.5 * (hi - lo) * g.weights[q] * integrand(model.PropertiesAt(k, x), x);
    }
  }
  return total;
}

Lump Merge(const std::vector<Lump>& parts, double station) {
  Lump merged;
  merged.x_m = station;
  double mdx = 0.0, mdz = 0.0;
  for (const auto& p : parts) {
    const double dx = p.x_m + p.cg_dx_m - station;
    merged.mass_kg += p.mass_kg;
    mdx += p.mass_kg * dx;
    mdz += p.mass_kg * p.cg_dz_m;
    merged.inertia_station_kgm2 +=
        p.InertiaAboutCg() + p.mass_kg * (dx * dx + p.cg_dz_m * p.cg_dz_m);
    merged.label += (merged.label.empty() ? "" : " + ") + p.label;
    merged.segments.insert(merged.segments.end(), p.segments.begin(),
                           p.segments.end());
    merged.masses.insert(merged.masses.end(), p.masses.begin(), p.masses.end());
  }
  merged.cg_dx_m = mdx / merged.mass_kg;
  merged.cg_dz_m = mdz / merged.mass_kg;
  return merged;
}

}  // namespace

SegmentIntegrals IntegrateSegment(const BeamModel& model, double a, double b) {
  SegmentIntegrals s;
  s.mass_kg = Integrate(model, a, b, [](const SectionProperties& p, double) {  // m_i (Eq. 17a)
    return p.mass_per_length_kg_per_m;
  });
  s.centroid_m = Integrate(model, a, b, [](const SectionProperties& p, double x) {
                   return x * p.mass_per_length_kg_per_m;
                 }) / s.mass_kg;
  const double xc = s.centroid_m;
  // I_y about the centroid (Eq. 17d).
  s.inertia_cg_kgm2 =
      Integrate(model, a, b, [xc](const SectionProperties& p, double x) {
        return (x - xc) * (x - xc) * p.mass_per_length_kg_per_m +
               p.rotary_inertia_per_length_kgm;
      });
  return s;
}

std::vector<Lump> BuildLumps(const Problem& problem, const BeamModel& model) {
  std::vector<Lump> lumps;
  const auto& b = problem.lump_boundaries_m;
  for (std::size_t i = 0; i + 1 < b.size(); ++i) {
    const SegmentIntegrals s = IntegrateSegment(model, b[i], b[i + 1]);
    Lump lump;
    lump.x_m = s.centroid_m;
    lump.mass_kg = s.mass_kg;
    lump.inertia_station_kgm2 = s.inertia_cg_kgm2;
    lump.label = "segment " + std::to_string(i + 1);
    lump.segments = {static_cast<int>(i)};
    lumps.push_back(lump);
  }
  // The rigid extension (x <= 0) is one body: its masses form one lump.
  std::vector<Lump> extension;
  const double L = model.length();
  for (std::size_t index = 0; index < problem.masses.size(); ++index) {
    const Mass& m = problem.masses[index];
    // A mass on a clamped root does not move: it is no lump.
    if (m.x_m >= L * (1 - 1e-12) && !model.RootIsElastic()) continue;
    Lump lump;
    lump.x_m = m.x_m;
    lump.mass_kg = m.mass_kg;
    lump.inertia_station_kgm2 = m.InertiaAboutStation();
    lump.cg_dx_m = m.cg_dx_m;
    lump.cg_dz_m = m.cg_dz_m;
    lump.label = m.name;
    lump.masses = {static_cast<int>(index)};
    if (m.x_m <= 0.0)
      extension.push_back(lump);
    else
      lumps.push_back(lump);
  }
  if (!extension.empty()) lumps.push_back(Merge(extension, extension.front().x_m));
  std::stable_sort(lumps.begin(), lumps.end(),
                   [](const Lump& a, const Lump& c) { return a.x_m < c.x_m; });
  // Lumps at one station merge.
  std::vector<Lump> result;
  const double tol = 1e-9 * model.length();
  for (std::size_t i = 0; i < lumps.size();) {
    std::size_t j = i + 1;
    while (j < lumps.size() && lumps[j].x_m - lumps[i].x_m <= tol) ++j;
    if (j == i + 1) {
      result.push_back(lumps[i]);
    } else {
      result.push_back(Merge({lumps.begin() + static_cast<long>(i),
                              lumps.begin() + static_cast<long>(j)},
                             lumps[i].x_m));
    }
    i = j;
  }
  return result;
}

}  // namespace sting

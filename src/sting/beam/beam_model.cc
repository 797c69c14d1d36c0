#include "sting/beam/beam_model.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "sting/beam/quadrature.h"
#include "sting/core/constants.h"
#include "sting/core/station.h"

namespace sting {
namespace {

// Linear radius, evaluated from the nearer end so that r - r_hole keeps its
// digits at a thin-walled end.
double RadiusAt(const Section& s, double x0, double x) {
  const double u = (x - x0) / s.length_m;
  const double dr = s.r_end_m - s.r_start_m;
  return u <= 0.5 ? s.r_start_m + dr * u : s.r_end_m - dr * (1.0 - u);
}
}  // namespace

BeamModel::BeamModel(const Problem& problem)
    : sections_(problem.sections),
      joints_(problem.joints),
      safety_factor_(problem.safety_factor) {
  starts_.reserve(sections_.size() + 1);
  double x = 0.0;
  for (const auto& s : sections_) {
    starts_.push_back(x);
    x += s.length_m;
  }
  starts_.push_back(x);
  length_ = x;
  std::sort(joints_.begin(), joints_.end(),
            [](const Joint& a, const Joint& b) { return a.x_m < b.x_m; });
}

int BeamModel::SectionAt(double x) const {
  const auto it = std::upper_bound(starts_.begin() + 1, starts_.end() - 1, x);
  return static_cast<int>(it - (starts_.begin() + 1));
}

SectionProperties BeamModel::PropertiesAt(int k, double x) const {
  const Section& s = sections_[k];
  const double r = RadiusAt(s, starts_[k], x);
  const double h = s.r_hole_m;
  SectionProperties p;
  p.outer_radius_m = r;
  p.area_m2 = kPi * (r - h) * (r + h);
  p.second_moment_m4 = kPi / 4.0 * (r * r - h * h) * (r * r + h * h);
  p.bending_stiffness_Nm2 = s.material.youngs_modulus_Pa * p.second_moment_m4;
  p.mass_per_length_kg_per_m = s.material.density_kg_per_m3 * p.area_m2;
  p.rotary_inertia_per_length_kgm =
      s.material.density_kg_per_m3 * p.second_moment_m4;
  return p;
}

double BeamModel::AllowableStress(int k) const {
  const Material& m = sections_[k].material;
  return m.yield_stress_Pa / m.safety_factor.value_or(safety_factor_);
}

const Joint* BeamModel::JointAt(double x) const {
  // joints_ is sorted by x, and two joints are further apart than tol.
  const double tol = StationTolerance(length_);
  const auto it = std::lower_bound(joints_.begin(), joints_.end(), x - tol,
                                   [](const Joint& j, double v) { return j.x_m < v; });
  if (it != joints_.end() && std::fabs(it->x_m - x) <= tol) return &*it;
  return nullptr;
}

bool BeamModel::RootIsElastic() const {
  const Joint* root = JointAt(length_);
  return root != nullptr && std::isfinite(root->k_theta_Nm_per_rad) &&
         std::isfinite(root->k_z_N_per_m);
}

Discretization Discretize(const BeamModel& model,
                          const std::vector<double>& points, int order) {
  const double L = model.length();
  const double tol = StationTolerance(L);
  // (x, rank): section ends (0) win over joints (1) and other points (2)
  // when points closer than tol merge, so a load at a section end lands on
  // the section end itself.
  std::vector<std::pair<double, int>> bp;
  for (int k = 0; k <= model.section_count(); ++k)
    bp.emplace_back(model.section_start(k), 0);
  for (const auto& j : model.joints()) bp.emplace_back(j.x_m, 1);
  for (double p : points)
    if (p >= -tol && p <= L + tol) bp.emplace_back(std::clamp(p, 0.0, L), 2);
  std::sort(bp.begin(), bp.end());
  std::vector<double> unique;
  std::vector<int> rank;
  for (const auto& [p, r] : bp) {
    if (unique.empty() || p - unique.back() > tol) {
      unique.push_back(p);
      rank.push_back(r);
    } else if (r < rank.back()) {
      unique.back() = p;
      rank.back() = r;
    }
  }
  unique.front() = 0.0;
  unique.back() = L;

  Discretization d;
  d.order = order;
  d.breakpoints = unique;
  const GaussRule& g = GaussLegendre(order);
  auto make_piece = [&](double a, double b, int k) {
    Piece p;
    p.a = a;
    p.b = b;
    p.section = k;
    p.x.resize(g.n);
    p.weight.resize(g.n);
    p.inv_EI.resize(g.n);
    p.mass_per_length.resize(g.n);
    for (int q = 0; q < g.n; ++q) {
      const double x = 0.5 * (a + b) + 0.5 * (b - a) * g.nodes[q];
      const SectionProperties sp = model.PropertiesAt(k, x);
      p.x[q] = x;
      p.weight[q] = 0.5 * (b - a) * g.weights[q];
      p.inv_EI[q] = 1.0 / sp.bending_stiffness_Nm2;
      p.mass_per_length[q] = sp.mass_per_length_kg_per_m;
    }
    d.pieces.push_back(std::move(p));
  };
  for (std::size_t i = 0; i + 1 < unique.size(); ++i) {
    d.first_piece.push_back(static_cast<int>(d.pieces.size()));
    const double a = unique[i], b = unique[i + 1];
    const int k = model.SectionAt(0.5 * (a + b));
    const Section& s = model.section(k);
    const double slope = (s.r_end_m - s.r_start_m) / s.length_m;
    const double ra = model.PropertiesAt(k, a).outer_radius_m;
    const double rb = model.PropertiesAt(k, b).outer_radius_m;
    if (std::fabs(slope) * (b - a) <= 1e-14 * std::max(ra, rb)) {
      make_piece(a, b, k);  // cylinder: the integrands are polynomials
      continue;
    }
    // Distance from x to the nearest pole of 1/EI: (r(x) - r_h)/|slope|.
    const double h = s.r_hole_m;
    std::vector<std::pair<double, double>> graded;
    // Pieces double in length away from the pole, so a wall thinner than
    // the reader accepts still needs few; the cap guards against a
    // distance that rounds to nothing.
    constexpr int kMaxPieces = 200;
    if (slope > 0) {  // radius grows toward the root: pole beyond a
      double x = a;
      while (x < b) {
        const double dist = (model.PropertiesAt(k, x).outer_radius_m - h) / slope;
        double next = std::min(b, x + dist);
        if (b - next < 1e-3 * (next - x) || !(next > x) ||
            static_cast<int>(graded.size()) + 1 >= kMaxPieces)
          next = b;
        graded.emplace_back(x, next);
        x = next;
      }
    } else {  // pole beyond b
      double x = b;
      while (x > a) {
        const double dist = (model.PropertiesAt(k, x).outer_radius_m - h) / -slope;
        double next = std::max(a, x - dist);
        if (next - a < 1e-3 * (x - next) || !(next < x) ||
            static_cast<int>(graded.size()) + 1 >= kMaxPieces)
          next = a;
        graded.emplace_back(next, x);
        x = next;
      }
      std::reverse(graded.begin(), graded.end());
    }
    for (const auto& [pa, pb] : graded) make_piece(pa, pb, k);
  }
  d.first_piece.push_back(static_cast<int>(d.pieces.size()));
  return d;
}

double SnapToBreakpoint(const Discretization& d, double x, double length) {
  const int i = FindBreakpoint(d, x, length);
  return i < 0 ? x : d.breakpoints[i];
}

int FindBreakpoint(const Discretization& d, double x, double length) {
  const double tol = StationTolerance(length);
  const auto it = std::lower_bound(d.breakpoints.begin(), d.breakpoints.end(),
                                   x - tol);
  if (it != d.breakpoints.end() && std::fabs(*it - x) <= tol)
    return static_cast<int>(it - d.breakpoints.begin());
  return -1;
}

}  // namespace sting

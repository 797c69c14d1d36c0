#include "sting/beam/statics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <stdexcept>

#include "sting/beam/quadrature.h"
#include "sting/core/constants.h"
#include "sting/core/station.h"

namespace sting {
namespace {

// Bending moment and shear of a load set along the sting, in closed form.
//
// The point loads are summed once, by increasing x: between two load points
// the shear is constant and the moment linear, so with P_j the j-th distinct
// load point, V_j and M_j the shear and moment just root-side of it (its own
// loads counted),
//   V_j = V_{j-1} + sum of fz at P_j,
//   M_j = M_{j-1} + V_{j-1} (P_j - P_{j-1}) + sum of my at P_j,
// and at x past P_j (and before P_{j+1}): V = V_j, M = M_j + V_j (x - P_j),
// which is sum_i fz_i (x - x_i) + sum my over the loads before x (a moment
// positive nose-up at x_i adds my_i to M = EI z'' root-side of it). A
// query is then a binary search, O(log n), not a pass over every load.
class MomentField {
 public:
  MomentField(const BeamModel& model, const Loads& loads)
      : model_(model), g_(loads.self_weight_gravity_m_per_s2) {
    // Cumulative integrals of mu and s mu from 0 to each section start.
    double m0 = 0.0, m1 = 0.0;
    for (int k = 0; k < model.section_count(); ++k) {
      cum_m0_.push_back(m0);
      cum_m1_.push_back(m1);
      const double len = model.section(k).length_m;
      double a0, a1;
      SectionIntegrals(k, len, &a0, &a1);
      m0 += a0;
      m1 += a1;
    }
    struct Point {
      double x, fz, my;
    };
    std::vector<Point> points;
    points.reserve(loads.forces.size() + loads.moments.size());
    for (const auto& f : loads.forces) points.push_back({f.x_m, f.fz_N, 0.0});
    for (const auto& c : loads.moments) points.push_back({c.x_m, 0.0, c.my_Nm});
    std::stable_sort(points.begin(), points.end(),
                     [](const Point& a, const Point& b) { return a.x < b.x; });
    double v = 0.0, m = 0.0;
    for (const Point& p : points) {
      if (x_.empty() || p.x != x_.back()) {
        if (!x_.empty()) m += v * (p.x - x_.back());
        x_.push_back(p.x);
        shear_.push_back(v);
        moment_.push_back(m);
      }
      v += p.fz;
      m += p.my;
      shear_.back() = v;
      moment_.back() = m;
    }
  }

  // M and V at x; with at_or_before, loads standing exactly at x count
  // (the value just root-side of x), otherwise they do not (tip side).
  void At(double x, bool at_or_before, double* moment, double* shear) const {
    double m = 0.0, v = 0.0;
    // The number of load points before x (or at it).
    const auto it = at_or_before ? std::upper_bound(x_.begin(), x_.end(), x)
                                 : std::lower_bound(x_.begin(), x_.end(), x);
    if (it != x_.begin()) {
      const auto j = static_cast<std::size_t>(it - x_.begin()) - 1;
      v = shear_[j];
      m = moment_[j] + shear_[j] * (x - x_[j]);
    }
    if (g_ != 0.0 && x > 0.0) {
      const int k = model_.SectionAt(std::min(x, model_.length()));
      double a0, a1;
      SectionIntegrals(k, x - model_.section_start(k), &a0, &a1);
      const double m0 = cum_m0_[k] + a0, m1 = cum_m1_[k] + a1;
      m += -g_ * (x * m0 - m1);
      v += -g_ * m0;
    }
    *moment = m;
    *shear = v;
  }

 private:
  // int_0^u mu and int_0^u (x_k + t) mu over section k from its start.
  void SectionIntegrals(int k, double u, double* i0, double* i1) const {
    const Section& s = model_.section(k);
    const double xk = model_.section_start(k);
    const double r0 = s.r_start_m, sl = (s.r_end_m - s.r_start_m) / s.length_m;
    const double h2 = s.r_hole_m * s.r_hole_m;
    const double c = s.material.density_kg_per_m3 * kPi;
    const double u2 = u * u, u3 = u2 * u, u4 = u3 * u;
    const double base = r0 * r0 * u + r0 * sl * u2 + sl * sl * u3 / 3.0 - h2 * u;
    *i0 = c * base;
    *i1 = xk * (*i0) + c * (r0 * r0 * u2 / 2.0 + 2.0 * r0 * sl * u3 / 3.0 +
                            sl * sl * u4 / 4.0 - h2 * u2 / 2.0);
  }

  const BeamModel& model_;
  double g_;
  std::vector<double> cum_m0_, cum_m1_;
  // The distinct load points by increasing x, and the shear and moment
  // just root-side of each.
  std::vector<double> x_, shear_, moment_;
};

void CheckLoads(const BeamModel& model, const Loads& loads) {
  const double L = model.length();
  for (const auto& f : loads.forces)
    if (!(f.x_m <= L * (1 + 1e-12)))
      throw std::invalid_argument("a force stands beyond the root");
  for (const auto& m : loads.moments)
    if (!(m.x_m <= L * (1 + 1e-12)))
      throw std::invalid_argument("a moment stands beyond the root");
}

DeflectionField ComputeField(const BeamModel& model, const Loads& loads,
                             const std::vector<double>& stations,
                             bool with_nodes) {
  CheckLoads(model, loads);
  std::vector<double> points = stations;
  for (const auto& f : loads.forces) points.push_back(f.x_m);
  for (const auto& m : loads.moments) points.push_back(m.x_m);
  DeflectionField field;
  field.discretization = Discretize(model, points);
  const Discretization& d = field.discretization;
  const double L = model.length();
  field.loads = loads;
  for (auto& f : field.loads.forces) f.x_m = SnapToBreakpoint(d, f.x_m, L);
  for (auto& m : field.loads.moments) m.x_m = SnapToBreakpoint(d, m.x_m, L);
  const GaussRule& g = GaussLegendre(d.order);
  const MomentField moments(model, field.loads);
  const std::size_t nb = d.breakpoints.size();
  field.z_breakpoint.assign(nb, 0.0);
  field.theta_breakpoint.assign(nb, 0.0);
  field.moment_plus.assign(nb, 0.0);
  field.shear_plus.assign(nb, 0.0);
  for (std::size_t i = 0; i < nb; ++i)
    moments.At(d.breakpoints[i], true, &field.moment_plus[i],
               &field.shear_plus[i]);
  if (with_nodes) {
    field.z_node.resize(d.pieces.size());
    field.theta_node.resize(d.pieces.size());
    field.moment_node.resize(d.pieces.size());
  }
  auto apply_joint = [&](std::size_t i, double* z, double* theta) {
    if (const Joint* j = model.JointAt(d.breakpoints[i])) {
      *theta += field.moment_plus[i] / j->k_theta_Nm_per_rad;
      *z += field.shear_plus[i] / j->k_z_N_per_m;
    }
  };
  double z = 0.0, theta = 0.0;
  apply_joint(nb - 1, &z, &theta);
  field.z_breakpoint[nb - 1] = z;
  field.theta_breakpoint[nb - 1] = theta;
  std::size_t bp = nb - 1;
  std::vector<double> f(g.n), m(g.n);
  for (std::size_t pi = d.pieces.size(); pi-- > 0;) {
    const Piece& p = d.pieces[pi];
    double i0 = 0.0, i1 = 0.0;
    for (int q = 0; q < g.n; ++q) {
      double v;
      moments.At(p.x[q], false, &m[q], &v);
      f[q] = m[q] * p.inv_EI[q];  // Eq. 1: z'' = M / EI
      i0 += p.weight[q] * f[q];
      i1 += p.weight[q] * (p.x[q] - p.a) * f[q];
    }
    if (with_nodes) {
      const double half = 0.5 * (p.b - p.a);
      auto& zn = field.z_node[pi];
      auto& tn = field.theta_node[pi];
      zn.assign(g.n, 0.0);
      tn.assign(g.n, 0.0);
      for (int i = 0; i < g.n; ++i) {
        double ri = 0.0, rm = 0.0;
        for (int j = 0; j < g.n; ++j) {
          ri += g.right_integral[i * g.n + j] * f[j];
          rm += g.right_moment[i * g.n + j] * f[j];
        }
        tn[i] = theta + half * ri;
        zn[i] = z + theta * (p.b - p.x[i]) + half * half * rm;
      }
      field.moment_node[pi] = m;
    }
    z += (p.b - p.a) * theta + i1;
    theta += i0;
    if (static_cast<int>(pi) == d.first_piece[bp - 1]) {
      --bp;
      apply_joint(bp, &z, &theta);
      field.z_breakpoint[bp] = z;
      field.theta_breakpoint[bp] = theta;
    }
  }
  return field;
}

// Stress |M| c / I on a piece at x (side: loads at x counted or not).
double StressAt(const BeamModel& model, const MomentField& moments, int k,
                double x, bool at_or_before) {
  double m, v;
  moments.At(x, at_or_before, &m, &v);
  const SectionProperties sp = model.PropertiesAt(k, x);
  return std::fabs(m) * sp.outer_radius_m / sp.second_moment_m4;  // Eq. 2: sigma = M c / I
}

StressExtreme Extreme(const BeamModel& model, int k, double stress, double x) {
  StressExtreme e;
  e.stress_Pa = stress;
  e.x_m = x;
  e.section = k;
  e.allowable_Pa = model.AllowableStress(k);
  e.margin = Margin(e.allowable_Pa, stress);
  return e;
}

// Largest stress on each piece: sampled at its nodes and ends, then, on the
// pieces that may hold the overall maximum stress or the smallest margin
// (sampled value within 10 % of the best), refined by golden section around
// the best sample. Between 18 samples of a smooth function the maximum
// cannot exceed the sampled one by anything near 10 %, so the skipped
// pieces cannot win.
void FindStressExtremes(const BeamModel& model, const Loads& loads,
                        const Discretization& d, StaticResult* result) {
  const MomentField moments(model, loads);
  struct Sampled {
    std::vector<double> xs, ss;
    std::size_t best = 0;
  };
  std::vector<Sampled> sampled(d.pieces.size());
  double top_stress = 0.0, top_ratio = 0.0;
  for (std::size_t i = 0; i < d.pieces.size(); ++i) {
    const Piece& p = d.pieces[i];
    Sampled& sp = sampled[i];
    sp.xs.push_back(p.a);
    sp.ss.push_back(StressAt(model, moments, p.section, p.a, true));
    for (double x : p.x) {
      sp.xs.push_back(x);
      sp.ss.push_back(StressAt(model, moments, p.section, x, false));
    }
    sp.xs.push_back(p.b);
    sp.ss.push_back(StressAt(model, moments, p.section, p.b, false));
    sp.best = static_cast<std::size_t>(std::max_element(sp.ss.begin(), sp.ss.end()) - sp.ss.begin());
    top_stress = std::max(top_stress, sp.ss[sp.best]);
    top_ratio = std::max(top_ratio, sp.ss[sp.best] / model.AllowableStress(p.section));
  }
  // The piece of each section with the largest sampled stress is refined
  // too, for the per-section maxima.
  std::vector<std::size_t> section_best(static_cast<std::size_t>(model.section_count()),
                                        d.pieces.size());
  for (std::size_t i = 0; i < d.pieces.size(); ++i) {
    std::size_t& b = section_best[static_cast<std::size_t>(d.pieces[i].section)];
    if (b == d.pieces.size() || sampled[i].ss[sampled[i].best] > sampled[b].ss[sampled[b].best])
      b = i;
  }
  result->section_max.assign(static_cast<std::size_t>(model.section_count()), StressExtreme{});
  for (int k = 0; k < model.section_count(); ++k) {
    StressExtreme& e = result->section_max[static_cast<std::size_t>(k)];
    e.section = k;
    e.x_m = model.section_start(k);
    e.allowable_Pa = model.AllowableStress(k);
    e.margin = Margin(e.allowable_Pa, 0.0);
  }
  bool first = true;
  for (std::size_t i = 0; i < d.pieces.size(); ++i) {
    const Piece& p = d.pieces[i];
    const Sampled& sp = sampled[i];
    double x_best = sp.xs[sp.best], s_best = sp.ss[sp.best];
    const bool candidate = s_best >= 0.9 * top_stress ||
                           s_best / model.AllowableStress(p.section) >= 0.9 * top_ratio ||
                           section_best[static_cast<std::size_t>(p.section)] == i;
    if (candidate && s_best > 0.0) {
      // Bracket the best sample by its neighbours (one side at a piece end).
      const std::size_t n = sp.xs.size();
      double lo = sp.xs[sp.best > 0 ? sp.best - 1 : 0], hi = sp.xs[std::min(sp.best + 1, n - 1)];
      const double phi = (std::sqrt(5.0) - 1.0) / 2.0;
      double x1 = hi - phi * (hi - lo), x2 = lo + phi * (hi - lo);
      double s1 = StressAt(model, moments, p.section, x1, false);
      double s2 = StressAt(model, moments, p.section, x2, false);
      for (int it = 0; it < 80 && hi - lo > 1e-13 * model.length(); ++it) {
        if (s1 > s2) {
          hi = x2; x2 = x1; s2 = s1;
          x1 = hi - phi * (hi - lo);
          s1 = StressAt(model, moments, p.section, x1, false);
        } else {
          lo = x1; x1 = x2; s1 = s2;
          x2 = lo + phi * (hi - lo);
          s2 = StressAt(model, moments, p.section, x2, false);
        }
      }
      const double x_mid = 0.5 * (lo + hi);
      const double s_mid = StressAt(model, moments, p.section, x_mid, false);
      if (s_mid > s_best) { s_best = s_mid; x_best = x_mid; }
    }
    const StressExtreme e = Extreme(model, p.section, s_best, x_best);
    StressExtreme& in_section = result->section_max[static_cast<std::size_t>(p.section)];
    if (e.stress_Pa > in_section.stress_Pa) in_section = e;
    if (first || e.stress_Pa > result->max_stress.stress_Pa)
      result->max_stress = e;
    if (first || e.margin < result->min_margin.margin) result->min_margin = e;
    first = false;
  }
}

}  // namespace

Loads GravityLoads(const Problem& problem, bool include_masses) {
  Loads loads;
  loads.self_weight_gravity_m_per_s2 = kStandardGravity;
  if (include_masses) {
    for (const auto& m : problem.masses) {
      const double weight = m.mass_kg * kStandardGravity;
      loads.forces.push_back({m.x_m, -weight});
      if (m.cg_dx_m != 0.0) loads.moments.push_back({m.x_m, weight * m.cg_dx_m});
    }
  }
  return loads;
}

Loads LoadsOf(const Problem& problem, const LoadCase& load_case) {
  Loads loads;
  if (load_case.self_weight) loads = GravityLoads(problem, true);
  loads.forces.insert(loads.forces.end(), load_case.forces.begin(),
                      load_case.forces.end());
  loads.moments.insert(loads.moments.end(), load_case.moments.begin(),
                       load_case.moments.end());
  return loads;
}

DeflectionField ComputeDeflectionField(const BeamModel& model,
                                       const Loads& loads,
                                       const std::vector<double>& stations) {
  return ComputeField(model, loads, stations, true);
}

void EvaluateAt(const DeflectionField& field, double length, double x,
                double* z, double* theta) {
  if (x < 0.0) {
    *theta = field.theta_breakpoint[0];
    *z = field.z_breakpoint[0] - x * field.theta_breakpoint[0];
    return;
  }
  const int i = FindBreakpoint(field.discretization, x, length);
  if (i < 0) throw std::invalid_argument("EvaluateAt: x is not a breakpoint");
  *z = field.z_breakpoint[i];
  *theta = field.theta_breakpoint[i];
}

StaticResult SolveStatic(const BeamModel& model, const Loads& loads,
                         const std::vector<double>& stations_m) {
  const double L = model.length();
  for (double x : stations_m)
    if (!(x <= L * (1 + 1e-12)))
      throw std::invalid_argument("a station lies beyond the root");
  const DeflectionField field = ComputeField(model, loads, stations_m, false);
  const Discretization& d = field.discretization;
  StaticResult result;
  result.tip_deflection_m = field.z_breakpoint[0];
  result.tip_rotation_rad = field.theta_breakpoint[0];

  std::vector<double> xs;
  for (double x : stations_m) xs.push_back(SnapToBreakpoint(d, std::min(x, L), L));
  std::sort(xs.begin(), xs.end());
  xs.erase(std::unique(xs.begin(), xs.end(),
                       [&](double a, double b) {
                         return SameStation(a, b, L);
                       }),
           xs.end());
  const MomentField moments(model, field.loads);
  for (double x : xs) {
    StationResult s;
    s.x_m = x;
    EvaluateAt(field, L, x, &s.deflection_m, &s.rotation_rad);
    moments.At(x, x < L, &s.moment_Nm, &s.shear_N);
    if (x < 0.0) {
      s.on_sting = false;
    } else {
      const double xc = std::min(x, L);
      s.section = model.SectionAt(xc);
      const SectionProperties sp = model.PropertiesAt(s.section, xc);
      s.stress_Pa = std::fabs(s.moment_Nm) * sp.outer_radius_m / sp.second_moment_m4;  // Eq. 2
      s.strain = s.stress_Pa / model.section(s.section).material.youngs_modulus_Pa;  // Eq. 3
      s.allowable_Pa = model.AllowableStress(s.section);
    }
    result.stations.push_back(s);
  }
  FindStressExtremes(model, field.loads, d, &result);
  if (HasWeibullSections(model)) {
    std::vector<WeibullNode> nodes;
    AppendWeibullNodes(model, d,
                       [&](double x, bool root_side) {
                         double m, v;
                         moments.At(x, root_side, &m, &v);
                         return m;
                       },
                       MomentPart::kMagnitude, &nodes);
    std::vector<double> section_max;
    for (const StressExtreme& e : result.section_max) section_max.push_back(e.stress_Pa);
    result.failure_probability = EvaluateFailure(model, nodes, &section_max);
  }
  return result;
}

MomentFunction MomentOf(const BeamModel& model, const Loads& loads) {
  struct Held {
    Loads loads;
    MomentField field;
    Held(const BeamModel& m, const Loads& l) : loads(l), field(m, loads) {}
  };
  const auto held = std::make_shared<const Held>(model, loads);
  return [held](double x, bool root_side) {
    double m, v;
    held->field.At(x, root_side, &m, &v);
    return m;
  };
}

StaticResult SolveLoadCase(const Problem& problem, const BeamModel& model,
                           const LoadCase& load_case,
                           const StaticOptions& options) {
  const Loads loads = LoadsOf(problem, load_case);
  std::vector<double> stations;
  for (int k = 0; k <= model.section_count(); ++k)
    stations.push_back(model.section_start(k));
  for (const auto& f : loads.forces) stations.push_back(f.x_m);
  for (const auto& m : loads.moments) stations.push_back(m.x_m);
  for (const auto& m : problem.masses) stations.push_back(m.x_m);
  for (const auto& j : problem.joints) stations.push_back(j.x_m);
  stations.insert(stations.end(), options.extra_stations_m.begin(),
                  options.extra_stations_m.end());
  StaticResult result = SolveStatic(model, loads, stations);
  if (options.governing_stations) {
    const double L = model.length();
    auto listed = [&](double x) {
      return std::any_of(result.stations.begin(), result.stations.end(),
                         [&](const StationResult& s) { return SameStation(s.x_m, x, L); });
    };
    const bool more = !listed(result.max_stress.x_m) || !listed(result.min_margin.x_m);
    if (more) {
      // The extremes stay the first solve's: a flat maximum's search places
      // x only to about 1e-8 L, and the stations must hold the x reported.
      stations.push_back(result.max_stress.x_m);
      stations.push_back(result.min_margin.x_m);
      StaticResult with = SolveStatic(model, loads, stations);
      with.max_stress = result.max_stress;
      with.min_margin = result.min_margin;
      with.section_max = result.section_max;
      result = std::move(with);
    }
  }
  result.name = load_case.name;
  return result;
}

}  // namespace sting

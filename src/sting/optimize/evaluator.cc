#include "sting/optimize/evaluator.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <numbers>

#include "sting/aero/aero_system.h"
#include "sting/aero/static_aeroelastic.h"
#include "sting/beam/beam_model.h"
#include "sting/beam/fem.h"
#include "sting/beam/influence.h"
#include "sting/beam/lumping.h"
#include "sting/beam/modes.h"
#include "sting/beam/statics.h"
#include "sting/core/errors.h"
#include "sting/core/progress.h"
#include "sting/dynamics/transient.h"
#include "sting/optimize/failure_constraint.h"

namespace sting {

const char* ToString(ConstraintKind k) {
  switch (k) {
    case ConstraintKind::kWall: return "wall";
    case ConstraintKind::kEnvelope: return "envelope";
    case ConstraintKind::kLength: return "length";
    case ConstraintKind::kStress: return "stress";
    case ConstraintKind::kFailureProbability: return "failure_probability";
    case ConstraintKind::kFrequency: return "frequency";
    case ConstraintKind::kMass: return "mass";
    case ConstraintKind::kDivergence: return "divergence";
    case ConstraintKind::kSettling: return "run_time";  // the transient's, as named in the results
    case ConstraintKind::kTransientStress: return "run_time";
    case ConstraintKind::kTipDeflection: return "tip_deflection";
    case ConstraintKind::kTipRotation: return "tip_rotation";
  }
  return "?";
}
namespace {

double& FieldOf(Section& s, DesignField f) {
  switch (f) {
    case DesignField::kRStart: return s.r_start_m;
    case DesignField::kREnd: return s.r_end_m;
    case DesignField::kRHole: return s.r_hole_m;
    case DesignField::kLength: return s.length_m;
  }
  return s.length_m;
}

// The envelope r_max(x): linear between its points, held beyond them.
double EnvelopeAt(const std::vector<EnvelopePoint>& e, double x) {
  if (x <= e.front().x_m) return e.front().r_max_m;
  if (x >= e.back().x_m) return e.back().r_max_m;
  for (std::size_t i = 1; i < e.size(); ++i)
    if (x <= e[i].x_m) {
      const double u = (x - e[i - 1].x_m) / (e[i].x_m - e[i - 1].x_m);
      return e[i - 1].r_max_m + u * (e[i].r_max_m - e[i - 1].r_max_m);
    }
  return e.back().r_max_m;
}

// The sting's own mass: a frustum of radii r1, r2 and hole rh holds
// pi L [(r1^2 + r1 r2 + r2^2)/3 - rh^2].
double StingMass(const Problem& p) {
  double m = 0.0;
  for (const Section& s : p.sections) {
    const double r1 = s.r_start_m, r2 = s.r_end_m;
    m += s.material.density_kg_per_m3 * std::numbers::pi * s.length_m *
         ((r1 * r1 + r1 * r2 + r2 * r2) / 3.0 - s.r_hole_m * s.r_hole_m);
  }
  return m;
}

const LoadCase& FindCase(const Problem& p, const std::string& name) {
  for (const LoadCase& c : p.load_cases)
    if (c.name == name) return c;
  throw std::invalid_argument("no load case '" + name + "'");
}

// The wall kept for the analyses where a design's hole would reach its
// outer radius (the wall constraint reports the violation).
constexpr double kMinWallFraction = 1e-3;

}  // namespace

DesignSpace::DesignSpace(const Problem& base, std::vector<int> materials)
    : base_(base), materials_(std::move(materials)) {
  const OptimizeSettings& o = *base.optimize;
  const auto n = static_cast<Eigen::Index>(o.variables.size());
  lower_.resize(n);
  upper_.resize(n);
  initial_.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const DesignVariable& v = o.variables[static_cast<std::size_t>(i)];
    lower_(i) = v.lower;
    upper_(i) = v.upper;
    Section s = base.sections[static_cast<std::size_t>(v.section)];
    initial_(i) = std::clamp(FieldOf(s, v.field), v.lower, v.upper);
  }
  if (materials_.size() != o.materials.size())
    throw std::invalid_argument("DesignSpace: one material index per choice");
  driven_.resize(o.variables.size());
  for (std::size_t i = 0; i < o.variables.size(); ++i) {
    auto& d = driven_[i];
    d.emplace_back(o.variables[i].section, o.variables[i].field);
    for (const DesignLink& l : o.links)
      for (std::size_t k = 0; k < d.size(); ++k)
        if (d[k].first == l.source_section && d[k].second == l.source_field) {
          d.emplace_back(l.section, l.field);
          break;
        }
  }
}

void ApplyBrittleFactor(Problem* p) {
  const auto& bsf = p->optimize->constraints.brittle_safety_factor;
  if (!bsf) return;
  for (Section& s : p->sections)
    if (s.material.brittle)
      s.material.safety_factor =
          std::max(*bsf, s.material.safety_factor.value_or(p->safety_factor));
}

Problem DesignSpace::Apply(const Eigen::VectorXd& x) const {
  const OptimizeSettings& o = *base_.optimize;
  Problem p = base_;
  const double length_before = p.Length();
  for (std::size_t i = 0; i < o.variables.size(); ++i) {
    const DesignVariable& v = o.variables[i];
    FieldOf(p.sections[static_cast<std::size_t>(v.section)], v.field) =
        x(static_cast<Eigen::Index>(i));
  }
  for (const DesignLink& l : o.links)
    FieldOf(p.sections[static_cast<std::size_t>(l.section)], l.field) =
        FieldOf(p.sections[static_cast<std::size_t>(l.source_section)], l.source_field);
  for (std::size_t k = 0; k < o.materials.size(); ++k) {
    const MaterialChoice& c = o.materials[k];
    p.sections[static_cast<std::size_t>(c.section)].material =
        c.candidates[static_cast<std::size_t>(materials_[k])];
  }
  ApplyBrittleFactor(&p);
  // Changed lengths carry every station with them: a station keeps its
  // fraction of its section (one at a section end stays at that end), one
  // on the rigid extension (x <= 0) stays, one at or beyond the old root
  // keeps its distance from the root.
  bool lengths_changed = false;
  for (std::size_t k = 0; k < p.sections.size(); ++k)
    lengths_changed = lengths_changed || p.sections[k].length_m != base_.sections[k].length_m;
  if (lengths_changed) {
    const double length_after = p.Length();
    auto map = [&](double s) {
      if (s <= 0.0) return s;
      if (s >= length_before * (1 - 1e-12)) return length_after + (s - length_before);
      double a_old = 0.0, a_new = 0.0;
      for (std::size_t k = 0; k < p.sections.size(); ++k) {
        const double l_old = base_.sections[k].length_m, l_new = p.sections[k].length_m;
        if (s < a_old + l_old) return a_new + (s - a_old) / l_old * l_new;
        a_old += l_old;
        a_new += l_new;
      }
      return length_after;
    };
    for (Mass& m : p.masses) m.x_m = map(m.x_m);
    for (LoadCase& c : p.load_cases) {
      for (PointForce& f : c.forces) f.x_m = map(f.x_m);
      for (PointMoment& m : c.moments) m.x_m = map(m.x_m);
    }
    for (Joint& j : p.joints) j.x_m = map(j.x_m);
    // An equal partition (`segments`) stays equal, as the reader makes it.
    const std::size_t nb = p.lump_boundaries_m.size();
    bool equal = nb >= 2;
    for (std::size_t i = 0; i < nb && equal; ++i)
      equal = std::fabs(p.lump_boundaries_m[i] - length_before * static_cast<double>(i) /
                                                     static_cast<double>(nb - 1)) <=
              1e-9 * length_before;
    for (std::size_t i = 0; i < nb; ++i)
      p.lump_boundaries_m[i] =
          equal ? length_after * static_cast<double>(i) / static_cast<double>(nb - 1)
                : map(p.lump_boundaries_m[i]);
    if (nb >= 2) {
      p.lump_boundaries_m.front() = 0.0;
      p.lump_boundaries_m.back() = length_after;
    }
    if (p.pitch_center_m) p.pitch_center_m = map(*p.pitch_center_m);
    if (p.simulation && p.simulation->nose_x_m) p.simulation->nose_x_m = map(*p.simulation->nose_x_m);
  }
  return p;
}

std::vector<std::string> DesignSpace::MaterialNames() const {
  const Problem p = Apply(initial_);
  std::vector<std::string> names;
  for (const Section& s : p.sections) names.push_back(s.material.name);
  return names;
}

Evaluator::Evaluator(const DesignSpace& space, std::vector<double> scales)
    : space_(space), scales_(std::move(scales)) {
  if (scales_.size() != space.base().optimize->objective.size())
    throw std::invalid_argument("Evaluator: one scale per objective term");
}

std::vector<int> OwnMaterials(const Problem& problem) {
  const OptimizeSettings& o = *problem.optimize;
  std::vector<int> own(o.materials.size(), 0);
  for (std::size_t k = 0; k < o.materials.size(); ++k) {
    const auto& c = o.materials[k];
    const std::string& name = problem.sections[static_cast<std::size_t>(c.section)].material.name;
    for (std::size_t j = 0; j < c.candidates.size(); ++j)
      if (c.candidates[j].name == name) own[k] = static_cast<int>(j);
  }
  return own;
}

std::vector<double> ObjectiveScales(const Problem& problem) {
  const OptimizeSettings& o = *problem.optimize;
  const DesignSpace space(problem, OwnMaterials(problem));
  std::vector<double> scales(o.objective.size(), 1.0);
  const Evaluator unscaled(space, scales);
  const Evaluation e = unscaled.AnalyseProblem(space.Apply(space.initial()));
  for (std::size_t k = 0; k < o.objective.size(); ++k) {
    if (o.objective[k].scale)
      scales[k] = *o.objective[k].scale;
    else if (e.ok && k < e.terms.size() && std::isfinite(e.terms[k]) && std::fabs(e.terms[k]) > 0.0)
      scales[k] = std::fabs(e.terms[k]);
  }
  return scales;
}

Evaluation Evaluator::Analyse(const Eigen::VectorXd& x) const {
  return AnalyseProblem(space_.Apply(x));
}

namespace {

// The wall rows: at least the wall the analyses need (1e-3 of the radius),
// so that a feasible design is analysed as it is; on every section a
// variable or link moves, and on all when a minimum wall is given.
void WallRows(const Problem& p, const OptimizeSettings& o, std::vector<ConstraintValue>& rows) {
  const OptimizeConstraints& oc = o.constraints;
  std::vector<bool> touched(p.sections.size(), false);
  for (const auto& v : o.variables) touched[static_cast<std::size_t>(v.section)] = true;
  for (const auto& l : o.links) touched[static_cast<std::size_t>(l.section)] = true;
  const double t_min = oc.min_wall_m.value_or(0.0);
  for (std::size_t k = 0; k < p.sections.size(); ++k) {
    if (!touched[k] && !oc.min_wall_m) continue;
    const Section& s = p.sections[k];
    const double r_min = std::min(s.r_start_m, s.r_end_m);
    ConstraintValue c;
    c.name = fmt::format("wall[section {}]", k);
    c.kind = ConstraintKind::kWall;
    const double t = std::max(t_min, kMinWallFraction * r_min);
    c.quantity = r_min - s.r_hole_m;
    c.limit = t;
    c.value = (s.r_hole_m + t) / r_min - 1.0;
    c.section = static_cast<int>(k);
    c.start_is_min = s.r_start_m <= s.r_end_m;
    rows.push_back(c);
  }
}

// r and r_max are both piecewise linear in x, so r <= r_max holds
// everywhere when it holds at the breakpoints of either: one row per
// section end ("node": at a joint the larger of the radii either side) and
// one per envelope point inside the sting (in the section that holds it).
// An envelope point on a node of the problem's own design (`own`) is that
// node's row already, and is left out when no length can move the nodes.
void EnvelopeRows(const Problem& p, const Problem& own, const OptimizeSettings& o,
                  std::vector<ConstraintValue>& rows) {
  const OptimizeConstraints& oc = o.constraints;
  const double L = p.Length();
  std::vector<double> starts = {0.0};
  for (const Section& s : p.sections) starts.push_back(starts.back() + s.length_m);
  auto radius = [&](std::size_t k, double xx) {
    const Section& s = p.sections[k];
    const double xi = std::clamp((xx - starts[k]) / s.length_m, 0.0, 1.0);
    return s.r_start_m + (s.r_end_m - s.r_start_m) * xi;
  };
  auto add = [&](const std::string& name, double xx, std::size_t k_left, std::size_t k_right) {
    ConstraintValue c;
    c.name = name;
    c.kind = ConstraintKind::kEnvelope;
    const double r_max = EnvelopeAt(oc.envelope, xx);
    const double rl = radius(k_left, xx), rr = radius(k_right, xx);
    c.section = static_cast<int>(rr >= rl ? k_right : k_left);
    c.quantity = std::max(rl, rr);
    c.limit = r_max;
    c.at_x_m = xx;
    c.value = c.quantity / r_max - 1.0;
    rows.push_back(c);
  };
  const std::size_t n = p.sections.size();
  for (std::size_t j = 0; j <= n; ++j)
    add(fmt::format("envelope[node {}]", j), starts[j], j == 0 ? 0 : j - 1, j == n ? n - 1 : j);
  bool lengths_vary = false;
  for (const auto& v : o.variables) lengths_vary = lengths_vary || v.field == DesignField::kLength;
  for (const auto& l : o.links) lengths_vary = lengths_vary || l.field == DesignField::kLength;
  for (std::size_t i = 0; i < oc.envelope.size(); ++i) {
    const double xe = oc.envelope[i].x_m;
    if (!(xe > 0.0 && xe < own.Length())) continue;
    if (!lengths_vary) {
      double x_node = 0.0;
      bool on_node = false;
      for (const Section& s : own.sections) {
        x_node += s.length_m;
        on_node = on_node || std::fabs(x_node - xe) <= 1e-9 * own.Length();
      }
      if (on_node) continue;
    }
    std::size_t k = 0;
    while (k + 1 < n && xe >= starts[k + 1]) ++k;
    if (xe >= L) k = n - 1;
    add(fmt::format("envelope[point {}]", i), std::min(xe, L), k, k);
  }
}

// The static solutions, one per load case used, solved when first asked.
class StaticSolutions {
 public:
  StaticSolutions(const Problem& p, const BeamModel& model) : p_(p), model_(model) {}
  const StaticResult& Of(const std::string& name) {
    for (const auto& [n, r] : solved_)
      if (n == name) return r;
    solved_.emplace_back(name, SolveLoadCase(p_, model_, FindCase(p_, name)));
    return solved_.back().second;
  }

 private:
  const Problem& p_;
  const BeamModel& model_;
  std::vector<std::pair<std::string, StaticResult>> solved_;
};

void StressRowsOf(const std::vector<std::string>& stress_cases, StaticSolutions& statics,
                  std::vector<ConstraintValue>& rows);

// The bending-stress rows: each section's largest stress over its
// allowable, in each stress load case (all of them unless named).
void StressRows(const Problem& p, const OptimizeSettings& o, StaticSolutions& statics,
                std::vector<ConstraintValue>& rows) {
  const OptimizeConstraints& oc = o.constraints;
  for (const auto& t : o.objective)
    if (t.kind == ObjectiveKind::kTipDeflection || t.kind == ObjectiveKind::kTipRotation) statics.Of(t.load_case);
  if (!oc.stress) return;
  std::vector<std::string> stress_cases = oc.stress_load_cases;
  if (stress_cases.empty())
    for (const auto& c : p.load_cases) stress_cases.push_back(c.name);
  for (const auto& name : stress_cases) statics.Of(name);
  StressRowsOf(stress_cases, statics, rows);
}

// The tip rows: |z(0)| / limit - 1 and |theta(0)| / limit - 1 under the
// named load case or each of them.
void TipRows(const Problem& p, const OptimizeConstraints& oc, StaticSolutions& statics,
             std::vector<ConstraintValue>& rows) {
  auto add = [&](ConstraintKind kind, double limit, const std::string& only) {
    for (const auto& lc : p.load_cases) {
      if (!only.empty() && lc.name != only) continue;
      const StaticResult& r = statics.Of(lc.name);
      const bool z = kind == ConstraintKind::kTipDeflection;
      ConstraintValue c;
      c.name = fmt::format("{}[{}]", z ? "tip_deflection" : "tip_rotation", lc.name);
      c.kind = kind;
      c.quantity = std::fabs(z ? r.tip_deflection_m : r.tip_rotation_rad);
      c.limit = limit;
      c.value = c.quantity / limit - 1.0;
      c.at_x_m = 0.0;
      c.load_case = lc.name;
      rows.push_back(c);
    }
  };
  if (oc.max_tip_deflection_m)
    add(ConstraintKind::kTipDeflection, *oc.max_tip_deflection_m, oc.tip_deflection_load_case);
  if (oc.max_tip_rotation_rad)
    add(ConstraintKind::kTipRotation, *oc.max_tip_rotation_rad, oc.tip_rotation_load_case);
}

void StressRowsOf(const std::vector<std::string>& stress_cases, StaticSolutions& statics,
                  std::vector<ConstraintValue>& rows) {
  for (const auto& name : stress_cases) {
    const StaticResult& r = statics.Of(name);
    for (const StressExtreme& s : r.section_max) {
      ConstraintValue c;
      c.name = fmt::format("stress[{}, section {}]", name, s.section);
      c.kind = ConstraintKind::kStress;
      c.quantity = s.stress_Pa;
      c.limit = s.allowable_Pa;
      c.value = s.stress_Pa / s.allowable_Pa - 1.0;
      c.at_x_m = s.x_m;
      c.section = s.section;
      c.load_case = name;
      rows.push_back(c);
    }
  }
}

// The first frequency of each model that a constraint or objective term
// asks for (0 where none does).
struct FirstFrequencies {
  double lumped_Hz = 0.0, reference_Hz = 0.0;
  bool lumped = false;  // the lumped one was asked for
  double Of(FrequencyModel m) const { return m == FrequencyModel::kLumped ? lumped_Hz : reference_Hz; }
};

FirstFrequencies SolveFirstFrequencies(const Problem& p, const BeamModel& model, const OptimizeSettings& o) {
  const OptimizeConstraints& oc = o.constraints;
  bool need_lumped = oc.min_frequency_Hz && oc.frequency_model == FrequencyModel::kLumped;
  bool need_reference = oc.min_frequency_Hz && oc.frequency_model == FrequencyModel::kReference;
  for (const auto& t : o.objective)
    if (t.kind == ObjectiveKind::kFrequency)
      (t.frequency_model == FrequencyModel::kLumped ? need_lumped : need_reference) = true;
  FirstFrequencies f;
  f.lumped = need_lumped;
  if (need_lumped) f.lumped_Hz = LumpedModes(p, model, 1).frequencies_Hz.at(0);
  if (need_reference) {
    ReferenceOptions ro;
    ro.count = 1;
    const ReferenceModes ref = ConvergedReference(p, model, ro);
    if (!ref.converged) throw NumericalError("the finite-element reference did not converge");
    f.reference_Hz = ref.solution.frequencies_Hz.at(0);
  }
  return f;
}

// Divergence: g = (1 + margin_min) q_max / q_D - 1, smooth in 1/q_D (the
// eigenvalue of C A) and -1 when the sting cannot diverge.
ConstraintValue DivergenceRow(const Problem& p, const BeamModel& model, double min_margin, Evaluation& e) {
  const std::vector<Lump> lumps = BuildLumps(p, model);
  std::vector<double> stations;
  for (const auto& l : lumps) stations.push_back(l.x_m);
  const InfluenceResult inf = ComputeInfluence(model, stations);
  const AeroSystem sys = BuildAeroSystem(p, model, lumps, inf.K);
  const Aerodynamics& a = *p.aerodynamics;
  const DivergenceResult d = SolveDivergence(sys, inf.C, inf.K, a.flow.alpha_p.Value(0.0), a.q_max_Pa);
  ConstraintValue c;
  c.name = "divergence_margin";
  c.kind = ConstraintKind::kDivergence;
  c.quantity = d.margin;
  c.limit = min_margin;
  const double inv_qd = d.diverges ? 1.0 / d.q_divergence_Pa : 0.0;
  c.value = (1.0 + min_margin) * a.q_max_Pa * inv_qd - 1.0;
  if (d.diverges) e.q_divergence_Pa = d.q_divergence_Pa;
  return c;
}

// The run's settling time; not settled by the end: the end plus the run,
// diverged: the end plus twice the run (worse than any time).
double SettlingTime(const TransientResult& tr, const SimulationSettings& sim) {
  const double span = sim.t_end_s - sim.t_start_s;
  if (tr.diverged) return sim.t_end_s + 2.0 * span;
  return std::isnan(tr.theta_1.settling_time) ? sim.t_end_s + span : tr.theta_1.settling_time;
}

void TransientRows(const TransientResult& tr, const SimulationSettings& sim, const BeamModel& model,
                   const OptimizeConstraints& oc, std::vector<ConstraintValue>& rows) {
  if (oc.settle_before_window) {
    ConstraintValue c;
    c.name = "settle_before_window";
    c.kind = ConstraintKind::kSettling;
    c.quantity = SettlingTime(tr, sim);
    c.limit = tr.window.first;
    c.value = (c.quantity - c.limit) / (sim.t_end_s - sim.t_start_s);
    rows.push_back(c);
  }
  if (oc.transient_stress) {
    ConstraintValue c;
    c.name = "transient_stress";
    c.kind = ConstraintKind::kTransientStress;
    // At the point of least margin: the allowable there, and the stress.
    c.limit = model.AllowableStress(tr.min_margin_section);
    c.quantity = c.limit / (1.0 + tr.min_margin);
    c.value = tr.diverged ? 10.0 : 1.0 / (1.0 + tr.min_margin) - 1.0;
    rows.push_back(c);
  }
}

ConstraintValue BoundRow(const char* name, ConstraintKind kind, double quantity, double limit) {
  ConstraintValue c;
  c.name = name;
  c.kind = kind;
  c.quantity = quantity;
  c.limit = limit;
  return c;
}

}  // namespace

Evaluation Evaluator::AnalyseProblem(Problem p) const {
  const OptimizeSettings& o = *space_.base().optimize;
  const OptimizeConstraints& oc = o.constraints;
  Evaluation e;
  ApplyBrittleFactor(&p);
  // Geometric constraints first: they need no analysis.
  WallRows(p, o, e.constraints);
  if (!oc.envelope.empty()) EnvelopeRows(p, space_.base(), o, e.constraints);
  if (oc.total_length_m) {
    ConstraintValue c = BoundRow("total_length", ConstraintKind::kLength, p.Length(), *oc.total_length_m);
    c.equality = true;
    c.value = p.Length() / *oc.total_length_m - 1.0;
    e.constraints.push_back(c);
  }
  // Keep a wall for the analyses (the constraint above reports it).
  for (Section& s : p.sections) {
    const double r_min = std::min(s.r_start_m, s.r_end_m);
    s.r_hole_m = std::min(s.r_hole_m, (1.0 - kMinWallFraction) * r_min);
  }
  e.mass_kg = StingMass(p);
  try {
    const BeamModel model(p);
    StaticSolutions statics(p, model);
    StressRows(p, o, statics, e.constraints);
    TipRows(p, oc, statics, e.constraints);
    for (FailureConstraintRow& row : FailureProbabilityConstraint(p, model, oc))
      e.constraints.push_back(std::move(row.value));
    const FirstFrequencies f = SolveFirstFrequencies(p, model, o);
    e.frequency_Hz = f.lumped ? f.lumped_Hz : f.reference_Hz;
    if (oc.min_frequency_Hz) {
      ConstraintValue c =
          BoundRow("frequency", ConstraintKind::kFrequency, f.Of(oc.frequency_model), *oc.min_frequency_Hz);
      c.value = 1.0 - c.quantity / c.limit;
      e.constraints.push_back(c);
    }
    if (oc.max_mass_kg) {
      ConstraintValue c = BoundRow("mass", ConstraintKind::kMass, e.mass_kg, *oc.max_mass_kg);
      c.value = e.mass_kg / *oc.max_mass_kg - 1.0;
      e.constraints.push_back(c);
    }
    if (oc.min_divergence_margin) e.constraints.push_back(DivergenceRow(p, model, *oc.min_divergence_margin, e));
    // The transient.
    bool need_transient = oc.settle_before_window || oc.transient_stress;
    for (const auto& t : o.objective)
      need_transient = need_transient || t.kind == ObjectiveKind::kTransientPeak ||
                       t.kind == ObjectiveKind::kSettlingTime;
    std::optional<TransientResult> tr;
    if (need_transient) {
      tr = TransientModel(p, model, *p.simulation).Simulate();
      TransientRows(*tr, *p.simulation, model, oc, e.constraints);
    }
    // The objective.
    for (const auto& t : o.objective) {
      double v = 0.0;
      switch (t.kind) {
        case ObjectiveKind::kTipDeflection:
          v = std::fabs(statics.Of(t.load_case).tip_deflection_m);
          e.tip_deflection_m = v;
          break;
        case ObjectiveKind::kTipRotation:
          v = std::fabs(statics.Of(t.load_case).tip_rotation_rad);
          e.tip_rotation_rad = v;
          break;
        case ObjectiveKind::kFrequency: v = f.Of(t.frequency_model); break;
        case ObjectiveKind::kMass: v = e.mass_kg; break;
        case ObjectiveKind::kTransientPeak:
          v = tr->diverged ? 10.0 * p.simulation->stop_rotation_rad : std::fabs(tr->theta_1.peak);
          break;
        case ObjectiveKind::kSettlingTime: v = SettlingTime(*tr, *p.simulation); break;
      }
      e.terms.push_back(v);
    }
  } catch (const Error& ex) {  // a defect of the program is not a failed analysis
    e.ok = false;
    e.error = ex.what();
    return e;
  }
  Summarize(e);
  return e;
}

void Evaluator::Summarize(Evaluation& e) const {
  const OptimizeSettings& o = *space_.base().optimize;
  const auto nt = static_cast<std::size_t>(o.objective.size());
  double f = 0.0;
  for (std::size_t k = 0; k < nt; ++k) {
    const double sign = o.objective[k].kind == ObjectiveKind::kFrequency ? -1.0 : 1.0;
    const double scale = k < scales_.size() ? scales_[k] : 1.0;
    f += o.objective[k].weight * sign * e.terms[k] / scale;
  }
  e.objective = f;
  for (const auto& c : e.constraints)
    e.max_violation = std::max(e.max_violation, c.equality ? std::fabs(c.value) : c.value);
  for (const auto& c : e.constraints)
    if (!std::isfinite(c.value)) {
      e.ok = false;
      e.error = fmt::format("the constraint {} is not finite", c.name);
    }
  if (!std::isfinite(e.objective)) {
    e.ok = false;
    e.error = "the objective is not finite";
  }
}

Evaluation Evaluator::Evaluate(const Eigen::VectorXd& x) {
  if (InterruptRequested()) throw InterruptedError();
  Evaluation e = Analyse(x);
  ++evaluations_;
  if (e.ok && e.max_violation <= tol_ && (!best_x_ || e.objective < best_f_)) {
    best_x_ = x;
    best_f_ = e.objective;
    best_e_ = e;
  }
  // `sting optimize --progress` (progress.h): this material assignment's
  // evaluations, its objective (scaled, as minimised) and worst violation.
  if (ProgressWanted())
    ReportProgress("optimize", [&] {
      return fmt::format("{}: evaluation {}, objective {:.6g}, worst violation {:.3g}, best feasible {}",
                         fmt::join(space_.MaterialNames(), "/"), evaluations_, e.objective,
                         std::max(e.max_violation, 0.0),
                         best_x_ ? fmt::format("{:.6g}", best_f_) : std::string("none yet"));
    });
  return e;
}

void Evaluator::Gradients(const Eigen::VectorXd& x, const Evaluation& at_x,
                          Eigen::VectorXd* grad, Eigen::MatrixXd* jacobian) {
  Gradients(x, at_x, grad, jacobian, space_.base().optimize->solver.analytic_gradients);
}

void Evaluator::FiniteDifferenceGradients(const Eigen::VectorXd& x, const Evaluation& at_x,
                                          Eigen::VectorXd* grad, Eigen::MatrixXd* jacobian) {
  Gradients(x, at_x, grad, jacobian, false);
}

void Evaluator::Gradients(const Eigen::VectorXd& x, const Evaluation& at_x, Eigen::VectorXd* grad,
                          Eigen::MatrixXd* jacobian, bool analytic) {
  const auto n = x.size();
  const auto m = static_cast<Eigen::Index>(at_x.constraints.size());
  grad->setZero(n);
  jacobian->setZero(m, n);
  std::vector<std::vector<char>> done(static_cast<std::size_t>(n),
                                      std::vector<char>(static_cast<std::size_t>(m + 1), 0));
  if (analytic) AnalyticGradients(x, at_x, grad, jacobian, &done);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto& d = done[static_cast<std::size_t>(i)];
    if (std::all_of(d.begin(), d.end(), [](char c) { return c != 0; })) continue;
    Eigen::VectorXd g;
    Eigen::MatrixXd J;
    Difference(x, at_x, i, &g, &J);
    if (!d[0]) (*grad)(i) = g(0);
    for (Eigen::Index j = 0; j < m; ++j)
      if (!d[static_cast<std::size_t>(j + 1)]) (*jacobian)(j, i) = J(j, 0);
  }
}


void Evaluator::Difference(const Eigen::VectorXd& x, const Evaluation& at_x, Eigen::Index i,
                           Eigen::VectorXd* grad, Eigen::MatrixXd* jacobian) {
  if (InterruptRequested()) throw InterruptedError();
  const auto m = static_cast<Eigen::Index>(at_x.constraints.size());
  const Eigen::VectorXd& lo = space_.lower();
  const Eigen::VectorXd& hi = space_.upper();
  const double h = 1e-6 * (hi(i) - lo(i));
  Eigen::VectorXd xp = x, xm = x;
  double step = 2.0 * h;
  const bool central = x(i) - h >= lo(i) && x(i) + h <= hi(i);
  if (central) {
    xp(i) += h;
    xm(i) -= h;
  } else if (x(i) + h <= hi(i)) {
    xp(i) += h;
    step = h;
  } else {
    xm(i) -= h;
    step = h;
  }
  Evaluation ep = central || xp(i) != x(i) ? Analyse(xp) : at_x;
  Evaluation em = central || xm(i) != x(i) ? Analyse(xm) : at_x;
  evaluations_ += (central ? 2 : 1);
  // A failed side (a trial design beside the edge of what can be
  // analysed): the one-sided difference from the other.
  if (central && ep.ok != em.ok) {
    (ep.ok ? em : ep) = at_x;
    step = h;
  }
  if (!ep.ok || !em.ok)
    throw NumericalError(fmt::format("an analysis failed beside the design point: {}",
                                     !ep.ok ? ep.error : em.error));
  grad->resize(1);
  jacobian->resize(m, 1);
  (*grad)(0) = (ep.objective - em.objective) / step;
  for (Eigen::Index j = 0; j < m; ++j)
    (*jacobian)(j, 0) = (ep.constraints[static_cast<std::size_t>(j)].value -
                         em.constraints[static_cast<std::size_t>(j)].value) /
                        step;
}

}  // namespace sting

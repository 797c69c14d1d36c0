#include "sting/beam/weibull.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "sting/beam/quadrature.h"
#include "sting/beam/statics.h"
#include "sting/core/constants.h"

namespace sting {
namespace {

constexpr int kOrder = 16;

// Levels of the geometric grading toward a root of M: 2^-K(m+1) <= 2^-52.
int GradingLevels(double m) {
  return std::clamp(static_cast<int>(std::ceil(52.0 / (m + 1.0))), 2, 52);
}

// A root of the smooth M between lo and hi (f(lo) and f(hi) of opposite
// signs) by the Illinois variant of regula falsi.
double FindRoot(const MomentFunction& moment, double lo, double f_lo, double hi, double f_hi,
                double tol) {
  int side = 0;
  double x = 0.5 * (lo + hi);
  for (int it = 0; it < 200 && hi - lo > tol; ++it) {
    x = (lo * f_hi - hi * f_lo) / (f_hi - f_lo);
    if (!(x > lo && x < hi)) x = 0.5 * (lo + hi);
    const double fx = moment(x, false);
    if (fx == 0.0) return x;
    if ((fx > 0.0) == (f_hi > 0.0)) {
      hi = x;
      f_hi = fx;
      if (side == -1) f_lo *= 0.5;
      side = -1;
    } else {
      lo = x;
      f_lo = fx;
      if (side == 1) f_hi *= 0.5;
      side = 1;
    }
  }
  return x;
}

struct Builder {
  const BeamModel& model;
  const MomentFunction& moment;
  MomentPart part;
  std::vector<WeibullNode>* nodes;
  const GaussRule& g = GaussLegendre(kOrder);

  // Gauss nodes on [a, b] (where M has one sign), moments evaluated afresh.
  void Rule(int k, double a, double b) {
    if (!(b > a)) return;
    const double half = 0.5 * (b - a), mid = 0.5 * (a + b);
    for (int q = 0; q < g.n; ++q) {
      const double x = mid + half * g.nodes[q];
      const double v = moment(x, false);
      const double value = part == MomentPart::kMagnitude ? std::fabs(v) : std::max(v, 0.0);
      if (value > 0.0) nodes->push_back({k, x, half * g.weights[q], value});
    }
  }

  // [a, b] graded toward a (toward_a) or b by halving K times.
  void Graded(int k, double a, double b, bool toward_a, int levels) {
    double outer = toward_a ? b : a;
    double h = b - a;
    for (int level = 0; level < levels; ++level) {
      h *= 0.5;
      if (toward_a) {
        Rule(k, a + h, outer);
        outer = a + h;
      } else {
        Rule(k, outer, b - h);
        outer = b - h;
      }
    }
    if (toward_a)
      Rule(k, a, outer);
    else
      Rule(k, outer, b);
  }

  // A part [a, b] of one sign of M, with |M| at its ends and its largest
  // sampled |M|.
  void SignedPart(int k, double a, double b, double end_a, double end_b, double largest,
                  double m) {
    const bool grade_a = end_a <= 0.5 * largest, grade_b = end_b <= 0.5 * largest;
    const int levels = GradingLevels(m);
    if (grade_a && grade_b) {
      const double mid = 0.5 * (a + b);
      Graded(k, a, mid, true, levels);
      Graded(k, mid, b, false, levels);
    } else if (grade_a || grade_b) {
      Graded(k, a, b, grade_a, levels);
    } else {
      Rule(k, a, b);
    }
  }

  void AddPiece(const Piece& p) {
    const int k = p.section;
    const double m = model.section(k).material.weibull->modulus;
    // Samples: the ends (one-sided) and the piece's own nodes.
    const int n = static_cast<int>(p.x.size());
    std::vector<double> xs(static_cast<std::size_t>(n) + 2), vs(xs.size());
    xs.front() = p.a;
    vs.front() = moment(p.a, true);
    for (int q = 0; q < n; ++q) {
      xs[static_cast<std::size_t>(q) + 1] = p.x[static_cast<std::size_t>(q)];
      vs[static_cast<std::size_t>(q) + 1] = moment(p.x[static_cast<std::size_t>(q)], false);
    }
    xs.back() = p.b;
    vs.back() = moment(p.b, false);
    // Split at the sign changes.
    const double tol = 1e-15 * std::max(model.length(), std::fabs(p.b));
    std::vector<double> cuts = {p.a};
    std::vector<double> cut_values = {vs.front()};
    for (std::size_t j = 0; j + 1 < xs.size(); ++j) {
      const double v0 = vs[j], v1 = vs[j + 1];
      if (j > 0 && v0 == 0.0 && xs[j] > cuts.back()) {
        cuts.push_back(xs[j]);
        cut_values.push_back(0.0);
      }
      if ((v0 < 0.0 && v1 > 0.0) || (v0 > 0.0 && v1 < 0.0)) {
        const double root = FindRoot(moment, xs[j], v0, xs[j + 1], v1, tol);
        if (root > cuts.back() && root < p.b) {
          cuts.push_back(root);
          cut_values.push_back(0.0);
        }
      }
    }
    cuts.push_back(p.b);
    cut_values.push_back(vs.back());
    const bool split = cuts.size() > 2;
    for (std::size_t c = 0; c + 1 < cuts.size(); ++c) {
      const double a = cuts[c], b = cuts[c + 1];
      // The sign and largest sampled |M| of the part, from the samples
      // strictly inside it (else its midpoint).
      double largest = 0.0, sign = 0.0;
      for (std::size_t j = 1; j + 1 < xs.size(); ++j)
        if (xs[j] > a && xs[j] < b && vs[j] != 0.0) {
          largest = std::max(largest, std::fabs(vs[j]));
          sign = vs[j] > 0.0 ? 1.0 : -1.0;
        }
      if (sign == 0.0) {
        const double v = moment(0.5 * (a + b), false);
        largest = std::fabs(v);
        sign = v > 0.0 ? 1.0 : v < 0.0 ? -1.0 : 0.0;
      }
      if (sign == 0.0) continue;  // no stress
      if (part == MomentPart::kPositive && sign < 0.0) continue;
      const double end_a = std::fabs(cut_values[c]), end_b = std::fabs(cut_values[c + 1]);
      largest = std::max({largest, end_a, end_b});
      if (!split && end_a > 0.5 * largest && end_b > 0.5 * largest) {
        // The piece's own rule, with the values already sampled.
        for (int q = 0; q < n; ++q) {
          const double v = vs[static_cast<std::size_t>(q) + 1];
          const double value = part == MomentPart::kMagnitude ? std::fabs(v) : std::max(v, 0.0);
          if (value > 0.0)
            nodes->push_back({k, p.x[static_cast<std::size_t>(q)],
                              p.weight[static_cast<std::size_t>(q)], value});
        }
        continue;
      }
      SignedPart(k, a, b, end_a, end_b, largest, m);
    }
  }
};

struct NodeTerms {
  double stress = 0.0;    // |M| r / I
  double geometry = 0.0;  // S_m r^2 (1 - rho^(m+2)) / (m+2), or S_m r sqrt(1 + r'^2)
};

// The section's slope r' = (r_end - r_start) / length.
double Slope(const Section& s) { return (s.r_end_m - s.r_start_m) / s.length_m; }

NodeTerms Terms(const BeamModel& model, const WeibullNode& node, double s_m) {
  const Section& s = model.section(node.section);
  const WeibullStrength& w = *s.material.weibull;
  const SectionProperties sp = model.PropertiesAt(node.section, node.x);
  const double r = sp.outer_radius_m, m = w.modulus;
  NodeTerms t;
  t.stress = node.moment * r / sp.second_moment_m4;  // Eq. 2 (signed)
  if (w.flaws == WeibullStrength::Flaws::kVolume) {
    const double rho = s.r_hole_m / r;
    t.geometry = s_m * r * r * (rho > 0.0 ? -std::expm1((m + 2.0) * std::log(rho)) : 1.0) / (m + 2.0);
  } else {
    const double slope = Slope(s);
    t.geometry = s_m * r * std::sqrt(1.0 + slope * slope);
  }
  return t;
}

// Per section: the reference stress, the sums over the nodes.
struct SectionSums {
  double reference = 0.0;  // largest sampled stress
  double size = 0.0;       // sum w g (sigma / reference)^m
};

}  // namespace

double SinePowerIntegral(double m) {
  return std::sqrt(kPi) * std::exp(std::lgamma(0.5 * (m + 1.0)) - std::lgamma(0.5 * m + 1.0));
}

bool HasWeibullSections(const BeamModel& model) {
  for (int k = 0; k < model.section_count(); ++k)
    if (model.section(k).material.weibull) return true;
  return false;
}

void AppendWeibullNodes(const BeamModel& model, const Discretization& d,
                        const MomentFunction& moment, MomentPart part,
                        std::vector<WeibullNode>* nodes) {
  Builder b{model, moment, part, nodes};
  for (const Piece& p : d.pieces)
    if (model.section(p.section).material.weibull) b.AddPiece(p);
}

FailureProbability EvaluateFailure(const BeamModel& model, const std::vector<WeibullNode>& nodes,
                                   const std::vector<double>* section_max_stress) {
  const auto ns = static_cast<std::size_t>(model.section_count());
  std::vector<double> s_m(ns, 0.0);
  for (std::size_t k = 0; k < ns; ++k)
    if (const auto& w = model.section(static_cast<int>(k)).material.weibull)
      s_m[k] = SinePowerIntegral(w->modulus);
  std::vector<NodeTerms> terms(nodes.size());
  std::vector<SectionSums> sums(ns);
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const auto k = static_cast<std::size_t>(nodes[i].section);
    terms[i] = Terms(model, nodes[i], s_m[k]);
    sums[k].reference = std::max(sums[k].reference, terms[i].stress);
  }
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const auto k = static_cast<std::size_t>(nodes[i].section);
    const double m = model.section(nodes[i].section).material.weibull->modulus;
    sums[k].size += nodes[i].weight * terms[i].geometry *
                    std::pow(terms[i].stress / sums[k].reference, m);
  }
  FailureProbability out;
  double top = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < ns; ++k) {
    const auto& w = model.section(static_cast<int>(k)).material.weibull;
    if (!w) continue;
    SectionFailure f;
    f.section = static_cast<int>(k);
    const SectionSums& s = sums[k];
    if (s.reference > 0.0 && s.size > 0.0) {
      f.log_risk = w->modulus * std::log(s.reference / w->characteristic_strength_Pa) +
                   std::log(s.size / w->effective_size);
      f.probability = -std::expm1(-std::exp(f.log_risk));
      const double max_stress =
          section_max_stress && k < section_max_stress->size()
              ? std::max((*section_max_stress)[k], s.reference)
              : s.reference;
      f.max_stress_Pa = max_stress;
      f.effective_size = s.size * std::pow(s.reference / max_stress, w->modulus);
      f.equivalent_strength_Pa =
          w->characteristic_strength_Pa * std::pow(w->effective_size / f.effective_size,
                                                   1.0 / w->modulus);
    }
    top = std::max(top, f.log_risk);
    out.sections.push_back(f);
  }
  if (std::isfinite(top)) {
    double sum = 0.0;
    for (const SectionFailure& f : out.sections) sum += std::exp(f.log_risk - top);
    out.log_risk = top + std::log(sum);
    out.value = -std::expm1(-std::exp(out.log_risk));
  }
  return out;
}

double LogRiskDerivative(const BeamModel& model, const std::vector<WeibullNode>& nodes,
                         const FailureProbability& at,
                         const std::function<GeometryDerivative(int section, double x)>& field) {
  if (!std::isfinite(at.log_risk)) return 0.0;
  const auto ns = static_cast<std::size_t>(model.section_count());
  std::vector<double> s_m(ns, 0.0), reference(ns, 0.0), size(ns, 0.0), derivative(ns, 0.0);
  for (std::size_t k = 0; k < ns; ++k)
    if (const auto& w = model.section(static_cast<int>(k)).material.weibull)
      s_m[k] = SinePowerIntegral(w->modulus);
  std::vector<NodeTerms> terms(nodes.size());
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const auto k = static_cast<std::size_t>(nodes[i].section);
    terms[i] = Terms(model, nodes[i], s_m[k]);
    reference[k] = std::max(reference[k], terms[i].stress);
  }
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const WeibullNode& node = nodes[i];
    const auto k = static_cast<std::size_t>(node.section);
    const Section& s = model.section(node.section);
    const WeibullStrength& w = *s.material.weibull;
    const double m = w.modulus;
    const double f = node.weight * terms[i].geometry * std::pow(terms[i].stress / reference[k], m);
    const GeometryDerivative dg = field(node.section, node.x);
    if (dg.radius == 0.0 && dg.hole == 0.0 && dg.slope == 0.0) {
      size[k] += f;
      continue;
    }
    const SectionProperties sp = model.PropertiesAt(node.section, node.x);
    const double r = sp.outer_radius_m, h = s.r_hole_m, I = sp.second_moment_m4;
    double d_r, d_h, d_s = 0.0;
    if (w.flaws == WeibullStrength::Flaws::kVolume) {
      const double rho = h / r;
      const double one_less = rho > 0.0 ? -std::expm1((m + 2.0) * std::log(rho)) : 1.0;
      d_r = (m + 2.0) / (r * one_less) - m * kPi * r * r * r / I;
      d_h = (rho > 0.0 ? -(m + 2.0) * std::pow(rho, m + 1.0) / (r * one_less) : 0.0) +
            m * kPi * h * h * h / I;
    } else {
      const double slope = Slope(s);
      d_r = (m + 1.0) / r - m * kPi * r * r * r / I;
      d_h = m * kPi * h * h * h / I;
      d_s = slope / (1.0 + slope * slope);
    }
    size[k] += f;
    derivative[k] += f * (d_r * dg.radius + d_h * dg.hole + d_s * dg.slope);
  }
  double total = 0.0;
  for (const SectionFailure& sf : at.sections) {
    const auto k = static_cast<std::size_t>(sf.section);
    if (!std::isfinite(sf.log_risk) || !(size[k] > 0.0)) continue;
    total += std::exp(sf.log_risk - at.log_risk) * derivative[k] / size[k];
  }
  return total;
}

std::vector<WeibullNode> WeibullNodesOfLoads(const BeamModel& model, const Loads& loads) {
  std::vector<double> points;
  for (const auto& f : loads.forces) points.push_back(f.x_m);
  for (const auto& c : loads.moments) points.push_back(c.x_m);
  const Discretization d = Discretize(model, points);
  std::vector<WeibullNode> nodes;
  // The loads snapped to the breakpoints, as the statics does.
  Loads snapped = loads;
  for (auto& f : snapped.forces) f.x_m = SnapToBreakpoint(d, f.x_m, model.length());
  for (auto& c : snapped.moments) c.x_m = SnapToBreakpoint(d, c.x_m, model.length());
  AppendWeibullNodes(model, d, MomentOf(model, snapped), MomentPart::kMagnitude, &nodes);
  return nodes;
}

FailureProbability FailureProbabilityOfLoads(const BeamModel& model, const Loads& loads) {
  return EvaluateFailure(model, WeibullNodesOfLoads(model, loads));
}

}  // namespace sting

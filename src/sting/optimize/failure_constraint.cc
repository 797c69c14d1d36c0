#include "sting/optimize/failure_constraint.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "sting/beam/statics.h"
#include "sting/beam/weibull.h"

namespace sting {

std::vector<FailureConstraintRow> FailureProbabilityConstraint(
    const Problem& p, const BeamModel& model, const OptimizeConstraints& oc,
    const std::vector<std::vector<std::pair<int, DesignField>>>* driven) {
  std::vector<FailureConstraintRow> rows;
  if (!oc.max_failure_probability) return rows;
  const double p_max = *oc.max_failure_probability;
  const double log_b_max = std::log(-std::log1p(-p_max));
  double m = std::numeric_limits<double>::infinity();
  for (int k = 0; k < model.section_count(); ++k)
    if (const auto& w = model.section(k).material.weibull) m = std::min(m, w->modulus);
  std::vector<std::string> cases = oc.failure_probability_load_cases;
  if (cases.empty())
    for (const LoadCase& c : p.load_cases) cases.push_back(c.name);
  for (const std::string& name : cases) {
    const auto lc = std::find_if(p.load_cases.begin(), p.load_cases.end(),
                                 [&](const LoadCase& c) { return c.name == name; });
    if (lc == p.load_cases.end()) throw std::invalid_argument("no load case '" + name + "'");
    FailureConstraintRow row;
    ConstraintValue& c = row.value;
    c.name = fmt::format("failure_probability[{}]", name);
    c.kind = ConstraintKind::kFailureProbability;
    c.load_case = name;
    c.limit = p_max;
    const std::vector<WeibullNode> nodes = WeibullNodesOfLoads(model, LoadsOf(p, *lc));
    const FailureProbability f = EvaluateFailure(model, nodes);
    c.quantity = f.value;
    // g = (B / B_max)^(1/m) - 1; -1 without stress or Weibull section.
    const double ratio = std::isfinite(f.log_risk) && std::isfinite(m)
                             ? std::exp((f.log_risk - log_b_max) / m)
                             : 0.0;
    c.value = ratio - 1.0;
    if (driven) {
      const std::size_t n = driven->size();
      row.gradient.assign(n, 0.0);
      row.analytic.assign(n, 0);
      for (std::size_t i = 0; i < n; ++i) {
        const auto& fields = (*driven)[i];
        if (lc->self_weight || std::any_of(fields.begin(), fields.end(), [](const auto& f2) {
              return f2.second == DesignField::kLength;
            }))
          continue;
        row.analytic[i] = 1;
        if (ratio == 0.0) continue;
        const double d_log_b = LogRiskDerivative(
            model, nodes, f, [&](int section, double x) {
              GeometryDerivative g;
              const Section& s = model.section(section);
              const double xi =
                  std::clamp((x - model.section_start(section)) / s.length_m, 0.0, 1.0);
              for (const auto& [k, field] : fields) {
                if (k != section) continue;
                switch (field) {
                  case DesignField::kRStart:
                    g.radius += 1.0 - xi;
                    g.slope -= 1.0 / s.length_m;
                    break;
                  case DesignField::kREnd:
                    g.radius += xi;
                    g.slope += 1.0 / s.length_m;
                    break;
                  case DesignField::kRHole: g.hole += 1.0; break;
                  case DesignField::kLength: break;
                }
              }
              return g;
            });
        row.gradient[i] = ratio / m * d_log_b;
      }
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace sting

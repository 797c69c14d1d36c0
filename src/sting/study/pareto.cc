#include "sting/study/pareto.h"

#include <cmath>

namespace sting {

std::vector<long> ParetoFront(const Study& study, const std::vector<CaseRecord>& records) {
  std::vector<std::pair<long, std::vector<double>>> points;
  for (const auto& rec : records) {
    if (!rec.ok || !rec.feasible) continue;
    std::vector<double> p;
    for (const auto& t : study.pareto) {
      const auto v = ResponseNumber(rec.responses[t.response]);
      if (!v || !std::isfinite(*v)) break;
      p.push_back(t.maximize ? -*v : *v);  // every goal as a minimum
    }
    if (p.size() == study.pareto.size()) points.emplace_back(rec.index, std::move(p));
  }
  std::vector<long> front;
  for (const auto& a : points) {
    bool dominated = false;
    for (const auto& b : points) {
      if (&a == &b) continue;
      bool no_worse = true, better = false;
      for (std::size_t j = 0; j < a.second.size(); ++j) {
        if (b.second[j] > a.second[j]) no_worse = false;
        if (b.second[j] < a.second[j]) better = true;
      }
      if (no_worse && better) {
        dominated = true;
        break;
      }
    }
    if (!dominated) front.push_back(a.first);
  }
  return front;
}

}  // namespace sting

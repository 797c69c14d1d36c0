#include "sting/study/sensitivity.h"

#include <cmath>
#include <limits>
#include <map>

namespace sting {
namespace {

bool AtNominal(const Study& study, const CaseRecord& r, std::size_t except) {
  for (std::size_t k = 0; k < study.factors.size(); ++k)
    if (k != except && r.factors[k] != study.factors[k].base) return false;
  return true;
}

std::string LevelText(const nlohmann::json& v) { return v.is_string() ? v.get<std::string>() : v.dump(); }

}  // namespace

nlohmann::json StudySensitivity(const Study& study, const std::vector<CaseRecord>& records) {
  nlohmann::json out = nlohmann::json::object();
  const bool oat = study.design == "one_at_a_time";
  for (std::size_t i = 0; i < study.responses.size(); ++i) {
    nlohmann::json per = nlohmann::json::object();
    for (std::size_t k = 0; k < study.factors.size(); ++k) {
      const StudyFactor& f = study.factors[k];
      std::vector<double> xs, ys;
      bool numeric = true;
      std::map<std::string, std::pair<double, int>> levels;
      for (const auto& rec : records) {
        if (!rec.ok) continue;
        if (oat && !AtNominal(study, rec, k)) continue;
        const auto y = ResponseNumber(rec.responses[i]);
        if (!y || !std::isfinite(*y)) continue;
        const auto x = FactorNumber(f, rec.factors[k], study.units);
        if (x) xs.push_back(*x);
        else numeric = false;
        ys.push_back(*y);
        auto& level = levels[LevelText(rec.factors[k])];
        level.first += *y;
        level.second += 1;
      }
      nlohmann::json s = {{"slope", nullptr}, {"standardized", nullptr}, {"main_effect", nullptr}};
      if (numeric && xs.size() >= 2) {
        const double n = static_cast<double>(xs.size());
        double mx = 0, my = 0;
        for (std::size_t j = 0; j < xs.size(); ++j) mx += xs[j] / n, my += ys[j] / n;
        double sxx = 0, sxy = 0, syy = 0;
        for (std::size_t j = 0; j < xs.size(); ++j) {
          sxx += (xs[j] - mx) * (xs[j] - mx);
          sxy += (xs[j] - mx) * (ys[j] - my);
          syy += (ys[j] - my) * (ys[j] - my);
        }
        if (sxx > 0) {
          const double slope = sxy / sxx;
          s["slope"] = slope;
          s["standardized"] = syy > 0 ? slope * std::sqrt(sxx / syy) : 0.0;
        }
      }
      const bool repeated = levels.size() < ys.size();
      if (levels.size() >= 2 && (repeated || oat)) {
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        nlohmann::json means = nlohmann::json::object();
        for (const auto& [name, sum] : levels) {
          const double m = sum.first / sum.second;
          lo = std::min(lo, m);
          hi = std::max(hi, m);
          means[name] = m;
        }
        s["main_effect"] = hi - lo;
        if (levels.size() <= 32) s["level_means"] = means;
      }
      per[f.pointer] = s;
    }
    out[study.responses[i].name] = per;
  }
  return out;
}

}  // namespace sting

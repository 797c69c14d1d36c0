#include "sting/identify/weibull_estimate.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>

#include "sting/beam/weibull.h"

namespace sting {
namespace {

// The likelihood equation h(m) and h'(m) on y_i = ln(x_i / max x) (<= 0).
struct Likelihood {
  const std::vector<double>& y;
  const std::vector<bool>& suspended;
  double mean_failure_y = 0.0;
  int failures = 0;

  void At(double m, double* h, double* dh, double* sum_w) const {
    double s0 = 0.0, s1 = 0.0, s2 = 0.0;
    for (double yi : y) {
      const double w = std::exp(m * yi);
      s0 += w;
      s1 += w * yi;
      s2 += w * yi * yi;
    }
    const double mean = s1 / s0;
    *h = mean - 1.0 / m - mean_failure_y;
    *dh = std::max(s2 / s0 - mean * mean, 0.0) + 1.0 / (m * m);
    *sum_w = s0;
  }
};

WeibullFit Solve(const std::vector<double>& x, const std::vector<bool>& suspended,
                 std::vector<double>& y) {
  const std::size_t n = x.size();
  double top = 0.0;
  for (double v : x) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw std::invalid_argument("every strength must be a positive finite number");
    top = std::max(top, v);
  }
  y.resize(n);
  for (std::size_t i = 0; i < n; ++i) y[i] = std::log(x[i] / top);
  WeibullFit fit;
  fit.count = static_cast<int>(n);
  double sum_f = 0.0, sum_f2 = 0.0;
  for (std::size_t i = 0; i < n; ++i)
    if (suspended.empty() || !suspended[i]) {
      ++fit.failures;
      sum_f += y[i];
      sum_f2 += y[i] * y[i];
    }
  if (fit.failures < 2) throw std::invalid_argument("at least two failures are needed");
  Likelihood lk{y, suspended, sum_f / fit.failures, fit.failures};
  // h -> -mean_F y (> 0 needed) as m -> inf, max y being 0.
  if (!(-lk.mean_failure_y > 1e-12))
    throw std::invalid_argument("the failure strengths are all equal");
  // Start: 1.28 / (standard deviation of the failures' logarithms).
  const double var = std::max(sum_f2 / fit.failures - lk.mean_failure_y * lk.mean_failure_y, 0.0);
  double m = var > 0.0 ? 1.28 / std::sqrt(var) : 1.0 / -lk.mean_failure_y;
  double h, dh, s0;
  lk.At(m, &h, &dh, &s0);
  double lo = m, hi = m;
  if (h < 0.0) {
    for (int k = 0; k < 400 && h < 0.0; ++k) {
      lo = hi;
      hi *= 2.0;
      lk.At(hi, &h, &dh, &s0);
    }
    if (h < 0.0) throw std::invalid_argument("the likelihood has no maximum (modulus unbounded)");
  } else {
    for (int k = 0; k < 400 && h > 0.0; ++k) {
      hi = lo;
      lo *= 0.5;
      lk.At(lo, &h, &dh, &s0);
    }
  }
  m = 0.5 * (lo + hi);
  for (int it = 0; it < 200; ++it) {
    lk.At(m, &h, &dh, &s0);
    ++fit.iterations;
    if (h == 0.0) break;
    if (h < 0.0) lo = m; else hi = m;
    double next = m - h / dh;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    const bool done = std::fabs(next - m) <= 1e-14 * m || hi - lo <= 1e-15 * hi;
    m = next;
    if (done) break;
  }
  lk.At(m, &h, &dh, &s0);
  fit.modulus = m;
  fit.characteristic_strength = top * std::exp(std::log(s0 / fit.failures) / m);
  return fit;
}

// Uniform (0, 1) from the 53 high bits (mt19937_64 is specified exactly, so
// the sequence is the same everywhere).
double Uniform(std::mt19937_64& rng) {
  return (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53;
}

double Quantile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return NAN;
  const double pos = p * static_cast<double>(sorted.size() - 1);
  const auto i = static_cast<std::size_t>(std::floor(pos));
  if (i + 1 >= sorted.size()) return sorted.back();
  const double f = pos - static_cast<double>(i);
  return sorted[i] + f * (sorted[i + 1] - sorted[i]);
}

}  // namespace

WeibullFit FitWeibull(const std::vector<double>& strengths, const std::vector<bool>& suspended) {
  if (!suspended.empty() && suspended.size() != strengths.size())
    throw std::invalid_argument("one suspended flag per strength");
  std::vector<double> y;
  return Solve(strengths, suspended, y);
}

double PivotDistribution::ModulusQuantile(double p) const { return Quantile(modulus_ratio, p); }
double PivotDistribution::StrengthQuantile(double p) const { return Quantile(strength_pivot, p); }

PivotDistribution SimulatePivots(int count, const std::vector<int>& suspended_ranks,
                                 int replicates, std::uint64_t seed) {
  if (replicates < 10 || count - static_cast<int>(suspended_ranks.size()) < 2)
    throw std::invalid_argument("SimulatePivots: at least two failures and ten replicates");
  PivotDistribution d;
  d.count = count;
  d.suspended_ranks = suspended_ranks;
  d.replicates = replicates;
  d.seed = seed;
  std::mt19937_64 rng(seed);
  const auto n = static_cast<std::size_t>(count);
  std::vector<double> x(n), y;
  std::vector<bool> suspended;
  if (!suspended_ranks.empty()) {
    suspended.assign(n, false);
    for (int k : suspended_ranks) suspended.at(static_cast<std::size_t>(k)) = true;
  }
  d.modulus_ratio.reserve(static_cast<std::size_t>(replicates));
  d.strength_pivot.reserve(static_cast<std::size_t>(replicates));
  double sum = 0.0;
  int degenerate = 0;
  for (int r = 0; r < replicates; ++r) {
    // Unit Weibull (m = s = 1): unit exponential strengths.
    for (auto& v : x) v = -std::log(Uniform(rng));
    if (!suspended.empty()) std::sort(x.begin(), x.end());
    WeibullFit f;
    try {
      f = Solve(x, suspended, y);
    } catch (const std::invalid_argument&) {
      // A degenerate draw (equal failures: probability zero in exact
      // arithmetic) is drawn again.
      if (++degenerate > replicates) throw std::runtime_error("SimulatePivots: degenerate draws");
      --r;
      continue;
    }
    d.modulus_ratio.push_back(f.modulus);
    d.strength_pivot.push_back(f.modulus * std::log(f.characteristic_strength));
    sum += f.modulus;
  }
  d.mean_modulus_ratio = sum / replicates;
  std::sort(d.modulus_ratio.begin(), d.modulus_ratio.end());
  std::sort(d.strength_pivot.begin(), d.strength_pivot.end());
  return d;
}

WeibullEstimate BoundEstimate(const WeibullFit& fit, const PivotDistribution& pivots,
                              double confidence) {
  WeibullEstimate e;
  e.fit = fit;
  e.confidence = confidence;
  e.unbiasing_factor = 1.0 / pivots.mean_modulus_ratio;
  e.unbiased_modulus = fit.modulus * e.unbiasing_factor;
  const double lo = 0.5 * (1.0 - confidence), hi = 0.5 * (1.0 + confidence);
  e.modulus_lower = fit.modulus / pivots.ModulusQuantile(hi);
  e.modulus_upper = fit.modulus / pivots.ModulusQuantile(lo);
  e.strength_lower = fit.characteristic_strength * std::exp(-pivots.StrengthQuantile(hi) / fit.modulus);
  e.strength_upper = fit.characteristic_strength * std::exp(-pivots.StrengthQuantile(lo) / fit.modulus);
  return e;
}

namespace {

// The specimens' indices from the weakest up (ties in the given order).
std::vector<std::size_t> AscendingOrder(const std::vector<double>& strengths) {
  std::vector<std::size_t> order(strengths.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return strengths[a] < strengths[b]; });
  return order;
}

}  // namespace

std::vector<int> SuspendedRanks(const std::vector<double>& strengths,
                                const std::vector<bool>& suspended) {
  const std::vector<std::size_t> order = AscendingOrder(strengths);
  std::vector<int> ranks;
  for (std::size_t r = 0; r < order.size(); ++r)
    if (!suspended.empty() && suspended[order[r]]) ranks.push_back(static_cast<int>(r));
  return ranks;
}

WeibullEstimate EstimateWeibull(const std::vector<double>& strengths,
                                const std::vector<bool>& suspended, double confidence,
                                int replicates, std::uint64_t seed) {
  const WeibullFit fit = FitWeibull(strengths, suspended);
  const PivotDistribution pivots =
      SimulatePivots(fit.count, SuspendedRanks(strengths, suspended), replicates, seed);
  return BoundEstimate(fit, pivots, confidence);
}

const char* ToString(SpecimenKind kind) {
  switch (kind) {
    case SpecimenKind::kRound3pt: return "round-3pt";
    case SpecimenKind::kRound4pt: return "round-4pt";
    case SpecimenKind::kRect3pt: return "rect-3pt";
    case SpecimenKind::kRect4pt: return "rect-4pt";
  }
  return "";
}

std::optional<SpecimenKind> SpecimenKindFromString(const std::string& text) {
  for (SpecimenKind k : {SpecimenKind::kRound3pt, SpecimenKind::kRound4pt, SpecimenKind::kRect3pt,
                         SpecimenKind::kRect4pt})
    if (text == ToString(k)) return k;
  return std::nullopt;
}

bool IsRound(SpecimenKind kind) {
  return kind == SpecimenKind::kRound3pt || kind == SpecimenKind::kRound4pt;
}
bool IsFourPoint(SpecimenKind kind) {
  return kind == SpecimenKind::kRound4pt || kind == SpecimenKind::kRect4pt;
}

double EffectiveVolume(const Specimen& s, double m) {
  const double span = s.outer_span + m * (IsFourPoint(s.kind) ? s.inner_span : 0.0);
  if (IsRound(s.kind))
    return SinePowerIntegral(m) * s.radius * s.radius * span / ((m + 1.0) * (m + 2.0));
  return s.width * s.depth * span / (2.0 * (m + 1.0) * (m + 1.0));
}

double EffectiveArea(const Specimen& s, double m) {
  const double span = s.outer_span + m * (IsFourPoint(s.kind) ? s.inner_span : 0.0);
  if (IsRound(s.kind)) return SinePowerIntegral(m) * s.radius * span / (m + 1.0);
  return span * (s.width * (m + 1.0) + s.depth) / ((m + 1.0) * (m + 1.0));
}

std::vector<PlotPosition> PlotPositions(const std::vector<double>& strengths,
                                        const std::vector<bool>& suspended) {
  const std::vector<std::size_t> order = AscendingOrder(strengths);
  const double n = static_cast<double>(strengths.size());
  std::vector<PlotPosition> out;
  double rank = 0.0;
  for (std::size_t j = 0; j < order.size(); ++j) {
    const std::size_t i = order[j];
    if (!suspended.empty() && suspended[i]) continue;
    // Johnson: the rank increment (N + 1 - previous rank) / (N + 1 - j),
    // j the 0-based position among all specimens (1 without suspensions).
    rank += (n + 1.0 - rank) / (n + 1.0 - static_cast<double>(j));
    out.push_back({strengths[i], (rank - 0.5) / n});
  }
  return out;
}

}  // namespace sting

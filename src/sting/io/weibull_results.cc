#include "sting/io/weibull_results.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "sting/io/results.h"

namespace sting {
namespace {

using QK = QuantityKind;

bool Volume(const WeibullStrength& w) { return w.flaws == WeibullStrength::Flaws::kVolume; }

// A strength in the report's unit.
double InUnit(double si, const WeibullReport& r) {
  return si / ParseQuantity("1 " + r.strength_unit, QK::kStress, UnitSystem::kSI);
}

}  // namespace

nlohmann::json FailureProbabilityJson(const UnitConverter& units, const BeamModel& model,
                                      const std::optional<FailureProbability>& f) {
  if (!f) return nullptr;
  const UnitConverter o{units};
  nlohmann::json sections = nlohmann::json::array();
  for (const SectionFailure& s : f->sections) {
    const Material& mat = model.section(s.section).material;
    const bool volume = Volume(*mat.weibull);
    const bool stressed = s.effective_size > 0.0;
    nlohmann::json size = stressed ? nlohmann::json(o(s.effective_size, volume ? QK::kVolume : QK::kArea))
                                   : nlohmann::json(nullptr);
    sections.push_back(
        {{"index", s.section},
         {"material", mat.name},
         {"flaws", volume ? "volume" : "surface"},
         {"value", s.probability},
         {"effective_volume", volume ? size : nlohmann::json(nullptr)},
         {"effective_area", volume ? nlohmann::json(nullptr) : size},
         {"max_stress", o(s.max_stress_Pa, QK::kStress)},
         {"equivalent_characteristic_strength",
          NumberOrNull(o(s.equivalent_strength_Pa, QK::kStress))}});
  }
  return {{"value", f->value}, {"sections", sections}};
}

std::string FailureProbabilityTable(const UnitConverter& units, const BeamModel& model,
                                    const std::optional<FailureProbability>& f) {
  if (!f) return "";
  const UnitConverter o{units};
  const std::string S = o.label(QK::kStress);
  std::string t = fmt::format("  failure probability (Weibull, weakest link) {:.4g}\n", f->value);
  for (const SectionFailure& s : f->sections) {
    const Material& mat = model.section(s.section).material;
    const bool volume = Volume(*mat.weibull);
    if (!(s.effective_size > 0.0)) {
      t += fmt::format("    section {} ({}): no tensile stress\n", s.section + 1, mat.name);
      continue;
    }
    t += fmt::format(
        "    section {} ({}): P_f {:.4g}, max stress {:.6g} {}, effective {} {:.4g} {}, "
        "equivalent characteristic strength {:.6g} {}\n",
        s.section + 1, mat.name, s.probability, o(s.max_stress_Pa, QK::kStress), S,
        volume ? "volume" : "area", o(s.effective_size, volume ? QK::kVolume : QK::kArea),
        o.label(volume ? QK::kVolume : QK::kArea), o(s.equivalent_strength_Pa, QK::kStress), S);
  }
  return t;
}

nlohmann::json WeibullBlockJson(const WeibullReport& r) {
  const bool volume = r.flaws == WeibullStrength::Flaws::kVolume;
  const std::optional<double>& size = volume ? r.effective_volume : r.effective_area;
  if (!size) return nullptr;
  const QK kind = volume ? QK::kVolume : QK::kArea;
  const UnitInfo unit = SystemUnit(r.units, kind);
  nlohmann::json block = {
      {"modulus", r.BlockModulus()},
      {"characteristic_strength",
       fmt::format("{:.10g} {}", InUnit(r.estimate.fit.characteristic_strength, r),
                   r.strength_unit)}};
  if (!volume) block["flaws"] = "surface";
  block[volume ? "effective_volume" : "effective_area"] =
      fmt::format("{:.10g} {}", *size / unit.to_si, unit.label);
  block["source"] = fmt::format(
      "sting weibull {}: {} specimens ({} failures), maximum likelihood (ASTM C1239), {} modulus",
      r.sample.file, r.estimate.fit.count, r.estimate.fit.failures,
      r.unbiased_in_block ? "unbiased" : "maximum-likelihood");
  return block;
}

nlohmann::json WeibullJson(const WeibullReport& r) {
  const WeibullEstimate& e = r.estimate;
  const UnitConverter o{r.units};
  auto opt = [&](const std::optional<double>& v, QK kind) {
    return v ? nlohmann::json(o(*v, kind)) : nlohmann::json(nullptr);
  };
  nlohmann::json specimen = nullptr;
  if (r.specimen) {
    const Specimen& s = *r.specimen;
    specimen = {{"type", ToString(s.kind)}, {"outer_span", o(s.outer_span, QK::kLength)}};
    if (IsFourPoint(s.kind)) specimen["inner_span"] = o(s.inner_span, QK::kLength);
    if (IsRound(s.kind)) {
      specimen["radius"] = o(s.radius, QK::kLength);
    } else {
      specimen["width"] = o(s.width, QK::kLength);
      specimen["depth"] = o(s.depth, QK::kLength);
    }
  }
  nlohmann::json specimens = nlohmann::json::array();
  for (std::size_t i = 0; i < r.sample.strength_Pa.size(); ++i)
    specimens.push_back({{"line", r.sample.lines[i]},
                         {"strength", InUnit(r.sample.strength_Pa[i], r)},
                         {"suspended", static_cast<bool>(r.sample.suspended[i])}});
  const double lo = 0.5 * (1.0 - e.confidence), hi = 0.5 * (1.0 + e.confidence);
  nlohmann::json block = WeibullBlockJson(r);
  return {{"units", {{"system", ToString(r.units)},
                     {"strength", r.strength_unit},
                     {"length", o.label(QK::kLength)},
                     {"volume", o.label(QK::kVolume)},
                     {"area", o.label(QK::kArea)}}},
          {"file", r.sample.file},
          {"count", e.fit.count},
          {"failures", e.fit.failures},
          {"suspended", e.fit.count - e.fit.failures},
          {"modulus", {{"value", e.fit.modulus},
                       {"unbiased", e.unbiased_modulus},
                       {"lower", e.modulus_lower},
                       {"upper", e.modulus_upper}}},
          {"characteristic_strength", {{"value", InUnit(e.fit.characteristic_strength, r)},
                                       {"lower", InUnit(e.strength_lower, r)},
                                       {"upper", InUnit(e.strength_upper, r)}}},
          {"confidence", e.confidence},
          {"unbiasing_factor", e.unbiasing_factor},
          {"pivots", {{"replicates", r.pivots.replicates},
                      {"seed", r.pivots.seed},
                      {"suspended_ranks", r.pivots.suspended_ranks},
                      {"modulus_ratio_quantiles", {r.pivots.ModulusQuantile(lo), r.pivots.ModulusQuantile(hi)}},
                      {"strength_pivot_quantiles", {r.pivots.StrengthQuantile(lo), r.pivots.StrengthQuantile(hi)}},
                      {"mean_modulus_ratio", r.pivots.mean_modulus_ratio}}},
          {"specimen", specimen},
          {"effective_size_modulus", r.BlockModulus()},
          {"effective_volume", opt(r.effective_volume, QK::kVolume)},
          {"effective_area", opt(r.effective_area, QK::kArea)},
          {"material", block.is_null() ? nlohmann::json(nullptr) : nlohmann::json{{"weibull", block}}},
          {"specimens", specimens}};
}

std::string WeibullTable(const WeibullReport& r) {
  const WeibullEstimate& e = r.estimate;
  const UnitConverter o{r.units};
  const std::string& U = r.strength_unit;
  std::string t = fmt::format("{}: {} specimens, {} failures, {} suspended\n", r.sample.file,
                              e.fit.count, e.fit.failures, e.fit.count - e.fit.failures);
  const int pct = static_cast<int>(std::lround(100.0 * e.confidence));
  t += fmt::format("  Weibull modulus m          {:.5g} (maximum likelihood), unbiased {:.5g}"
                   " (factor {:.4f}); {} % bounds {:.5g} to {:.5g}\n",
                   e.fit.modulus, e.unbiased_modulus, e.unbiasing_factor, pct, e.modulus_lower,
                   e.modulus_upper);
  t += fmt::format("  characteristic strength    {:.6g} {}; {} % bounds {:.6g} to {:.6g} {}\n",
                   InUnit(e.fit.characteristic_strength, r), U, pct, InUnit(e.strength_lower, r),
                   InUnit(e.strength_upper, r), U);
  t += fmt::format("  (bounds from {} simulated samples of {}, seed {})\n", r.pivots.replicates,
                   e.fit.count, r.pivots.seed);
  if (r.effective_volume)
    t += fmt::format("  specimen effective volume  {:.6g} {} (m = {:.5g})\n",
                     o(*r.effective_volume, QK::kVolume), o.label(QK::kVolume), r.BlockModulus());
  if (r.effective_area)
    t += fmt::format("  specimen effective area    {:.6g} {} (m = {:.5g})\n",
                     o(*r.effective_area, QK::kArea), o.label(QK::kArea), r.BlockModulus());
  const nlohmann::json block = WeibullBlockJson(r);
  if (!block.is_null()) t += fmt::format("  material block: \"weibull\": {}\n", block.dump());
  return t;
}

PlotSpec WeibullPlot(const WeibullReport& r) {
  const WeibullEstimate& e = r.estimate;
  PlotSpec spec;
  spec.name = "weibull";
  spec.title = fmt::format("Weibull plot: m = {:.4g}, characteristic strength {:.5g} {} ({} failures)",
                           e.fit.modulus, InUnit(e.fit.characteristic_strength, r),
                           r.strength_unit, e.fit.failures);
  spec.x_label = fmt::format("ln(strength / {})", r.strength_unit);
  spec.y_label = "ln ln(1/(1 - F))";
  spec.key = "inside top left box opaque";  // the fitted lines rise to the right
  PlotSeries points{"failures (plotting positions)", {}, {}, true};
  double lo = INFINITY, hi = -INFINITY;
  for (const PlotPosition& p : PlotPositions(r.sample.strength_Pa, r.sample.suspended)) {
    const double x = std::log(InUnit(p.strength, r));
    points.x.push_back(x);
    points.y.push_back(std::log(-std::log1p(-p.probability)));
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
  const double pad = 0.1 * (hi - lo);
  lo -= pad;
  hi += pad;
  // Lines y = m (x - ln s); two of them in one series, broken between.
  auto line = [&](const std::string& title, double m, double s, double m2, double s2) {
    const double ls = std::log(InUnit(s, r)), ls2 = std::log(InUnit(s2, r));
    PlotSeries series{title, {lo, hi}, {m * (lo - ls), m * (hi - ls)}, false};
    if (m2 > 0.0) {
      series.x.insert(series.x.end(), {NAN, lo, hi});
      series.y.insert(series.y.end(), {NAN, m2 * (lo - ls2), m2 * (hi - ls2)});
    }
    return series;
  };
  spec.series.push_back(points);
  spec.series.push_back(
      line("maximum likelihood", e.fit.modulus, e.fit.characteristic_strength, 0.0, 0.0));
  const int pct = static_cast<int>(std::lround(100.0 * e.confidence));
  spec.series.push_back(line(fmt::format("{} % bounds of the characteristic strength", pct),
                             e.fit.modulus, e.strength_lower, e.fit.modulus, e.strength_upper));
  spec.series.push_back(line(fmt::format("{} % bounds of the modulus", pct), e.modulus_lower,
                             e.fit.characteristic_strength, e.modulus_upper,
                             e.fit.characteristic_strength));
  return spec;
}

}  // namespace sting

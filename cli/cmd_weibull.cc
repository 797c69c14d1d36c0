// sting weibull DATA.csv: the Weibull modulus and characteristic strength of
// specimen fracture strengths by maximum likelihood (ASTM C1239), the
// unbiased modulus and confidence bounds on both (pivotal quantities,
// simulated), the specimens' effective volume and area (ASTM C1683 forms),
// and a `weibull` block for a material (docs/commands/weibull.md).
#include <fmt/format.h>

#include <memory>

#include "common.h"
#include "sting/io/plot.h"
#include "sting/io/weibull_reader.h"
#include "sting/io/weibull_results.h"
#include "sting/core/errors.h"

namespace sting::cli {
namespace {

struct WeibullCommandOptions {
  std::string data, unit, units = "US", column, suspended_column;
  std::string specimen, outer_span, inner_span, radius, width, depth;
  std::string effective_volume, effective_area, flaws = "volume", modulus = "unbiased";
  double confidence = 0.9;
  int replicates = 20000;
  std::uint64_t seed = 1;
  std::string json, plot, out_material;
};

double PositiveOption(const std::string& text, QuantityKind kind, UnitSystem units,
                      const std::string& option) {
  const double v = ParseOptionQuantity(text, kind, units, option);
  if (!(v > 0.0))
    throw InputError("", option, fmt::format("'{}' must be positive", text));
  return v;
}

// The specimen of the options, checked; empty without --specimen.
std::optional<Specimen> SpecimenOf(const WeibullCommandOptions& o, UnitSystem units) {
  if (o.specimen.empty()) {
    for (const auto& [value, option] :
         {std::pair{o.outer_span, "--outer-span"}, {o.inner_span, "--inner-span"},
          {o.radius, "--radius"}, {o.width, "--width"}, {o.depth, "--depth"}})
      if (!value.empty())
        throw InputError("", option, "describes a specimen: give --specimen too");
    return std::nullopt;
  }
  const auto kind = SpecimenKindFromString(o.specimen);
  if (!kind)
    throw InputError("", "--specimen",
                     fmt::format("unknown specimen '{}' (valid: round-3pt, round-4pt, rect-3pt, "
                                 "rect-4pt)",
                                 o.specimen));
  if (!o.effective_volume.empty() || !o.effective_area.empty())
    throw InputError("", o.effective_volume.empty() ? "--effective-area" : "--effective-volume",
                     "give the specimen or its effective size, not both");
  Specimen s;
  s.kind = *kind;
  if (o.outer_span.empty())
    throw InputError("", "--outer-span", fmt::format("a {} specimen needs its outer span", o.specimen));
  s.outer_span = PositiveOption(o.outer_span, QuantityKind::kLength, units, "--outer-span");
  if (IsFourPoint(s.kind)) {
    if (o.inner_span.empty())
      throw InputError("", "--inner-span",
                       fmt::format("a {} specimen needs its inner span", o.specimen));
    s.inner_span = PositiveOption(o.inner_span, QuantityKind::kLength, units, "--inner-span");
    if (!(s.inner_span < s.outer_span))
      throw InputError("", "--inner-span",
                       fmt::format("the inner span '{}' is not shorter than the outer span '{}'",
                                   o.inner_span, o.outer_span));
  } else if (!o.inner_span.empty()) {
    throw InputError("", "--inner-span",
                     fmt::format("a {} specimen has no inner span", o.specimen));
  }
  if (IsRound(s.kind)) {
    if (!o.width.empty() || !o.depth.empty())
      throw InputError("", o.width.empty() ? "--depth" : "--width",
                       "a round specimen has a radius, not a width and depth");
    if (o.radius.empty())
      throw InputError("", "--radius", fmt::format("a {} specimen needs its radius", o.specimen));
    s.radius = PositiveOption(o.radius, QuantityKind::kLength, units, "--radius");
  } else {
    if (!o.radius.empty())
      throw InputError("", "--radius", "a rectangular specimen has a width and depth, not a radius");
    if (o.width.empty() || o.depth.empty())
      throw InputError("", o.width.empty() ? "--width" : "--depth",
                       fmt::format("a {} specimen needs --width and --depth", o.specimen));
    s.width = PositiveOption(o.width, QuantityKind::kLength, units, "--width");
    s.depth = PositiveOption(o.depth, QuantityKind::kLength, units, "--depth");
  }
  return s;
}

int RunWeibull(const WeibullCommandOptions& o) {
  UnitSystem units;
  try {
    units = UnitSystemFromString(o.units);
  } catch (const std::invalid_argument& e) {
    throw InputError("", "--units", e.what());
  }
  WeibullReport report;
  report.units = units;
  report.strength_unit = o.unit.empty() ? (units == UnitSystem::kUS ? "psi" : "MPa") : o.unit;
  if (o.flaws == "surface")
    report.flaws = WeibullStrength::Flaws::kSurface;
  else if (o.flaws != "volume")
    throw InputError("", "--flaws",
                     fmt::format("unknown flaw population '{}' (valid: volume, surface)", o.flaws));
  if (o.modulus == "mle")
    report.unbiased_in_block = false;
  else if (o.modulus != "unbiased")
    throw InputError("", "--modulus",
                     fmt::format("unknown modulus '{}' (valid: unbiased, mle)", o.modulus));
  report.specimen = SpecimenOf(o, units);
  if (!o.effective_volume.empty())
    report.effective_volume =
        PositiveOption(o.effective_volume, QuantityKind::kVolume, units, "--effective-volume");
  if (!o.effective_area.empty())
    report.effective_area =
        PositiveOption(o.effective_area, QuantityKind::kArea, units, "--effective-area");
  const bool volume = report.flaws == WeibullStrength::Flaws::kVolume;
  if (!o.out_material.empty() && !report.specimen &&
      !(volume ? report.effective_volume : report.effective_area))
    throw InputError("", "--out-material",
                     fmt::format("the material block needs the specimens' effective {}: give "
                                 "--specimen (with its spans and size) or {}",
                                 volume ? "volume" : "area",
                                 volume ? "--effective-volume" : "--effective-area"));
  report.sample = ReadStrengths(o.data, report.strength_unit, o.column, o.suspended_column);
  CheckOutputs({{"--json", o.json},
                {"--out-material", o.out_material},
                {"--plot", o.plot, Output::Kind::kFolder, {"weibull.csv", "weibull.png", "weibull.svg"}}},
               {o.data});

  const WeibullFit fit = FitWeibull(report.sample.strength_Pa, report.sample.suspended);
  report.pivots = SimulatePivots(fit.count,
                                 SuspendedRanks(report.sample.strength_Pa, report.sample.suspended),
                                 o.replicates, o.seed);
  report.estimate = BoundEstimate(fit, report.pivots, o.confidence);
  if (report.specimen) {
    report.effective_volume = EffectiveVolume(*report.specimen, report.BlockModulus());
    report.effective_area = EffectiveArea(*report.specimen, report.BlockModulus());
  }
  const nlohmann::json json = WeibullJson(report);
  for (const double v : {report.estimate.fit.modulus, report.estimate.unbiased_modulus,
                         report.estimate.modulus_lower, report.estimate.modulus_upper,
                         report.estimate.strength_lower, report.estimate.strength_upper})
    if (!std::isfinite(v) || !(v > 0.0))
      throw NumericalError("weibull: an estimate or bound is not a positive finite number");
  Report(o.json, json, report.sample.source_sha256)
      .File(o.out_material, [&] { return nlohmann::json{{"weibull", WeibullBlockJson(report)}}.dump(2) + "\n"; })
      .Write([&] { return WeibullTable(report); });
  if (!o.plot.empty()) {
    const PlotOutcome p = WritePlot(o.plot, WeibullPlot(report));
    if (!p.message.empty()) PrintMessage(fmt::format("note: {}", p.message));
  }
  return 0;
}

}  // namespace

void SetupWeibull(CLI::App& app, Runner* runner) {
  auto o = std::make_shared<WeibullCommandOptions>();
  CLI::App* sub = AddSubcommand(app, "weibull", &o->data);
  sub->add_option("--unit", o->unit, "Unit of the strengths (default psi, MPa with --units SI)");
  sub->add_option("--units", o->units,
                  "US (in, in^3: the default) or SI (m, m^3): bare lengths and the reported sizes")
      ->type_name("US|SI");
  sub->add_option("--column", o->column, "The strength column, by header name or number (default 1)");
  sub->add_option("--suspended-column", o->suspended_column,
                  "A column marking suspended (censored) specimens with 1, failures with 0");
  sub->add_option("--specimen", o->specimen, "round-3pt, round-4pt, rect-3pt or rect-4pt");
  sub->add_option("--outer-span", o->outer_span, "Outer (support) span, e.g. \"40 mm\"");
  sub->add_option("--inner-span", o->inner_span, "Inner (loading) span of four-point flexure");
  sub->add_option("--radius", o->radius, "Radius of a round specimen");
  sub->add_option("--width", o->width, "Width of a rectangular specimen");
  sub->add_option("--depth", o->depth, "Depth of a rectangular specimen (in the load's direction)");
  sub->add_option("--effective-volume", o->effective_volume,
                  "The specimens' effective volume, instead of a specimen, e.g. \"2.5 mm^3\"");
  sub->add_option("--effective-area", o->effective_area,
                  "The specimens' effective area, instead of a specimen");
  sub->add_option("--flaws", o->flaws, "Flaw population of the material block: volume (default) or surface");
  sub->add_option("--modulus", o->modulus,
                  "Modulus of the material block and the effective sizes: unbiased (default) or mle");
  sub->add_option("--confidence", o->confidence, "Two-sided confidence of the bounds (default 0.9)")
      ->check(CLI::Range(0.5, 0.999));
  sub->add_option("--replicates", o->replicates,
                  "Simulated samples for the pivot distributions (default 20000)")
      ->check(CLI::Range(1000, 1000000));
  sub->add_option("--seed", o->seed, "Seed of the simulation (default 1)");
  sub->add_option("--json", o->json, "Write the results as JSON to FILE ('-': stdout)");
  sub->add_option("--plot", o->plot, "Write the Weibull plot (CSV, PNG, SVG) into DIR");
  sub->add_option("--out-material", o->out_material,
                  "Write {\"weibull\": {...}}, the block of a material, to FILE ('-': stdout)");
  OnRun(sub, runner, o, &RunWeibull);
}

}  // namespace sting::cli

// Weibull results in the file's units: the failure probability of a load
// case (static, trim), of a run (simulate), and the parameter estimate of
// `sting weibull` (docs/commands/weibull.md).
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "sting/beam/beam_model.h"
#include "sting/beam/weibull.h"
#include "sting/io/plot.h"
#include "sting/io/results.h"
#include "sting/io/weibull_reader.h"
#include "sting/model/units.h"
#include "sting/identify/weibull_estimate.h"

namespace sting {

// {"value", "sections": [{"index", "material", "flaws", "value",
// "effective_volume", "effective_area", "max_stress",
// "equivalent_characteristic_strength"}]}, or null without a Weibull section.
nlohmann::json FailureProbabilityJson(const UnitConverter& units, const BeamModel& model,
                                      const std::optional<FailureProbability>& f);
// The lines of the readable table ("" without a Weibull section).
std::string FailureProbabilityTable(const UnitConverter& units, const BeamModel& model,
                                    const std::optional<FailureProbability>& f);

// `sting weibull`: what was asked and found.
struct WeibullReport {
  StrengthSample sample;
  std::string strength_unit;  // the strengths' unit ("psi")
  UnitSystem units = UnitSystem::kUS;  // of lengths, volumes and areas
  WeibullEstimate estimate;
  PivotDistribution pivots;
  std::optional<Specimen> specimen;
  // The specimens' effective volume and area (SI), from the specimen at the
  // block's modulus, or given.
  std::optional<double> effective_volume, effective_area;
  bool unbiased_in_block = true;  // the block's modulus: unbiased, else the MLE
  WeibullStrength::Flaws flaws = WeibullStrength::Flaws::kVolume;
  double BlockModulus() const {
    return unbiased_in_block ? estimate.unbiased_modulus : estimate.fit.modulus;
  }
};

// The `weibull` block of a material, quantities as unit strings (null
// without the specimens' effective size of the flaws).
nlohmann::json WeibullBlockJson(const WeibullReport& r);
nlohmann::json WeibullJson(const WeibullReport& r);
std::string WeibullTable(const WeibullReport& r);
// The Weibull plot: ln ln(1/(1 - F)) against ln strength, the failures at
// their plotting positions, the fitted line and the lines of the bounds.
PlotSpec WeibullPlot(const WeibullReport& r);

}  // namespace sting

#include "sting/io/weibull_reader.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "sting/io/csv_reader.h"
#include "sting/core/errors.h"
#include "sting/model/units.h"

namespace sting {

using QK = QuantityKind;

WeibullStrength ReadWeibullStrength(const JsonNode& node) {
  node.ExpectObject({"modulus", "characteristic_strength", "flaws", "effective_volume",
                     "effective_area", "source"});
  WeibullStrength w;
  const JsonNode mn = node.At("modulus");
  w.modulus = mn.Number();
  if (!(w.modulus >= kMinWeibullModulus && w.modulus <= kMaxWeibullModulus))
    mn.Fail(fmt::format("the Weibull modulus must lie in [{:g}, {:g}], found {}",
                        kMinWeibullModulus, kMaxWeibullModulus, w.modulus));
  w.characteristic_strength_Pa = node.At("characteristic_strength").PositiveQuantity(QK::kStress);
  if (auto f = node.Find("flaws")) w.flaws = f->Choice(WeibullStrength::kFlawsNames, "flaw population");
  const bool volume = w.flaws == WeibullStrength::Flaws::kVolume;
  const char* wanted = volume ? "effective_volume" : "effective_area";
  const char* other = volume ? "effective_area" : "effective_volume";
  if (node.Has(other))
    node.At(other).Fail(fmt::format(
        "{} flaws scale with the specimens' {}: give {}, not {}", volume ? "volume" : "surface",
        volume ? "effective volume" : "effective area", wanted, other));
  if (!node.Has(wanted))
    node.Fail(fmt::format("the specimens' {} is missing: give {} (`sting weibull` computes it "
                          "from the specimen's geometry)",
                          volume ? "effective volume" : "effective area", wanted));
  w.effective_size = node.At(wanted).PositiveQuantity(volume ? QK::kVolume : QK::kArea);
  if (auto s = node.Find("source")) w.source = s->String();
  return w;
}

void ReadMaxFailureProbability(const JsonNode& node, const Problem& problem,
                               OptimizeConstraints* c) {
  std::optional<JsonNode> value = node;
  if (node.value().is_object()) {
    node.ExpectObject({"value", "load_cases"});
    value = node.At("value");
    if (!node.Has("load_cases") && problem.load_cases.empty())
      node.Fail("the failure probability holds under the load cases: the problem has none");
    const std::vector<JsonNode> listed =
        node.Has("load_cases") ? node.At("load_cases").Elements(true) : std::vector<JsonNode>{};
    for (const JsonNode& e : listed) {
      const std::string name = e.String();
      if (std::none_of(problem.load_cases.begin(), problem.load_cases.end(),
                       [&](const LoadCase& lc) { return lc.name == name; })) {
        std::string known;
        for (const auto& lc : problem.load_cases)
          known += fmt::format("{}\"{}\"", known.empty() ? "" : ", ", lc.name);
        e.Fail(problem.load_cases.empty()
                   ? fmt::format("unknown load case '{}': the problem has none", name)
                   : fmt::format("unknown load case '{}' (known: {})", name, known));
      }
      auto& cases = c->failure_probability_load_cases;
      if (std::find(cases.begin(), cases.end(), name) != cases.end())
        e.Fail(fmt::format("load case '{}' is listed twice", name));
      cases.push_back(name);
    }
  } else if (problem.load_cases.empty()) {
    node.Fail("the failure probability holds under the load cases: the problem has none");
  }
  const double p = value->Number();
  if (!(p > 0.0 && p < 1.0))
    value->Fail(fmt::format("a failure probability must lie in (0, 1), found {}", p));
  c->max_failure_probability = p;
}

void CheckFailureProbabilityMaterials(const JsonNode& node, const Problem& problem,
                                      const OptimizeSettings& settings) {
  for (const Section& s : problem.sections)
    if (s.material.weibull) return;
  for (const MaterialChoice& choice : settings.materials)
    for (const Material& m : choice.candidates)
      if (m.weibull) return;
  node.Fail("no section's material (nor any material candidate) has a Weibull strength: give "
            "the brittle material a \"weibull\" block (docs/commands/weibull.md)");
}

int StrengthSample::failures() const {
  return static_cast<int>(std::count(suspended.begin(), suspended.end(), false));
}

StrengthSample ReadStrengths(const std::string& path, const std::string& unit,
                             const std::string& column, const std::string& suspended_column) {
  double to_si = 1.0;
  try {
    to_si = ParseQuantity("1 " + unit, QK::kStress, UnitSystem::kSI);
  } catch (const std::invalid_argument& e) {
    throw InputError("", "--unit", fmt::format("'{}': {}", unit, e.what()));
  }
  std::string sha256;
  const CsvTable table = ReadCsvFile(path, &sha256);
  std::size_t strength_column = 0, flag_column = 0;
  try {
    if (!column.empty()) strength_column = table.Column(column);
    if (!suspended_column.empty()) flag_column = table.Column(suspended_column);
  } catch (const std::invalid_argument& e) {
    throw InputError(path, "", e.what());
  }
  if (!suspended_column.empty() && flag_column == strength_column)
    throw InputError("", "--suspended-column",
                     "the suspended flags cannot be the strength column itself");
  if (table.rows() > kMaxSpecimens)
    throw InputError(path, fmt::format("line {}", table.lines[kMaxSpecimens]),
                     fmt::format("more than {} specimens", kMaxSpecimens));
  StrengthSample s;
  s.file = path;
  s.source_sha256 = sha256;
  const std::string& name = table.names[strength_column];
  for (std::size_t i = 0; i < table.rows(); ++i) {
    const std::string where = fmt::format("line {}", table.lines[i]);
    const double v = table.columns[strength_column][i];
    if (!(v > 0.0))
      throw InputError(path, where,
                       fmt::format("column '{}': a fracture strength must be positive, found {:g} {}",
                                   name, v, unit));
    bool suspended = false;
    if (!suspended_column.empty()) {
      const double f = table.columns[flag_column][i];
      if (f != 0.0 && f != 1.0)
        throw InputError(path, where,
                         fmt::format("column '{}': a suspended flag is 1 (suspended) or 0 "
                                     "(failed from the flaws analysed), found {:g}",
                                     table.names[flag_column], f));
      suspended = f == 1.0;
    }
    s.strength_Pa.push_back(v * to_si);
    s.suspended.push_back(suspended);
    s.lines.push_back(table.lines[i]);
  }
  const int r = s.failures();
  if (r < 2)
    throw InputError(path, "",
                     fmt::format("{} failure{} ({} specimen{}): the Weibull modulus needs at least "
                                 "two failures",
                                 r, r == 1 ? "" : "s", s.strength_Pa.size(),
                                 s.strength_Pa.size() == 1 ? "" : "s"));
  // The likelihood has a finite maximum when the largest strength exceeds
  // the mean of the failures' logarithms (docs/commands/weibull.md): not
  // so when every failure has one strength and no suspension lies above it.
  double lo = INFINITY, hi = 0.0, top = 0.0;
  for (std::size_t i = 0; i < s.strength_Pa.size(); ++i) {
    top = std::max(top, s.strength_Pa[i]);
    if (s.suspended[i]) continue;
    lo = std::min(lo, s.strength_Pa[i]);
    hi = std::max(hi, s.strength_Pa[i]);
  }
  if (!(hi > lo * (1 + 1e-12)) && !(top > hi * (1 + 1e-12)))
    throw InputError(path, "",
                     fmt::format("all {} failure strengths are equal ({:g} {}): the Weibull "
                                 "modulus cannot be estimated",
                                 r, hi / to_si, unit));
  return s;
}

}  // namespace sting

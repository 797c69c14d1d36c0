// The enum name tables (core/enum_names.h) and the reader's Choice: each
// spelling maps both ways, an unknown one is refused with the valid names
// and the value's JSON pointer.
#include "sting/core/enum_names.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "sting/core/errors.h"
#include "sting/io/json_reader.h"
#include "sting/model/analysis.h"
#include "sting/model/identify.h"
#include "sting/model/simulation.h"

namespace sting {
namespace {

enum class Colour { kRed, kGreen, kBlue };
constexpr EnumName<Colour> kColourNames[] = {{Colour::kRed, "red"}, {Colour::kGreen, "green"}};

TEST(EnumNames, NamesMapBothWays) {
  EXPECT_STREQ(NameOf(kColourNames, Colour::kRed), "red");
  EXPECT_STREQ(NameOf(kColourNames, Colour::kGreen), "green");
  EXPECT_STREQ(NameOf(kColourNames, Colour::kBlue), "?");  // not in the table
  EXPECT_STREQ(NameOf(kColourNames, Colour::kBlue, "none"), "none");
  EXPECT_EQ(FromName(kColourNames, "green"), Colour::kGreen);
  EXPECT_FALSE(FromName(kColourNames, "Green").has_value());  // spellings are exact
  EXPECT_FALSE(FromName(kColourNames, "").has_value());
  EXPECT_EQ(ValidNames(kColourNames), "\"red\", \"green\"");
}

TEST(EnumNames, EveryTableEntryRoundTrips) {
  for (const auto& [value, name] : kBeamTheoryNames) {
    EXPECT_EQ(ToString(value), name);
    EXPECT_EQ(BeamTheoryFromString(name), value);
  }
  for (const auto& [value, name] : kDampingLawNames) EXPECT_EQ(ToString(value), name);
  for (const auto& [value, name] : kTraceQuantityNames) EXPECT_EQ(ToString(value), name);
  EXPECT_THROW(BeamTheoryFromString("bernoulli"), std::invalid_argument);
}

TEST(EnumNames, ChoiceReadsANameAndRefusesOthersWithTheirPointer) {
  const nlohmann::json doc = {{"integrator", "rk4"}, {"other", "euler"}};
  const JsonNode root(doc, "p.json", "", UnitSystem::kSI);
  EXPECT_EQ(root.At("integrator").Choice(SimulationSettings::kIntegratorNames, "integrator"),
            SimulationSettings::Integrator::kRk4);
  try {
    (void)root.At("other").Choice(SimulationSettings::kIntegratorNames, "integrator");
    FAIL() << "an unknown name was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "p.json");
    EXPECT_EQ(e.pointer(), "/other");
    EXPECT_EQ(e.message(), "unknown integrator 'euler' (valid: \"dopri5\", \"rk4\")");
  }
}

}  // namespace
}  // namespace sting

// Unit parsing and conversion against the defining constants
// (NIST SP 811: 1 in = 0.0254 m exactly, 1 lbf = 4.4482216152605 N).
#include "sting/model/units.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace sting {
namespace {

using QK = QuantityKind;

TEST(Units, LengthsAndStresses) {
  EXPECT_DOUBLE_EQ(ParseQuantity("48.5 in", QK::kLength, UnitSystem::kSI), 48.5 * 0.0254);
  EXPECT_DOUBLE_EQ(ParseQuantity("2 ft", QK::kLength, UnitSystem::kSI), 0.6096);
  EXPECT_DOUBLE_EQ(ParseQuantity("30e6 psi", QK::kStress, UnitSystem::kSI),
                   30e6 * 4.4482216152605 / (0.0254 * 0.0254));
  EXPECT_DOUBLE_EQ(ParseQuantity("1500 psf", QK::kStress, UnitSystem::kUS),
                   1500 * 4.4482216152605 / (0.3048 * 0.3048));
  EXPECT_DOUBLE_EQ(ParseQuantity("200 GPa", QK::kStress, UnitSystem::kUS), 200e9);
  EXPECT_DOUBLE_EQ(ParseQuantity("124 ksi", QK::kStress, UnitSystem::kUS),
                   124e3 * 4.4482216152605 / (0.0254 * 0.0254));
}

TEST(Units, CompoundUnits) {
  EXPECT_DOUBLE_EQ(ParseQuantity("0.525 lbf/in^3", QK::kSpecificWeight, UnitSystem::kSI),
                   0.525 * 4.4482216152605 / (0.0254 * 0.0254 * 0.0254));
  EXPECT_DOUBLE_EQ(ParseQuantity("2.5 ft^2", QK::kArea, UnitSystem::kSI), 2.5 * 0.3048 * 0.3048);
  // lbf*s^2/in is a mass: 1 lbf / (1 in/s^2).
  EXPECT_DOUBLE_EQ(ParseQuantity("1 lbf*s^2/in", QK::kMass, UnitSystem::kSI),
                   4.4482216152605 / 0.0254);
  EXPECT_DOUBLE_EQ(ParseQuantity("3 lbf·in·s^2", QK::kMassInertia, UnitSystem::kSI),
                   3 * 4.4482216152605 * 0.0254);
  EXPECT_DOUBLE_EQ(ParseQuantity("7850 kg/m^3", QK::kDensity, UnitSystem::kUS), 7850.0);
  EXPECT_DOUBLE_EQ(ParseQuantity("2 kg m^2", QK::kMassInertia, UnitSystem::kUS), 2.0);
  EXPECT_DOUBLE_EQ(ParseQuantity("1e6 lbf*in/rad", QK::kRotationalStiffness, UnitSystem::kSI),
                   1e6 * 4.4482216152605 * 0.0254);
  EXPECT_DOUBLE_EQ(ParseQuantity("1 N*m/deg", QK::kRotationalStiffness, UnitSystem::kSI),
                   180.0 / std::numbers::pi);
}

TEST(Units, AnglesAreDegreesByDefault) {
  EXPECT_DOUBLE_EQ(ParseQuantity("8 deg", QK::kAngle, UnitSystem::kUS), 8 * std::numbers::pi / 180);
  EXPECT_DOUBLE_EQ(ParseQuantity("8", QK::kAngle, UnitSystem::kSI), 8 * std::numbers::pi / 180);
  EXPECT_DOUBLE_EQ(ParseQuantity("0.1 rad", QK::kAngle, UnitSystem::kUS), 0.1);
}

TEST(Units, BareNumbersTakeTheSystemUnit) {
  EXPECT_DOUBLE_EQ(ParseQuantity("2", QK::kLength, UnitSystem::kUS), 0.0508);
  EXPECT_DOUBLE_EQ(ParseQuantity("2", QK::kLength, UnitSystem::kSI), 2.0);
  EXPECT_DOUBLE_EQ(SystemUnit(UnitSystem::kUS, QK::kMass).to_si, 4.4482216152605 / 0.0254);
  EXPECT_DOUBLE_EQ(SystemUnit(UnitSystem::kUS, QK::kDensity).to_si,
                   4.4482216152605 / std::pow(0.0254, 4));
}

TEST(Units, RejectsUnknownUnitsAndWrongDimensions) {
  EXPECT_THROW(ParseQuantity("3 furlong", QK::kLength, UnitSystem::kUS), std::invalid_argument);
  EXPECT_THROW(ParseQuantity("3 psi", QK::kLength, UnitSystem::kUS), std::invalid_argument);
  EXPECT_THROW(ParseQuantity("8 deg", QK::kLength, UnitSystem::kUS), std::invalid_argument);
  EXPECT_THROW(ParseQuantity("1 lbf*in", QK::kRotationalStiffness, UnitSystem::kUS),
               std::invalid_argument);
  EXPECT_THROW(ParseQuantity("in", QK::kLength, UnitSystem::kUS), std::invalid_argument);
  EXPECT_THROW(ParseQuantity("nan in", QK::kLength, UnitSystem::kUS), std::invalid_argument);
  EXPECT_THROW(ParseQuantity("1e400 in", QK::kLength, UnitSystem::kUS), std::invalid_argument);
  EXPECT_THROW(ParseQuantity("1 lbf/", QK::kForce, UnitSystem::kUS), std::invalid_argument);
  EXPECT_THROW(ParseQuantity("1 in^x", QK::kLength, UnitSystem::kUS), std::invalid_argument);
  try {
    ParseQuantity("3 psi", QK::kLength, UnitSystem::kUS);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("length"), std::string::npos) << e.what();
  }
}

TEST(Units, SystemNames) {
  EXPECT_EQ(UnitSystemFromString("US"), UnitSystem::kUS);
  EXPECT_EQ(UnitSystemFromString("SI"), UnitSystem::kSI);
  EXPECT_THROW(UnitSystemFromString("imperial"), std::invalid_argument);
}

// Display units (output_units, --units): presets, choices over a system,
// the kinds made of the chosen ones, and errors.
TEST(DisplayUnits, PresetsChoicesAndDerivedKinds) {
  const DisplayUnits us = DisplayOf(UnitSystem::kUS);
  EXPECT_EQ(us.Of(QuantityKind::kStress).label, "psi");
  EXPECT_EQ(us.Of(QuantityKind::kMass).label, "lbf*s^2/in");
  const DisplayUnits ksi = ParseDisplayUnits("US-ksi", UnitSystem::kSI);
  EXPECT_EQ(ksi.system, UnitSystem::kUS);
  EXPECT_EQ(ksi.Of(QuantityKind::kStress).label, "ksi");
  EXPECT_NEAR(ksi.Of(QuantityKind::kStress).to_si, 6894757.293168361, 1e-6);
  EXPECT_EQ(ksi.Of(QuantityKind::kPressure).label, "psi");  // q stays in psi
  EXPECT_EQ(ksi.Of(QuantityKind::kLength).label, "in");
  const DisplayUnits mm = ParseDisplayUnits("SI-mm", UnitSystem::kUS);
  EXPECT_EQ(mm.Of(QuantityKind::kLength).label, "mm");
  EXPECT_DOUBLE_EQ(mm.Of(QuantityKind::kLength).to_si, 1e-3);
  EXPECT_EQ(mm.Of(QuantityKind::kArea).label, "mm^2");
  EXPECT_DOUBLE_EQ(mm.Of(QuantityKind::kArea).to_si, 1e-6);
  EXPECT_EQ(mm.Of(QuantityKind::kMassInertia).label, "kg*mm^2");
  EXPECT_DOUBLE_EQ(mm.Of(QuantityKind::kMassInertia).to_si, 1e-6);
  EXPECT_EQ(mm.Of(QuantityKind::kTranslationalStiffness).label, "N/mm");
  EXPECT_DOUBLE_EQ(mm.Of(QuantityKind::kTranslationalStiffness).to_si, 1e3);
  EXPECT_EQ(mm.Of(QuantityKind::kMoment).label, "N*mm");
  EXPECT_EQ(mm.Of(QuantityKind::kStress).label, "MPa");
  EXPECT_EQ(mm.Of(QuantityKind::kPressure).label, "kPa");
  // Choices over the file's system, and after a preset.
  const DisplayUnits choice = ParseDisplayUnits("mass=lbm, length=ft", UnitSystem::kUS);
  EXPECT_EQ(choice.system, UnitSystem::kUS);
  EXPECT_NEAR(choice.Of(QuantityKind::kMass).to_si, 0.45359237, 1e-12);
  EXPECT_EQ(choice.Of(QuantityKind::kForce).label, "lbf");
  EXPECT_EQ(choice.Of(QuantityKind::kMassInertia).label, "lbm*ft^2");
  EXPECT_EQ(ParseDisplayUnits("US-ksi,length=mm", UnitSystem::kSI).Of(QuantityKind::kLength).label, "mm");
  EXPECT_THROW(ParseDisplayUnits("stress=mm", UnitSystem::kUS), std::invalid_argument);
  EXPECT_THROW(ParseDisplayUnits("speed=m/s", UnitSystem::kUS), std::invalid_argument);
  EXPECT_THROW(ParseDisplayUnits("metric", UnitSystem::kUS), std::invalid_argument);
  EXPECT_THROW(ParseDisplayUnits("length=mm,SI", UnitSystem::kUS), std::invalid_argument);
  EXPECT_THROW(ParseDisplayUnits("", UnitSystem::kUS), std::invalid_argument);
  EXPECT_THROW(ParseDisplayUnits("US,", UnitSystem::kUS), std::invalid_argument);
  EXPECT_THROW(ParseDisplayUnits("SI,,length=mm", UnitSystem::kUS), std::invalid_argument);
  // The moment follows the force and length unless chosen.
  const DisplayUnits si_mm = ParseDisplayUnits("SI,length=mm", UnitSystem::kUS);
  EXPECT_EQ(si_mm.Of(QuantityKind::kMoment).label, "N*mm");
  EXPECT_DOUBLE_EQ(si_mm.Of(QuantityKind::kMoment).to_si, 1e-3);
  EXPECT_EQ(si_mm.Of(QuantityKind::kRotationalStiffness).label, "N*mm/rad");
}

}  // namespace
}  // namespace sting

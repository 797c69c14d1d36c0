// Lump masses, centres and pitch inertias against closed forms.
#include "sting/beam/lumping.h"

#include <gtest/gtest.h>

#include <cmath>

#include "test_support.h"

namespace sting {
namespace {

using test::Frustum;
using test::kPi;
using test::OneSection;
using test::Relative;

TEST(Lumping, UniformSegments) {
  const double L = 2.0, r = 0.04, h = 0.01;
  Problem p = OneSection(Frustum(L, r, r, h), 4);
  const BeamModel model(p);
  const auto lumps = BuildLumps(p, model);
  ASSERT_EQ(lumps.size(), 4u);
  const double rho = p.sections[0].material.density_kg_per_m3;
  const double mu = rho * kPi * (r * r - h * h), seg = L / 4;
  const double rotary = rho * kPi / 4 * (std::pow(r, 4) - std::pow(h, 4));
  for (int i = 0; i < 4; ++i) {
    EXPECT_LT(Relative(lumps[i].x_m, seg * (i + 0.5)), 1e-14);
    EXPECT_LT(Relative(lumps[i].mass_kg, mu * seg), 1e-14);
    // Thin-rod term m l^2 / 12 plus the cross-sections' rho I l.
    EXPECT_LT(Relative(lumps[i].inertia_station_kgm2, mu * seg * seg * seg / 12 + rotary * seg), 1e-13);
  }
}

TEST(Lumping, SolidConeCentroidAndMassAcrossASectionEnd) {
  // A cone frustum split into two sections must lump as one body.
  const double L = 1.0, r0 = 0.02, r1 = 0.06;
  Problem whole = OneSection(Frustum(L, r0, r1), 1);
  Problem split;
  split.sections = {Frustum(0.37, r0, r0 + (r1 - r0) * 0.37), Frustum(0.63, r0 + (r1 - r0) * 0.37, r1)};
  test::SetSegments(&split, 1);
  const Lump a = BuildLumps(whole, BeamModel(whole))[0];
  const Lump b = BuildLumps(split, BeamModel(split))[0];
  EXPECT_LT(Relative(a.mass_kg, b.mass_kg), 1e-14);
  EXPECT_LT(Relative(a.x_m, b.x_m), 1e-14);
  EXPECT_LT(Relative(a.inertia_station_kgm2, b.inertia_station_kgm2), 1e-12);
  // Frustum volume pi L (r0^2 + r0 r1 + r1^2) / 3; centroid from the small
  // end L (r0^2 + 2 r0 r1 + 3 r1^2) / (4 (r0^2 + r0 r1 + r1^2)).
  const double rho = whole.sections[0].material.density_kg_per_m3;
  EXPECT_LT(Relative(a.mass_kg, rho * kPi * L * (r0 * r0 + r0 * r1 + r1 * r1) / 3), 1e-14);
  EXPECT_LT(Relative(a.x_m, L * (r0 * r0 + 2 * r0 * r1 + 3 * r1 * r1) / (4 * (r0 * r0 + r0 * r1 + r1 * r1))),
            1e-14);
}

TEST(Lumping, MassesBecomeLumpsAndTheModelIsLumpOne) {
  Problem p = OneSection(Frustum(2.0, 0.04, 0.04), 2);
  Mass model;
  model.name = "model";
  model.mass_kg = 100.0;
  model.cg_dx_m = -0.15;
  model.inertia_cg_kgm2 = 3.0;
  Mass balance;
  balance.name = "balance";
  balance.x_m = -0.05;
  balance.mass_kg = 20.0;
  Mass clamp;
  clamp.name = "clamp";
  clamp.x_m = 0.5;  // the first segment's centroid: merges with it
  clamp.mass_kg = 5.0;
  p.masses = {model, balance, clamp};
  const auto lumps = BuildLumps(p, BeamModel(p));
  ASSERT_EQ(lumps.size(), 3u);
  // The rigid extension's two masses form lump 1 at the model's station.
  EXPECT_EQ(lumps[0].x_m, 0.0);
  EXPECT_DOUBLE_EQ(lumps[0].mass_kg, 120.0);
  EXPECT_DOUBLE_EQ(lumps[0].cg_dx_m, (100.0 * -0.15 + 20.0 * -0.05) / 120.0);
  EXPECT_DOUBLE_EQ(lumps[0].inertia_station_kgm2, 3.0 + 100.0 * 0.15 * 0.15 + 20.0 * 0.05 * 0.05);
  EXPECT_NEAR(lumps[1].x_m, 0.5, 1e-12);
  const double seg_mass = p.sections[0].material.density_kg_per_m3 * kPi * 0.04 * 0.04 * 1.0;
  EXPECT_LT(Relative(lumps[1].mass_kg, seg_mass + 5.0), 1e-14);
  EXPECT_NE(lumps[1].label.find("clamp"), std::string::npos);
}

}  // namespace
}  // namespace sting

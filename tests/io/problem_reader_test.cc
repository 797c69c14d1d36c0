// The problem reader: unit systems, unit strings, the built-in material
// library (report Table 1) and overrides, and unit invariance of results.
#include "sting/io/problem_reader.h"

#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cmath>

#include "sting/beam/influence.h"
#include "sting/beam/lumping.h"
#include "sting/beam/rayleigh.h"
#include "sting/beam/statics.h"
#include "sting/io/json_reader.h"
#include "sting/model/errors.h"
#include "test_support.h"

namespace sting {
namespace {

using test::kInch;
using test::kPoundForce;
using test::Relative;

Problem FromText(const std::string& text) { return ReadProblem(ParseJsonText(text, "t.json"), "t.json"); }

TEST(ProblemReader, StandardLibraryHoldsTable1) {
  const auto lib = ReadMaterialLibrary(ParseJsonText(StandardMaterialsText(), "std"), "std");
  ASSERT_EQ(lib.size(), 9u);
  const double psi = kPoundForce / (kInch * kInch);
  struct Row { const char* name; double E_msi, w, yield_ksi; bool brittle; };
  const Row rows[] = {{"aluminium", 10.4, 0.101, 73, false},   {"titanium", 16.0, 0.170, 170, false},
                      {"nickel_base", 29.0, 0.296, 175, false}, {"steel", 30.0, 0.281, 250, false},
                      {"cobalt_base", 33.6, 0.320, 116, false}, {"molybdenum", 46.0, 0.370, 125, false},
                      {"tungsten", 59.0, 0.700, 220, false},    {"carbide", 90.0, 0.525, 124, true},
                      {"carbide_conservative", 82.2, 0.510, 124, true}};
  for (const Row& row : rows) {
    const auto it = std::find_if(lib.begin(), lib.end(), [&](const Material& m) { return m.name == row.name; });
    ASSERT_NE(it, lib.end()) << row.name;
    EXPECT_LT(Relative(it->youngs_modulus_Pa, row.E_msi * 1e6 * psi), 1e-14);
    EXPECT_LT(Relative(it->density_kg_per_m3 * kStandardGravity, row.w * kPoundForce / std::pow(kInch, 3)), 1e-14);
    EXPECT_LT(Relative(it->yield_stress_Pa, row.yield_ksi * 1e3 * psi), 1e-14);
    EXPECT_EQ(it->brittle, row.brittle);
    EXPECT_FALSE(it->source.empty());
  }
}

TEST(ProblemReader, OverridesAndInlineMaterials) {
  const Problem p = FromText(R"({"units": "US",
    "materials": {"define": [{"name": "steel", "E": 27e6},
                             {"name": "composite", "E": "20 Msi", "density": "1600 kg/m^3",
                              "yield_stress": "600 MPa", "safety_factor": 2.5}]},
    "sting": {"sections": [{"length": 10, "r_start": 1, "r_end": 1, "material": "steel"},
                           {"length": 10, "r_start": 1, "r_end": 1, "material": "composite"}]}})");
  const double psi = kPoundForce / (kInch * kInch);
  EXPECT_LT(Relative(p.sections[0].material.youngs_modulus_Pa, 27e6 * psi), 1e-14);
  EXPECT_LT(Relative(p.sections[0].material.yield_stress_Pa, 250e3 * psi), 1e-14);  // kept
  EXPECT_DOUBLE_EQ(p.sections[1].material.density_kg_per_m3, 1600.0);
  EXPECT_DOUBLE_EQ(*p.sections[1].material.safety_factor, 2.5);
  const BeamModel model(p);
  EXPECT_DOUBLE_EQ(model.AllowableStress(1), 600e6 / 2.5);
}

TEST(ProblemReader, DefaultsAndConversions) {
  const Problem p = FromText(R"({"units": "US",
    "sting": {"sections": [{"length": "48.5 in", "r_start": 1.5, "r_end": 2.25, "r_hole": 0.375, "material": "carbide"}]},
    "masses": [{"x": 0, "weight": 400, "Iy_cg": 120, "cg": [-6, 0]}]})");
  EXPECT_DOUBLE_EQ(p.sections[0].length_m, 48.5 * kInch);
  EXPECT_DOUBLE_EQ(p.sections[0].r_hole_m, 0.375 * kInch);
  EXPECT_EQ(p.masses[0].name, "model");
  EXPECT_LT(Relative(p.masses[0].mass_kg, 400 * kPoundForce / kStandardGravity), 1e-14);
  EXPECT_LT(Relative(p.masses[0].inertia_cg_kgm2, 120 * kPoundForce * kInch), 1e-14);
  ASSERT_EQ(p.lump_boundaries_m.size(), 15u);  // 14 segments by default
  EXPECT_DOUBLE_EQ(p.safety_factor, 1.0);
}

// The same sting three ways: US numbers, SI numbers, strings with units.
const char* kUs = R"({"units": "US",
  "sting": {"sections": [{"length": 48.5, "r_start": 1.9, "r_end": 2.3, "r_hole": 0.5, "material": "carbide"},
                         {"length": 79.0, "r_start": 2.3, "r_end": 3.25, "r_hole": 0.5, "material": "steel"}]},
  "joints": [{"x": 48.5, "k_theta": 4e9, "k_z": 2e8}],
  "masses": [{"x": 0, "weight": 400, "Iy_cg": 120, "cg": [-6, 0.5]}],
  "load_cases": [{"name": "c", "self_weight": true, "forces": [{"x": 0, "fz": 24000}], "moments": [{"x": -3, "my": 5000}]}],
  "lumping": {"segments": 6}})";

std::string SiVersion() {
  const double in = 0.0254, lbf = 4.4482216152605, psi = lbf / (in * in);
  const double sw = lbf / (in * in * in);
  return fmt::format(R"({{"units": "SI",
  "materials": {{"define": [{{"name": "carbide", "E": {}, "specific_weight": {}, "yield_stress": {}}},
                            {{"name": "steel", "E": {}, "specific_weight": {}, "yield_stress": {}}}]}},
  "sting": {{"sections": [{{"length": {}, "r_start": {}, "r_end": {}, "r_hole": {}, "material": "carbide"}},
                         {{"length": {}, "r_start": {}, "r_end": {}, "r_hole": {}, "material": "steel"}}]}},
  "joints": [{{"x": {}, "k_theta": {}, "k_z": {}}}],
  "masses": [{{"x": 0, "mass": {}, "Iy_cg": {}, "cg": [{}, {}]}}],
  "load_cases": [{{"name": "c", "self_weight": true, "forces": [{{"x": 0, "fz": {}}}], "moments": [{{"x": {}, "my": {}}}]}}],
  "lumping": {{"segments": 6}}}})",
      90e6 * psi, 0.525 * sw, 124e3 * psi, 30e6 * psi, 0.281 * sw, 250e3 * psi, 48.5 * in, 1.9 * in,
      2.3 * in, 0.5 * in, 79.0 * in, 2.3 * in, 3.25 * in, 0.5 * in, 48.5 * in, 4e9 * lbf * in, 2e8 * lbf / in,
      400 * lbf / 9.80665, 120 * lbf * in, -6 * in, 0.5 * in, 24000 * lbf, -3 * in, 5000 * lbf * in);
}

const char* kStrings = R"({"units": "SI",
  "materials": {"define": [{"name": "carbide", "E": "90e6 psi", "specific_weight": "0.525 lbf/in^3", "yield_stress": "124 ksi"},
                           {"name": "steel", "E": "30 Msi", "specific_weight": "0.281 lbf/in^3", "yield_stress": "250e3 psi"}]},
  "sting": {"sections": [{"length": "48.5 in", "r_start": "1.9 in", "r_end": "2.3 in", "r_hole": "0.5 in", "material": "carbide"},
                         {"length": "79 in", "r_start": "2.3 in", "r_end": "3.25 in", "r_hole": "0.5 in", "material": "steel"}]},
  "joints": [{"x": "48.5 in", "k_theta": "4e9 lbf*in/rad", "k_z": "2e8 lbf/in"}],
  "masses": [{"x": "0 in", "weight": "400 lbf", "Iy_cg": "120 lbf*in*s^2", "cg": ["-0.5 ft", "0.5 in"]}],
  "load_cases": [{"name": "c", "self_weight": true, "forces": [{"x": 0, "fz": "24 kip"}], "moments": [{"x": "-3 in", "my": "5000 lbf*in"}]}],
  "lumping": {"segments": 6}})";

struct Summary {
  double tip_z, tip_theta, max_stress, max_x, rayleigh, c00, k_last;
};

Summary Analyse(const Problem& p) {
  const BeamModel model(p);
  const StaticResult r = SolveLoadCase(p, model, p.load_cases[0]);
  std::vector<double> stations;
  for (const auto& l : BuildLumps(p, model)) stations.push_back(l.x_m);
  const InfluenceResult inf = ComputeInfluence(model, stations);
  const auto n = inf.K.rows() - 1;
  return {r.tip_deflection_m, r.tip_rotation_rad, r.max_stress.stress_Pa, r.max_stress.x_m,
          RayleighFrequency(p, model).frequency_Hz, inf.C(0, 0), inf.K(n, n)};
}

TEST(ProblemReader, ResultsDoNotDependOnTheUnitsOfTheInput) {
  const Summary us = Analyse(FromText(kUs));
  for (const std::string& text : {SiVersion(), std::string(kStrings)}) {
    const Summary other = Analyse(FromText(text));
    EXPECT_LT(Relative(other.tip_z, us.tip_z), 1e-12);
    EXPECT_LT(Relative(other.tip_theta, us.tip_theta), 1e-12);
    EXPECT_LT(Relative(other.max_stress, us.max_stress), 1e-12);
    EXPECT_LT(Relative(other.max_x, us.max_x), 1e-9);
    EXPECT_LT(Relative(other.rayleigh, us.rayleigh), 1e-12);
    EXPECT_LT(Relative(other.c00, us.c00), 1e-12);
    EXPECT_LT(Relative(other.k_last, us.k_last), 1e-10);
  }
}

TEST(ProblemReader, ErrorsCarryFileAndPointer) {
  try {
    FromText(R"({"units": "US", "sting": {"sections": [{"length": 10, "r_start": 2.5, "r_end": 3,
                 "r_hole": 2.6, "material": "steel"}]}})");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "t.json");
    EXPECT_EQ(e.pointer(), "/sting/sections/0/r_hole");
    EXPECT_EQ(e.message(), "2.6 in is not smaller than r_start 2.5 in");
  }
}

}  // namespace
}  // namespace sting

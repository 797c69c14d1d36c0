// Every validation rule through the command line: exit status 2, a message
// naming the file and the JSON pointer, and no output file written.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_support.h"

namespace sting::test {
namespace {

using nlohmann::json;

json BaseProblem() {
  return json::parse(R"({
    "name": "base", "units": "US",
    "sting": {"sections": [
        {"length": 48.5, "r_start": 1.5, "r_end": 2.25, "r_hole": 0.375, "material": "carbide"},
        {"length": 51.5, "r_start": 2.25, "r_end": 2.75, "r_hole": 0.375, "material": "steel"}],
      "joints": [{"x": 48.5, "k_theta": 1e9}]},
    "masses": [{"name": "model", "x": 0.0, "weight": 400.0, "Iy_cg": 120.0, "cg": [-6.0, 0.0]},
               {"name": "clamp", "x": 20.0, "weight": 10.0}],
    "load_cases": [{"name": "c7", "self_weight": false, "forces": [{"x": 0.0, "fz": 24000.0}],
                    "moments": [{"x": 0.0, "my": 100.0}]},
                   {"name": "gravity", "self_weight": true}],
    "lumping": {"boundaries": [0, 20, 48.5, 100]},
    "materials": {"define": [{"name": "ti", "E": 16e6, "specific_weight": 0.17, "yield_stress": 170e3}]},
    "safety_factor": 1.5,
    "aerodynamics": {
      "flow": {"q": {"type": "table", "t": [0, 0.1, 0.3], "values": [0, 10, 10],
                     "interpolation": "monotone_cubic"},
               "V": "750 ft/s",
               "alpha_p": {"type": "ramp", "from": 0, "to": 2, "t_start": 0, "t_end": 0.1}},
      "bodies": [{"mass": "model", "S": 1000, "d": 50, "CN_alpha": "0.1 1/deg", "Cm_alpha": 0.2}],
      "sting_loads": {"C": [0, 0.5, 1.0]}
    }
  })");
}

struct Rule {
  const char* what;
  json patch;            // RFC 6902 operations on the base problem
  const char* pointer;   // expected in the message ("" for a file-level error)
  const char* command = "static";
};

json Op(const char* op, const char* path, json value = nullptr) {
  json o = {{"op", op}, {"path", path}};
  if (std::string(op) != "remove") o["value"] = value;
  return json::array({o});
}

const std::vector<Rule>& Rules() {
  static const std::vector<Rule> rules = {
      {"missing units", Op("remove", "/units"), "/units"},
      {"unknown unit system", Op("replace", "/units", "metric"), "/units"},
      {"unknown top-level key", Op("add", "/stting", 1), "/stting"},
      {"typo in a section key", Op("add", "/sting/sections/0/r_strat", 1), "/sting/sections/0/r_strat"},
      {"negative length", Op("replace", "/sting/sections/0/length", -1), "/sting/sections/0/length"},
      {"zero length", Op("replace", "/sting/sections/1/length", 0), "/sting/sections/1/length"},
      {"zero radius", Op("replace", "/sting/sections/1/r_start", 0), "/sting/sections/1/r_start"},
      {"negative radius", Op("replace", "/sting/sections/1/r_end", -2), "/sting/sections/1/r_end"},
      {"negative hole", Op("replace", "/sting/sections/0/r_hole", -0.1), "/sting/sections/0/r_hole"},
      {"hole not smaller than r_start", Op("replace", "/sting/sections/0/r_hole", 1.5), "/sting/sections/0/r_hole"},
      {"hole larger than r_end", Op("replace", "/sting/sections/1/r_start", 0.3), "/sting/sections/1/r_hole"},
      {"unknown material", Op("replace", "/sting/sections/0/material", "unobtainium"), "/sting/sections/0/material"},
      {"no sections", Op("replace", "/sting/sections", json::array()), "/sting/sections"},
      {"sections not an array", Op("replace", "/sting/sections", 3), "/sting/sections"},
      {"missing sting", Op("remove", "/sting"), "/sting"},
      {"length is an array", Op("replace", "/sting/sections/0/length", json::array({1})), "/sting/sections/0/length"},
      {"wrong dimension", Op("replace", "/sting/sections/0/length", "48.5 psi"), "/sting/sections/0/length"},
      {"unknown unit", Op("replace", "/sting/sections/0/length", "3 furlong"), "/sting/sections/0/length"},
      {"not a number", Op("replace", "/sting/sections/0/length", "nan in"), "/sting/sections/0/length"},
      {"overflowing number", Op("replace", "/sting/sections/0/length", 1e308), "/sting/sections/0/length"},
      {"mass beyond the root", Op("replace", "/masses/1/x", 100.5), "/masses/1/x"},
      {"mass centre beyond the root", Op("replace", "/masses/1/x", 99.0),
       "/masses/1/cg/0"},  // with the patch below adding a cg
      {"weight and mass", Op("add", "/masses/0/mass", 1.0), "/masses/0/mass"},
      {"neither weight nor mass", Op("remove", "/masses/1/weight"), "/masses/1/weight"},
      {"zero weight", Op("replace", "/masses/1/weight", 0), "/masses/1/weight"},
      {"Iy and Iy_cg", Op("add", "/masses/0/Iy", 5000.0), "/masses/0/Iy_cg"},
      {"Iy below m d^2", json::array({{{"op", "remove"}, {"path", "/masses/0/Iy_cg"}},
                                      {{"op", "add"}, {"path", "/masses/0/Iy"}, {"value", 1.0}}}),
       "/masses/0/Iy"},
      {"cg of wrong size", Op("replace", "/masses/0/cg", json::array({1})), "/masses/0/cg"},
      {"duplicated mass names", Op("replace", "/masses/1/name", "model"), "/masses/1/name"},
      {"typo in a mass key", Op("add", "/masses/0/wieght", 1), "/masses/0/wieght"},
      {"force beyond the root", Op("replace", "/load_cases/0/forces/0/x", 101), "/load_cases/0/forces/0/x"},
      {"moment beyond the root", Op("replace", "/load_cases/0/moments/0/x", 200), "/load_cases/0/moments/0/x"},
      {"force without fz", Op("remove", "/load_cases/0/forces/0/fz"), "/load_cases/0/forces/0/fz"},
      {"self_weight not a boolean", Op("replace", "/load_cases/1/self_weight", "yes"), "/load_cases/1/self_weight"},
      {"duplicated load case names", Op("replace", "/load_cases/1/name", "c7"), "/load_cases/1/name"},
      {"typo in a load case key", Op("add", "/load_cases/0/force", json::array()), "/load_cases/0/force"},
      {"boundaries not from 0", Op("replace", "/lumping/boundaries/0", 1), "/lumping/boundaries/0"},
      {"boundaries not increasing", Op("replace", "/lumping/boundaries/2", 10), "/lumping/boundaries/2"},
      {"boundaries beyond the root", Op("replace", "/lumping/boundaries/2", 120), "/lumping/boundaries/2"},
      {"boundaries not ending at L", Op("replace", "/lumping/boundaries/3", 90), "/lumping/boundaries/3"},
      {"segments and boundaries", Op("add", "/lumping/segments", 4), "/lumping/boundaries"},
      {"negative segments", Op("replace", "/lumping", json{{"segments", -1}}), "/lumping/segments"},
      {"massless sting without masses", json::array({{{"op", "replace"}, {"path", "/lumping"}, {"value", {{"segments", 0}}}},
                                                     {{"op", "remove"}, {"path", "/masses"}},
                                                     {{"op", "remove"}, {"path", "/aerodynamics"}}}),
       "/lumping/segments"},
      {"fractional segments", Op("replace", "/lumping", json{{"segments", 2.5}}), "/lumping/segments"},
      {"huge segment count", Op("replace", "/lumping", json{{"segments", 100000000}}), "/lumping/segments"},
      {"joint beyond the root", Op("replace", "/sting/joints/0/x", 150), "/sting/joints/0/x"},
      {"joint without springs", Op("remove", "/sting/joints/0/k_theta"), "/sting/joints/0"},
      {"negative joint stiffness", Op("replace", "/sting/joints/0/k_theta", -5), "/sting/joints/0/k_theta"},
      {"joint stiffness in wrong unit", Op("replace", "/sting/joints/0/k_theta", "1e9 lbf*in"), "/sting/joints/0/k_theta"},
      {"joints in two places", Op("add", "/joints", json::array()), "/joints"},
      {"material without E", Op("remove", "/materials/define/0/E"), "/materials/define/0/E"},
      {"material with density and specific weight", Op("add", "/materials/define/0/density", 1.0),
       "/materials/define/0/density"},
      {"material defined twice", Op("add", "/materials/define/-", json{{"name", "ti"}, {"E", 1}}),
       "/materials/define/1/name"},
      {"missing library", Op("add", "/materials/library", "no_such_library.json"), "/materials/library"},
      {"zero safety factor", Op("replace", "/safety_factor", 0), "/safety_factor"},
      {"wall thinner than a millionth of the radius",
       Op("replace", "/sting/sections/1/r_hole", 2.25 * (1 - 1e-8)), "/sting/sections/1/r_hole"},
      {"implausibly small radius", Op("replace", "/sting/sections/0/r_start", 1e-9), "/sting/sections/0/r_start"},
      {"station far ahead of the sting", Op("replace", "/masses/1/x", -1e300), "/masses/1/x"},
      {"force far ahead of the sting", Op("replace", "/load_cases/0/forces/0/x", "-1e6 ft"),
       "/load_cases/0/forces/0/x"},
      {"absurd force", Op("replace", "/load_cases/0/forces/0/fz", 1e300), "/load_cases/0/forces/0/fz"},
      {"pitch centre far away", Op("add", "/sting/pitch_center", -1e30), "/sting/pitch_center"},
      {"hexadecimal number", Op("replace", "/sting/sections/0/length", "0x30 in"), "/sting/sections/0/length"},
      {"default mass name taken", Op("replace", "/masses/0/name", "mass 3"), "/masses/2",
       "static"},  // with a third, unnamed mass added below
      {"check validates too", Op("replace", "/sting/sections/0/r_hole", 2.0), "/sting/sections/0/r_hole", "check"},
      {"influence validates too", Op("replace", "/masses/0/x", 120), "/masses/0/x", "influence"},
      // The aerodynamics block: every command validates it.
      {"history times not increasing", Op("replace", "/aerodynamics/flow/q/t/1", 0), "/aerodynamics/flow/q/t/1"},
      {"NaN in a history table", Op("replace", "/aerodynamics/flow/q/values/1", "nan"), "/aerodynamics/flow/q/values/1"},
      {"empty history table", Op("replace", "/aerodynamics/flow/q/t", json::array()), "/aerodynamics/flow/q/t"},
      {"one-point history table", json::array({{{"op", "replace"}, {"path", "/aerodynamics/flow/q/t"}, {"value", {0}}},
                                               {{"op", "replace"}, {"path", "/aerodynamics/flow/q/values"}, {"value", {1}}}}),
       "/aerodynamics/flow/q/t"},
      {"history sizes differ", Op("replace", "/aerodynamics/flow/q/values", {0, 10}), "/aerodynamics/flow/q/values"},
      {"unknown history type", Op("replace", "/aerodynamics/flow/q/type", "spline"), "/aerodynamics/flow/q/type"},
      {"unknown interpolation", Op("replace", "/aerodynamics/flow/q/interpolation", "cubic"),
       "/aerodynamics/flow/q/interpolation"},
      {"negative dynamic pressure", Op("replace", "/aerodynamics/flow/q/values/2", -1), "/aerodynamics/flow/q"},
      {"history value in a wrong unit", Op("add", "/aerodynamics/flow/q/unit", "lbf"), "/aerodynamics/flow/q/unit"},
      {"zero velocity", Op("replace", "/aerodynamics/flow/V", 0), "/aerodynamics/flow/V"},
      {"velocity in a wrong unit", Op("replace", "/aerodynamics/flow/V", "750 psi"), "/aerodynamics/flow/V"},
      {"ramp ending before it starts", Op("replace", "/aerodynamics/flow/alpha_p/t_end", -1),
       "/aerodynamics/flow/alpha_p/t_end"},
      {"fourier q without q_max", Op("replace", "/aerodynamics/flow/q",
                                     json{{"type", "fourier"}, {"a0", 5}, {"a", {1}}, {"b", {0}}, {"period", 0.2}}),
       "/aerodynamics/flow/q"},
      {"missing trace file", Op("replace", "/aerodynamics/flow/q", json{{"type", "csv"}, {"file", "none.csv"}}),
       "/aerodynamics/flow/q/file"},
      {"unknown key in the flow", Op("add", "/aerodynamics/flow/Mach", 0.8), "/aerodynamics/flow/Mach"},
      {"body on an unknown mass", Op("replace", "/aerodynamics/bodies/0/mass", "wing"), "/aerodynamics/bodies/0/mass"},
      {"two bodies on one mass", Op("add", "/aerodynamics/bodies/-", json{{"mass", "model"}, {"S", 1}, {"CN_alpha", 1}}),
       "/aerodynamics/bodies/1/mass"},
      {"CN_alpha and a CN table", Op("add", "/aerodynamics/bodies/0/CN", json{{"alpha", {0, 10}}, {"values", {0, 1}}}),
       "/aerodynamics/bodies/0/CN"},
      {"no normal force", Op("remove", "/aerodynamics/bodies/0/CN_alpha"), "/aerodynamics/bodies/0"},
      {"zero reference area", Op("replace", "/aerodynamics/bodies/0/S", 0), "/aerodynamics/bodies/0/S"},
      {"pitching moment without d", Op("remove", "/aerodynamics/bodies/0/d"), "/aerodynamics/bodies/0"},
      {"slope in a wrong unit", Op("replace", "/aerodynamics/bodies/0/CN_alpha", "0.1 1/in"),
       "/aerodynamics/bodies/0/CN_alpha"},
      {"coefficient table not increasing",
       json::array({{{"op", "remove"}, {"path", "/aerodynamics/bodies/0/CN_alpha"}},
                    {{"op", "add"}, {"path", "/aerodynamics/bodies/0/CN"},
                     {"value", {{"alpha", {0, 5, 5}}, {"values", {0, 0.5, 0.6}}}}}}),
       "/aerodynamics/bodies/0/CN/alpha/2"},
      {"typo in a body key", Op("add", "/aerodynamics/bodies/0/CN_alfa", 1), "/aerodynamics/bodies/0/CN_alfa"},
      {"sting loads of the wrong count", Op("replace", "/aerodynamics/sting_loads/C", {1, 2}),
       "/aerodynamics/sting_loads/C"},
      {"sting loads given and estimated",
       Op("add", "/aerodynamics/sting_loads/estimate", json{{"model_planform_area", 100}, {"alpha_ref", 16}}),
       "/aerodynamics/sting_loads"},
      {"estimate at 95 deg",
       Op("replace", "/aerodynamics/sting_loads", json{{"estimate", {{"model_planform_area", 100}, {"alpha_ref", 95}}}}),
       "/aerodynamics/sting_loads/estimate/alpha_ref"},
      {"negative constant dynamic pressure", Op("replace", "/aerodynamics/flow/q", -5), "/aerodynamics/flow/q"},
      {"sting pitch of 120 deg", Op("replace", "/aerodynamics/flow/alpha_p", 120), "/aerodynamics/flow/alpha_p"},
      {"estimate outside the C_N table",
       json::array({{{"op", "remove"}, {"path", "/aerodynamics/bodies/0/CN_alpha"}},
                    {{"op", "add"}, {"path", "/aerodynamics/bodies/0/CN"},
                     {"value", {{"alpha", {0, 10}}, {"values", {0, 1}}}}},
                    {{"op", "replace"}, {"path", "/aerodynamics/sting_loads"},
                     {"value", {{"estimate", {{"model_planform_area", 100}, {"alpha_ref", 16}}}}}}}),
       "/aerodynamics/sting_loads/estimate/alpha_ref"},
      {"run ending before it starts", Op("add", "/simulation", json{{"t_end", 0.0}}), "/simulation/t_end"},
      {"unknown integrator", Op("add", "/simulation", json{{"t_end", 0.1}, {"integrator", "euler"}}),
       "/simulation/integrator"},
      {"too many output samples", Op("add", "/simulation", json{{"t_end", 100}, {"output_rate", 1e6}}),
       "/simulation/output_rate"},
      {"window outside the run", Op("add", "/simulation", json{{"t_end", 0.1}, {"window", {0.0, 0.5}}}),
       "/simulation/window"},
      {"damping ratio of 1", Op("add", "/simulation", json{{"t_end", 0.1}, {"damping", {{"modal", {1.0}}}}}),
       "/simulation/damping/modal/0"},
      {"negative friction", Op("add", "/simulation", json{{"t_end", 0.1}, {"damping", {{"fcof", -0.1}}}}),
       "/simulation/damping/fcof"},
      {"friction of the wrong count",
       Op("add", "/simulation", json{{"t_end", 0.1}, {"damping", {{"fcof", {0.1, 0.2}}}}}),
       "/simulation/damping/fcof", "simulate"},
      {"reduction with both forms",
       Op("add", "/simulation", json{{"t_end", 0.1}, {"reduction", {{"cutoff", 100}, {"modes", 3}}}}),
       "/simulation/reduction"},
      {"divergence needs aerodynamics", Op("remove", "/aerodynamics"), "/aerodynamics", "divergence"},
      {"trim needs a body", json::array({{{"op", "remove"}, {"path", "/aerodynamics/sting_loads"}},
                                          {{"op", "remove"}, {"path", "/aerodynamics/bodies"}}}),
       "/aerodynamics/bodies", "trim"},
      {"trim validates too", Op("replace", "/aerodynamics/flow/q/t/2", 0.05), "/aerodynamics/flow/q/t/2", "trim"},
  };
  return rules;
}

class ValidationRule : public ::testing::TestWithParam<std::size_t> {};

TEST_P(ValidationRule, ExitsTwoWithPointerAndWritesNothing) {
  const Rule& rule = Rules()[GetParam()];
  json problem = BaseProblem();
  if (std::string(rule.what) == "mass centre beyond the root")
    problem["masses"][1]["cg"] = json::array({2.0, 0.0});
  if (std::string(rule.what) == "default mass name taken")
    problem["masses"].push_back({{"x", 5.0}, {"weight", 1.0}});
  problem = problem.patch(rule.patch);
  ScratchDir dir;
  WriteText(dir.path() / "p.json", problem.dump(2));
  const CliResult r = RunSting(std::string(rule.command) + " p.json --json out.json", dir.path());
  EXPECT_EQ(r.exit_code, 2) << rule.what << "\n" << r.err;
  const std::string expected = std::string("p.json: ") + rule.pointer + ":";
  EXPECT_NE(r.err.find(expected), std::string::npos) << rule.what << ": '" << r.err << "'";
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "out.json")) << rule.what;
  EXPECT_TRUE(r.out.empty()) << rule.what;
}

INSTANTIATE_TEST_SUITE_P(AllRules, ValidationRule, ::testing::Range<std::size_t>(0, Rules().size()),
                         [](const auto& param_info) {
                           std::string name = Rules()[param_info.param].what;
                           for (char& c : name)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return name;
                         });

TEST(Validation, TheBaseProblemIsValid) {
  ScratchDir dir;
  WriteText(dir.path() / "p.json", BaseProblem().dump(2));
  for (const char* cmd : {"check", "static", "influence"}) {
    const CliResult r = RunSting(std::string(cmd) + " p.json", dir.path());
    EXPECT_EQ(r.exit_code, 0) << cmd << ": " << r.err;
  }
}

TEST(Validation, SyntaxErrorsNameTheLine) {
  ScratchDir dir;
  WriteText(dir.path() / "p.json", "{\n  \"units\": \"US\",\n  \"sting\": {\n}\n  oops\n");
  const CliResult r = RunSting("static p.json --json out.json", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("p.json: line 5"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "out.json"));
  WriteText(dir.path() / "q.json", "{\"units\": \"US\", \"sting\": ");
  EXPECT_EQ(RunSting("check q.json", dir.path()).exit_code, 2);
}

TEST(Validation, DuplicateKeysAndOverflowingNumbers) {
  ScratchDir dir;
  WriteText(dir.path() / "p.json",
            R"({"units": "US", "sting": {"sections": [{"length": 100, "r_start": 1, "r_end": 1,
                "length": 10, "material": "steel"}]}})");
  const CliResult dup = RunSting("check p.json --json out.json", dir.path());
  EXPECT_EQ(dup.exit_code, 2);
  EXPECT_NE(dup.err.find("p.json: /sting/sections/0/length: the key 'length' is given twice"),
            std::string::npos)
      << dup.err;
  WriteText(dir.path() / "q.json", R"({"units": "US", "lumping": {"segments": 1e999}})");
  const CliResult big = RunSting("check q.json --json out.json", dir.path());
  EXPECT_EQ(big.exit_code, 2);
  EXPECT_NE(big.err.find("q.json: invalid JSON"), std::string::npos) << big.err;
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "out.json"));
  json p = BaseProblem();
  p["lumping"] = {{"segments", 18446744073709551615ull}};
  WriteText(dir.path() / "r.json", p.dump());
  const CliResult huge = RunSting("check r.json", dir.path());
  EXPECT_EQ(huge.exit_code, 2);
  EXPECT_NE(huge.err.find("18446744073709551615 is out of range"), std::string::npos) << huge.err;
}

TEST(Validation, UnknownKeysSuggestTheNearestOne) {
  ScratchDir dir;
  json p = BaseProblem();
  p["sting"]["sections"][0]["r_strat"] = 1.0;
  WriteText(dir.path() / "p.json", p.dump());
  const CliResult r = RunSting("check p.json", dir.path());
  EXPECT_NE(r.err.find("did you mean 'r_start'"), std::string::npos) << r.err;
}

TEST(Validation, StationsBeyondTheRoot) {
  ScratchDir dir;
  WriteText(dir.path() / "p.json", BaseProblem().dump());
  const CliResult r = RunSting("static p.json --stations 50,150 --json out.json", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--stations"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "out.json"));
  EXPECT_EQ(RunSting("static p.json --stations 5,abc", dir.path()).exit_code, 2);
  EXPECT_EQ(RunSting("influence p.json --stations 0,-3", dir.path()).exit_code, 2);
  EXPECT_EQ(RunSting("static p.json --case nosuch", dir.path()).exit_code, 2);
  EXPECT_EQ(RunSting("static p.json --case c7 --case c7", dir.path()).exit_code, 2);
}

}  // namespace
}  // namespace sting::test

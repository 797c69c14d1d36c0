// Every validation rule through the command line: exit status 2, a message
// naming the file and the JSON pointer, and no output file written.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <numbers>
#include <set>
#include <string>
#include <vector>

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

// A minimal valid optimize block (one variable) merged with `change` (RFC
// 7386: a null removes a key), added to the base problem.
json Optimize(json change = json::object()) {
  json block = {{"variables", {{{"section", 0}, {"field", "r_start"}, {"min", 1.0}, {"max", 2.0}}}}};
  block.merge_patch(change);
  return Op("add", "/optimize", block);
}

// An optimize block whose constraints are `constraints`.
json Constrain(json constraints) { return Optimize({{"constraints", constraints}}); }
json Solver(json solver) { return Optimize({{"solver", solver}}); }

// A carbide override with a Weibull block (define entry 1), merged with
// `change` (RFC 7386: a null removes a key).
json Weibull(json change) {
  json block = {{"modulus", 10.3}, {"characteristic_strength", "290 ksi"},
                {"effective_volume", "1.8e-4 in^3"}};
  block.merge_patch(change);
  return Op("add", "/materials/define/-", json{{"name", "carbide"}, {"weibull", block}});
}

// Further patch operations after `first`.
json Then(json first, const json& more) {
  for (const auto& op : more) first.push_back(op);
  return first;
}

const json kLengthVariable = {{"section", 1}, {"field", "length"}, {"min", 40}, {"max", 60}};

const std::vector<Rule>& Rules() {
  static const std::vector<Rule> rules = {
      {"missing units", Op("remove", "/units"), "/units"},
      {"unknown unit system", Op("replace", "/units", "metric"), "/units"},
      {"unknown top-level key", Op("add", "/stting", 1), "/stting"},
      {"output unit of the wrong dimension", Op("add", "/output_units", json{{"stress", "mm"}}),
       "/output_units/stress"},
      {"unknown output units preset", Op("add", "/output_units", "metric"), "/output_units"},
      {"typo in output units", Op("add", "/output_units", json{{"stres", "ksi"}}), "/output_units/stres"},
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
      {"unknown plunge form", Op("add", "/aerodynamics/plunge", "exactly"), "/aerodynamics/plunge"},
      {"plunge form not a string", Op("add", "/aerodynamics/plunge", 1), "/aerodynamics/plunge"},
      {"sting loads of the wrong count", Op("replace", "/aerodynamics/sting_loads/C", {1, 2}),
       "/aerodynamics/sting_loads/C"},
      {"sting loads given and estimated",
       Op("add", "/aerodynamics/sting_loads/estimate", json{{"model_planform_area", 100}, {"alpha_ref", 16}}),
       "/aerodynamics/sting_loads"},
      {"sting loads given and by planform",
       Op("add", "/aerodynamics/sting_loads/planform", json{{"sum_C", 1.0}}), "/aerodynamics/sting_loads"},
      {"planform without sum_C",
       Op("replace", "/aerodynamics/sting_loads", json{{"planform", {{"shielded_to", 10}}}}),
       "/aerodynamics/sting_loads/planform/sum_C"},
      {"planform sum_C of 0",
       Op("replace", "/aerodynamics/sting_loads", json{{"planform", {{"sum_C", 0}}}}),
       "/aerodynamics/sting_loads/planform/sum_C"},
      {"planform cylinder factor of -1",
       Op("replace", "/aerodynamics/sting_loads",
          json{{"planform", {{"sum_C", 3.31}, {"cylinder_factor", -1}}}}),
       "/aerodynamics/sting_loads/planform/cylinder_factor"},
      {"planform shielded past the root",
       Op("replace", "/aerodynamics/sting_loads",
          json{{"planform", {{"sum_C", 3.31}, {"shielded_to", "100 in"}}}}),
       "/aerodynamics/sting_loads/planform/shielded_to"},
      {"typo in the planform",
       Op("replace", "/aerodynamics/sting_loads", json{{"planform", {{"sum_c", 3.31}}}}),
       "/aerodynamics/sting_loads/planform/sum_c"},
      {"planform on a massless sting",
       json::array({{{"op", "replace"}, {"path", "/lumping"}, {"value", {{"segments", 0}}}},
                    {{"op", "replace"}, {"path", "/aerodynamics/sting_loads"},
                     {"value", {{"planform", {{"sum_C", 3.31}}}}}}}),
       "/aerodynamics/sting_loads/planform"},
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
      {"friction on the rotation of a point mass without pitch inertia",
       Then(Op("replace", "/masses/0", json{{"name", "model"}, {"x", 0.0}, {"weight", 400.0}}),
            Op("add", "/simulation", json{{"t_end", 0.01}, {"damping", {{"fcom", 0.01}}}})),
       "/simulation/damping/fcom", "simulate"},
      {"a nonzero initial rotation of a point mass without pitch inertia",
       Then(Op("replace", "/masses/0", json{{"name", "model"}, {"x", 0.0}, {"weight", 400.0}}),
            Op("add", "/simulation",
               json{{"t_end", 0.01}, {"initial", {{"theta", {0.1, 0.0, 0.0, 0.0, 0.0}}}}})),
       "/simulation/initial/theta", "simulate"},
      {"reduction with both forms",
       Op("add", "/simulation", json{{"t_end", 0.1}, {"reduction", {{"cutoff", 100}, {"modes", 3}}}}),
       "/simulation/reduction"},
      {"divergence needs aerodynamics", Op("remove", "/aerodynamics"), "/aerodynamics", "divergence"},
      {"trim needs a body", json::array({{{"op", "remove"}, {"path", "/aerodynamics/sting_loads"}},
                                          {{"op", "remove"}, {"path", "/aerodynamics/bodies"}}}),
       "/aerodynamics/bodies", "trim"},
      {"trim validates too", Op("replace", "/aerodynamics/flow/q/t/2", 0.05), "/aerodynamics/flow/q/t/2", "trim"},
      // The optimize block: every command validates it.
      {"unknown key in optimize", Optimize({{"objectve", "mass"}}), "/optimize/objectve"},
      {"optimize without variables", Optimize({{"variables", nullptr}}), "/optimize/variables"},
      {"no variables", Optimize({{"variables", json::array()}}), "/optimize/variables"},
      {"variable on a section past the end", Optimize({{"variables", {{{"section", 2}, {"field", "r_end"},
                                                                       {"min", 1}, {"max", 2}}}}}),
       "/optimize/variables/0/section"},
      {"fractional section index", Optimize({{"variables", {{{"section", 0.5}, {"field", "r_end"},
                                                              {"min", 1}, {"max", 2}}}}}),
       "/optimize/variables/0/section"},
      {"unknown section name", Optimize({{"variables", {{{"section", "nose"}, {"field", "r_end"},
                                                          {"min", 1}, {"max", 2}}}}}),
       "/optimize/variables/0/section"},
      {"ambiguous section name",
       Then(Optimize({{"variables", {{{"section", "a"}, {"field", "r_end"}, {"min", 1}, {"max", 2}}}}}),
            json::array({{{"op", "add"}, {"path", "/sting/sections/0/name"}, {"value", "a"}},
                         {{"op", "add"}, {"path", "/sting/sections/1/name"}, {"value", "a"}}})),
       "/optimize/variables/0/section"},
      {"unknown design field", Optimize({{"variables", {{{"section", 0}, {"field", "r_mid"},
                                                          {"min", 1}, {"max", 2}}}}}),
       "/optimize/variables/0/field"},
      {"variable without max", Optimize({{"variables", {{{"section", 0}, {"field", "r_end"}, {"min", 1}}}}}),
       "/optimize/variables/0/max"},
      {"min not below max", Optimize({{"variables", {{{"section", 0}, {"field", "r_end"},
                                                       {"min", 3}, {"max", "3 in"}}}}}),
       "/optimize/variables/0/max"},
      {"zero lower bound of a radius", Optimize({{"variables", {{{"section", 0}, {"field", "r_end"},
                                                                  {"min", 0}, {"max", 2}}}}}),
       "/optimize/variables/0/min"},
      {"negative lower bound of a hole", Optimize({{"variables", {{{"section", 0}, {"field", "r_hole"},
                                                                    {"min", -0.1}, {"max", 0.5}}}}}),
       "/optimize/variables/0/min"},
      {"bound in a wrong unit", Optimize({{"variables", {{{"section", 0}, {"field", "length"},
                                                           {"min", 10}, {"max", "60 psi"}}}}}),
       "/optimize/variables/0/max"},
      {"variable given twice",
       Optimize({{"variables", {{{"section", 1}, {"field", "r_end"}, {"min", 1}, {"max", 3}},
                                {{"section", 1}, {"field", "r_end"}, {"min", 2}, {"max", 4}}}}}),
       "/optimize/variables/1"},
      {"link onto a variable",
       Optimize({{"links", {{{"section", 0}, {"field", "r_start"}, {"equals", {{"section", 1}, {"field", "r_end"}}}}}}}),
       "/optimize/links/0"},
      {"two links onto one field",
       Optimize({{"links", {{{"section", 1}, {"field", "r_start"}, {"equals", {{"section", 0}, {"field", "r_end"}}}},
                            {{"section", 1}, {"field", "r_start"}, {"equals", {{"section", 0}, {"field", "r_start"}}}}}}}),
       "/optimize/links/1"},
      {"link onto itself",
       Optimize({{"links", {{{"section", 1}, {"field", "r_end"}, {"equals", {{"section", 1}, {"field", "r_end"}}}}}}}),
       "/optimize/links/0/equals"},
      {"length following a radius",
       Optimize({{"links", {{{"section", 1}, {"field", "length"}, {"equals", {{"section", 0}, {"field", "r_end"}}}}}}}),
       "/optimize/links/0/equals/field"},
      {"link on a later link's target",
       Optimize({{"links", {{{"section", 1}, {"field", "r_end"}, {"equals", {{"section", 1}, {"field", "r_start"}}}},
                            {{"section", 1}, {"field", "r_start"}, {"equals", {{"section", 0}, {"field", "r_start"}}}}}}}),
       "/optimize/links/0/equals"},
      {"link from an unknown section",
       Optimize({{"links", {{{"section", 1}, {"field", "r_start"}, {"equals", {{"section", 7}, {"field", "r_end"}}}}}}}),
       "/optimize/links/0/equals/section"},
      {"unknown objective", Optimize({{"objective", "stiffness"}}), "/optimize/objective"},
      {"objective of a wrong type", Optimize({{"objective", 3}}), "/optimize/objective"},
      {"empty objective list", Optimize({{"objective", json::array()}}), "/optimize/objective"},
      {"objective on an unknown load case", Optimize({{"objective", {{"type", "tip_rotation"}, {"load_case", "c8"}}}}),
       "/optimize/objective/load_case"},
      {"load case on a mass objective", Optimize({{"objective", {{"type", "mass"}, {"load_case", "c7"}}}}),
       "/optimize/objective/load_case"},
      {"model on a tip objective", Optimize({{"objective", {{"type", "tip_deflection"}, {"model", "lumped"}}}}),
       "/optimize/objective/model"},
      {"unknown frequency model", Optimize({{"objective", {{"type", "frequency"}, {"model", "fem"}}}}),
       "/optimize/objective/model"},
      {"transient objective without simulation",
       Optimize({{"objective", {{{"type", "mass"}}, {{"type", "transient_peak"}}}}}), "/optimize/objective/1/type"},
      {"settling time objective without simulation", Optimize({{"objective", "settling_time"}}),
       "/optimize/objective"},
      {"zero objective weight", Optimize({{"objective", {{{"type", "mass"}, {"weight", 0}}}}}),
       "/optimize/objective/0/weight"},
      {"objective scale in a wrong unit", Optimize({{"objective", {{"type", "tip_rotation"}, {"scale", "1 in"}}}}),
       "/optimize/objective/scale"},
      {"negative objective scale", Optimize({{"objective", {{"type", "mass"}, {"scale", "-1 kg"}}}}),
       "/optimize/objective/scale"},
      {"objective term given twice",
       Optimize({{"objective", {{{"type", "tip_deflection"}, {"load_case", "c7"}}, "tip_deflection"}}}),
       "/optimize/objective/1"},
      {"default objective without load cases", Then(Optimize(), Op("remove", "/load_cases")),
       "/optimize/objective"},
      {"tip objective without load cases", Then(Optimize({{"objective", {{"type", "tip_rotation"}}}}),
                                                Op("remove", "/load_cases")),
       "/optimize/objective/type"},
      {"stress constraint of a wrong type", Constrain({{"stress", "all"}}), "/optimize/constraints/stress"},
      {"stress under an unknown load case", Constrain({{"stress", {{"load_cases", {"c7", "c9"}}}}}),
       "/optimize/constraints/stress/load_cases/1"},
      {"stress load case listed twice", Constrain({{"stress", {{"load_cases", {"c7", "c7"}}}}}),
       "/optimize/constraints/stress/load_cases/1"},
      {"stress without load cases",
       Then(Optimize({{"objective", "mass"}, {"constraints", {{"stress", true}}}}), Op("remove", "/load_cases")),
       "/optimize/constraints/stress"},
      {"zero brittle safety factor", Constrain({{"brittle_safety_factor", 0}}),
       "/optimize/constraints/brittle_safety_factor"},
      {"divergence margin of -1", Constrain({{"divergence_margin", -1}}), "/optimize/constraints/divergence_margin"},
      {"divergence margin without aerodynamics",
       Then(Constrain({{"divergence_margin", 0.2}}), Op("remove", "/aerodynamics")),
       "/optimize/constraints/divergence_margin"},
      {"divergence margin without a body",
       Then(Constrain({{"divergence_margin", 0.2}}),
            json::array({{{"op", "remove"}, {"path", "/aerodynamics/sting_loads"}},
                         {{"op", "remove"}, {"path", "/aerodynamics/bodies"}}})),
       "/optimize/constraints/divergence_margin"},
      {"zero minimum frequency", Constrain({{"min_frequency", 0}}), "/optimize/constraints/min_frequency"},
      {"minimum frequency in a wrong unit", Constrain({{"min_frequency", "15 s"}}),
       "/optimize/constraints/min_frequency"},
      {"frequency model without a minimum", Constrain({{"frequency_model", "reference"}}),
       "/optimize/constraints/frequency_model"},
      {"unknown constraint frequency model", Constrain({{"min_frequency", 15}, {"frequency_model", "exact"}}),
       "/optimize/constraints/frequency_model"},
      {"max_mass and max_weight", Constrain({{"max_mass", "2000 kg"}, {"max_weight", 4000}}),
       "/optimize/constraints/max_weight"},
      {"negative maximum mass", Constrain({{"max_mass", "-1 kg"}}), "/optimize/constraints/max_mass"},
      {"maximum weight in a wrong unit", Constrain({{"max_weight", "100 kg"}}), "/optimize/constraints/max_weight"},
      {"empty envelope", Constrain({{"envelope", json::array()}}), "/optimize/constraints/envelope"},
      {"envelope not increasing",
       Constrain({{"envelope", {{{"x", 10}, {"r_max", 3}}, {{"x", 10}, {"r_max", 4}}}}}),
       "/optimize/constraints/envelope/1/x"},
      {"zero envelope radius", Constrain({{"envelope", {{{"x", 0}, {"r_max", 0}}}}}),
       "/optimize/constraints/envelope/0/r_max"},
      {"typo in an envelope point", Constrain({{"envelope", {{{"x", 0}, {"rmax", 3}}}}}),
       "/optimize/constraints/envelope/0/rmax"},
      {"zero minimum wall", Constrain({{"min_wall", 0}}), "/optimize/constraints/min_wall"},
      {"total length without a length variable", Constrain({{"total_length", 100}}),
       "/optimize/constraints/total_length"},
      {"total length out of reach",
       Optimize({{"variables", {kLengthVariable}}, {"constraints", {{"total_length", 120}}}}),
       "/optimize/constraints/total_length"},
      {"zero total length", Optimize({{"variables", {kLengthVariable}}, {"constraints", {{"total_length", 0}}}}),
       "/optimize/constraints/total_length"},
      {"settling before the window without simulation", Constrain({{"settle_before_window", true}}),
       "/optimize/constraints/settle_before_window"},
      {"settling before the window without a window",
       Then(Constrain({{"settle_before_window", true}}), Op("add", "/simulation", json{{"t_end", 0.3}})),
       "/optimize/constraints/settle_before_window"},
      {"transient stress without simulation", Constrain({{"transient_stress", true}}),
       "/optimize/constraints/transient_stress"},
      {"transient stress not a boolean", Constrain({{"transient_stress", 1}}),
       "/optimize/constraints/transient_stress"},
      {"unknown constraint", Constrain({{"max_stress", 1}}), "/optimize/constraints/max_stress"},
      // Weibull strength (a carbide override with a block, the define's
      // entry 1) and the failure-probability constraint.
      {"negative Weibull modulus", Weibull({{"modulus", -10}}), "/materials/define/1/weibull/modulus"},
      {"Weibull modulus above 100", Weibull({{"modulus", 150}}), "/materials/define/1/weibull/modulus"},
      {"missing effective volume", Weibull({{"effective_volume", nullptr}}), "/materials/define/1/weibull"},
      {"zero characteristic strength", Weibull({{"characteristic_strength", 0}}),
       "/materials/define/1/weibull/characteristic_strength"},
      {"characteristic strength in a wrong unit", Weibull({{"characteristic_strength", "300 in"}}),
       "/materials/define/1/weibull/characteristic_strength"},
      {"effective volume in a wrong unit", Weibull({{"effective_volume", "2 in^2"}}),
       "/materials/define/1/weibull/effective_volume"},
      {"negative effective volume", Weibull({{"effective_volume", "-2 mm^3"}}),
       "/materials/define/1/weibull/effective_volume"},
      {"unknown flaw population", Weibull({{"flaws", "edge"}}), "/materials/define/1/weibull/flaws"},
      {"surface flaws with an effective volume", Weibull({{"flaws", "surface"}}),
       "/materials/define/1/weibull/effective_volume"},
      {"surface flaws without an effective area",
       Weibull({{"flaws", "surface"}, {"effective_volume", nullptr}}), "/materials/define/1/weibull"},
      {"typo in a Weibull key", Weibull({{"modulsu", 10}}), "/materials/define/1/weibull/modulsu"},
      {"Weibull strength on a ductile material",
       Op("add", "/materials/define/0/weibull",
          json{{"modulus", 10}, {"characteristic_strength", 3e5}, {"effective_volume", 1e-4}}),
       "/materials/define/0/weibull"},
      {"failure probability of 1", Then(Weibull(json::object()), Constrain({{"max_failure_probability", 1.0}})),
       "/optimize/constraints/max_failure_probability"},
      {"negative failure probability",
       Then(Weibull(json::object()), Constrain({{"max_failure_probability", {{"value", -1e-3}}}})),
       "/optimize/constraints/max_failure_probability/value"},
      {"failure probability of an unknown load case",
       Then(Weibull(json::object()), Constrain({{"max_failure_probability", {{"value", 1e-3}, {"load_cases", {"c9"}}}}})),
       "/optimize/constraints/max_failure_probability/load_cases/0"},
      {"failure probability load case twice",
       Then(Weibull(json::object()), Constrain({{"max_failure_probability", {{"value", 1e-3}, {"load_cases", {"c7", "c7"}}}}})),
       "/optimize/constraints/max_failure_probability/load_cases/1"},
      {"failure probability without a Weibull material", Constrain({{"max_failure_probability", 1e-3}}),
       "/optimize/constraints/max_failure_probability"},
      {"zero tip deflection limit", Constrain({{"max_tip_deflection", 0}}), "/optimize/constraints/max_tip_deflection"},
      {"tip rotation limit of 90 deg", Constrain({{"max_tip_rotation", 90}}), "/optimize/constraints/max_tip_rotation"},
      {"tip limit of an unknown load case", Constrain({{"max_tip_deflection", {{"value", 1}, {"load_case", "c9"}}}}),
       "/optimize/constraints/max_tip_deflection/load_case"},
      {"typo in a tip limit", Constrain({{"max_tip_rotation", {{"value", 1}, {"load_cas", "c7"}}}}),
       "/optimize/constraints/max_tip_rotation/load_cas"},
      {"unknown candidate material", Optimize({{"materials", {{{"section", 1}, {"candidates", {"steel", "mithril"}}}}}}),
       "/optimize/materials/0/candidates/1"},
      {"candidate listed twice", Optimize({{"materials", {{{"section", 1}, {"candidates", {"ti", "ti"}}}}}}),
       "/optimize/materials/0/candidates/1"},
      {"no candidates", Optimize({{"materials", {{{"section", 1}, {"candidates", json::array()}}}}}),
       "/optimize/materials/0/candidates"},
      {"candidates for a section twice",
       Optimize({{"materials", {{{"section", 1}, {"candidates", {"steel"}}}, {{"section", 1}, {"candidates", {"ti"}}}}}}),
       "/optimize/materials/1/section"},
      {"unknown optimisation library", Solver({{"library", "scipy"}}), "/optimize/solver/library"},
      {"unknown algorithm", Solver({{"algorithm", "LD_LBFGS"}}), "/optimize/solver/algorithm"},
      {"unknown gradients", Solver({{"gradients", "automatic"}}), "/optimize/solver/gradients"},
      {"brittle safety factor below 1", Optimize({{"constraints", {{"brittle_safety_factor", 0.5}}}}),
       "/optimize/constraints/brittle_safety_factor"},
      {"algorithm with Ipopt", Solver({{"library", "ipopt"}, {"algorithm", "LD_SLSQP"}}), "/optimize/solver/algorithm"},
      {"MMA with a total length",
       Optimize({{"variables", {kLengthVariable}}, {"constraints", {{"total_length", 100}}},
                 {"solver", {{"algorithm", "LD_MMA"}}}}),
       "/optimize/solver/algorithm"},
      {"tolerance of 0.1", Solver({{"tolerance", 0.1}}), "/optimize/solver/tolerance"},
      {"zero tolerance", Solver({{"tolerance", 0}}), "/optimize/solver/tolerance"},
      {"zero evaluations", Solver({{"max_evaluations", 0}}), "/optimize/solver/max_evaluations"},
      {"too many starts", Solver({{"multistart", 1001}}), "/optimize/solver/multistart"},
      {"gradient check not a boolean", Solver({{"gradient_check", "yes"}}), "/optimize/solver/gradient_check"},
      {"too many threads", Solver({{"threads", 257}}), "/optimize/solver/threads"},
      {"zero enumeration limit", Solver({{"max_enumeration", 0}}), "/optimize/solver/max_enumeration"},
      {"seed beyond 32 bits", Solver({{"seed", 4294967296ll}}), "/optimize/solver/seed"},
      {"negative seed", Solver({{"seed", -1}}), "/optimize/solver/seed"},
      {"typo in a solver key", Solver({{"tolerence", 1e-6}}), "/optimize/solver/tolerence"},
      {"check validates the optimize block", Optimize({{"objective", "stiffness"}}), "/optimize/objective", "check"},
  };
  return rules;
}

class ValidationRule : public ::testing::TestWithParam<std::size_t> {};

// The base problem with a rule's patch applied.
json Patched(const Rule& rule) {
  json problem = BaseProblem();
  if (std::string(rule.what) == "mass centre beyond the root")
    problem["masses"][1]["cg"] = json::array({2.0, 0.0});
  if (std::string(rule.what) == "default mass name taken")
    problem["masses"].push_back({{"x", 5.0}, {"weight", 1.0}});
  return problem.patch(rule.patch);
}

TEST_P(ValidationRule, ExitsTwoWithPointerAndWritesNothing) {
  const Rule& rule = Rules()[GetParam()];
  const json problem = Patched(rule);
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

// The base problem with every key of the optimize block.
json FullOptimizeProblem() {
  json p = BaseProblem();
  p["sting"]["sections"][0]["name"] = "front";
  p["sting"]["sections"][1]["name"] = "rear";
  p["simulation"] = {{"t_end", 0.3}, {"window", {0.2, 0.3}}};
  p["optimize"] = json::parse(R"({
    "variables": [{"section": "front", "field": "r_start", "min": 1.0, "max": "3 in"},
                  {"section": 0, "field": "length", "min": 40, "max": "5 ft"},
                  {"section": "rear", "field": "r_end", "min": 2, "max": 3.5},
                  {"section": 1, "field": "r_hole", "min": 0, "max": 0.5}],
    "links": [{"section": 1, "field": "r_start", "equals": {"section": 0, "field": "r_end"}},
              {"section": 0, "field": "r_hole", "equals": {"section": "rear", "field": "r_hole"}}],
    "objective": [{"type": "tip_deflection", "load_case": "c7", "weight": 2, "scale": "0.1 in"},
                  {"type": "tip_rotation", "scale": "0.5 deg"},
                  {"type": "frequency", "model": "reference", "scale": "20 Hz"},
                  {"type": "mass", "weight": 0.5, "scale": "50 kg"},
                  {"type": "transient_peak", "weight": 0.1},
                  "settling_time"],
    "constraints": {
      "stress": {"load_cases": ["c7", "gravity"]},
      "brittle_safety_factor": 1.5,
      "divergence_margin": 0.2,
      "min_frequency": "15 Hz",
      "frequency_model": "lumped",
      "max_weight": "2000 lbf",
      "envelope": [{"x": 0, "r_max": 2.5}, {"x": 100, "r_max": 4}],
      "min_wall": 0.5,
      "total_length": 100,
      "settle_before_window": true,
      "transient_stress": true,
      "max_tip_deflection": "12 in",
      "max_tip_rotation": {"value": 10, "load_case": "c7"}
    },
    "materials": [{"section": "front", "candidates": ["carbide", "steel"]},
                  {"section": 1, "candidates": ["steel", "ti"]}],
    "solver": {"library": "nlopt", "algorithm": "LN_COBYLA", "tolerance": 1e-6, "max_evaluations": 500,
               "multistart": 4, "gradient_check": true, "threads": 2, "max_enumeration": 16,
               "seed": 4294967295}
  })");
  return p;
}

// The full optimize block with Ipopt without an algorithm, stress on every
// load case and the default objective.
json IpoptOptimizeProblem() {
  json p = FullOptimizeProblem();
  p["optimize"]["solver"] = {{"library", "ipopt"}};
  p["optimize"]["constraints"]["stress"] = true;
  p["optimize"].erase("objective");
  return p;
}

// Every key of the optimize block, valid: `check` accepts it.
TEST(Validation, AFullOptimizeBlockIsValid) {
  ScratchDir dir;
  const json p = FullOptimizeProblem();
  WriteText(dir.path() / "p.json", p.dump(2));
  const CliResult r = RunSting("check p.json", dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  WriteText(dir.path() / "q.json", IpoptOptimizeProblem().dump(2));
  const CliResult q = RunSting("check q.json", dir.path());
  EXPECT_EQ(q.exit_code, 0) << q.err;
}

// The table's rules that the JSON Schema of the problem file rejects too
// (docs/schema/problem.schema.json, `sting schema problem`). Structural:
// unknown keys, missing required keys, wrong JSON types, names that are not
// choices, empty arrays, both of two exclusive keys, integer bounds, array
// sizes and repeats.
const std::set<std::string>& StructuralRules() {
  static const std::set<std::string> names = {
      "unknown top-level key", "typo in a section key", "typo in a mass key",
      "typo in a load case key", "unknown key in the flow", "typo in a body key",
      "typo in the planform", "unknown key in optimize", "typo in an envelope point",
      "unknown constraint", "typo in a Weibull key", "typo in a solver key", "missing units",
      "missing sting", "neither weight nor mass", "force without fz", "joint without springs",
      "no normal force", "planform without sum_C", "optimize without variables",
      "variable without max", "missing effective volume", "surface flaws without an effective area",
      "sections not an array", "length is an array", "self_weight not a boolean",
      "NaN in a history table", "plunge form not a string", "objective of a wrong type",
      "stress constraint of a wrong type", "transient stress not a boolean",
      "gradient check not a boolean", "unknown unit system", "unknown history type",
      "unknown interpolation", "unknown plunge form", "unknown integrator", "unknown design field",
      "unknown objective", "unknown frequency model", "unknown constraint frequency model",
      "unknown flaw population", "unknown optimisation library", "unknown algorithm",
      "unknown gradients", "check validates the optimize block", "no sections",
      "empty history table", "no variables", "empty objective list", "empty envelope",
      "no candidates", "weight and mass", "Iy and Iy_cg", "segments and boundaries",
      "joints in two places", "material with density and specific weight",
      "CN_alpha and a CN table", "sting loads given and estimated",
      "sting loads given and by planform", "reduction with both forms", "max_mass and max_weight",
      "negative segments", "huge segment count", "zero evaluations", "too many starts",
      "too many threads", "zero enumeration limit", "seed beyond 32 bits", "negative seed",
      "fractional segments", "fractional section index", "cg of wrong size",
      "one-point history table", "stress load case listed twice",
      "failure probability load case twice", "candidate listed twice",
      "frequency model without a minimum", "typo in a tip limit", "typo in output units",
  };
  return names;
}

// Rules the schema rejects as well although they are not structural: a
// bound on one plain number (a positive length, a modulus in [1, 100]) and
// the syntax of a number with its unit.
const std::set<std::string>& SchemaBoundRules() {
  static const std::set<std::string> names = {
      "negative length", "zero length", "zero radius", "negative radius", "negative hole",
      "unknown unit", "not a number", "zero weight", "negative joint stiffness",
      "zero safety factor", "hexadecimal number", "zero reference area", "planform sum_C of 0",
      "planform cylinder factor of -1", "damping ratio of 1", "negative friction",
      "zero objective weight", "negative objective scale", "zero brittle safety factor",
      "divergence margin of -1", "zero minimum frequency", "negative maximum mass",
      "zero envelope radius", "zero minimum wall", "zero total length", "negative Weibull modulus",
      "Weibull modulus above 100", "zero characteristic strength", "negative effective volume",
      "failure probability of 1", "negative failure probability", "brittle safety factor below 1",
      "tolerance of 0.1", "zero tolerance", "zero tip deflection limit",
  };
  return names;
}

// An independent validator (python3-jsonschema, draft 2020-12) agrees with
// the reader: it rejects every structural rule of the table (and the bounds
// above), and accepts every other rule's file, whose faults only the reader
// sees (units, stations, references, conditions between values). The base
// problem and the full optimize blocks validate.
TEST(Validation, TheSchemaAgreesWithTheReader) {
  ScratchDir dir;
  std::string rejected, accepted = "base.json full.json ipopt.json";
  WriteText(dir.path() / "base.json", BaseProblem().dump(2));
  WriteText(dir.path() / "full.json", FullOptimizeProblem().dump(2));
  WriteText(dir.path() / "ipopt.json", IpoptOptimizeProblem().dump(2));
  std::size_t structural = 0, bounds = 0;
  for (std::size_t i = 0; i < Rules().size(); ++i) {
    const std::string name = Rules()[i].what;
    const std::string file = "rule" + std::to_string(i) + ".json";
    WriteText(dir.path() / file, Patched(Rules()[i]).dump(2));
    const bool is_structural = StructuralRules().count(name) > 0;
    const bool is_bound = SchemaBoundRules().count(name) > 0;
    structural += is_structural;
    bounds += is_bound;
    (is_structural || is_bound ? rejected : accepted) += " " + file;
  }
  // Every name above is a rule of the table.
  EXPECT_EQ(structural, StructuralRules().size());
  EXPECT_EQ(bounds, SchemaBoundRules().size());
  EXPECT_EQ(structural, 80u);
  const std::string check = std::string("'" STING_SCHEMA_PYTHON "' '") +
                            SourcePath("tests/tools/check_schema.py") + "' ";
  const std::string schema = "'" + SourcePath("docs/schema/problem.schema.json") + "' ";
  const CliResult bad = RunCommand(check + "invalid " + schema + rejected, dir.path());
  EXPECT_EQ(bad.exit_code, 0) << bad.out << bad.err;
  EXPECT_NE(bad.out.find(std::to_string(structural + bounds) + " files, 0 disagree"), std::string::npos) << bad.out;
  const CliResult good = RunCommand(check + "valid " + schema + accepted, dir.path());
  EXPECT_EQ(good.exit_code, 0) << good.out << good.err;
  EXPECT_NE(good.out.find(std::to_string(Rules().size() - structural - bounds + 3) + " files, 0 disagree"),
            std::string::npos)
      << good.out;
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
  // The pointer, the line and column (of the number's first digit) and why.
  EXPECT_NE(big.err.find("q.json: /lumping/segments: line 1, column 41: the number 1e999 is out "
                         "of range"),
            std::string::npos)
      << big.err;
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

TEST(Validation, EmptyOptionValuesAreBadInput) {
  // An empty value used to be taken for the option left out (--stations ''
  // gave the default stations): every option that takes a value, and the
  // positional file, of every command.
  struct Command {
    const char* name;
    const char* problem;
    std::vector<const char*> options;
  };
  const std::vector<Command> commands = {
      {"check", "problems/uniform_steel.json", {"--json"}},
      {"static", "problems/uniform_steel.json", {"--json", "--csv", "--stations", "--case"}},
      {"influence", "problems/uniform_steel.json", {"--json", "--csv", "--stations"}},
      {"modes", "problems/uniform_steel.json",
       {"--count", "--json", "--csv", "--plot", "--theory", "--tolerance"}},
      {"divergence", "problems/hirt_steel.json", {"--json", "--alpha-p", "--q-max"}},
      {"trim", "problems/hirt_steel.json", {"--json", "--csv", "--alpha-p", "--target-alpha", "--q"}},
      {"simulate", "problems/hirt_steel.json",
       {"--json", "--csv", "--plot", "--t-end", "--integrator", "--alpha-p", "--tolerance"}},
      {"optimize", "problems/hirt_sizing.json",
       {"--json", "--out-problem", "--plot", "--library", "--algorithm", "--multistart", "--threads",
        "--max-evaluations"}},
      {"identify", "problems/tunnel_f_identify.json",
       {"--trace", "--json", "--out-problem", "--plot", "--starts", "--threads"}},
      {"study", "examples/q_rise.study.json", {"--out", "--jobs", "--shard", "--merge", "--case-problem"}},
  };
  ScratchDir dir;
  for (const Command& c : commands) {
    for (const char* option : c.options) {
      const std::string args = std::string(c.name) + " '" + SourcePath(c.problem) + "' " + option + " ''";
      const CliResult r = RunSting(args, dir.path());
      EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
      // The options with a range of integers refused it already, in the
      // command-line parser's words.
      const bool ranged = r.err.find(std::string(option) + ": Value  not in range") != std::string::npos;
      EXPECT_TRUE(ranged || r.err.find(std::string("error: ") + option +
                                       ": an empty value is not accepted") != std::string::npos)
          << args << ": " << r.err;
    }
    const CliResult r = RunSting(std::string(c.name) + " ''", dir.path());
    EXPECT_EQ(r.exit_code, 2) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(": an empty value is not accepted"), std::string::npos) << c.name << ": " << r.err;
  }
  // Nothing was written into the folder (a study's default --out included).
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir.path())) ++entries;
  EXPECT_EQ(entries, 0u);
}

TEST(Validation, AnEndlessInputFileIsRefused) {
  ScratchDir dir;
  const CliResult r = RunSting("check /dev/zero --json out.json", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("error: /dev/zero: the file is larger than 256 MiB, the limit of an input file"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "out.json"));
}

TEST(Validation, DeepNestingIsRefusedWithItsLine) {
  // 60,000 levels crashed `sting study` (a stack overflow).
  ScratchDir dir;
  WriteText(dir.path() / "s.json",
            "{\"base\": \"p.json\",\n\"factors\": " + std::string(60000, '[') + std::string(60000, ']') + "}");
  const CliResult r = RunSting("study s.json --out out", dir.path());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("s.json: line 2, column 267: the values are nested more than 256 deep"),
            std::string::npos)
      << r.err;
}

TEST(Validation, EchoedInputIsEscapedAndCut) {
  ScratchDir dir;
  json p = BaseProblem();
  p["sting"]["sections"][1]["material"] = std::string("st\0eel", 6);
  WriteText(dir.path() / "p.json", p.dump());
  CliResult r = RunSting("check p.json", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  // Printed whole, past the NUL.
  EXPECT_NE(r.err.find("p.json: /sting/sections/1/material: unknown material 'st\\0eel' (known: "),
            std::string::npos)
      << r.err;
  // A 10 MB cell of a trace: cut to 80 characters in the message.
  p = BaseProblem();
  p["aerodynamics"]["flow"]["q"] = {{"type", "csv"}, {"file", "q.csv"}};
  WriteText(dir.path() / "p.json", p.dump());
  WriteText(dir.path() / "q.csv", "t,q\n0,0\n0.1," + std::string(10000000, '5') + "z\n");
  r = RunSting("check p.json", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_LT(r.err.size(), 400u);
  EXPECT_NE(r.err.find("q.csv: line 3: column 'q': '" + std::string(80, '5') + "...' is not a finite"),
            std::string::npos)
      << r.err.substr(0, 400);
}

TEST(Validation, ManyForcesCostLinearTime) {
  // 5e4 forces of 1 lbf, evenly spread over a uniform solid steel cantilever
  // (L = 100 in, r = 2 in, E = 30e6 psi): the reader and the statics passed
  // over every force for every force (about 3 minutes); now seconds. The
  // answers are the closed forms, summed here: a force F at b from the root
  // gives the tip z = F b^2 (3L - b) / (6 EI) and theta = F b^2 / (2 EI),
  // and the root moment is sum F b.
  constexpr int kForces = 50000;
  const double L = 100.0, EI = 30e6 * std::numbers::pi * 16.0 / 4.0;
  json p = {{"units", "US"},
            {"sting", {{"sections", {{{"length", L}, {"r_start", 2}, {"r_end", 2}, {"r_hole", 0},
                                      {"material", "steel"}}}}}},
            {"load_cases", {{{"name", "many"}, {"forces", json::array()}}}}};
  long double z = 0, theta = 0, root = 0;
  for (int i = 0; i < kForces; ++i) {
    const double x = L * (i + 0.5) / kForces;
    p["load_cases"][0]["forces"].push_back({{"x", x}, {"fz", 1.0}});
    const long double b = L - x;
    z += b * b * (3 * L - b) / (6 * EI);
    theta += b * b / (2 * EI);
    root += b;
  }
  ScratchDir dir;
  WriteText(dir.path() / "p.json", p.dump());
  const auto start = std::chrono::steady_clock::now();
  const CliResult r = RunSting("static p.json --json out.json", dir.path());
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_LT(seconds, 20.0);
  const json out = json::parse(ReadText(dir.path() / "out.json"));
  const json& c = out["load_cases"][0];
  EXPECT_NEAR(c["tip"]["deflection"].get<double>(), static_cast<double>(z), 1e-9 * static_cast<double>(z));
  EXPECT_NEAR(c["tip"]["rotation_deg"].get<double>(), static_cast<double>(theta) * 180 / std::numbers::pi,
              1e-9 * static_cast<double>(theta) * 180 / std::numbers::pi);
  const json& last = c["stations"].back();
  EXPECT_DOUBLE_EQ(last["x"].get<double>(), L);
  EXPECT_NEAR(last["moment"].get<double>(), static_cast<double>(root), 1e-9 * static_cast<double>(root));
  EXPECT_EQ(c["stations"].size(), static_cast<std::size_t>(kForces + 2));
}

}  // namespace
}  // namespace sting::test

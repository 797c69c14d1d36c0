// The shipped problems run through the command line and must give their
// stated answers: closed forms for the analytic ones, the independent SciPy
// reference (tests/reference/hirt_reference.py) for the HIRT-like stings.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_support.h"
#include "test_support.h"

namespace sting::test {
namespace {

nlohmann::json StaticJson(const std::string& problem) {
  ScratchDir dir;
  const CliResult r = RunSting("static '" + SourcePath(problem) + "' --json out.json", dir.path());
  EXPECT_EQ(r.exit_code, 0) << problem << ": " << r.err;
  return nlohmann::json::parse(ReadText(dir.path() / "out.json"));
}

const nlohmann::json& Case(const nlohmann::json& j, const std::string& name) {
  for (const auto& c : j.at("load_cases"))
    if (c.at("name") == name) return c;
  throw std::runtime_error("no case " + name);
}

TEST(Problems, UniformSteelClosedForms) {
  const auto j = StaticJson("problems/uniform_steel.json");
  const double E = 30e6, r = 2.0, L = 100.0, I = kPi * std::pow(r, 4) / 4, EI = E * I;
  const double q = 0.281 * kPi * r * r;  // lbf/in
  const auto& force = Case(j, "tip force").at("tip");
  EXPECT_LT(Relative(force.at("deflection"), 1000 * L * L * L / (3 * EI)), 1e-10);
  EXPECT_LT(Relative(force.at("rotation_deg"), 1000 * L * L / (2 * EI) * 180 / kPi), 1e-10);
  const auto& moment = Case(j, "tip moment").at("tip");
  EXPECT_LT(Relative(moment.at("deflection"), 1e4 * L * L / (2 * EI)), 1e-10);
  EXPECT_LT(Relative(moment.at("rotation_deg"), 1e4 * L / EI * 180 / kPi), 1e-10);
  const auto& weight = Case(j, "self weight").at("tip");
  EXPECT_LT(Relative(weight.at("deflection"), -q * std::pow(L, 4) / (8 * EI)), 1e-10);
  // Max stress of the tip force at the root: P L r / I.
  EXPECT_LT(Relative(Case(j, "tip force").at("max_stress").at("value"), 1000 * L * r / I), 1e-12);
  const double mu = q / (9.80665 / 0.0254);
  EXPECT_LT(Relative(j.at("rayleigh").at("frequency_hz_without_masses"),
                     std::sqrt(162.0 / 13.0 * EI / (mu * std::pow(L, 4))) / (2 * kPi)),
            1e-10);
}

TEST(Problems, TaperedHollowPartialFractions) {
  const auto j = StaticJson("problems/tapered_hollow.json");
  const double E = 30e6 * kPoundForce / (kInch * kInch);
  const double ctf = static_cast<double>(HollowFrustumMoment(2, 1.5, 0.030, 0.055, 0.008, E));
  const double caf = static_cast<double>(HollowFrustumMoment(1, 1.5, 0.030, 0.055, 0.008, E));
  const auto& tip = Case(j, "tip force").at("tip");
  EXPECT_LT(Relative(tip.at("deflection"), 2000 * ctf), 1e-10);
  EXPECT_LT(Relative(tip.at("rotation_deg"), 2000 * caf * 180 / kPi), 1e-10);
  EXPECT_EQ(j.at("units").at("length"), "m");
}

struct HirtReference {
  const char* problem;
  double rotation_deg, deflection_in, frequency_hz;  // hirt_reference.py
};

TEST(Problems, HirtStingsAgainstTheIndependentReference) {
  for (const HirtReference& ref :
       {HirtReference{"problems/hirt_steel.json", 7.4035115042, 8.19048540525, 16.9830307175},
        HirtReference{"problems/hirt_carbide.json", 2.46783716807, 2.73016180175, 21.5203500225},
        HirtReference{"problems/hirt_composite.json", 5.27877381984, 7.07032744109, 13.2383644165}}) {
    const auto j = StaticJson(ref.problem);
    const auto& c = Case(j, "condition 7");
    EXPECT_LT(Relative(c.at("tip").at("rotation_deg"), ref.rotation_deg), 1e-9) << ref.problem;
    EXPECT_LT(Relative(c.at("tip").at("deflection"), ref.deflection_in), 1e-9) << ref.problem;
    EXPECT_LT(Relative(j.at("rayleigh").at("frequency_hz_without_masses"), ref.frequency_hz), 1e-9)
        << ref.problem;
    // The peak stress is at the end of the forward frustum: P x r / I there.
    const double I = kPi / 4 * (std::pow(2.3, 4) - std::pow(0.5, 4));
    EXPECT_LT(Relative(c.at("max_stress").at("value"), 24000 * 48.5 * 2.3 / I), 1e-9);
    EXPECT_NEAR(c.at("max_stress").at("x").get<double>(), 48.5, 1e-6);
  }
}

TEST(Problems, EveryShippedProblemRunsEveryCommand) {
  for (const auto& entry : std::filesystem::directory_iterator(SourcePath("problems"))) {
    if (entry.path().extension() != ".json") continue;
    ScratchDir dir;
    for (const char* cmd : {"check", "static", "influence", "modes --count 3"}) {
      const CliResult r = RunSting(std::string(cmd) + " '" + entry.path().string() + "'", dir.path());
      EXPECT_EQ(r.exit_code, 0) << cmd << " " << entry.path() << ": " << r.err;
    }
    // Problems with aerodynamic bodies run the static aeroelastic commands,
    // problems with a simulation block the transient.
    const std::string text = ReadText(entry.path());
    std::vector<std::string> more;
    if (text.find("\"bodies\"") != std::string::npos)
      more = {"divergence", "trim", "trim --target-alpha 8"};
    if (text.find("\"simulation\"") != std::string::npos) more.push_back("simulate");
    for (const std::string& cmd : more) {
      const CliResult r = RunSting(cmd + " '" + entry.path().string() + "'", dir.path());
      EXPECT_EQ(r.exit_code, 0) << cmd << " " << entry.path() << ": " << r.err;
    }
  }
}

}  // namespace
}  // namespace sting::test

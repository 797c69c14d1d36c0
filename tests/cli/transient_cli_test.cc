// `sting simulate` on ordinary inputs that used to go wrong: a point mass
// given without pitch inertia (its rotation has no inertia and is condensed)
// and a data window too short for a frequency.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>

#include "cli_support.h"

namespace sting::test {
namespace {

using nlohmann::json;

json Simulate(const json& problem, const std::string& extra = "") {
  ScratchDir dir;
  WriteText(dir.path() / "p.json", problem.dump());
  const CliResult r = RunSting("simulate p.json --json out.json" + extra, dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return r.exit_code == 0 ? json::parse(ReadText(dir.path() / "out.json")) : json();
}

json ModelWithInertia(double Iy_cg, const std::string& name = "model") {
  json p = json::parse(ReadText(SourcePath("problems/hirt_composite_n1.json")));
  p["masses"][0]["Iy_cg"] = Iy_cg;
  p["masses"][0]["cg"] = {0.0, 0.0};
  p["masses"][0]["name"] = name;
  p["aerodynamics"]["bodies"][0]["mass"] = name;
  return p;
}

TEST(TransientCli, PointMassWithoutPitchInertia) {
  // The model of the one-lump HIRT problem as a point mass: every command
  // runs, and the transient's answer is the limit of a small inertia,
  // whatever the mass's name (which used to decide the outcome).
  ScratchDir dir;
  WriteText(dir.path() / "p.json", ModelWithInertia(0.0).dump());
  for (const char* command : {"check", "static", "modes", "trim --target-alpha 8"}) {
    const CliResult r = RunSting(std::string(command) + " p.json", dir.path());
    EXPECT_EQ(r.exit_code, 0) << command << "\n" << r.err;
  }
  const json a = Simulate(ModelWithInertia(0.0));
  const json b = Simulate(ModelWithInertia(0.0, "a model whose name is long enough to move memory"));
  ASSERT_TRUE(a.is_object() && b.is_object());
  EXPECT_EQ(a["summary"]["diverged"], false);
  EXPECT_EQ(a["summary"], b["summary"]);
  // The lumped system has one mode: the rotation has none.
  EXPECT_EQ(a["simulation"]["lowest_frequency_hz"], a["simulation"]["highest_frequency_hz"]);
  // 1e-4 of the model's real pitch inertia (120 lbf in s^2).
  const json c = Simulate(ModelWithInertia(0.012));
  ASSERT_TRUE(c.is_object());
  for (const char* series : {"theta_1", "z_1"})
    for (const char* key : {"mean", "peak"}) {
      const double exact = a["summary"][series][key].get<double>();
      EXPECT_NEAR(c["summary"][series][key].get<double>(), exact, 1e-4 * std::fabs(exact))
          << series << "." << key;
    }
}

TEST(TransientCli, NoFrequencyFromLessThanTwoCycles) {
  // The steel HIRT sting's window (0.5 to 0.8 s) holds half a period of its
  // heavily damped 1.6 Hz motion: no frequency, no oscillation amplitude,
  // and the reason in the summary and the table.
  ScratchDir dir;
  const std::string steel = SourcePath("problems/hirt_steel.json");
  const CliResult r = RunSting("simulate " + steel + " --json out.json", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(ReadText(dir.path() / "out.json"));
  for (const char* series : {"theta_1", "z_1"}) {
    const json& s = j["summary"][series];
    EXPECT_TRUE(s["frequency_hz"].is_null()) << series;
    EXPECT_TRUE(s["oscillation_amplitude"].is_null()) << series;
    EXPECT_NE(s["oscillation_note"].get<std::string>().find("two full cycles"), std::string::npos);
    EXPECT_TRUE(s["mean"].is_number());
  }
  const CliResult table = RunSting("simulate " + steel, dir.path());
  EXPECT_NE(table.out.find("no frequency or oscillation amplitude"), std::string::npos)
      << table.out;
  // The step-loaded composite sting rings for 2.4 cycles in its 0.2 to
  // 0.8 s window: a frequency, near the 4.06 Hz damped frequency of the
  // system linearised about its trim.
  const CliResult step = RunSting(
      "simulate " + SourcePath("problems/hirt_composite_step.json") + " --json step.json",
      dir.path());
  ASSERT_EQ(step.exit_code, 0) << step.err;
  const json k = json::parse(ReadText(dir.path() / "step.json"));
  EXPECT_GT(k["summary"]["theta_1"]["window_cycles"].get<double>(), 2.0);
  EXPECT_NEAR(k["summary"]["theta_1"]["frequency_hz"].get<double>(), 4.07, 0.05);
  EXPECT_TRUE(k["summary"]["theta_1"]["oscillation_note"].is_null());
}

TEST(TransientCli, AModelTooStiffForTheStepLimitFailsAtOnce) {
  // 500 lumping segments of the full (unreduced) HIRT model: its highest
  // lumped mode bounds an explicit step so far below the run's length that
  // the default step limit would end it only after hours of work. The least
  // step count is known before the run starts, and it fails then.
  ScratchDir dir;
  json p = json::parse(ReadText(SourcePath("problems/hirt_composite.json")));
  p["lumping"] = {{"segments", 500}};
  WriteText(dir.path() / "p.json", p.dump());
  const CliResult r = RunSting("simulate p.json --json out.json", dir.path());
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(r.err.rfind("numerical failure: the run needs at least ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("modal reduction"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "out.json"));
  // Reduced to its modes below 1 kHz, the same model runs.
  p["simulation"]["reduction"] = {{"cutoff", "1000 Hz"}};
  p["simulation"]["t_end"] = 0.05;
  p["simulation"]["window"] = {0.0, 0.05};
  WriteText(dir.path() / "p.json", p.dump());
  EXPECT_EQ(RunSting("simulate p.json", dir.path()).exit_code, 0);
}

}  // namespace
}  // namespace sting

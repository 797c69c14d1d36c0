// `sting simulate`: the result keys of the issue, the CSV columns, exit
// status 1 and a written trace when the sting diverges, bad input.
#include <gtest/gtest.h>

#include <filesystem>

#include <nlohmann/json.hpp>

#include "cli_support.h"
#include "sting/model/simulation.h"

namespace sting::test {
namespace {

using nlohmann::json;

TEST(SimulateCli, SummaryKeysAndCsvColumns) {
  ScratchDir dir;
  const std::string problem = SourcePath("problems/hirt_composite_n1.json");
  const CliResult r = RunSting("simulate " + problem + " --t-end 0.3 --json out.json --csv out.csv",
                               dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(ReadText(dir.path() / "out.json"));
  for (const char* series : {"theta_1", "z_1"})
    for (const char* key : {"peak", "time_of_peak", "mean", "oscillation_amplitude", "frequency_hz",
                            "settling_time"})
      EXPECT_TRUE(j["summary"][series].contains(key)) << series << "." << key;
  for (const char* key : {"value", "time", "margin"})
    EXPECT_TRUE(j["summary"]["max_stress"].contains(key)) << key;
  EXPECT_EQ(j["summary"]["diverged"], false);
  EXPECT_TRUE(j["summary"]["message"].is_string());
  const std::string csv = ReadText(dir.path() / "out.csv");
  const std::string header = csv.substr(0, csv.find('\n'));
  // One lump (the model): its z_1 and theta_1 once, no per-lump columns.
  EXPECT_EQ(header,
            "t_s,theta_1_deg,z_1_in,alpha_T_1_deg,alpha_plunge_1_deg,z_nose_in,"
            "root_moment_lbf_in,max_stress_psi");
  // 0.3 s at 10 kHz: 3001 rows after the header; theta_1 in degrees agrees
  // with the summary's peak.
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3002);
  // alpha_T_1 = alpha_p + theta_1 + alpha_plunge_1 in every row (Eq. 43).
  std::istringstream rows(csv.substr(csv.find('\n') + 1));
  std::string line;
  double worst = 0.0, peak = 0.0;
  const double alpha_p = 2.72;
  while (std::getline(rows, line)) {
    std::vector<double> v;
    std::stringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) v.push_back(std::stod(cell));
    worst = std::max(worst, std::fabs(v[3] - (alpha_p + v[1] + v[4])));
    if (std::fabs(v[1]) > std::fabs(peak)) peak = v[1];
  }
  EXPECT_LT(worst, 1e-6);
  EXPECT_NEAR(peak, j["summary"]["theta_1"]["peak"].get<double>(), 1e-6);
}

TEST(SimulateCli, DivergenceStopsWithExitOneAndKeepsTheTrace) {
  ScratchDir dir;
  json p = json::parse(ReadText(SourcePath("problems/hirt_steel.json")));
  p["simulation"]["stop"] = {{"max_rotation", 5.0}};
  WriteText(dir.path() / "p.json", p.dump());
  const CliResult r = RunSting("simulate p.json --json out.json --csv out.csv", dir.path());
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("diverged"), std::string::npos) << r.err;
  const json j = json::parse(ReadText(dir.path() / "out.json"));
  EXPECT_EQ(j["summary"]["diverged"], true);
  EXPECT_LT(j["simulation"]["t_last"].get<double>(), 0.8);
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "out.csv"));
}

TEST(SimulateCli, BadInput) {
  ScratchDir dir;
  json p = json::parse(ReadText(SourcePath("problems/hirt_steel.json")));
  p.erase("simulation");
  WriteText(dir.path() / "p.json", p.dump());
  CliResult r = RunSting("simulate p.json --json out.json", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("p.json: /simulation:"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "out.json"));
  const std::string steel = SourcePath("problems/hirt_steel.json");
  for (const char* args : {"--integrator euler", "--tolerance 1", "--t-end -1", "--alpha-p 100"}) {
    r = RunSting("simulate " + steel + " " + args, dir.path());
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
  }
}

TEST(SimulateCli, TheStepLimitIsANumericalFailure) {
  // A Rayleigh stiffness damping of 1e12 s makes the damped modes so stiff
  // that the step shrinks toward nothing: the run used to go on without end.
  ScratchDir dir;
  json p = json::parse(ReadText(SourcePath("problems/hirt_composite_n1.json")));
  p["simulation"]["damping"] = {{"rayleigh", {{"stiffness", 1e12}}}};
  p["simulation"]["max_steps"] = 3000;
  WriteText(dir.path() / "p.json", p.dump());
  CliResult r = RunSting("simulate p.json --json out.json --csv out.csv", dir.path());
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(r.err.rfind("numerical failure: 3000 steps (simulation.max_steps) reach only t = ", 0), 0u)
      << r.err;
  for (const char* advice : {"modal reduction", "smaller damping", "larger max_steps"})
    EXPECT_NE(r.err.find(advice), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "out.json"));
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "out.csv"));
  // The limit is the number of steps a run may take: a run that needs N
  // completes with max_steps N and fails with N - 1.
  p = json::parse(ReadText(SourcePath("problems/hirt_composite_n1.json")));
  WriteText(dir.path() / "q.json", p.dump());
  r = RunSting("simulate q.json --t-end 0.1 --json out.json", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const long steps = json::parse(ReadText(dir.path() / "out.json"))["simulation"]["steps"].get<long>();
  ASSERT_GT(steps, 10);
  for (long limit : {steps, steps - 1}) {
    p["simulation"]["max_steps"] = limit;
    WriteText(dir.path() / "q.json", p.dump());
    r = RunSting("simulate q.json --t-end 0.1", dir.path());
    EXPECT_EQ(r.exit_code, limit == steps ? 0 : 1) << limit << ": " << r.err;
  }
  // Bad values are bad input.
  for (const json& bad : {json(0), json(-5), json(2.5), json("many"), json(1e10)}) {
    p["simulation"]["max_steps"] = bad;
    WriteText(dir.path() / "q.json", p.dump());
    r = RunSting("simulate q.json", dir.path());
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.err;
    EXPECT_NE(r.err.find("q.json: /simulation/max_steps: "), std::string::npos) << r.err;
  }
}

TEST(SimulateCli, NoShippedProblemComesNearTheDefaultStepLimit) {
  // The default limit is to stop runaway runs, never a shipped one: each
  // takes less than a quarter of it.
  for (const auto& entry : std::filesystem::directory_iterator(SourcePath("problems"))) {
    if (entry.path().extension() != ".json") continue;
    if (ReadText(entry.path()).find("\"simulation\"") == std::string::npos) continue;
    ScratchDir dir;
    const CliResult r = RunSting("simulate '" + entry.path().string() + "' --json out.json", dir.path());
    ASSERT_EQ(r.exit_code, 0) << entry.path() << ": " << r.err;
    const long steps = json::parse(ReadText(dir.path() / "out.json"))["simulation"]["steps"].get<long>();
    EXPECT_LT(4 * steps, SimulationSettings::kDefaultMaxSteps) << entry.path();
  }
}

}  // namespace
}  // namespace sting::test

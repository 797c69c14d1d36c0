// `sting optimize`: the result keys of the issue on the shipped HIRT sizing
// study, the written design run by `static` (its rotation and stresses
// are the optimiser's), Ipopt against NLopt, exit 1 naming the binding
// constraint on an impossible problem, bad input.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <map>
#include <sstream>
#include <vector>
#include <nlohmann/json.hpp>

#include "cli_support.h"

namespace sting::test {
namespace {

using nlohmann::json;

TEST(OptimizeCli, HirtSizingStudyKeysAndARunnableDesign) {
  ScratchDir dir;
  const std::string problem = SourcePath("problems/hirt_sizing.json");
  const CliResult r = RunSting("optimize " + problem + " --json out.json --out-problem design.json",
                               dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(ReadText(dir.path() / "out.json"));
  EXPECT_TRUE(j["status"].is_string());
  EXPECT_EQ(j["feasible"], true);
  EXPECT_TRUE(j["objective"].is_number());
  EXPECT_LE(j["max_violation"].get<double>(), 1e-6);
  ASSERT_TRUE(j["active_constraints"].is_array());
  EXPECT_FALSE(j["active_constraints"].empty());
  EXPECT_GT(j["evaluations"].get<long>(), 0);
  ASSERT_EQ(j["materials"].size(), 3u);
  ASSERT_EQ(j["candidates"].size(), 8u);
  for (const json& c : j["candidates"]) {
    EXPECT_TRUE(c.contains("objective") && c.contains("feasible") && c.contains("materials"));
    // Every feasible candidate is no better than the winner.
    if (c["feasible"] == true) {
      EXPECT_GE(c["objective"].get<double>(), j["objective"].get<double>());
    }
  }
  ASSERT_TRUE(j["design"].is_object());
  // The design file is the design key, and every command runs it; static's
  // condition-7 rotation is the optimised objective and its stresses keep
  // within the allowable.
  EXPECT_EQ(json::parse(ReadText(dir.path() / "design.json")), j["design"]);
  WriteText(dir.path() / "design_here.json", ReadText(dir.path() / "design.json"));
  const CliResult s = RunSting("static design.json --json static.json", dir.path());
  ASSERT_EQ(s.exit_code, 0) << s.err;
  const json st = json::parse(ReadText(dir.path() / "static.json"));
  const json& c7 = st["load_cases"][0];
  EXPECT_NEAR(std::fabs(c7["tip"]["rotation_deg"].get<double>()),
              j["objective_terms"][0]["value"].get<double>(), 1e-9);
  EXPECT_GE(c7["min_margin"]["value"].get<double>(), -1e-6);
  for (const char* cmd : {"check", "divergence", "modes"}) {
    const CliResult o = RunSting(std::string(cmd) + " design.json", dir.path());
    EXPECT_EQ(o.exit_code, 0) << cmd << ": " << o.err;
  }
  // The winner's materials are those of the design file.
  for (std::size_t k = 0; k < 3; ++k)
    EXPECT_EQ(j["design"]["sting"]["sections"][k]["material"], j["materials"][k]);
}

TEST(OptimizeCli, RunTimeConstraintsHoldInTheDesignsOwnSimulation) {
  ScratchDir dir;
  const std::string problem = SourcePath("problems/hirt_sizing_runtime.json");
  const CliResult r = RunSting("optimize " + problem + " --json out.json --out-problem design.json",
                               dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(ReadText(dir.path() / "out.json"));
  ASSERT_EQ(j["feasible"], true);
  // `simulate` on the written design: theta_1 settles before the window
  // opens and the transient's least margin is not negative.
  const CliResult s = RunSting("simulate design.json --json sim.json", dir.path());
  ASSERT_EQ(s.exit_code, 0) << s.err;
  const json sim = json::parse(ReadText(dir.path() / "sim.json"));
  const double window_start = sim["simulation"]["window"][0].get<double>();
  EXPECT_DOUBLE_EQ(window_start, 0.65);
  EXPECT_LE(sim["summary"]["theta_1"]["settling_time"].get<double>(), window_start);
  EXPECT_GE(sim["summary"]["min_margin"]["value"].get<double>(), -1e-6);
  for (const json& c : j["constraints"])
    if (c["name"] == "settle_before_window") {
      EXPECT_NEAR(c["quantity"].get<double>(), sim["summary"]["theta_1"]["settling_time"].get<double>(),
                  1e-12);
    }
}

TEST(OptimizeCli, IpoptAndSlsqpAgree) {
  ScratchDir dir;
  const std::string problem = SourcePath("problems/hirt_sizing.json");
  const CliResult a = RunSting("optimize " + problem + " --json a.json", dir.path());
  const CliResult b = RunSting("optimize " + problem + " --library ipopt --json b.json", dir.path());
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const json ja = json::parse(ReadText(dir.path() / "a.json"));
  const json jb = json::parse(ReadText(dir.path() / "b.json"));
  EXPECT_EQ(ja["materials"], jb["materials"]);
  EXPECT_NEAR(jb["objective"].get<double>() / ja["objective"].get<double>(), 1.0, 1e-4);
  EXPECT_EQ(jb["solver"]["library"], "ipopt");
  // Ipopt reports multipliers; NLopt none.
  EXPECT_TRUE(jb["constraints"][0]["multiplier"].is_number());
  EXPECT_TRUE(ja["constraints"][0]["multiplier"].is_null());
}

TEST(OptimizeCli, IpoptsModuleMissingIsExitTwoBeforeAnyAnalysis) {
  // Ipopt is a module loaded on demand; STING_IPOPT_MODULE, when set, is
  // the only place looked in. Missing, it is bad input naming where Ipopt
  // was asked for, and nothing is written.
  ScratchDir dir;
  const std::string problem = SourcePath("problems/hirt_sizing.json");
  CliResult r = RunCommand("STING_IPOPT_MODULE=/nonexistent/sting_ipopt.so '" STING_BINARY "' optimize " + problem +
                               " --library ipopt --json a.json",
                           dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--library: Ipopt is not available: its module sting_ipopt.so is in none of "
                       "/nonexistent/sting_ipopt.so (STING_IPOPT_MODULE)"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "a.json"));
  // A file that is no module of this interface is passed over alike.
  WriteText(dir.path() / "fake.so", "not a shared object");
  r = RunCommand("STING_IPOPT_MODULE=fake.so '" STING_BINARY "' optimize " + problem + " --library ipopt", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("fake.so ("), std::string::npos) << r.err;
  // NLopt needs no module.
  r = RunCommand("STING_IPOPT_MODULE=/nonexistent/sting_ipopt.so '" STING_BINARY "' optimize " + problem + " --quiet",
                 dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST(OptimizeCli, ImpossibleStressLimitExitsOneNamingIt) {
  ScratchDir dir;
  json p = json::parse(ReadText(SourcePath("problems/hirt_sizing.json")));
  // Ten times condition 7: no radius inside the envelope carries it.
  p["load_cases"][0]["forces"][0]["fz"] = 240000.0;
  p["optimize"].erase("materials");
  WriteText(dir.path() / "p.json", p.dump());
  const CliResult r = RunSting("optimize p.json --json out.json", dir.path());
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("stress[condition 7, section"), std::string::npos) << r.err;
  const json j = json::parse(ReadText(dir.path() / "out.json"));
  EXPECT_EQ(j["feasible"], false);
  EXPECT_GT(j["max_violation"].get<double>(), 1.0);
}

// Length variables move the stations with them: a mass, a joint and the
// explicit lumping boundaries inside the root cylinder, whose length is free
// (40 to 70 in). The written design reads back, keeps every station on the
// sting at its fraction of its section and runs under check, static, modes.
TEST(OptimizeCli, LengthVariablesCarryTheStations) {
  ScratchDir dir;
  json p = json::parse(ReadText(SourcePath("problems/hirt_sizing.json")));
  p["masses"].push_back({{"name", "clamp"}, {"x", 120.0}, {"weight", 50.0}});
  p["sting"]["joints"] = {{{"x", 97.5}, {"k_theta", 5e9}}};
  p["lumping"] = {{"boundaries", {0, 20, 48.5, 67.5, 97.5, 127.5}}};
  p["optimize"]["variables"].push_back({{"section", 2}, {"field", "length"}, {"min", 40}, {"max", 70}});
  p["optimize"].erase("materials");
  WriteText(dir.path() / "p.json", p.dump());
  const CliResult r = RunSting("optimize p.json --out-problem design.json", dir.path());
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.err;
  ASSERT_TRUE(std::filesystem::exists(dir.path() / "design.json")) << r.err;
  const json d = json::parse(ReadText(dir.path() / "design.json"));
  const double l2 = d["sting"]["sections"][2]["length"].get<double>();
  const double L = 48.5 + 19.0 + l2;
  EXPECT_NEAR(d["masses"].back()["x"].get<double>(), 67.5 + (120.0 - 67.5) / 60.0 * l2, 1e-9);
  EXPECT_NEAR(d["sting"]["joints"][0]["x"].get<double>(), 67.5 + 30.0 / 60.0 * l2, 1e-9);
  EXPECT_NEAR(d["lumping"]["boundaries"][5].get<double>(), L, 1e-9);
  EXPECT_NEAR(d["lumping"]["boundaries"][4].get<double>(), 67.5 + 30.0 / 60.0 * l2, 1e-9);
  EXPECT_NEAR(d["sting"]["pitch_center"].get<double>(), L, 1e-9);
  for (const char* cmd : {"check", "static", "modes"}) {
    const CliResult o = RunSting(std::string(cmd) + " design.json", dir.path());
    EXPECT_EQ(o.exit_code, 0) << cmd << ": " << o.err;
  }
}

TEST(OptimizeCli, OutProblemAloneAndAnUnconvergedSolver) {
  ScratchDir dir;
  const std::string problem = SourcePath("problems/hirt_sizing.json");
  const CliResult a = RunSting("optimize " + problem + " --out-problem d.json", dir.path());
  EXPECT_EQ(a.exit_code, 0) << a.err;
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "d.json"));
  // Two evaluations cannot converge: exit 1, and the JSON says so.
  const CliResult b = RunSting("optimize " + problem + " --max-evaluations 2 --json out.json", dir.path());
  EXPECT_EQ(b.exit_code, 1) << b.err;
  const json j = json::parse(ReadText(dir.path() / "out.json"));
  EXPECT_EQ(j["solver_success"], false);
  EXPECT_NE(b.err.find(j["feasible"] == true ? "did not converge" : "no feasible design"),
            std::string::npos)
      << b.err;
}

// The transient objective: the peak theta_1 the optimiser reports is what
// `simulate` sees on the written design.
TEST(OptimizeCli, TransientPeakObjectiveMatchesSimulate) {
  ScratchDir dir;
  json p = json::parse(ReadText(SourcePath("problems/hirt_sizing_runtime.json")));
  p["optimize"]["objective"] = "transient_peak";
  p["optimize"]["materials"] = {{{"section", 0}, {"candidates", {"carbide"}}},
                                {{"section", 1}, {"candidates", {"steel"}}}};
  WriteText(dir.path() / "p.json", p.dump());
  const CliResult r = RunSting("optimize p.json --json out.json --out-problem design.json", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(ReadText(dir.path() / "out.json"));
  const CliResult s = RunSting("simulate design.json --json sim.json", dir.path());
  ASSERT_EQ(s.exit_code, 0) << s.err;
  const json sim = json::parse(ReadText(dir.path() / "sim.json"));
  EXPECT_NEAR(j["objective_terms"][0]["value"].get<double>(),
              std::fabs(sim["summary"]["theta_1"]["peak"].get<double>()), 1e-9);
  EXPECT_EQ(j["objective_terms"][0]["unit"], "deg");
}

// Ctrl-C: the run stops, keeps the finished assignments and the best point
// of the interrupted ones, writes the results and says so.
TEST(OptimizeCli, InterruptKeepsTheResultsSoFar) {
  ScratchDir dir;
  json p = json::parse(ReadText(SourcePath("problems/hirt_sizing_runtime.json")));
  p["optimize"]["solver"]["multistart"] = 40;  // a long run (tens of seconds)
  p["optimize"]["solver"]["threads"] = 1;
  WriteText(dir.path() / "p.json", p.dump());
  const auto start = std::chrono::steady_clock::now();
  CliResult r = RunSting(
      "optimize p.json --json out.json 2> int_err.txt & pid=$!; sleep 2; kill -INT $pid; wait $pid",
      dir.path());
  r.err = ReadText(dir.path() / "int_err.txt");
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("interrupted: the results so far are written"), std::string::npos) << r.err;
  EXPECT_LT(seconds, 15.0);
  const json j = json::parse(ReadText(dir.path() / "out.json"));
  EXPECT_EQ(j["interrupted"], true);
  EXPECT_TRUE(j["design"].is_object());
  ASSERT_EQ(j["candidates"].size(), 8u);
  int not_run = 0;
  for (const json& c : j["candidates"])
    if (c["status"] == "not run (interrupted)") ++not_run;
  EXPECT_GT(not_run, 0);
}

// --plot: the radius profile and the stress against the allowable; along
// the optimal sting the plotted stress never passes the plotted allowable.
TEST(OptimizeCli, PlotsStayWithinTheAllowable) {
  ScratchDir dir;
  const CliResult r =
      RunSting("optimize " + SourcePath("problems/hirt_sizing.json") + " --plot plots", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_TRUE(std::filesystem::exists(dir.path() / "plots" / "optimum_radius.csv"));
  const std::string csv = ReadText(dir.path() / "plots" / "optimum_stress.csv");
  std::istringstream rows(csv);
  std::string line;
  std::map<std::string, std::vector<std::pair<double, double>>> series;
  std::getline(rows, line);  // header
  while (std::getline(rows, line)) {
    const auto a = line.find(','), b = line.rfind(',');
    std::string name = line.substr(0, a);
    if (name.size() >= 2 && name.front() == '"') name = name.substr(1, name.size() - 2);
    series[name].emplace_back(std::stod(line.substr(a + 1, b - a - 1)),
                                           std::stod(line.substr(b + 1)));
  }
  ASSERT_EQ(series.size(), 2u);
  const auto& stress = series["condition 7"];
  const auto& allowable = series["allowable"];
  ASSERT_EQ(stress.size(), allowable.size());
  ASSERT_GT(stress.size(), 300u);
  for (std::size_t i = 0; i < stress.size(); ++i)
    EXPECT_LE(stress[i].second, allowable[i].second * (1 + 1e-9)) << "x = " << stress[i].first;
}

TEST(OptimizeCli, BadInput) {
  ScratchDir dir;
  const CliResult none = RunSting("optimize " + SourcePath("problems/hirt_steel.json"), dir.path());
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("/optimize"), std::string::npos) << none.err;
  const CliResult alg = RunSting(
      "optimize " + SourcePath("problems/hirt_sizing.json") + " --algorithm LD_FOO", dir.path());
  EXPECT_EQ(alg.exit_code, 2);
  EXPECT_NE(alg.err.find("--algorithm"), std::string::npos) << alg.err;
  const CliResult lib = RunSting(
      "optimize " + SourcePath("problems/hirt_sizing.json") + " --library scipy", dir.path());
  EXPECT_EQ(lib.exit_code, 2);
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

}  // namespace
}  // namespace sting::test

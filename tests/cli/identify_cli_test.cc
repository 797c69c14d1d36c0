// `sting identify`: the result keys of the issue on the shipped Tunnel-F
// example (a synthetic measured run made with FCOF = 0.03, FCOM = 0.05 and
// 2 % noise), the fitted problem written and run again, --trace, and bad
// traces rejected naming the file and line with nothing written.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>

#include <fstream>
#include <map>
#include <sstream>
#include <functional>
#include <nlohmann/json.hpp>

#include "cli_support.h"

namespace sting::test {
namespace {

using nlohmann::json;

TEST(IdentifyCli, TunnelFExampleRecoversTheConstants) {
  ScratchDir dir;
  const std::string problem = SourcePath("problems/tunnel_f_identify.json");
  const CliResult r = RunSting(
      "identify " + problem + " --json out.json --out-problem fitted.json --plot plots", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(ReadText(dir.path() / "out.json"));
  for (const auto& [name, truth] : {std::pair{"fcof", 0.03}, std::pair{"fcom", 0.05}}) {
    const json& p = j["parameters"][name];
    ASSERT_TRUE(p.is_object()) << name;
    const double v = p["value"].get<double>(), u = p["uncertainty"].get<double>();
    EXPECT_NEAR(v, truth, 0.05 * truth) << name;
    // The Gauss-Newton interval is local, and a friction model's residual
    // is not smooth in FCOF and FCOM: for the shipped noise draw it does not
    // cover the truth (README, `sting identify`; the synthetic traces of
    // tests/identify check the coverage). Here: finite and well inside the
    // value.
    EXPECT_GT(u, 0.0) << name;
    EXPECT_LT(u, 0.1 * v) << name << " = " << v << " +- " << u;
    EXPECT_EQ(p["lower"].get<double>(), 0.0);
    EXPECT_EQ(p["upper"].get<double>(), 0.2);
  }
  EXPECT_GT(j["residual_rms"].get<double>(), 0.0);
  ASSERT_TRUE(j["warnings"].is_array());
  // theta_1 and z_1 of a first-mode response fix one combination of FCOF
  // and FCOM better than each: more of one needs less of the other. The
  // trade-off warning is given exactly when |correlation| > 0.95.
  const double rho = j["correlation"][0][1].get<double>();
  EXPECT_LT(rho, -0.5);
  bool trade_off = false;
  for (const json& w : j["warnings"]) trade_off |= w.get<std::string>().find("trade off") != std::string::npos;
  EXPECT_EQ(trade_off, std::fabs(rho) > 0.95) << rho;
  EXPECT_EQ(r.err.find("warning: fcof and fcom trade off") != std::string::npos, trade_off);
  ASSERT_EQ(j["damping_laws"].size(), 3u);
  for (const json& l : j["damping_laws"]) {
    EXPECT_TRUE(l["residual_rms"].is_number());
    EXPECT_EQ(l["best"].get<bool>(), l["law"] == "coulomb_like") << l["law"];
  }
  // The fitted problem carries the constants and runs.
  const json fitted = json::parse(ReadText(dir.path() / "fitted.json"));
  EXPECT_DOUBLE_EQ(fitted["simulation"]["damping"]["fcof"].get<double>(),
                   j["parameters"]["fcof"]["value"].get<double>());
  EXPECT_DOUBLE_EQ(fitted["simulation"]["damping"]["fcom"].get<double>(),
                   j["parameters"]["fcom"]["value"].get<double>());
  const CliResult sim = RunSting("simulate fitted.json --csv sim.csv", dir.path());
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  // The written problem, simulated on its own, is the fitted trace: its
  // theta_1 at the trace's times equals the plotted fit.
  std::map<long, double> simulated;  // by time in 0.1 ms
  {
    std::istringstream rows(ReadText(dir.path() / "sim.csv"));
    std::string line;
    std::getline(rows, line);
    while (std::getline(rows, line)) {
      double t = 0, th = 0;
      std::sscanf(line.c_str(), "%lf,%lf", &t, &th);
      simulated[std::lround(t * 1e4)] = th;
    }
  }
  int compared = 0;
  {
    std::istringstream rows(ReadText(dir.path() / "plots" / "identify_run1_theta_1.csv"));
    std::string line;
    std::getline(rows, line);
    while (std::getline(rows, line)) {
      if (line.rfind("\"fitted\",", 0) != 0) continue;
      double t = 0, th = 0;
      std::sscanf(line.c_str() + 9, "%lf,%lf", &t, &th);
      const auto it = simulated.find(std::lround(t * 1e4));
      ASSERT_NE(it, simulated.end()) << t;
      EXPECT_NEAR(it->second, th, 1e-5) << "t = " << t;
      ++compared;
    }
  }
  EXPECT_EQ(compared, 1001);
  // The fitted run's summary matches the measured trace's (mean and
  // oscillation amplitude over the whole run, as the fit reports them).
  for (const json& s : j["runs"][0]["signals"]) {
    const double m = s["oscillation_amplitude"]["measured"].get<double>();
    EXPECT_NEAR(s["oscillation_amplitude"]["fitted"].get<double>(), m, 0.05 * m) << s["quantity"];
  }
  for (const char* f : {"identify_run1_theta_1.csv", "identify_run1_z_1.csv",
                        "identify_run1_theta_1_residual.csv"})
    EXPECT_TRUE(std::filesystem::exists(dir.path() / "plots" / f)) << f;
}

// A small identify problem (n = 1, no flow) whose run reads `trace.csv`.
json SmallProblem() {
  std::ifstream in(SourcePath("problems/hirt_composite_n1.json"));
  json j = json::parse(in);
  j.erase("aerodynamics");
  j["simulation"] = {{"t_end", 0.01}, {"initial", {{"z", {0.4}}, {"theta", {0.6}}}}};
  json run = {{"file", "trace.csv"},
              {"signals", json::array({{{"quantity", "theta_1"}, {"column", "theta"}}})}};
  j["identify"] = {{"runs", json::array({run})},
                   {"parameters", json::array({{{"parameter", "fcof"}, {"min", 0}, {"max", 0.1}}})}};
  return j;
}

std::string GoodTrace() {
  std::string s = "t,theta\n";
  for (int i = 0; i <= 20; ++i) s += fmt::format("{:.4f},{:.5f}\n", i * 0.0005, 0.6 * std::cos(i * 0.1));
  return s;
}

struct BadTrace {
  const char* what;
  std::function<void(json*, std::string*)> edit;
  std::vector<std::string> message;  // every piece must appear
};

TEST(IdentifyCli, BadTracesAreRejectedNamingTheFileAndLine) {
  const std::vector<BadTrace> cases = {
      {"time not increasing",
       [](json*, std::string* csv) { *csv = "t,theta\n0,0.1\n0.001,0.2\n0.001,0.3\n0.002,0.1\n"; },
       {"trace.csv", "line 4", "increase"}},
      {"time going back",
       [](json*, std::string* csv) { *csv = "t,theta\n0,0.1\n0.002,0.2\n0.001,0.3\n"; },
       {"trace.csv", "line 4"}},
      {"missing column",
       [](json* j, std::string*) { j->at("identify")["runs"][0]["signals"][0]["column"] = "pitch"; },
       {"p.json", "/identify/runs/0/signals/0", "pitch"}},
      {"missing time column",
       [](json* j, std::string*) { j->at("identify")["runs"][0]["time_column"] = "time"; },
       {"p.json", "/identify/runs/0", "time"}},
      {"NaN",
       [](json*, std::string* csv) { *csv = "t,theta\n0,0.1\n0.001,nan\n0.002,0.1\n"; },
       {"trace.csv", "line 3"}},
      {"empty cell",
       [](json*, std::string* csv) { *csv = "t,theta\n0,0.1\n0.001,\n0.002,0.1\n"; },
       {"trace.csv", "line 3"}},
      {"one row",
       [](json*, std::string* csv) { *csv = "t,theta\n0,0.1\n"; },
       {"p.json", "/identify/runs/0/file", "1 data row"}},
      {"window outside the trace",
       [](json* j, std::string*) { j->at("identify")["runs"][0]["window"] = {0.0, 0.5}; },
       {"p.json", "/identify/runs/0/window", "not inside the trace"}},
      {"window before the simulation",
       [](json* j, std::string*) {
         j->at("simulation")["t_start"] = 0.004;
         j->at("identify")["runs"][0]["window"] = {0.0, 0.008};
       },
       {"p.json", "/identify/runs/0/window", "before the simulation"}},
      {"missing file",
       [](json* j, std::string*) { j->at("identify")["runs"][0]["file"] = "nowhere.csv"; },
       {"p.json", "/identify/runs/0/file", "nowhere.csv"}},
      {"unknown quantity",
       [](json* j, std::string*) { j->at("identify")["runs"][0]["signals"][0]["quantity"] = "alpha"; },
       {"/identify/runs/0/signals/0/quantity", "alpha"}},
      {"unknown parameter",
       [](json* j, std::string*) { j->at("identify")["parameters"][0]["parameter"] = "fcox"; },
       {"/identify/parameters/0/parameter", "fcox"}},
      {"empty range",
       [](json* j, std::string*) { j->at("identify")["parameters"][0]["max"] = 0; },
       {"/identify/parameters/0/max", "must exceed"}},
      {"lump out of range",
       [](json* j, std::string*) { j->at("identify")["parameters"][0]["lump"] = 3; },
       {"/identify/parameters/0/lump"}},
      {"offset of an unmeasured signal",
       [](json* j, std::string*) {
         j->at("identify")["parameters"].push_back(
             {{"parameter", "offset"}, {"signal", "z_1"}, {"min", -1}, {"max", 1}});
       },
       {"/identify/parameters/1/signal", "z_1"}},
      {"lump and joint at once",
       [](json* j, std::string*) {
         j->at("identify")["parameters"][0]["lump"] = 1;
         j->at("identify")["parameters"][0]["joint"] = 0;
       },
       {"/identify/parameters/0/joint", "not both"}},
      {"two forms of friction",
       [](json* j, std::string*) {
         j->at("simulation")["damping"] = {{"fcof", 0.02}};
         j->at("identify")["parameters"][0]["parameter"] = "coulomb_force";
       },
       {"/identify/parameters/0", "coulomb_force is fitted while the simulation's damping has fcof"}},
      {"duplicate parameter",
       [](json* j, std::string*) {
         j->at("identify")["parameters"].push_back({{"parameter", "fcof"}, {"min", 0}, {"max", 1}});
       },
       {"/identify/parameters/1", "fcof"}},
      {"no simulation block",
       [](json* j, std::string*) { j->erase("simulation"); },
       {"/identify/runs", "simulation block"}},
      {"unknown key",
       [](json* j, std::string*) { j->at("identify")["fit"] = {{"algoritm", "LN_BOBYQA"}}; },
       {"/identify/fit", "algoritm"}},
      {"unknown algorithm",
       [](json* j, std::string*) { j->at("identify")["fit"] = {{"algorithm", "LD_SLSQP"}}; },
       {"/identify/fit/algorithm", "LD_SLSQP"}},
      {"constant signal",
       [](json*, std::string* csv) { *csv = "t,theta\n0,0.6\n0.001,0.6\n0.002,0.6\n"; },
       {"p.json", "/identify/runs/0/signals/0", "constant"}},
      {"a mode without mass",
       [](json* j, std::string*) {
         j->at("masses")[0]["Iy_cg"] = 0;
         j->at("masses")[0]["cg"] = {0, 0};
         j->at("identify")["frequencies"] = {{{"mode", 2}, {"value", 50}}};
       },
       {"p.json", "/identify/frequencies/0/mode", "1 modes"}},
      {"t_end short of the window",
       [](json* j, std::string*) { j->at("identify")["runs"][0]["t_end"] = 0.01; },
       {"p.json", "/identify/runs/0/t_end", "must reach"}},
      {"shifted window before the simulation",
       [](json* j, std::string*) {
         j->at("identify")["runs"][0]["window"] = {0.0, 0.008};
         j->at("identify")["parameters"].push_back(
             {{"parameter", "time_shift"}, {"min", -0.002}, {"max", 0.002}});
       },
       {"p.json", "/identify/runs/0/window", "shifted by -0.002"}},
      {"staged without calibration",
       [](json* j, std::string*) { j->at("identify")["fit"] = {{"staged", true}}; },
       {"/identify/fit/staged"}},
  };
  for (const BadTrace& c : cases) {
    ScratchDir dir;
    json j = SmallProblem();
    std::string csv = GoodTrace();
    c.edit(&j, &csv);
    WriteText(dir.path() / "p.json", j.dump(1));
    WriteText(dir.path() / "trace.csv", csv);
    const CliResult r = RunSting("identify p.json --json out.json --out-problem fitted.json", dir.path());
    EXPECT_EQ(r.exit_code, 2) << c.what << ": " << r.err;
    for (const std::string& piece : c.message)
      EXPECT_NE(r.err.find(piece), std::string::npos) << c.what << ": '" << piece << "' not in " << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir.path() / "out.json")) << c.what;
    EXPECT_FALSE(std::filesystem::exists(dir.path() / "fitted.json")) << c.what;
    // Every command validates the block.
    EXPECT_EQ(RunSting("check p.json", dir.path()).exit_code, 2) << c.what;
  }
}

// A trace that starts before the simulation is fine when the time shift
// keeps every compared sample inside it (model time = trace time + shift).
TEST(IdentifyCli, AShiftMayBringAnEarlyTraceIntoTheRun) {
  ScratchDir dir;
  json j = SmallProblem();
  j["identify"]["parameters"].push_back({{"parameter", "time_shift"}, {"min", 0.002}, {"max", 0.004}});
  j["identify"]["compare_laws"] = false;
  WriteText(dir.path() / "p.json", j.dump(1));
  std::string csv = "t,theta\n";
  for (int i = -4; i <= 16; ++i) csv += fmt::format("{:.4f},{:.5f}\n", i * 0.0005, 0.6 * std::cos(i * 0.1));
  WriteText(dir.path() / "trace.csv", csv);
  const CliResult r = RunSting("identify p.json --json out.json", dir.path());
  EXPECT_NE(r.exit_code, 2) << r.err;
  const json out = json::parse(ReadText(dir.path() / "out.json"));
  EXPECT_EQ(out["runs"][0]["window"][0].get<double>(), -0.002);
  EXPECT_EQ(out["runs"][0]["signals"][0]["samples"].get<int>(), 21);
  // With a window of its own the rule is the same.
  j["identify"]["runs"][0]["window"] = {-0.002, 0.006};
  WriteText(dir.path() / "p.json", j.dump(1));
  EXPECT_NE(RunSting("identify p.json", dir.path()).exit_code, 2);
}

TEST(IdentifyCli, TraceOptionReplacesTheRunsFile) {
  ScratchDir dir;
  json j = SmallProblem();
  j["identify"]["runs"][0]["file"] = "not_yet_measured.csv";
  WriteText(dir.path() / "p.json", j.dump(1));
  std::filesystem::create_directory(dir.path() / "data");
  WriteText(dir.path() / "data" / "run7.csv", GoodTrace());
  const CliResult r = RunSting("identify p.json --trace data/run7.csv --json out.json", dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const json out = json::parse(ReadText(dir.path() / "out.json"));
  EXPECT_NE(out["runs"][0]["file"].get<std::string>().find("run7.csv"), std::string::npos);
  const CliResult two = RunSting("identify p.json --trace data/run7.csv --trace data/run7.csv", dir.path());
  EXPECT_EQ(two.exit_code, 2);
  EXPECT_NE(two.err.find("--trace"), std::string::npos) << two.err;
}

// An output the fit could not be written to is refused before the fit
// (exit 2, nothing written), not found after it; a trace is no output.
TEST(IdentifyCli, AnUnusableOutputIsRefusedBeforeTheFit) {
  ScratchDir dir;
  WriteText(dir.path() / "p.json", SmallProblem().dump(1));
  WriteText(dir.path() / "trace.csv", GoodTrace());
  // The fit itself runs (the same problem and options, outputs that work).
  const CliResult good = RunSting("identify p.json --starts 2 --json good.json", dir.path());
  ASSERT_NE(good.exit_code, 2) << good.err;
  const auto start = std::chrono::steady_clock::now();
  const CliResult r = RunSting("identify p.json --starts 2 --json out.json --out-problem nodir/x.json", dir.path());
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("error: --out-problem: nodir/x.json: cannot write: its folder 'nodir' does not exist"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.out, "");  // no table: nothing was fitted
  EXPECT_LT(seconds, 5.0);
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "out.json"));
  const std::string trace = ReadText(dir.path() / "trace.csv");
  for (const char* output : {"--json trace.csv", "--out-problem ./trace.csv", "--out-problem p.json"}) {
    const CliResult t = RunSting(std::string("identify p.json --starts 2 ") + output, dir.path());
    EXPECT_EQ(t.exit_code, 2) << output;
    EXPECT_NE(t.err.find("choose another output"), std::string::npos) << t.err;
  }
  EXPECT_EQ(ReadText(dir.path() / "trace.csv"), trace);
  EXPECT_EQ(ReadText(dir.path() / "p.json"), SmallProblem().dump(1));
  // A --trace file is an input as well.
  WriteText(dir.path() / "run2.csv", GoodTrace());
  const CliResult given = RunSting("identify p.json --starts 2 --trace run2.csv --json run2.csv", dir.path());
  EXPECT_EQ(given.exit_code, 2) << given.err;
  EXPECT_EQ(ReadText(dir.path() / "run2.csv"), GoodTrace());
}

// Ctrl-C: the starts stop, the best point so far is reported with its
// uncertainty and written, and the message says so.
TEST(IdentifyCli, InterruptKeepsTheBestFitSoFar) {
  ScratchDir dir;
  const auto start = std::chrono::steady_clock::now();
  CliResult r = RunSting("identify " + SourcePath("problems/tunnel_f_identify.json") +
                             " --starts 40 --threads 1 --json out.json 2> int_err.txt & pid=$!; "
                             "sleep 2; kill -INT $pid; wait $pid",
                         dir.path());
  r.err = ReadText(dir.path() / "int_err.txt");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("interrupted: the best fit so far is written"), std::string::npos) << r.err;
  EXPECT_LT(seconds, 15.0);
  const json j = json::parse(ReadText(dir.path() / "out.json"));
  EXPECT_EQ(j["fit"]["interrupted"], true);
  EXPECT_TRUE(j["parameters"]["fcof"]["value"].is_number());
  EXPECT_TRUE(j["damping_laws"].empty());
}


// The data count against the unknowns: a calibration point gives one
// measured value for each of its deflection and rotation. One point with
// both and one frequency are three values: enough for two parameters, not
// for three.
TEST(IdentifyCli, ACalibrationPointCountsEachOfItsMeasures) {
  json p = json::parse(ReadText(SourcePath("examples/guide/joint_stiffness.json")));
  p["identify"]["calibration"].erase(1);
  ScratchDir dir;
  WriteText(dir.path() / "two.json", p.dump());
  const CliResult two = RunSting("check two.json", dir.path());
  EXPECT_EQ(two.exit_code, 0) << two.err;
  p["identify"]["parameters"].push_back(
      {{"parameter", "joint_k_theta"}, {"joint", 1}, {"min", 1e7}, {"max", 1e9}});
  WriteText(dir.path() / "three.json", p.dump());
  const CliResult three = RunSting("check three.json", dir.path());
  EXPECT_EQ(three.exit_code, 2);
  EXPECT_NE(three.err.find("three.json: /identify/parameters: 3 parameters from 3 measured values: fewer data "
                           "than unknowns"),
            std::string::npos)
      << three.err;
  // Without the rotation the point is one value: two parameters from two.
  p["identify"]["parameters"].erase(2);
  p["identify"]["calibration"][0].erase("rotation");
  WriteText(dir.path() / "one.json", p.dump());
  const CliResult one = RunSting("check one.json", dir.path());
  EXPECT_EQ(one.exit_code, 2);
  EXPECT_NE(one.err.find("2 parameters from 2 measured values"), std::string::npos) << one.err;
}

}  // namespace
}  // namespace sting::test

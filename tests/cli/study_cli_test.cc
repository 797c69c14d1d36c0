// `sting study`: a 3 x 4 grid equals the single commands run on the same
// problems; shards merged equal the unsharded table; a killed study resumed
// has every case exactly once; a failing case is recorded and the others
// complete; bad study files are rejected before any case runs.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>

#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "cli_support.h"

namespace sting::test {
namespace {

using nlohmann::json;

// A CSV line split at commas, honouring double quotes.
std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') out.back() += '"', ++i;
      else if (c == '"') quoted = false;
      else out.back() += c;
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  return out;
}

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::string Cell(std::size_t row, const std::string& column) const {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == column) return rows.at(row).at(i);
    ADD_FAILURE() << "no column " << column;
    return "";
  }
};

Table ReadCsv(const std::filesystem::path& p) {
  std::istringstream in(ReadText(p));
  Table t;
  std::string line;
  std::getline(in, line);
  t.header = SplitCsv(line);
  while (std::getline(in, line)) t.rows.push_back(SplitCsv(line));
  return t;
}

std::vector<std::string> Lines(const std::filesystem::path& p) {
  std::istringstream in(ReadText(p));
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

TEST(StudyCli, GridOfTwelveEqualsTheSingleCommands) {
  ScratchDir dir;
  const json study = {
      {"base", SourcePath("problems/hirt_steel.json")},
      {"factors",
       {{{"pointer", "/masses/0/weight"}, {"values", {200, 400, 800}}},
        {{"pointer", "/sting/sections/0/r_start"}, {"range", {{"from", 1.9}, {"to", 2.5}, {"count", 4}}}}}},
      {"responses",
       {"static.tip.rotation_deg", "static.load_cases[1].tip.deflection", "static.rayleigh.frequency_hz",
        "modes.reference.frequencies_hz[0]", "modes.lumped.frequencies_hz[1]", "divergence.margin",
        "trim.theta_1_deg"}},
      {"modes", {{"count", 2}, {"tolerance", 1e-5}}}};
  WriteText(dir.path() / "grid.json", study.dump(1));
  const CliResult r = RunSting("study grid.json --out out --jobs 2", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Table t = ReadCsv(dir.path() / "out/results.csv");
  const std::vector<std::string> header = {"case", "/masses/0/weight", "/sting/sections/0/r_start",
                                           "static.tip.rotation_deg", "static.load_cases[1].tip.deflection",
                                           "static.rayleigh.frequency_hz", "modes.reference.frequencies_hz[0]",
                                           "modes.lumped.frequencies_hz[1]", "divergence.margin",
                                           "trim.theta_1_deg", "feasible", "status"};
  EXPECT_EQ(t.header, header);
  ASSERT_EQ(t.rows.size(), 12u);
  const json base = json::parse(ReadText(SourcePath("problems/hirt_steel.json")));
  const double weights[] = {200, 400, 800};
  for (std::size_t i = 0; i < 12; ++i) {
    SCOPED_TRACE("case " + std::to_string(i));
    // The case built here, independently of the study: the last factor
    // varies fastest.
    const double weight = weights[i / 4];
    const double r_start = 1.9 + 0.6 * static_cast<double>(i % 4) / 3.0;
    EXPECT_EQ(t.rows[i][0], std::to_string(i));
    EXPECT_DOUBLE_EQ(std::stod(t.Cell(i, "/masses/0/weight")), weight);
    EXPECT_NEAR(std::stod(t.Cell(i, "/sting/sections/0/r_start")), r_start, 1e-15);
    EXPECT_EQ(t.Cell(i, "status"), "ok");
    EXPECT_EQ(t.Cell(i, "feasible"), "true");
    json problem = base;
    problem["masses"][0]["weight"] = weight;
    problem["sting"]["sections"][0]["r_start"] = std::stod(t.Cell(i, "/sting/sections/0/r_start"));
    WriteText(dir.path() / "case.json", problem.dump());
    ASSERT_EQ(RunSting("static case.json --json static.json", dir.path()).exit_code, 0);
    ASSERT_EQ(RunSting("modes case.json --count 2 --tolerance 1e-5 --json modes.json", dir.path()).exit_code, 0);
    const int div = RunSting("divergence case.json --json divergence.json", dir.path()).exit_code;
    ASSERT_TRUE(div == 0 || div == 1);
    const int trim = RunSting("trim case.json --json trim.json", dir.path()).exit_code;
    ASSERT_TRUE(trim == 0 || trim == 1);
    const json s = json::parse(ReadText(dir.path() / "static.json"));
    const json m = json::parse(ReadText(dir.path() / "modes.json"));
    const json d = json::parse(ReadText(dir.path() / "divergence.json"));
    const json tr = json::parse(ReadText(dir.path() / "trim.json"));
    EXPECT_EQ(std::stod(t.Cell(i, "static.tip.rotation_deg")),
              s["load_cases"][0]["tip"]["rotation_deg"].get<double>());
    EXPECT_EQ(std::stod(t.Cell(i, "static.load_cases[1].tip.deflection")),
              s["load_cases"][1]["tip"]["deflection"].get<double>());
    EXPECT_EQ(std::stod(t.Cell(i, "static.rayleigh.frequency_hz")), s["rayleigh"]["frequency_hz"].get<double>());
    EXPECT_EQ(std::stod(t.Cell(i, "modes.reference.frequencies_hz[0]")),
              m["reference"]["frequencies_hz"][0].get<double>());
    EXPECT_EQ(std::stod(t.Cell(i, "modes.lumped.frequencies_hz[1]")), m["lumped"]["frequencies_hz"][1].get<double>());
    EXPECT_EQ(std::stod(t.Cell(i, "divergence.margin")), d["divergence"]["margin"].get<double>());
    EXPECT_EQ(std::stod(t.Cell(i, "trim.theta_1_deg")), tr["trim"]["theta_1_deg"].get<double>());
  }
  // --case-problem writes the problem a case ran.
  const CliResult one = RunSting("study grid.json --case-problem 7", dir.path());
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const json p7 = json::parse(one.out);
  EXPECT_EQ(p7["masses"][0]["weight"].get<double>(), 400.0);
  const json summary = json::parse(ReadText(dir.path() / "out/results.json"));
  EXPECT_EQ(summary["cases"].get<long>(), 12);
  EXPECT_EQ(summary["completed"].get<long>(), 12);
  // The heaviest model has the lowest frequency; the stiffest forward
  // frustum the smallest tip rotation.
  EXPECT_GE(summary["best"]["modes.reference.frequencies_hz[0]"]["min"]["case"].get<long>(), 8);
  EXPECT_EQ(summary["best"]["static.tip.rotation_deg"]["min"]["case"].get<long>() % 4, 3);
}

// An optimisation per case: the sizing study under three weight budgets
// gives what `sting optimize` gives for each (the study runs each case's
// candidates on one thread, the command on the problem's threads).
TEST(StudyCli, AnOptimizationPerCaseEqualsTheCommand) {
  ScratchDir dir;
  const json study = {{"base", SourcePath("problems/hirt_sizing.json")},
                      {"factors", {{{"pointer", "/optimize/constraints/max_weight"}, {"values", {800, 1000, 1200}}}}},
                      {"responses", {"optimize.objective", "optimize.responses.mass", "optimize.feasible",
                                     "optimize.materials[0]", "optimize.responses.tip_rotation"}}};
  WriteText(dir.path() / "o.json", study.dump());
  const CliResult r = RunSting("study o.json --out out --quiet", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Table t = ReadCsv(dir.path() / "out/results.csv");
  ASSERT_EQ(t.rows.size(), 3u);
  json base = json::parse(ReadText(SourcePath("problems/hirt_sizing.json")));
  for (std::size_t i = 0; i < 3; ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(t.Cell(i, "status"), "ok");
    base["optimize"]["constraints"]["max_weight"] = std::stod(t.Cell(i, "/optimize/constraints/max_weight"));
    WriteText(dir.path() / "case.json", base.dump());
    const CliResult one = RunSting("optimize case.json --json opt.json", dir.path());
    ASSERT_TRUE(one.exit_code == 0 || one.exit_code == 1) << one.err;
    const json o = json::parse(ReadText(dir.path() / "opt.json"));
    EXPECT_EQ(std::stod(t.Cell(i, "optimize.objective")), o["objective"].get<double>());
    EXPECT_EQ(std::stod(t.Cell(i, "optimize.responses.mass")), o["responses"]["mass"].get<double>());
    EXPECT_EQ(t.Cell(i, "optimize.feasible"), o["feasible"].get<bool>() ? "true" : "false");
    EXPECT_EQ(t.Cell(i, "optimize.materials[0]"), o["materials"][0].get<std::string>());
  }
  // A looser weight budget never gives a worse tip rotation.
  EXPECT_LE(std::stod(t.Cell(2, "optimize.responses.tip_rotation")),
            std::stod(t.Cell(0, "optimize.responses.tip_rotation")) * (1 + 1e-9));
}

json SmallStudy(int weights) {
  return {{"base", SourcePath("problems/hirt_steel.json")},
          {"factors",
           {{{"pointer", "/masses/0/weight"}, {"range", {{"from", 100}, {"to", 1000}, {"count", weights}}}, {"unit", "lbf"}},
            {{"pointer", "/sting/sections/0/material"}, {"values", {"steel", "carbide"}}}}},
          {"responses", {"static.tip.rotation_deg", "modes.lumped.frequencies_hz[0]"}},
          {"constraints", {{{"response", "static.tip.rotation_deg"}, {"max", 5.0}}}},
          {"modes", {{"count", 1}, {"tolerance", 1e-4}}}};
}

TEST(StudyCli, ShardsMergedEqualTheUnshardedTable) {
  ScratchDir dir;
  WriteText(dir.path() / "s.json", SmallStudy(7).dump());
  ASSERT_EQ(RunSting("study s.json --out all --jobs 1 --quiet", dir.path()).exit_code, 0);
  std::set<long> seen;
  for (int k = 1; k <= 3; ++k) {
    const CliResult r = RunSting(fmt::format("study s.json --out shard{} --shard {}/3 --quiet", k, k), dir.path());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    for (const auto& line : Lines(dir.path() / fmt::format("shard{}/cases.jsonl", k))) {
      const long c = json::parse(line)["case"].get<long>();
      EXPECT_EQ(c % 3, k - 1);
      EXPECT_TRUE(seen.insert(c).second) << "case " << c << " in two shards";
    }
  }
  EXPECT_EQ(seen.size(), 14u);
  const CliResult m = RunSting("study s.json --merge shard1 shard2 shard3 --out merged --quiet", dir.path());
  ASSERT_EQ(m.exit_code, 0) << m.err;
  const std::string all = ReadText(dir.path() / "all/results.csv");
  EXPECT_EQ(ReadText(dir.path() / "merged/results.csv"), all);
  EXPECT_EQ(Lines(dir.path() / "all/results.csv").size(), 15u);
  // A merge missing a shard says so and exits 1, with what it has.
  const CliResult part = RunSting("study s.json --merge shard1 shard3 --out part --quiet", dir.path());
  EXPECT_EQ(part.exit_code, 1);
  EXPECT_NE(part.err.find("5 of 14 cases are in none"), std::string::npos) << part.err;
  // A shard of another study is refused.
  WriteText(dir.path() / "other.json", SmallStudy(6).dump());
  const CliResult other = RunSting("study other.json --merge shard1 --out x --quiet", dir.path());
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_NE(other.err.find("different study"), std::string::npos) << other.err;
}

// Starts `sting <args>` in `dir` without waiting for it (stdout to out.txt,
// stderr to err.txt) and gives its process id.
pid_t StartSting(const std::string& args, const std::filesystem::path& dir) {
  const std::string command = "cd '" + dir.string() + "' && ('" STING_BINARY "' " + args +
                              " > out.txt 2> err.txt & echo $! > pid)";
  EXPECT_EQ(std::system(command.c_str()), 0);
  return std::stoi(ReadText(dir / "pid"));
}

// Waits up to `seconds` for `file` to hold at least `lines` lines.
void WaitForLines(const std::filesystem::path& file, std::size_t lines, double seconds) {
  for (double t = 0; t < seconds; t += 0.025) {
    if (std::filesystem::exists(file) && Lines(file).size() >= lines) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
  }
}

// Waits up to `seconds` for the process to end.
void WaitForExit(pid_t pid, double seconds) {
  for (double t = 0; t < seconds && ::kill(pid, 0) == 0; t += 0.025)
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
}

// Every case of the study exactly once in cases.jsonl, and the table equal
// to an uninterrupted run's.
void ExpectExactlyOnce(const std::filesystem::path& dir, std::size_t cases) {
  std::map<long, int> count;
  for (const auto& line : Lines(dir / "cases.jsonl")) ++count[json::parse(line)["case"].get<long>()];
  EXPECT_EQ(count.size(), cases);
  for (const auto& [c, n] : count) EXPECT_EQ(n, 1) << "case " << c;
}

TEST(StudyCli, KilledStudyResumesWithEveryCaseOnce) {
  ScratchDir dir;
  // Enough cases that the kill lands part-way.
  json study = SmallStudy(400);
  study["modes"] = {{"count", 6}, {"tolerance", 1e-6}};
  study["responses"] = {"static.tip.rotation_deg", "modes.reference.frequencies_hz[0]"};
  WriteText(dir.path() / "s.json", study.dump());
  ASSERT_EQ(RunSting("study s.json --out ref --jobs 2 --quiet", dir.path()).exit_code, 0);
  const pid_t pid = StartSting("study s.json --out run --jobs 2 --quiet", dir.path());
  // Wait for some cases, then kill without warning.
  WaitForLines(dir.path() / "run/cases.jsonl", 20, 5.0);
  ASSERT_EQ(::kill(pid, SIGKILL), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const std::size_t before = Lines(dir.path() / "run/cases.jsonl").size();
  EXPECT_GE(before, 20u);
  EXPECT_LT(before, 800u) << "the study finished before the kill";
  // Without --resume the folder is refused, untouched.
  const CliResult again = RunSting("study s.json --out run --quiet", dir.path());
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_NE(again.err.find("--resume"), std::string::npos);
  EXPECT_EQ(Lines(dir.path() / "run/cases.jsonl").size(), before);
  // A cut-short last line (a kill inside a write) is run again.
  {
    std::ofstream(dir.path() / "run/cases.jsonl", std::ios::app) << "{\"case\": 7, \"facto";
  }
  const CliResult resumed = RunSting("study s.json --out run --resume --quiet", dir.path());
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  ExpectExactlyOnce(dir.path() / "run", 800);
  EXPECT_EQ(ReadText(dir.path() / "run/results.csv"), ReadText(dir.path() / "ref/results.csv"));
  // Resuming a finished study runs nothing and changes nothing.
  const CliResult idle = RunSting("study s.json --out run --resume --quiet", dir.path());
  ASSERT_EQ(idle.exit_code, 0);
  ExpectExactlyOnce(dir.path() / "run", 800);
}

TEST(StudyCli, CtrlCKeepsTheFinishedCases) {
  ScratchDir dir;
  json study = SmallStudy(400);
  study["modes"] = {{"count", 6}, {"tolerance", 1e-6}};
  study["responses"] = {"modes.reference.frequencies_hz[0]"};
  study.erase("constraints");
  WriteText(dir.path() / "s.json", study.dump());
  // With the progress line (a line in a log: stderr is a file here).
  const pid_t pid = StartSting("study s.json --out run --jobs 1 --progress", dir.path());
  WaitForLines(dir.path() / "run/cases.jsonl", 5, 5.0);
  ASSERT_EQ(::kill(pid, SIGINT), 0);
  WaitForExit(pid, 10.0);
  const std::string err = ReadText(dir.path() / "err.txt");
  EXPECT_NE(err.find("interrupted:"), std::string::npos) << err;
  // Its last progress line tells the run as interrupted, not as finished
  // with no time left.
  std::istringstream lines(err);
  std::string progress;
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("study [", 0) == 0) progress = line;
  EXPECT_NE(progress.find("cases"), std::string::npos) << err;
  EXPECT_EQ(progress.size() - progress.rfind("  interrupted"), std::string("  interrupted").size()) << progress;
  EXPECT_EQ(progress.find("left"), std::string::npos) << progress;
  // The table of what finished is written.
  const Table t = ReadCsv(dir.path() / "run/results.csv");
  EXPECT_EQ(t.rows.size(), Lines(dir.path() / "run/cases.jsonl").size());
  EXPECT_LT(t.rows.size(), 800u);
  ASSERT_EQ(RunSting("study s.json --out run --resume --quiet", dir.path()).exit_code, 0);
  ExpectExactlyOnce(dir.path() / "run", 800);
}

TEST(StudyCli, FailingCasesAreRecordedAndTheOthersComplete) {
  ScratchDir dir;
  // A hole as large as the forward radius (1.9 in) is a bad combination;
  // q = 40 psi is beyond the steel sting's divergence (21.6 psi), so its
  // transient diverges.
  const json study = {
      {"base", SourcePath("problems/hirt_steel.json")},
      {"set", {{"/simulation/t_end", 0.4}, {"/simulation/window", {0.3, 0.4}}}},
      {"factors",
       {{{"pointer", "/sting/sections/0/r_hole"}, {"values", {0.5, 1.9}}},
        {{"pointer", "/aerodynamics/flow/q/values/6"}, {"with", {"/aerodynamics/flow/q/values/7"}}, {"values", {20, 40}}}}},
      {"responses", {"static.tip.rotation_deg", "simulate.theta_1.peak"}}};
  WriteText(dir.path() / "f.json", study.dump());
  const CliResult r = RunSting("study f.json --out out", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("3 case(s) failed"), std::string::npos) << r.err;
  // Warned before running: the level refused alone in the base.
  EXPECT_NE(r.err.find("warning: f.json: /factors/0/values/1: 1.9 set alone"), std::string::npos) << r.err;
  const Table t = ReadCsv(dir.path() / "out/results.csv");
  ASSERT_EQ(t.rows.size(), 4u);
  EXPECT_EQ(t.Cell(0, "status"), "ok");
  EXPECT_FALSE(t.Cell(0, "simulate.theta_1.peak").empty());
  const std::string diverged = t.Cell(1, "status");
  EXPECT_EQ(diverged.rfind("failed: simulate: ", 0), 0u) << diverged;
  EXPECT_NE(diverged.find("would have broken"), std::string::npos) << diverged;
  // The static response of the diverging case is still there.
  EXPECT_FALSE(t.Cell(1, "static.tip.rotation_deg").empty());
  for (std::size_t i : {2u, 3u}) {
    EXPECT_EQ(t.Cell(i, "status").rfind("failed: bad input (factor /sting/sections/0/r_hole = 1.9): ", 0), 0u)
        << t.Cell(i, "status");
    EXPECT_NE(t.Cell(i, "status").find("hirt_steel.json: /sting/sections/0/r_hole: "), std::string::npos);
    EXPECT_TRUE(t.Cell(i, "static.tip.rotation_deg").empty());
    EXPECT_EQ(t.Cell(i, "feasible"), "false");
  }
  const json summary = json::parse(ReadText(dir.path() / "out/results.json"));
  EXPECT_EQ(summary["failed"].get<long>(), 3);
  EXPECT_EQ(summary["failed_cases"].size(), 3u);
}

TEST(StudyCli, BadStudyFilesAreRejectedBeforeAnyCaseRuns) {
  const json good = SmallStudy(3);
  struct Bad {
    std::string name;
    std::function<void(json&)> edit;
    std::string pointer;  // named in the message
    std::string words;
  };
  const std::vector<Bad> table = {
      {"missing pointer", [](json& s) { s["factors"][0]["pointer"] = "/masses/3/weight"; }, "/factors/0/pointer", "does not exist"},
      {"missing key", [](json& s) { s["factors"][1]["pointer"] = "/sting/sections/0/materiel"; }, "/factors/1/pointer", "does not exist"},
      {"not a pointer", [](json& s) { s["factors"][0]["pointer"] = "masses/0/weight"; }, "/factors/0/pointer", "start with '/'"},
      {"empty range", [](json& s) { s["factors"][0]["range"]["count"] = 0; }, "/factors/0/range/count", "empty range"},
      {"from = to", [](json& s) { s["factors"][0]["range"]["to"] = 100; }, "/factors/0/range", "empty range"},
      {"empty values", [](json& s) { s["factors"][1]["values"] = json::array(); }, "/factors/1/values", "empty"},
      {"twice", [](json& s) { s["factors"][1]["values"] = {"steel", "steel"}; }, "/factors/1/values/1", "twice"},
      {"log from 0", [](json& s) { s["factors"][0]["log_range"] = s["factors"][0]["range"]; s["factors"][0].erase("range"); s["factors"][0]["log_range"]["from"] = 0; }, "/factors/0/log_range/from", "from > 0"},
      {"unknown response", [](json& s) { s["responses"][0] = "static.tipp.rotation_deg"; }, "/responses/0", "not a result of static"},
      {"unknown analysis", [](json& s) { s["responses"][1] = "statics.tip"; }, "/responses/1", "unknown analysis"},
      {"bad index", [](json& s) { s["responses"][1] = "modes.lumped.frequencies_hz[x]"; }, "/responses/1", "index"},
      {"constraint on no response", [](json& s) { s["constraints"][0]["response"] = "divergence.margin"; }, "/constraints/0/response", "not one of"},
      {"constraint without limit", [](json& s) { s["constraints"][0].erase("max"); }, "/constraints/0", "'min', 'max'"},
      {"pareto of one", [](json& s) { s["pareto"] = {{{"response", "static.tip.rotation_deg"}, {"goal", "min"}}}; }, "/pareto", "two or three"},
      {"unknown design", [](json& s) { s["design"] = "factorial"; }, "/design", "unknown design"},
      {"list of wrong length", [](json& s) { s["design"] = {{"type", "list"}, {"cases", {{100}}}}; s["factors"][0].erase("range"); s["factors"][0].erase("unit"); s["factors"][1].erase("values"); }, "/design/cases/0", "1 values for 2 factors"},
      {"unknown key", [](json& s) { s["factor"] = 1; }, "/factor", "unknown key"},
      {"two factors on one value", [](json& s) { s["factors"][1]["pointer"] = "/masses/0/weight"; }, "/factors/1/pointer", "set by another"},
      {"nested pointers", [](json& s) { s["factors"][1]["pointer"] = "/masses/0"; s["factors"][1]["values"] = {1, 2}; }, "/factors/1/pointer", "nested"},
      {"bad base", [](json& s) { s["base"] = "no_such_problem.json"; }, "", "no_such_problem.json"},
      {"invalid base", [](json& s) { s["set"] = {{"/masses/0/weight", -1}}; }, "/set/~1masses~10~1weight", "positive"},
      {"huge grid", [](json& s) { s["factors"][0]["range"]["count"] = 1000000; s["factors"][1]["values"] = {"steel", "carbide", "aluminum"}; }, "/factors/1/values", "limit"},
      {"misspelt deep key", [](json& s) { s["responses"][0] = "static.tip.rotation_degg"; s.erase("constraints"); }, "/responses/0", "has no 'rotation_degg'"},
      {"an array", [](json& s) { s["responses"][1] = "modes.lumped.frequencies_hz"; }, "/responses/1", "an array, not a single value"},
      {"an object", [](json& s) { s["responses"][0] = "static.rayleigh"; s.erase("constraints"); }, "/responses/0", "not a single value"},
      {"analysis the base lacks", [](json& s) { s["base"] = SourcePath("problems/uniform_steel.json"); s["factors"][0]["pointer"] = "/load_cases/0/forces/0/fz"; s["factors"][0].erase("unit"); s["responses"][1] = "divergence.margin"; }, "/responses/1", "aerodynamics"},
      {"bad unit", [](json& s) { s["factors"][0]["unit"] = "furlong"; }, "/factors/0/unit", "furlong"},
      {"count 1 from != to", [](json& s) { s["factors"][0]["range"]["count"] = 1; }, "/factors/0/range", "count 1"},
      {"huge index", [](json& s) { s["factors"][0]["pointer"] = "/masses/99999999999999999999999/weight"; }, "/factors/0/pointer", "does not exist"},
      {"set makes the base invalid", [](json& s) { s["set"] = {{"/sting/sections/0/r_hole", 5.0}}; }, "/set/~1sting~1sections~10~1r_hole", "r_hole"},
  };
  // The structural faults, which the study file's JSON Schema rejects too
  // (docs/schema/study.schema.json, validated by python3-jsonschema); it
  // accepts the others, which only the reader sees.
  const std::set<std::string> structural = {"not a pointer", "empty range", "empty values", "unknown analysis",
                                            "constraint without limit", "pareto of one", "unknown design",
                                            "unknown key"};
  ScratchDir schema_dir;
  std::string rejected, accepted = " good.json";
  WriteText(schema_dir.path() / "good.json", good.dump());
  for (const Bad& bad : table) {
    SCOPED_TRACE(bad.name);
    ScratchDir dir;
    json s = good;
    bad.edit(s);
    WriteText(dir.path() / "bad.json", s.dump());
    const std::string file = "bad" + std::to_string(&bad - table.data()) + ".json";
    WriteText(schema_dir.path() / file, s.dump());
    (structural.count(bad.name) ? rejected : accepted) += " " + file;
    const CliResult r = RunSting("study bad.json --out out", dir.path());
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(bad.words), std::string::npos) << r.err;
    if (!bad.pointer.empty()) {
      EXPECT_NE(r.err.find(": " + bad.pointer + ":"), std::string::npos) << r.err;
    }
    EXPECT_FALSE(std::filesystem::exists(dir.path() / "out")) << "an output folder was made";
  }
  const std::string check = std::string("'" STING_SCHEMA_PYTHON "' '") + SourcePath("tests/tools/check_schema.py") +
                            "' ";
  const std::string schema = "'" + SourcePath("docs/schema/study.schema.json") + "'";
  const CliResult invalid = RunCommand(check + "invalid " + schema + rejected, schema_dir.path());
  EXPECT_EQ(invalid.exit_code, 0) << invalid.out << invalid.err;
  EXPECT_NE(invalid.out.find(std::to_string(structural.size()) + " files, 0 disagree"), std::string::npos)
      << invalid.out;
  const CliResult valid = RunCommand(check + "valid " + schema + accepted, schema_dir.path());
  EXPECT_EQ(valid.exit_code, 0) << valid.out << valid.err;
  EXPECT_NE(valid.out.find(std::to_string(table.size() - structural.size() + 1) + " files, 0 disagree"),
            std::string::npos)
      << valid.out;
  ScratchDir dir;
  WriteText(dir.path() / "trunc.json", good.dump().substr(0, 60));
  const CliResult r = RunSting("study trunc.json --out out", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("trunc.json"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "out"));
  // An index past the base's results is not refused (a factor may make it
  // exist: more lumps, more modes): a note, and the cases say what is
  // missing.
  {
    json s = good;
    s["responses"][1] = "modes.lumped.frequencies_hz[3]";
    WriteText(dir.path() / "index.json", s.dump());
    const CliResult ri = RunSting("study index.json --out index --quiet", dir.path());
    EXPECT_EQ(ri.exit_code, 0) << ri.err;
    EXPECT_NE(ri.err.find("note: response 'modes.lumped.frequencies_hz[3]': modes.lumped.frequencies_hz has no "
                          "element [3] (it has 1) in the base problem's results: checked case by case"),
              std::string::npos)
        << ri.err;
    const Table t = ReadCsv(dir.path() / "index/results.csv");
    ASSERT_EQ(t.rows.size(), 6u);
    EXPECT_NE(t.Cell(0, "status").find("has no element [3]"), std::string::npos);
  }
  // An inline base's errors are named under /base of the study file.
  {
    json s = good;
    s["base"] = json::parse(ReadText(SourcePath("problems/hirt_steel.json")));
    s["base"]["sting"]["sections"][0]["r_hole"] = 3.0;
    WriteText(dir.path() / "inline.json", s.dump());
    const CliResult rb = RunSting("study inline.json --out inline", dir.path());
    EXPECT_EQ(rb.exit_code, 2);
    EXPECT_NE(rb.err.find("inline.json: /base/sting/sections/0/r_hole: "), std::string::npos) << rb.err;
    EXPECT_FALSE(std::filesystem::exists(dir.path() / "inline"));
  }
  // A `set` that makes another value invalid is named at /set.
  {
    json s = good;
    s["set"] = {{"/sting/sections/0/r_start", 0.4}};
    WriteText(dir.path() / "set.json", s.dump());
    const CliResult rs = RunSting("study set.json --out set", dir.path());
    EXPECT_EQ(rs.exit_code, 2);
    EXPECT_NE(rs.err.find("set.json: /set: the values set make the base problem invalid: /sting/sections/0/r_hole"),
              std::string::npos)
        << rs.err;
  }
  // A second run into a folder in use is refused, the first unharmed.
  {
    json s = good;
    s["factors"][0]["range"]["count"] = 100;
    s["modes"] = {{"count", 6}, {"tolerance", 1e-6}};
    s["responses"] = {"modes.reference.frequencies_hz[0]"};
    s.erase("constraints");
    WriteText(dir.path() / "busy.json", s.dump());
    const pid_t pid = StartSting("study busy.json --out busy --jobs 1 --quiet", dir.path());
    WaitForLines(dir.path() / "busy/cases.jsonl", 0, 5.0);
    const CliResult second = RunSting("study busy.json --out busy --resume --quiet", dir.path());
    EXPECT_EQ(second.exit_code, 2);
    EXPECT_NE(second.err.find("another `sting study` is running into this folder"), std::string::npos) << second.err;
    WaitForExit(pid, 60.0);
    ExpectExactlyOnce(dir.path() / "busy", 200);
  }
  WriteText(dir.path() / "good.json", good.dump());
  for (const char* option : {"--shard 0/3", "--shard 4/3", "--shard 1-3", "--merge a --resume"}) {
    const CliResult o = RunSting(std::string("study good.json --out out ") + option, dir.path());
    EXPECT_EQ(o.exit_code, 2) << option;
    EXPECT_FALSE(std::filesystem::exists(dir.path() / "out")) << option;
  }
}

// The case problem written into another folder keeps its relative paths
// (material library, a q(t) trace) working from there: the command run on
// it equals the same command on the case built here by hand beside the base.
TEST(StudyCli, ACaseProblemWrittenElsewhereRunsFromThere) {
  ScratchDir dir;
  namespace fs = std::filesystem;
  fs::create_directories(dir.path() / "base/lib");
  fs::create_directories(dir.path() / "elsewhere");
  WriteText(dir.path() / "base/lib/mats.json", ReadText(SourcePath("materials/standard.json")));
  WriteText(dir.path() / "base/q.csv", "t,q\n0,0\n0.1,4\n0.2,14\n0.3,20\n1.0,20\n");
  json base = json::parse(ReadText(SourcePath("problems/hirt_steel.json")));
  base["materials"] = {{"library", "lib/mats.json"}};
  base["aerodynamics"]["flow"]["q"] = {{"type", "csv"}, {"file", "q.csv"}};
  WriteText(dir.path() / "base/problem.json", base.dump(1));
  const json study = {{"base", "problem.json"},
                      {"factors", {{{"pointer", "/masses/0/weight"}, {"values", {200, 500}}}}},
                      {"responses", {"static.tip.rotation_deg"}}};
  WriteText(dir.path() / "base/s.json", study.dump(1));
  json hand = base;
  hand["masses"][0]["weight"] = 500;
  WriteText(dir.path() / "base/hand.json", hand.dump(1));
  ASSERT_EQ(RunSting("trim hand.json --json ../hand_trim.json", dir.path() / "base").exit_code, 0);
  const json expected = json::parse(ReadText(dir.path() / "hand_trim.json"));

  const CliResult w = RunSting("study base/s.json --case-problem 1 --out elsewhere/case.json", dir.path());
  ASSERT_EQ(w.exit_code, 0) << w.err;
  const json written = json::parse(ReadText(dir.path() / "elsewhere/case.json"));
  EXPECT_EQ(written["materials"]["library"], "../base/lib/mats.json");
  EXPECT_EQ(written["aerodynamics"]["flow"]["q"]["file"], "../base/q.csv");
  const CliResult r = RunSting("trim case.json --json trim.json", dir.path() / "elsewhere");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json got = json::parse(ReadText(dir.path() / "elsewhere/trim.json"));
  EXPECT_EQ(got["trim"]["theta_1_deg"], expected["trim"]["theta_1_deg"]);
  EXPECT_EQ(got["trim"]["q"], expected["trim"]["q"]);
  // To standard output: the paths from the working folder.
  const CliResult out = RunSting("study base/s.json --case-problem 1", dir.path());
  ASSERT_EQ(out.exit_code, 0) << out.err;
  EXPECT_EQ(json::parse(out.out)["aerodynamics"]["flow"]["q"]["file"], "base/q.csv");
  WriteText(dir.path() / "from_stdout.json", out.out);
  EXPECT_EQ(RunSting("trim from_stdout.json", dir.path()).exit_code, 0);
  // Written over an input, it is refused and the input kept.
  for (const char* target : {"base/s.json", "base/problem.json", "base/q.csv", "base/lib/mats.json"}) {
    const std::string before = ReadText(dir.path() / target);
    const CliResult over = RunSting(std::string("study base/s.json --case-problem 1 --out ") + target, dir.path());
    EXPECT_EQ(over.exit_code, 2) << target;
    EXPECT_NE(over.err.find("error: --out: "), std::string::npos) << over.err;
    EXPECT_EQ(ReadText(dir.path() / target), before) << target;
  }
}

// A merge writes into a new or empty folder or one of this study's, never
// over another study's results; the merged folder is a study folder itself.
TEST(StudyCli, MergeRefusesAFolderOfAnotherStudy) {
  ScratchDir dir;
  WriteText(dir.path() / "s.json", SmallStudy(3).dump());
  WriteText(dir.path() / "other.json", SmallStudy(2).dump());
  for (int k = 1; k <= 2; ++k)
    ASSERT_EQ(RunSting(fmt::format("study s.json --out shard{} --shard {}/2 --quiet", k, k), dir.path()).exit_code, 0);
  ASSERT_EQ(RunSting("study other.json --out theirs --quiet", dir.path()).exit_code, 0);
  const std::string theirs = ReadText(dir.path() / "theirs/results.csv");
  const CliResult refused = RunSting("study s.json --merge shard1 shard2 --out theirs --quiet", dir.path());
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("holds the results of a different study"), std::string::npos) << refused.err;
  EXPECT_EQ(ReadText(dir.path() / "theirs/results.csv"), theirs);
  // A folder with files but no study.json is no study's folder.
  std::filesystem::create_directory(dir.path() / "notes");
  WriteText(dir.path() / "notes/results.csv", "mine\n");
  const CliResult notes = RunSting("study s.json --merge shard1 shard2 --out notes --quiet", dir.path());
  EXPECT_EQ(notes.exit_code, 2);
  EXPECT_NE(notes.err.find("no study.json"), std::string::npos) << notes.err;
  EXPECT_EQ(ReadText(dir.path() / "notes/results.csv"), "mine\n");
  // An empty folder, then the same folder again, then one of the shards.
  std::filesystem::create_directory(dir.path() / "empty");
  ASSERT_EQ(RunSting("study s.json --merge shard1 shard2 --out empty --quiet", dir.path()).exit_code, 0);
  const std::string merged = ReadText(dir.path() / "empty/results.csv");
  EXPECT_EQ(Lines(dir.path() / "empty/results.csv").size(), 7u);
  EXPECT_EQ(Lines(dir.path() / "empty/cases.jsonl").size(), 6u);
  ASSERT_EQ(RunSting("study s.json --merge shard1 shard2 --out empty --quiet", dir.path()).exit_code, 0);
  EXPECT_EQ(ReadText(dir.path() / "empty/results.csv"), merged);
  ASSERT_EQ(RunSting("study s.json --merge empty --out again --quiet", dir.path()).exit_code, 0);
  EXPECT_EQ(ReadText(dir.path() / "again/results.csv"), merged);
  // Resumed, the merged folder has nothing left to run.
  ASSERT_EQ(RunSting("study s.json --out again --resume --quiet", dir.path()).exit_code, 0);
  EXPECT_EQ(Lines(dir.path() / "again/cases.jsonl").size(), 6u);
  EXPECT_EQ(ReadText(dir.path() / "again/results.csv"), merged);
  ASSERT_EQ(RunSting("study s.json --merge shard1 shard2 --out shard1 --quiet", dir.path()).exit_code, 0);
  EXPECT_EQ(ReadText(dir.path() / "shard1/results.csv"), merged);
  // A run's folder: one that is a file is refused before any case; missing
  // parents are made.
  WriteText(dir.path() / "a_file", "x");
  EXPECT_EQ(RunSting("study s.json --out a_file --quiet", dir.path()).exit_code, 2);
  EXPECT_EQ(RunSting("study s.json --out a_file/run --quiet", dir.path()).exit_code, 2);
  EXPECT_EQ(RunSting("study s.json --out deep/er/run --quiet", dir.path()).exit_code, 0);
  EXPECT_EQ(ReadText(dir.path() / "deep/er/run/results.csv"), merged);
}

// A case that fails on an error the analysis raises, away from any factor's
// pointer (a list of one damping value per lump that the factor's lumping no
// longer fits), names the factors whose values differ from the base's.
TEST(StudyCli, AnAnalysisErrorNamesTheFactor) {
  ScratchDir dir;
  json base = json::parse(ReadText(SourcePath("problems/hirt_steel.json")));
  ASSERT_EQ(base["lumping"], json({{"segments", 14}}));  // 15 lumps
  base["simulation"]["t_end"] = 0.3;
  base["simulation"]["window"] = {0.2, 0.3};
  base["simulation"]["damping"] = {{"fcof", std::vector<double>(15, 0.03)}};
  WriteText(dir.path() / "base.json", base.dump(1));
  const json study = {{"base", "base.json"},
                      {"factors",
                       {{{"pointer", "/lumping/segments"}, {"values", {14, 10}}},
                        {{"pointer", "/masses/0/weight"}, {"values", {400, 500}}}}},
                      {"responses", {"simulate.theta_1.peak"}}};
  ASSERT_EQ(base["masses"][0]["weight"], 400);
  WriteText(dir.path() / "s.json", study.dump(1));
  const CliResult r = RunSting("study s.json --out out --quiet", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Table t = ReadCsv(dir.path() / "out/results.csv");
  ASSERT_EQ(t.rows.size(), 4u);
  EXPECT_EQ(t.Cell(0, "status"), "ok");
  EXPECT_EQ(t.Cell(1, "status"), "ok");
  EXPECT_EQ(t.Cell(2, "status").rfind("failed: bad input (factor /lumping/segments = 10): ", 0), 0u) << t.Cell(2, "status");
  EXPECT_EQ(t.Cell(3, "status").rfind("failed: bad input (factors /lumping/segments = 10, /masses/0/weight = 500): ", 0),
            0u)
      << t.Cell(3, "status");
  for (std::size_t i : {2u, 3u})
    EXPECT_NE(t.Cell(i, "status").find("/simulation/damping/fcof: 15 values for 11 lumps"), std::string::npos)
        << t.Cell(i, "status");
}

TEST(StudyCli, ShippedExamplesRun) {
  ScratchDir dir;
  const CliResult r = RunSting("study " + SourcePath("examples/fig4_materials.study.json") + " --out fig4 --plot", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Table t = ReadCsv(dir.path() / "fig4/results.csv");
  ASSERT_EQ(t.rows.size(), 40u);
  // Every row is ok; the frequency falls with model weight for each
  // material, and at each weight the all-carbide sting (3x the modulus) is
  // the stiffest and the all-steel one the most flexible (Fig. 4).
  const std::string f = "modes.reference.frequencies_hz[0]";
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    EXPECT_EQ(t.Cell(i, "status"), "ok") << i;
    if (i % 10 != 0) {
      EXPECT_LT(std::stod(t.Cell(i, f)), std::stod(t.Cell(i - 1, f))) << i;
    }
  }
  for (std::size_t w = 0; w < 10; ++w) {
    const double steel = std::stod(t.Cell(w, f)), carbide = std::stod(t.Cell(30 + w, f));
    EXPECT_GT(carbide, std::stod(t.Cell(10 + w, f)));
    EXPECT_GT(carbide, std::stod(t.Cell(20 + w, f)));
    EXPECT_LT(steel, std::stod(t.Cell(10 + w, f)));
    EXPECT_EQ(std::stod(t.Cell(w, "static.tip.rotation_deg")), std::stod(t.Cell(0, "static.tip.rotation_deg")));
  }
  // Table 2's direction: with a light model the carbide-forward sting
  // (rows 20 to 29) vibrates slower than the steel one, its heavy nose
  // holding the kinetic energy; a heavy model makes stiffness win.
  EXPECT_LT(std::stod(t.Cell(20, f)), std::stod(t.Cell(0, f)));
  EXPECT_GT(std::stod(t.Cell(29, f)), std::stod(t.Cell(9, f)));
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "fig4/plots/pareto.csv"));
}

}  // namespace
// --jobs 0 takes the CPUs the process may use (its affinity mask), not the
// machine's: under taskset -c 0 (or a Slurm allocation of one CPU) one case
// runs at a time. results.json says how many ran at once.
TEST(StudyCli, JobsZeroFollowsTheAffinityMask) {
  ScratchDir dir;
  WriteText(dir.path() / "s.json", SmallStudy(3).dump());
  ASSERT_EQ(RunCommand("taskset -c 0 '" STING_BINARY "' study s.json --out one --jobs 0 --quiet", dir.path()).exit_code, 0);
  EXPECT_EQ(json::parse(ReadText(dir.path() / "one/results.json"))["jobs"], 1);
  ASSERT_EQ(RunSting("study s.json --out two --jobs 2 --quiet", dir.path()).exit_code, 0);
  EXPECT_EQ(json::parse(ReadText(dir.path() / "two/results.json"))["jobs"], 2);
  // An old spelling beside its replacement is a usage error.
  EXPECT_EQ(RunSting("study s.json --out four --jobs 1 --threads 2 --quiet", dir.path()).exit_code, 2);
  // The old spelling --threads still works, with a warning.
  const CliResult old = RunSting("study s.json --out three --threads 1 --quiet", dir.path());
  ASSERT_EQ(old.exit_code, 0) << old.err;
  EXPECT_NE(old.err.find("warning: --threads is deprecated"), std::string::npos) << old.err;
  EXPECT_EQ(json::parse(ReadText(dir.path() / "three/results.json"))["jobs"], 1);
}

// --force runs anew into a folder of earlier results (this study's or
// another's), and refuses a folder that holds anything a study does not
// write, removing nothing.
TEST(StudyCli, ForceReRunsIntoAStudyFolderOnly) {
  ScratchDir dir;
  WriteText(dir.path() / "s.json", SmallStudy(2).dump());
  ASSERT_EQ(RunSting("study s.json --out run --quiet --plot run/plots", dir.path()).exit_code, 0);
  const std::string first = ReadText(dir.path() / "run/results.csv");
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "run/plots"));
  // Without --force the folder is refused; with it, the same table again.
  EXPECT_EQ(RunSting("study s.json --out run --quiet", dir.path()).exit_code, 2);
  const CliResult again = RunSting("study s.json --out run --quiet --force", dir.path());
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(ReadText(dir.path() / "run/results.csv"), first);
  EXPECT_EQ(Lines(dir.path() / "run/cases.jsonl").size(), 4u);
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "run/plots"));  // not asked for this time
  // Another study's folder is run into too.
  json other = SmallStudy(3);
  WriteText(dir.path() / "other.json", other.dump());
  ASSERT_EQ(RunSting("study other.json --out run --quiet --force", dir.path()).exit_code, 0);
  EXPECT_EQ(Lines(dir.path() / "run/cases.jsonl").size(), 6u);
  // A folder with a file of its own is no study's: refused, kept.
  std::filesystem::create_directory(dir.path() / "mine");
  WriteText(dir.path() / "mine/notes.txt", "keep me");
  const CliResult refused = RunSting("study s.json --out mine --quiet --force", dir.path());
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("mine/notes.txt: no study run writes it"), std::string::npos) << refused.err;
  EXPECT_EQ(ReadText(dir.path() / "mine/notes.txt"), "keep me");
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "mine/cases.jsonl"));
  // --force and --resume exclude each other; --force takes no --merge.
  EXPECT_EQ(RunSting("study s.json --out run --force --resume", dir.path()).exit_code, 2);
  EXPECT_EQ(RunSting("study s.json --out run --force --merge run", dir.path()).exit_code, 2);
  // A plot folder inside --out, given with --plot, is the study's own; a
  // file of the user's in a plot folder is not.
  ASSERT_EQ(RunSting("study s.json --out p --quiet --plot p/figures", dir.path()).exit_code, 0);
  ASSERT_EQ(RunSting("study s.json --out p --quiet --plot p/figures --force", dir.path()).exit_code, 0);
  WriteText(dir.path() / "p/figures/notes.txt", "keep me");
  EXPECT_EQ(RunSting("study s.json --out p --quiet --plot p/figures --force", dir.path()).exit_code, 2);
  EXPECT_EQ(ReadText(dir.path() / "p/figures/notes.txt"), "keep me");
  // An input of the run inside the folder: refused, kept.
  std::filesystem::create_directory(dir.path() / "p2");
  WriteText(dir.path() / "p2/s.json", SmallStudy(2).dump());
  ASSERT_EQ(RunSting("study p2/s.json --out p2 --quiet", dir.path()).exit_code, 0);
  const CliResult inside = RunSting("study p2/s.json --out p2 --quiet --force", dir.path());
  EXPECT_EQ(inside.exit_code, 2);
  EXPECT_NE(inside.err.find("is an input of this run inside the folder"), std::string::npos) << inside.err;
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "p2/s.json"));
  // A study.json no run wrote (a hand-written study file) is not a study's folder.
  std::filesystem::create_directory(dir.path() / "hand");
  WriteText(dir.path() / "hand/study.json", SmallStudy(2).dump());
  EXPECT_EQ(RunSting("study s.json --out hand --quiet --force", dir.path()).exit_code, 2);
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "hand/study.json"));
}

// The units of the results are no factor: responses and constraints
// compare numbers across cases.
TEST(StudyCli, OutputUnitsCannotVaryBetweenCases) {
  ScratchDir dir;
  json study = SmallStudy(2);
  study["set"] = {{"/output_units", "US"}};
  study["factors"].push_back({{"pointer", "/output_units"}, {"values", {"US", "SI-mm"}}});
  WriteText(dir.path() / "s.json", study.dump());
  const CliResult r = RunSting("study s.json --out run --quiet", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("/factors/2/pointer"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "run"));
}

// --plot DIR puts the plots where it says; a bare --plot (the old flag)
// still writes OUT/plots, with a warning.
TEST(StudyCli, PlotTakesAFolderAndTheBareFlagWarns) {
  ScratchDir dir;
  WriteText(dir.path() / "s.json", SmallStudy(3).dump());
  ASSERT_EQ(RunSting("study s.json --out a --quiet --plot figures", dir.path()).exit_code, 0);
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "figures/static_tip_rotation_deg_vs__masses_0_weight.csv"));
  const CliResult bare = RunSting("study s.json --out b --quiet --plot", dir.path());
  ASSERT_EQ(bare.exit_code, 0) << bare.err;
  EXPECT_NE(bare.err.find("warning: a bare --plot is deprecated"), std::string::npos) << bare.err;
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "b/plots/static_tip_rotation_deg_vs__masses_0_weight.csv"));
  // One line per material (the other factor), each rising with the weight's
  // three levels: no line alternates between the materials.
  const std::string plot = ReadText(dir.path() / "figures/static_tip_rotation_deg_vs__masses_0_weight.csv");
  EXPECT_NE(plot.find("\"/sting/sections/0/material = steel\""), std::string::npos) << plot;
  EXPECT_NE(plot.find("\"/sting/sections/0/material = carbide\""), std::string::npos) << plot;
  EXPECT_EQ(std::count(plot.begin(), plot.end(), '\n'), 1 + 6);
}

}  // namespace sting::test

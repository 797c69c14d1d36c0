// The command line: help, exit codes, JSON keys of interface.md, atomic
// outputs.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_support.h"

namespace sting::test {
namespace {

TEST(Cli, HelpAndUsage) {
  ScratchDir dir;
  for (const char* cmd : {"--help", "check --help", "static --help", "influence --help"}) {
    const CliResult r = RunSting(cmd, dir.path());
    EXPECT_EQ(r.exit_code, 0) << cmd;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << cmd;
  }
  EXPECT_EQ(RunSting("", dir.path()).exit_code, 2);
  EXPECT_EQ(RunSting("frobnicate x.json", dir.path()).exit_code, 2);
  EXPECT_EQ(RunSting("static", dir.path()).exit_code, 2);
  EXPECT_EQ(RunSting("static --bogus x.json", dir.path()).exit_code, 2);
  const CliResult missing = RunSting("static nowhere.json", dir.path());
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("nowhere.json"), std::string::npos);
}

TEST(Cli, StaticJsonHasTheContractKeys) {
  ScratchDir dir;
  const CliResult r = RunSting("static '" + SourcePath("problems/hirt_composite.json") +
                                   "' --json out.json --csv out.csv --stations 10,20.5",
                               dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(ReadText(dir.path() / "out.json"));
  EXPECT_EQ(j.at("units").at("length"), "in");
  for (const char* k : {"length", "mass", "weight"}) EXPECT_TRUE(j.at("sting").contains(k));
  const auto& c = j.at("load_cases").at(0);
  for (const char* k : {"name", "tip", "max_stress", "min_margin", "stations"}) EXPECT_TRUE(c.contains(k)) << k;
  EXPECT_TRUE(c.at("tip").contains("deflection"));
  EXPECT_TRUE(c.at("tip").contains("rotation_deg"));
  for (const char* k : {"value", "x", "material", "allowable", "margin"}) EXPECT_TRUE(c.at("max_stress").contains(k));
  for (const char* k : {"value", "x", "material"}) EXPECT_TRUE(c.at("min_margin").contains(k));
  bool has10 = false, has20 = false;
  for (const auto& s : c.at("stations")) {
    for (const char* k : {"x", "deflection", "rotation_deg", "moment", "stress", "strain"}) EXPECT_TRUE(s.contains(k));
    has10 |= s.at("x") == 10.0;
    has20 |= s.at("x") == 20.5;
  }
  EXPECT_TRUE(has10 && has20);
  EXPECT_TRUE(j.at("rayleigh").contains("frequency_hz"));
  EXPECT_TRUE(j.at("rayleigh").contains("frequency_hz_without_masses"));
  const std::string csv = ReadText(dir.path() / "out.csv");
  EXPECT_EQ(csv.rfind("case,x_in,deflection_in,rotation_deg", 0), 0u);
  EXPECT_NE(r.out.find("tip deflection"), std::string::npos);
}

TEST(Cli, InfluenceJsonHasTheContractKeys) {
  ScratchDir dir;
  const CliResult r = RunSting("influence '" + SourcePath("problems/hirt_composite.json") + "' --json -", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto n = j.at("stations").size();
  EXPECT_EQ(n, 15u);
  EXPECT_EQ(j.at("C").size(), 2 * n);
  EXPECT_EQ(j.at("C").at(0).size(), 2 * n);
  EXPECT_EQ(j.at("K").size(), 2 * n);
  EXPECT_LE(j.at("symmetry_error").get<double>(), 1e-12);
  EXPECT_LE(j.at("identity_error").get<double>(), 1e-9);
  // Stations of the lumps increase; the model is lump 1 at x = 0.
  EXPECT_EQ(j.at("stations").at(0), 0.0);
}

TEST(Cli, InfluenceAtChosenStationsInTheirOrder) {
  ScratchDir dir;
  const CliResult r = RunSting("influence '" + SourcePath("problems/uniform_steel.json") +
                                   "' --stations 50,0,25 --json -", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("stations"), nlohmann::json({50.0, 0.0, 25.0}));
  // CTF at the tip of the uniform cantilever: L^3 / 3EI (in/lbf).
  const double EI = 30e6 * 3.14159265358979323846 * 16 / 4;
  EXPECT_NEAR(j.at("C").at(1).at(1).get<double>() / (1e6 / (3 * EI)), 1.0, 1e-12);
  const CliResult dup = RunSting("influence '" + SourcePath("problems/uniform_steel.json") +
                                     "' --stations 50,50", dir.path());
  EXPECT_EQ(dup.exit_code, 2);
  EXPECT_NE(dup.err.find("--stations"), std::string::npos);
}

TEST(Cli, CheckSummarises) {
  ScratchDir dir;
  const CliResult r = RunSting("check '" + SourcePath("problems/hirt_composite.json") + "' --json c.json", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("carbide"), std::string::npos);
  EXPECT_NE(r.out.find("OK"), std::string::npos);
  const auto j = nlohmann::json::parse(ReadText(dir.path() / "c.json"));
  EXPECT_EQ(j.at("sting").at("sections").size(), 3u);
  EXPECT_EQ(j.at("lumps").size(), 15u);
}

TEST(Cli, UnwritableOutputFailsCleanly) {
  ScratchDir dir;
  const CliResult r = RunSting("static '" + SourcePath("problems/uniform_steel.json") +
                                   "' --json no/such/dir/out.json", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no/such/dir/out.json"), std::string::npos);
  const CliResult same = RunSting("static '" + SourcePath("problems/uniform_steel.json") +
                                      "' --json a.json --csv a.json", dir.path());
  EXPECT_EQ(same.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "a.json"));
}

TEST(Cli, AFailedRunLeavesNoOutputAtAll) {
  ScratchDir dir;
  const std::string problem = "'" + SourcePath("problems/uniform_steel.json") + "'";
  const CliResult r = RunSting("static " + problem + " --json out.json --csv no/such/dir/x.csv", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "out.json"));
  const CliResult alias = RunSting("static " + problem + " --json same.json --csv ./same.json", dir.path());
  EXPECT_EQ(alias.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "same.json"));
  for (const auto& entry : std::filesystem::directory_iterator(dir.path()))
    EXPECT_EQ(entry.path().filename().string().find(".tmp-"), std::string::npos) << entry.path();
}

TEST(Cli, AMassOnTheClampedRootIsNoLump) {
  ScratchDir dir;
  WriteText(dir.path() / "p.json", R"({"units": "US",
      "sting": {"sections": [{"length": 100, "r_start": 2, "r_end": 2, "material": "steel"}]},
      "masses": [{"name": "model", "x": 0, "weight": 100}, {"name": "clamp", "x": 100, "weight": 50}]})");
  for (const char* cmd : {"check", "static", "influence"}) {
    const CliResult r = RunSting(std::string(cmd) + " p.json", dir.path());
    EXPECT_EQ(r.exit_code, 0) << cmd << ": " << r.err;
  }
}

TEST(Cli, WorksFromAnyFolderWithTheBuiltInLibrary) {
  ScratchDir dir;
  WriteText(dir.path() / "p.json", R"({"units": "SI", "sting": {"sections": [
      {"length": 1, "r_start": 0.02, "r_end": 0.03, "material": "tungsten"}]}})");
  const CliResult r = RunSting("static p.json", dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("self weight"), std::string::npos);
}

}  // namespace
}  // namespace sting::test

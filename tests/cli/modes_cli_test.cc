// `sting modes` through the command line: the documented JSON keys, the
// error report, the CSV table and the plots (with and without gnuplot).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_support.h"

namespace sting::test {
namespace {

TEST(ModesCli, JsonHasTheContractKeysAndConsistentErrors) {
  ScratchDir dir;
  const CliResult r = RunSting("modes '" + SourcePath("problems/hirt_composite.json") +
                                   "' --count 4 --json out.json --csv modes.csv", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(ReadText(dir.path() / "out.json"));
  const auto& lumped = j.at("lumped");
  ASSERT_EQ(lumped.at("frequencies_hz").size(), 4u);
  ASSERT_EQ(lumped.at("shapes").size(), 4u);
  EXPECT_EQ(lumped.at("shapes").at(0).size(), 30u);  // 15 lumps: z and theta
  EXPECT_EQ(j.at("lumped_translational").at("frequencies_hz").size(), 4u);
  const auto& ref = j.at("reference");
  EXPECT_EQ(ref.at("frequencies_hz").size(), 4u);
  EXPECT_GT(ref.at("elements").get<int>(), 10);
  EXPECT_TRUE(ref.at("converged").get<bool>());
  EXPECT_LT(ref.at("relative_change").get<double>(), 1e-6);
  EXPECT_TRUE(j.at("rayleigh").contains("frequency_hz"));
  for (int k = 0; k < 4; ++k) {
    const double f = lumped.at("frequencies_hz").at(k), fr = ref.at("frequencies_hz").at(k);
    EXPECT_NEAR(lumped.at("errors").at(k).get<double>(), f / fr - 1, 1e-12);
    // The largest |z| of each lumped shape is positive.
    double best = 0;
    for (int i = 0; i < 15; ++i) {
      const double z = lumped.at("shapes").at(k).at(i);
      if (std::fabs(z) > std::fabs(best)) best = z;
    }
    EXPECT_GT(best, 0.0);
  }
  // Rayleigh never below the reference first frequency.
  EXPECT_GE(j.at("rayleigh").at("frequency_hz").get<double>(),
            ref.at("frequencies_hz").at(0).get<double>());
  EXPECT_EQ(ReadText(dir.path() / "modes.csv").rfind("mode,reference_Hz,lumped_Hz,lumped_error_percent", 0), 0u);
  EXPECT_NE(r.out.find("Rayleigh"), std::string::npos);
}

TEST(ModesCli, PlotsWithGnuplotAndCsvWithout) {
  ScratchDir dir;
  const std::string problem = "'" + SourcePath("problems/uniform_steel.json") + "'";
  const CliResult r = RunSting("modes " + problem + " --plot plots", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "plots" / "mode_shapes.csv"));
  if (std::filesystem::exists("/usr/bin/gnuplot")) {
    EXPECT_GT(std::filesystem::file_size(dir.path() / "plots" / "mode_shapes.png"), 1000u);
    EXPECT_NE(ReadText(dir.path() / "plots" / "mode_shapes.svg").find("<svg"), std::string::npos);
  }
  const std::string cmd = "env STING_GNUPLOT=/nonexistent/gnuplot '" STING_BINARY "' modes " + problem +
                          " --plot np > out.txt 2> err.txt";
  const int status = std::system(("cd '" + dir.path().string() + "' && " + cmd).c_str());
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_NE(ReadText(dir.path() / "err.txt").find("gnuplot is not installed"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "np" / "mode_shapes.csv"));
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "np" / "mode_shapes.png"));
}

TEST(ModesCli, BadOptions) {
  ScratchDir dir;
  const std::string problem = "'" + SourcePath("problems/uniform_steel.json") + "'";
  for (const char* bad : {"--count 0", "--count 500", "--theory bernoulli", "--tolerance 1"}) {
    const CliResult r = RunSting("modes " + problem + " " + bad + " --json out.json", dir.path());
    EXPECT_EQ(r.exit_code, 2) << bad;
    EXPECT_FALSE(std::filesystem::exists(dir.path() / "out.json")) << bad;
  }
}

}  // namespace
}  // namespace sting::test

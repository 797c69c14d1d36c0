// `sting weibull` and the failure probability through the command line:
// the estimate of the shipped illustrative strengths against SciPy
// (tests/reference/weibull_mle.py), the specimen's effective volume against
// its closed form, the material block read back by a problem, bad strength
// files (exit 2 naming the file and line, nothing written), the keys of
// static, trim, simulate and study, and the optimiser's P_f design
// re-checked by `static`.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <nlohmann/json.hpp>

#include "cli_support.h"

namespace sting::test {
namespace {

using nlohmann::json;

constexpr double kInch = 0.0254;

const char* kShipped = "problems/carbide_flexure_illustrative.csv";
const std::string kSpecimen =
    " --unit ksi --specimen rect-3pt --outer-span \"30 mm\" --width \"5 mm\" --depth \"5 mm\"";

json Reference() {
  return json::parse(ReadText(SourcePath("tests/reference/weibull_mle.json")));
}

TEST(WeibullCli, ShippedStrengthsAgainstScipyAndClosedForms) {
  ScratchDir dir;
  const CliResult r = RunSting("weibull '" + SourcePath(kShipped) + "'" + kSpecimen +
                                   " --json out.json --out-material block.json --plot plots",
                               dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(ReadText(dir.path() / "out.json"));
  const json ref = Reference()["illustrative"];
  EXPECT_EQ(j["count"].get<int>(), 30);
  EXPECT_EQ(j["count"].get<int>(), ref["count"].get<int>());
  const double m = j["modulus"]["value"].get<double>();
  EXPECT_NEAR(m, ref["modulus"].get<double>(), 2e-7 * m);
  const double s = j["characteristic_strength"]["value"].get<double>();
  EXPECT_NEAR(s, ref["characteristic_strength_ksi"].get<double>(), 2e-8 * s);
  const double mu = j["modulus"]["unbiased"].get<double>();
  EXPECT_LT(mu, m);
  EXPECT_LT(j["modulus"]["lower"].get<double>(), mu);
  EXPECT_GT(j["modulus"]["upper"].get<double>(), m);
  EXPECT_LT(j["characteristic_strength"]["lower"].get<double>(), s);
  EXPECT_GT(j["characteristic_strength"]["upper"].get<double>(), s);
  // ASTM C1683, three-point bar: b d L / (2 (m + 1)^2), at the block's
  // (unbiased) modulus, in in^3.
  const double b = 5e-3, d = 5e-3, L = 30e-3;
  const double v = b * d * L / (2 * (mu + 1) * (mu + 1)) / std::pow(kInch, 3);
  EXPECT_NEAR(j["effective_volume"].get<double>(), v, 1e-12 * v);
  const double a = L * (b * (mu + 1) + d) / ((mu + 1) * (mu + 1)) / (kInch * kInch);
  EXPECT_NEAR(j["effective_area"].get<double>(), a, 1e-12 * a);
  EXPECT_EQ(j["units"]["volume"], "in^3");
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "plots/weibull.csv"));
  // The block, read back as a material of a problem.
  const json block = json::parse(ReadText(dir.path() / "block.json"));
  EXPECT_DOUBLE_EQ(block["weibull"]["modulus"].get<double>(), mu);
  json problem = json::parse(ReadText(SourcePath("problems/hirt_sizing.json")));
  problem.erase("optimize");
  problem["materials"] = {{"define", {{{"name", "carbide"}, {"weibull", block["weibull"]}}}}};
  WriteText(dir.path() / "p.json", problem.dump());
  const CliResult st = RunSting("static p.json --json -", dir.path());
  ASSERT_EQ(st.exit_code, 0) << st.err;
  const json sj = json::parse(st.out);
  const json& f = sj["load_cases"][0]["failure_probability"];
  ASSERT_TRUE(f.is_object());
  EXPECT_GT(f["value"].get<double>(), 0.0);
  EXPECT_LT(f["value"].get<double>(), 1.0);
  EXPECT_EQ(f["sections"][0]["material"], "carbide");
  EXPECT_EQ(f["sections"][0]["index"], 0);
  EXPECT_TRUE(f["sections"][0]["effective_area"].is_null());
  EXPECT_GT(f["sections"][0]["effective_volume"].get<double>(), 0.0);
}

// The example's block is what `sting weibull` makes of the shipped CSV.
TEST(WeibullCli, ExampleBlockIsTheFitOfTheShippedStrengths) {
  ScratchDir dir;
  const CliResult r =
      RunSting("weibull '" + SourcePath(kShipped) + "'" + kSpecimen + " --out-material -", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json fitted = json::parse(r.out)["weibull"];
  const json example = json::parse(ReadText(SourcePath("problems/hirt_sizing_weibull.json")));
  const json& used = example["materials"]["define"][0]["weibull"];
  EXPECT_DOUBLE_EQ(used["modulus"].get<double>(), fitted["modulus"].get<double>());
  EXPECT_EQ(used["characteristic_strength"], fitted["characteristic_strength"]);
  EXPECT_EQ(used["effective_volume"], fitted["effective_volume"]);
}

struct BadStrengths {
  const char* what;
  const char* csv;
  const char* expected;  // in the message
  const char* options = "";
};

class WeibullBadInput : public ::testing::TestWithParam<BadStrengths> {};

TEST_P(WeibullBadInput, ExitsTwoNamingTheLineAndWritesNothing) {
  const BadStrengths& c = GetParam();
  ScratchDir dir;
  WriteText(dir.path() / "s.csv", c.csv);
  const CliResult r = RunSting(std::string("weibull s.csv --json out.json --out-material m.json "
                                           "--effective-volume 1e-4 ") + c.options,
                               dir.path());
  EXPECT_EQ(r.exit_code, 2) << c.what << ": " << r.err;
  EXPECT_NE(r.err.find(c.expected), std::string::npos) << c.what << ": " << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "out.json")) << c.what;
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "m.json")) << c.what;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, WeibullBadInput,
    ::testing::Values(
        BadStrengths{"one value", "strength\n300\n", "s.csv: 1 failure"},
        BadStrengths{"no values", "strength\n", "s.csv: the file has no data rows"},
        BadStrengths{"all equal", "300\n300\n300\n", "all 3 failure strengths are equal"},
        BadStrengths{"NaN", "300\nnan\n310\n", "s.csv: line 2"},
        BadStrengths{"negative", "strength\n300\n-5\n320\n", "s.csv: line 3"},
        BadStrengths{"zero", "300\n0\n", "s.csv: line 2"},
        BadStrengths{"text", "300\nabc\n", "s.csv: line 2"},
        BadStrengths{"suspended flag", "s,f\n300,0\n310,2\n320,0\n", "s.csv: line 3", "--suspended-column f"},
        BadStrengths{"one failure", "s,f\n300,0\n310,1\n320,1\n", "1 failure", "--suspended-column f"},
        BadStrengths{"unknown column", "300\n310\n", "no column 'x'", "--column x"},
        BadStrengths{"unknown unit", "300\n310\n", "--unit", "--unit furlong"},
        BadStrengths{"strength unit of a length", "300\n310\n", "--unit", "--unit in"},
        BadStrengths{"unknown specimen", "300\n310\n", "--specimen", "--specimen disc"},
        BadStrengths{"specimen and size", "300\n310\n", "--effective-volume",
                     "--specimen rect-3pt --outer-span 1 --width 0.2 --depth 0.2"},
        BadStrengths{"no flaw size", "300\n310\n", "--out-material", "--flaws surface"},
        BadStrengths{"negative size", "300\n310\n", "--effective-area", "--effective-area -1"},
        BadStrengths{"unknown flaws", "300\n310\n", "--flaws", "--flaws edge"}));

// Specimen options: each missing or contradictory one names itself.
TEST(WeibullCli, SpecimenOptions) {
  ScratchDir dir;
  WriteText(dir.path() / "s.csv", "300\n310\n290\n");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--specimen rect-4pt --outer-span 1 --width 0.2 --depth 0.2", "--inner-span"},
      {"--specimen rect-4pt --outer-span 1 --inner-span 1.5 --width 0.2 --depth 0.2", "--inner-span"},
      {"--specimen rect-3pt --outer-span 1 --inner-span 0.5 --width 0.2 --depth 0.2", "--inner-span"},
      {"--specimen rect-3pt --outer-span 1 --width 0.2", "--depth"},
      {"--specimen rect-3pt --outer-span 1 --radius 0.1", "--radius"},
      {"--specimen round-3pt --outer-span 1 --width 0.2 --depth 0.1", "--width"},
      {"--specimen round-3pt --outer-span 1", "--radius"},
      {"--specimen round-3pt --radius 0.1", "--outer-span"},
      {"--specimen round-3pt --outer-span \"-1 in\" --radius 0.1", "--outer-span"},
      {"--specimen round-3pt --outer-span \"1 psi\" --radius 0.1", "--outer-span"},
      {"--outer-span 1", "--outer-span"},
  };
  for (const auto& [options, named] : cases) {
    const CliResult r = RunSting("weibull s.csv --json out.json " + options, dir.path());
    EXPECT_EQ(r.exit_code, 2) << options << ": " << r.err;
    EXPECT_NE(r.err.find(named), std::string::npos) << options << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir.path() / "out.json"));
  }
  // An output onto the input is refused before anything runs.
  const CliResult same = RunSting("weibull s.csv --json s.csv", dir.path());
  EXPECT_EQ(same.exit_code, 2) << same.err;
  EXPECT_EQ(ReadText(dir.path() / "s.csv"), "300\n310\n290\n");
  // Round rod in four-point flexure, SI.
  const CliResult ok = RunSting(
      "weibull s.csv --units SI --unit MPa --specimen round-4pt --outer-span \"40 mm\" "
      "--inner-span \"20 mm\" --radius \"3.175 mm\" --modulus mle --json -",
      dir.path());
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  const json j = json::parse(ok.out);
  EXPECT_EQ(j["specimen"]["type"], "round-4pt");
  EXPECT_EQ(j["units"]["volume"], "m^3");
  EXPECT_DOUBLE_EQ(j["effective_size_modulus"].get<double>(), j["modulus"]["value"].get<double>());
}

// The failure probability's keys where a brittle section has a Weibull
// strength, null where none has; the optimiser's design re-checked by
// `static` holds P_f at its limit.
TEST(WeibullCli, StaticTrimOptimizeKeys) {
  ScratchDir dir;
  const std::string example = "'" + SourcePath("problems/hirt_sizing_weibull.json") + "'";
  const CliResult none = RunSting("static '" + SourcePath("problems/hirt_sizing.json") + "' --json -", dir.path());
  ASSERT_EQ(none.exit_code, 0) << none.err;
  EXPECT_TRUE(json::parse(none.out)["load_cases"][0]["failure_probability"].is_null());
  const CliResult st = RunSting("static " + example + " --json -", dir.path());
  ASSERT_EQ(st.exit_code, 0) << st.err;
  const json s = json::parse(st.out);
  const double today = s["load_cases"][0]["failure_probability"]["value"].get<double>();
  EXPECT_GT(today, 0.1);  // the yield-margin design is far from 1e-3
  EXPECT_NE(RunSting("static " + example, dir.path()).out.find("equivalent characteristic strength"),
            std::string::npos);
  const CliResult tr = RunSting("trim " + example + " --json -", dir.path());
  ASSERT_EQ(tr.exit_code, 0) << tr.err;
  const json trim = json::parse(tr.out);
  const json& tf = trim["trim"]["failure_probability"];
  ASSERT_TRUE(tf.is_object());
  EXPECT_GT(tf["value"].get<double>(), 0.0);
  const CliResult op = RunSting("optimize " + example + " --json o.json --out-problem design.json",
                                dir.path());
  ASSERT_EQ(op.exit_code, 0) << op.err;
  const json o = json::parse(ReadText(dir.path() / "o.json"));
  bool found = false;
  for (const auto& c : o["constraints"])
    if (c["name"] == "failure_probability[condition 7]") {
      found = true;
      EXPECT_EQ(c["kind"], "failure_probability");
      EXPECT_LE(c["quantity"].get<double>(), 1e-3 * (1 + 1e-6));
      EXPECT_TRUE(c["satisfied"].get<bool>());
    }
  EXPECT_TRUE(found);
  const CliResult re = RunSting("static design.json --case \"condition 7\" --json -", dir.path());
  ASSERT_EQ(re.exit_code, 0) << re.err;
  const double pf = json::parse(re.out)["load_cases"][0]["failure_probability"]["value"].get<double>();
  EXPECT_LE(pf, 1e-3 * (1 + 1e-6));
  EXPECT_GE(pf, 1e-3 * (1 - 1e-3));  // the constraint binds
}

// simulate's summary and a study's responses.
TEST(WeibullCli, SimulateAndStudyResponses) {
  ScratchDir dir;
  json p = json::parse(ReadText(SourcePath("problems/hirt_carbide.json")));
  const json example = json::parse(ReadText(SourcePath("problems/hirt_sizing_weibull.json")));
  if (!p.contains("materials")) p["materials"] = json::object();
  p["materials"]["define"] = example["materials"]["define"];
  WriteText(dir.path() / "p.json", p.dump(1));
  const CliResult r = RunSting("simulate p.json --json s.json", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json sim = json::parse(ReadText(dir.path() / "s.json"));
  const json& f = sim["summary"]["failure_probability"];
  ASSERT_TRUE(f.is_object());
  const double value = f["value"].get<double>(), envelope = f["envelope"].get<double>();
  EXPECT_GT(value, 0.0);
  EXPECT_GE(envelope, value);
  EXPECT_LE(envelope, 1.0);
  EXPECT_TRUE(f["time"].is_number());
  const json study = {{"base", "p.json"},
                      {"factors", {{{"pointer", "/masses/0/weight"}, {"values", {400}}}}},
                      {"responses", {"static.failure_probability.value",
                                     "simulate.failure_probability.value"}}};
  WriteText(dir.path() / "study.json", study.dump());
  const CliResult sr = RunSting("study study.json --out out --quiet", dir.path());
  ASSERT_EQ(sr.exit_code, 0) << sr.err;
  // results.csv: a header, then case 0; the responses equal the commands'.
  std::istringstream csv(ReadText(dir.path() / "out/results.csv"));
  std::string header, row;
  std::getline(csv, header);
  std::getline(csv, row);
  auto split = [](const std::string& line) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    return cells;
  };
  const auto names = split(header), values = split(row);
  ASSERT_EQ(names.size(), values.size()) << header << "\n" << row;
  auto column = [&](const std::string& name) {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == name) return std::stod(values[i]);
    ADD_FAILURE() << "no column " << name << " in " << header;
    return std::nan("");
  };
  const CliResult st = RunSting("static p.json --json -", dir.path());
  const double pf = json::parse(st.out)["load_cases"][0]["failure_probability"]["value"].get<double>();
  EXPECT_NEAR(column("static.failure_probability.value"), pf, 1e-12 * pf);
  EXPECT_NEAR(column("simulate.failure_probability.value"), value, 1e-12 * value);
}

}  // namespace
}  // namespace sting::test

// `sting divergence` and `sting trim` on the shipped HIRT problems, checked
// against `sting static` (an independent path: the continuous statics under
// the 24,000 lbf of condition 7) through the single-mass closed forms
//   q_D = q_max alpha_T / theta_F,  alpha_p = alpha_T - theta_F,
// theta_F the tip rotation under the normal force at alpha_T = 8 deg.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>

#include "cli_support.h"

namespace sting::test {
namespace {

using nlohmann::json;

std::string fmt_number(double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

json RunJson(const std::string& args, int expected_exit = 0) {
  ScratchDir dir;
  const CliResult r = RunSting(args + " --json out.json", dir.path());
  EXPECT_EQ(r.exit_code, expected_exit) << args << "\n" << r.err;
  return json::parse(ReadText(dir.path() / "out.json"));
}

struct Hirt {
  const char* file;
  double report_alpha_p_deg;  // the report's Section 3.1, where it gives one
};

TEST(AeroCli, HirtDivergenceAndTrimAgreeWithTheStatics) {
  for (const char* name : {"hirt_steel", "hirt_carbide", "hirt_composite"}) {
    const std::string problem = SourcePath(std::string("problems/") + name + ".json");
    const json st = RunJson("static " + problem + " --case 'condition 7'");
    const double theta_F = st["load_cases"][0]["tip"]["rotation_deg"].get<double>();
    const double stress = st["load_cases"][0]["max_stress"]["value"].get<double>();

    const json d = RunJson("divergence " + problem);
    EXPECT_NEAR(d["divergence"]["q_divergence"].get<double>(), 20.0 * 8.0 / theta_F, 1e-9) << name;
    EXPECT_NEAR(d["divergence"]["margin"].get<double>(), 8.0 / theta_F - 1.0, 1e-9) << name;
    EXPECT_EQ(d["units"]["dynamic_pressure"], "psi");

    const json t = RunJson("trim " + problem + " --target-alpha 8");
    EXPECT_NEAR(t["trim"]["alpha_p_deg"].get<double>(), 8.0 - theta_F, 1e-9) << name;
    EXPECT_NEAR(t["trim"]["alpha_T_deg"].get<double>(), 8.0, 1e-10) << name;
    EXPECT_NEAR(t["trim"]["theta_1_deg"].get<double>(), theta_F, 1e-9) << name;
    EXPECT_NEAR(t["trim"]["max_stress"]["value"].get<double>(), stress, 1e-6 * stress) << name;
    EXPECT_NEAR(t["trim"]["bodies"][0]["normal_force"].get<double>(), 24000.0, 1e-6) << name;
    // The root bending moment: the static solution's at the root station
    // (the last one), 24,000 lbf x 127.5 in for the body at the tip.
    const json& root = st["load_cases"][0]["stations"].back();
    EXPECT_NEAR(root["x"].get<double>(), 127.5, 1e-12) << name;
    EXPECT_NEAR(t["trim"]["root_moment"].get<double>(), root["moment"].get<double>(),
                1e-6 * 3.06e6) << name;
    EXPECT_NEAR(t["trim"]["root_moment"].get<double>(), 24000.0 * 127.5, 1e-6 * 3.06e6) << name;
    for (const char* key : {"margin", "allowable", "x", "material"})
      EXPECT_TRUE(t["trim"]["max_stress"].contains(key)) << key;
  }
}

// --target-normal-force against the plain statics: the model's force
// depends on alpha_T alone (C_N linear here, no sting airloads), so the trim
// to 24,000 lbf is condition 7 (the trim to alpha_T = 8 deg) and the trim to
// 12,000 lbf, given with its unit, turns the tip by half of condition 7's
// rotation at alpha_T = 4 deg.
TEST(AeroCli, TargetNormalForceIsTheStaticsOfThatForce) {
  const std::string problem = SourcePath("problems/hirt_composite.json");
  const json st = RunJson("static " + problem + " --case 'condition 7'");
  const double theta_F = st["load_cases"][0]["tip"]["rotation_deg"].get<double>();
  const double z_F = st["load_cases"][0]["tip"]["deflection"].get<double>();
  const json full = RunJson("trim " + problem + " --target-normal-force 24000");
  EXPECT_NEAR(full["trim"]["bodies"][0]["normal_force"].get<double>(), 24000.0, 1e-6);
  EXPECT_NEAR(full["trim"]["alpha_T_deg"].get<double>(), 8.0, 1e-10);
  EXPECT_NEAR(full["trim"]["theta_1_deg"].get<double>(), theta_F, 1e-9);
  EXPECT_NEAR(full["trim"]["z_1"].get<double>(), z_F, 1e-9);
  const json half = RunJson("trim " + problem + " --target-normal-force '12000 lbf'");
  EXPECT_NEAR(half["trim"]["bodies"][0]["normal_force"].get<double>(), 12000.0, 1e-6);
  EXPECT_NEAR(half["trim"]["alpha_T_deg"].get<double>(), 4.0, 1e-10);
  EXPECT_NEAR(half["trim"]["theta_1_deg"].get<double>(), 0.5 * theta_F, 1e-9);
  // One target only; a force past C_N's reach (alpha_T beyond 90 deg) is bad input.
  ScratchDir dir;
  const CliResult both = RunSting("trim " + problem + " --target-normal-force 1000 --target-alpha 2", dir.path());
  EXPECT_EQ(both.exit_code, 2);
  const CliResult far = RunSting("trim " + problem + " --target-normal-force 1e9", dir.path());
  EXPECT_EQ(far.exit_code, 2);
  EXPECT_NE(far.err.find("--target-normal-force"), std::string::npos) << far.err;
}

// One lump (the model on a massless sting) and the 15-lump sting: the
// trimmed root moment is the moment of every trimmed lump load about the
// root, not the moment at the last lump station.
TEST(AeroCli, TrimRootMomentIsAtTheRoot) {
  for (const char* name : {"hirt_composite_n1", "hirt_composite"}) {
    const json t =
        RunJson("trim " + SourcePath(std::string("problems/") + name + ".json") + " --target-alpha 8");
    double moment = 0.0;
    for (const json& l : t["trim"]["lumps"])
      moment += l["force"].get<double>() * (127.5 - l["x"].get<double>()) + l["moment"].get<double>();
    EXPECT_GT(std::fabs(moment), 1e6) << name;
    EXPECT_NEAR(t["trim"]["root_moment"].get<double>(), moment, 1e-9 * std::fabs(moment)) << name;
    EXPECT_NEAR(t["trim"]["stations"].back()["x"].get<double>(), 127.5, 1e-12) << name;
  }
}

TEST(AeroCli, SteelStingStoryOfSection31) {
  const std::string steel = SourcePath("problems/hirt_steel.json");
  // About 0.6 deg of preset for 8 deg; the margin is small (8 %).
  const json t = RunJson("trim " + steel + " --target-alpha 8");
  EXPECT_NEAR(t["trim"]["alpha_p_deg"].get<double>(), 0.60, 0.01);
  const json d = RunJson("divergence " + steel);
  EXPECT_GT(d["divergence"]["margin"].get<double>(), 0.0);
  EXPECT_LT(d["divergence"]["margin"].get<double>(), 0.1);
  // alpha_p = 0.85 deg: alpha_T = 0.85 / (1 - lambda), far past 8 deg.
  const double lambda = d["divergence"]["lambda"].get<double>();
  const json t85 = RunJson("trim " + steel + " --alpha-p 0.85");
  EXPECT_NEAR(t85["trim"]["alpha_T_deg"].get<double>(), 0.85 / (1 - lambda), 1e-9);
  // Past divergence: no equilibrium, exit 1, nothing written.
  ScratchDir dir;
  const CliResult r = RunSting("trim " + steel + " --q '22 psi' --json out.json", dir.path());
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("divergence"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "out.json"));
  // A q_max above q_D fails the divergence check (exit 1) but still reports.
  const json over = RunJson("divergence " + steel + " --q-max '22 psi'", 1);
  EXPECT_LT(over["divergence"]["margin"].get<double>(), 0.0);
}

// A uniform solid steel cantilever (100 in, r = 2 in, E = 30e6 psi) with the
// model at its tip: S = 1500 in^2, C_N_alpha = 0.1 /deg and an axial force
// C_A. The follower beam-column (static_aeroelastic.cc) diverges at
// cos kL = 1 - C_A / C_N_alpha, q_D = (kL)^2 EI / (L^2 S C_A), only for
// C_A <= 2 C_N_alpha = 11.46.
json AxialProblem(double CA, int segments) {
  return json::parse(R"({"name": "axial", "units": "US",
    "sting": {"sections": [{"length": 100, "r_start": 2, "r_end": 2, "material": "steel"}]},
    "masses": [{"name": "model", "x": 0, "weight": 400, "Iy_cg": 10}],
    "lumping": {"segments": )" + std::to_string(segments) + R"(},
    "aerodynamics": {"flow": {"q": 10}, "q_max": 12,
      "bodies": [{"mass": "model", "S": 1500, "CN_alpha": "0.1 1/deg", "CA": )" +
                     fmt_number(CA) + "}]}}");
}

TEST(AeroCli, AxialForceDivergenceOnlyWhereTheBeamColumnHasOne) {
  const double pi = std::acos(-1.0), EI = 30e6 * pi * 16 / 4, L = 100, S = 1500;
  const double CNa = 0.1 * 180 / pi;
  ScratchDir dir;
  {
    const double CA = 6.0, kL = std::acos(1 - CA / CNa);
    const double q_D = kL * kL * EI / (L * L * S * CA);  // 10.966 psi
    WriteText(dir.path() / "p.json", AxialProblem(CA, 8).dump());
    const CliResult r = RunSting("divergence p.json --json out.json", dir.path());
    EXPECT_EQ(r.exit_code, 1) << r.err;  // q_max = 12 psi > q_D
    EXPECT_NE(r.err.find("check failed"), std::string::npos) << r.err;
    const json d = json::parse(ReadText(dir.path() / "out.json"))["divergence"];
    EXPECT_TRUE(d["diverges"].get<bool>());
    EXPECT_NEAR(d["q_divergence"].get<double>(), q_D, 1e-6 * q_D);
    EXPECT_EQ(d["refinement"]["status"], "converged");
    EXPECT_NEAR(d["refinement"]["levels"].back()["kL"].get<double>(), kL, 1e-6);
  }
  {
    // C_A = 12: no root of the continuous sting; the 8 lumps have one (a
    // few thousand psi), far below this q_max, which is not divergence.
    WriteText(dir.path() / "p.json", AxialProblem(12.0, 8).dump());
    const CliResult r = RunSting("divergence p.json --q-max 1e6 --json out.json", dir.path());
    EXPECT_EQ(r.exit_code, 0) << r.err;
    const json d = json::parse(ReadText(dir.path() / "out.json"))["divergence"];
    EXPECT_FALSE(d["diverges"].get<bool>());
    EXPECT_TRUE(d["q_divergence"].is_null());
    EXPECT_TRUE(d["margin"].is_null());
    EXPECT_EQ(d["refinement"]["status"], "not_converged");
    const json& lumped = d["refinement"]["levels"][0];
    EXPECT_EQ(lumped["stations"], 9);
    ASSERT_TRUE(lumped["q_divergence"].is_number());
    EXPECT_LT(lumped["q_divergence"].get<double>(), 1e6);
    const CliResult text = RunSting("divergence p.json --q-max 1e6", dir.path());
    EXPECT_EQ(text.exit_code, 0);
    EXPECT_NE(text.out.find("converged under refinement"), std::string::npos) << text.out;
    EXPECT_NE(text.out.find("no divergence is claimed"), std::string::npos) << text.out;
    EXPECT_EQ(text.out.find("DIVERGES"), std::string::npos) << text.out;
    // The linear aeroelastic analysis of the same lumps does not claim the
    // lumping's root either (its determinant crosses zero there too).
    const CliResult ae =
        RunSting("aeroelastic p.json --q-max 1e6 --q-points 5 --json ae.json", dir.path());
    EXPECT_EQ(ae.exit_code, 0) << ae.err;
    const json a = json::parse(ReadText(dir.path() / "ae.json"));
    EXPECT_TRUE(a["q_divergence"].is_null());
    EXPECT_EQ(a["divergence_check"], "not_converged");
    EXPECT_NE(a["divergence_note"].get<std::string>().find("does not converge"), std::string::npos);
  }
}

TEST(AeroCli, BadOptions) {
  const std::string steel = SourcePath("problems/hirt_steel.json");
  ScratchDir dir;
  for (const char* args : {"trim P --alpha-p 1 --target-alpha 8", "trim P --alpha-p 95",
                           "trim P --q abc", "trim P --q '20 in'", "divergence P --q-max -3",
                           "divergence P --alpha-p '3 furlong'"}) {
    std::string a = args;
    a.replace(a.find('P'), 1, steel);
    const CliResult r = RunSting(a, dir.path());
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find("--"), std::string::npos) << args << ": " << r.err;
  }
}

TEST(AeroCli, CsvTraceErrorsNameTheLine) {
  ScratchDir dir;
  json p = json::parse(ReadText(SourcePath("problems/hirt_steel.json")));
  p["aerodynamics"]["flow"]["q"] = {{"type", "csv"}, {"file", "q.csv"}, {"value_column", "q"}};
  WriteText(dir.path() / "p.json", p.dump());
  WriteText(dir.path() / "q.csv", "t,q\n0,0\n0.1,abc\n");
  CliResult r = RunSting("check p.json", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("q.csv: line 3: column 'q': 'abc'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("/aerodynamics/flow/q/file"), std::string::npos) << r.err;
  WriteText(dir.path() / "q.csv", "t,q\n0,0\n0.1,5\n0.1,6\n");
  r = RunSting("check p.json", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("q.csv: line 4: times must increase"), std::string::npos) << r.err;
  WriteText(dir.path() / "q.csv", "t,q\n0,20\n");
  r = RunSting("check p.json", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("at least two"), std::string::npos) << r.err;
  WriteText(dir.path() / "q.csv", "t,q\n0,0\n0.1,20\n0.3,20\n");
  r = RunSting("trim p.json --target-alpha 8", dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  // A Fourier fit of a trace: `check` reports its residual. The trace is
  // 10 + 6 cos(w t) - 2 sin(2 w t) (period 0.4 s) sampled at 41 points, so a
  // two-term fit is exact and a one-term fit leaves the sin(2 w t) term:
  // rms 2/sqrt(2) (the samples cover one period, uniformly).
  std::string csv = "t,q\n";
  for (int i = 0; i < 40; ++i) {
    const double t = 0.01 * i, w = 2 * 3.141592653589793 / 0.4;
    csv += std::to_string(t) + "," + fmt_number(10 + 6 * std::cos(w * t) - 2 * std::sin(2 * w * t)) + "\n";
  }
  WriteText(dir.path() / "q.csv", csv);
  p["aerodynamics"]["q_max"] = 20;
  for (int terms : {2, 1}) {
    p["aerodynamics"]["flow"]["q"] = {{"type", "fourier_fit"}, {"file", "q.csv"}, {"terms", terms},
                                      {"period", 0.4}};
    WriteText(dir.path() / "p.json", p.dump());
    r = RunSting("check p.json --json out.json", dir.path());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const json fit = json::parse(ReadText(dir.path() / "out.json"))["aerodynamics"]["histories"]["q"]["fit"];
    EXPECT_EQ(fit["samples"], 40);
    if (terms == 2)
      EXPECT_LT(fit["rms"].get<double>(), 1e-5);  // the CSV holds 6 decimals of t
    else
      EXPECT_NEAR(fit["rms"].get<double>(), 2.0 / std::sqrt(2.0), 1e-4);
  }
}

}  // namespace
}  // namespace sting::test

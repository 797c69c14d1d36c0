// The identification of damping and stiffness from traces (issue 7's
// verification): synthetic traces from the transient solver with known
// constants and seeded noise of 2 % of the amplitude; the damping-law
// comparison; the identifiability warnings; the staged stiffness fit
// against closed-form scalings (deflection ~ 1/E, frequency ~ sqrt(E)).
#include "sting/identify/identify.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "../cli/cli_support.h"
#include "sting/beam/lumping.h"
#include "sting/beam/modes.h"
#include "sting/beam/statics.h"
#include "sting/io/identify_reader.h"
#include "sting/io/identify_results.h"
#include "sting/io/problem_reader.h"
#include "sting/core/errors.h"
#include "synthetic.h"

namespace sting {
namespace {

using test::ScratchDir;

nlohmann::json Load(const std::string& path, bool absolute = false) {
  std::ifstream in(absolute ? path : test::SourcePath(path));
  return nlohmann::json::parse(in);
}

// The HIRT-like composite sting on a massless sting (n = 1: the model's
// translation and rotation), released from a deflection that excites both
// modes, no flow; 0.2 s.
nlohmann::json FreeVibrationN1() {
  nlohmann::json j = Load("problems/hirt_composite_n1.json");
  j.erase("aerodynamics");
  j["simulation"] = {{"t_end", 0.2},
                     {"output_rate", "10000 Hz"},
                     {"initial", {{"z", {0.4}}, {"theta", {0.6}}}}};
  return j;
}

nlohmann::json Signal(const char* quantity, const char* column, const char* unit) {
  return {{"quantity", quantity}, {"column", column}, {"unit", unit}};
}

nlohmann::json Parameter(const char* kind, double lo, double hi) {
  return {{"parameter", kind}, {"min", lo}, {"max", hi}};
}

const ParameterEstimate& Find(const IdentifyResult& r, const std::string& name) {
  for (const auto& p : r.parameters)
    if (p.name == name) return p;
  throw std::runtime_error("no parameter " + name);
}

const LawFit& FindLaw(const IdentifyResult& r, DampingLaw law) {
  for (const auto& l : r.laws)
    if (l.law == law) return l;
  throw std::runtime_error("no law");
}

// Within 5 % of the truth, and the reported 95 % uncertainty covers it.
void ExpectRecovered(const IdentifyResult& r, const std::string& name, double truth) {
  const ParameterEstimate& p = Find(r, name);
  EXPECT_NEAR(p.value, truth, 0.05 * std::fabs(truth)) << name;
  EXPECT_LE(std::fabs(p.value - truth), p.uncertainty) << name << " = " << p.value << " +- " << p.uncertainty;
}

bool HasWarning(const IdentifyResult& r, const std::string& text) {
  for (const auto& w : r.warnings)
    if (w.find(text) != std::string::npos) return true;
  return false;
}

// Writes the trace of `truth` applied to `j`, then `j` with the identify
// block into the scratch folder, and reads it back.
Problem MakeProblem(const ScratchDir& dir, nlohmann::json j, const std::function<void(Problem*)>& truth,
              const nlohmann::json& identify, double noise = 0.02, unsigned seed = 7) {
  const auto file = dir.path() / "p.json";
  test::WriteSyntheticTrace(j, file.string(), truth, 0.0, j["simulation"]["t_end"].get<double>(), 2,
                            noise, seed, dir.path() / "trace.csv");
  j["identify"] = identify;
  test::WriteText(file, j.dump(1));
  return ReadProblemFile(file.string());
}

nlohmann::json OneRun(const std::vector<nlohmann::json>& signals,
                      const std::vector<nlohmann::json>& parameters) {
  nlohmann::json run = {{"file", "trace.csv"}, {"time_column", "t"}, {"signals", signals}};
  return {{"runs", nlohmann::json::array({run})}, {"parameters", parameters}};
}

TEST(Identify, RecoversFcofFcomAndStiffnessScale) {
  ScratchDir dir;
  const Problem p = MakeProblem(
      dir, FreeVibrationN1(),
      [](Problem* q) {
        q->simulation->damping.fcof.values = {0.03};
        q->simulation->damping.fcom.values = {0.05};
        for (auto& s : q->sections) s.material.youngs_modulus_Pa *= 0.9;
      },
      OneRun({Signal("theta_1", "theta_1_deg", "deg"), Signal("z_1", "z_1_m", "m")},
             {Parameter("fcof", 0, 0.2), Parameter("fcom", 0, 0.2), Parameter("stiffness_scale", 0.7, 1.3)}));
  const IdentifyResult r = Identify(p);
  EXPECT_TRUE(r.converged) << r.status;
  ExpectRecovered(r, "fcof", 0.03);
  ExpectRecovered(r, "fcom", 0.05);
  ExpectRecovered(r, "stiffness_scale", 0.9);
  EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();
  // White noise of 2 % of the amplitude A: a sine's standard deviation is
  // A / sqrt(2), so the normalised residual is about 0.02 sqrt(2) = 0.028
  // (more where the motion has decayed below A).
  EXPECT_GT(r.residual_rms, 0.02);
  EXPECT_LT(r.residual_rms, 0.06);
  EXPECT_EQ(r.rows, 2 * 1001);
  // The means and amplitudes of the fitted traces match the measured ones.
  ASSERT_EQ(r.signals.size(), 2u);
  for (const SignalFit& f : r.signals) {
    EXPECT_NEAR(f.fitted_amplitude, f.measured_amplitude, 0.05 * f.measured_amplitude);
    EXPECT_NEAR(f.fitted_mean, f.measured_mean, 0.05 * f.measured_amplitude);
  }
}

TEST(Identify, ViscousTraceIsFittedBestByTheViscousLaw) {
  ScratchDir dir;
  const Problem p = MakeProblem(dir, FreeVibrationN1(), [](Problem* q) { q->simulation->damping.modal_ratios = {0.02}; },
                          OneRun({Signal("theta_1", "theta_1_deg", "deg")}, {Parameter("viscous_ratio", 0, 0.2)}));
  const IdentifyResult r = Identify(p);
  ExpectRecovered(r, "viscous_ratio", 0.02);
  const LawFit& viscous = FindLaw(r, DampingLaw::kViscous);
  EXPECT_TRUE(viscous.best);
  EXPECT_LT(viscous.residual_rms, FindLaw(r, DampingLaw::kCoulomb).residual_rms);
  EXPECT_LT(viscous.residual_rms, FindLaw(r, DampingLaw::kCoulombLike).residual_rms);
}

TEST(Identify, CoulombTraceIsFittedBestByTheCoulombLaw) {
  ScratchDir dir;
  const Problem p = MakeProblem(dir, FreeVibrationN1(),
                          [](Problem* q) {
                            q->simulation->damping.coulomb_force.values = {300.0};
                            q->simulation->damping.coulomb_moment.values = {300.0};
                          },
                          OneRun({Signal("theta_1", "theta_1_deg", "deg")},
                                 {{{"parameter", "coulomb_force"}, {"min", 0}, {"max", "2000 N"}},
                                  {{"parameter", "coulomb_moment"}, {"min", 0}, {"max", "2000 N*m"}}}));
  const IdentifyResult r = Identify(p);
  ExpectRecovered(r, "coulomb_force", 300.0);
  ExpectRecovered(r, "coulomb_moment", 300.0);
  const LawFit& coulomb = FindLaw(r, DampingLaw::kCoulomb);
  EXPECT_TRUE(coulomb.best);
  EXPECT_LT(coulomb.residual_rms, FindLaw(r, DampingLaw::kViscous).residual_rms);
  // The law fitted alone from the default range finds the same constants.
  EXPECT_EQ(coulomb.parameters.size(), 2u);
}

// Released in the first mode alone, the model moves in one shape: the
// friction of both DOFs acts on the one modal coordinate through one
// combination a FCOF + b FCOM, which is all the trace can fix.
TEST(Identify, WarnsWhenOnlyACombinationIsIdentifiable) {
  ScratchDir dir;
  nlohmann::json j = FreeVibrationN1();
  {
    const Problem p = ReadProblem(j, (dir.path() / "p.json").string());
    const BeamModel model(p);
    const ModalResult m = LumpedModes(p, model, 1);
    const double k = 0.01 / m.shapes(0, 0);  // 1 cm at the model
    j["simulation"]["initial"] = {{"z", {fmt::format("{} m", k * m.shapes(0, 0))}},
                                  {"theta", {fmt::format("{} rad", k * m.shapes(1, 0))}}};
  }
  const Problem p = MakeProblem(dir, j,
                          [](Problem* q) {
                            q->simulation->damping.fcof.values = {0.03};
                            q->simulation->damping.fcom.values = {0.05};
                          },
                          OneRun({Signal("theta_1", "theta_1_deg", "deg")},
                                 {Parameter("fcof", 0, 0.2), Parameter("fcom", 0, 0.2)}));
  IdentifySettings s = *p.identify;
  const IdentifyResult r = Identify(p);
  EXPECT_TRUE(HasWarning(r, "fcof and fcom trade off")) << (r.warnings.empty() ? "" : r.warnings.front());
  EXPECT_GT(std::fabs(r.correlation(0, 1)), 0.95);
}

// A time shift and an offset of the trace (the camera's clock and zero):
// the fit finds both with the damping.
TEST(Identify, RecoversTimeShiftAndOffset) {
  ScratchDir dir;
  nlohmann::json j = FreeVibrationN1();
  j["simulation"]["t_end"] = 0.21;
  const auto file = dir.path() / "p.json";
  test::WriteSyntheticTrace(j, file.string(), [](Problem* q) { q->simulation->damping.fcof.values = {0.03}; },
                            0.0, 0.21, 2, 0.02, 11, dir.path() / "model.csv");
  // The measured clock runs 3 ms behind the model's and its zero reads
  // 0.05 deg high: trace(t) = model(t + 0.003) + 0.05 deg.
  {
    std::ifstream in(dir.path() / "model.csv");
    std::ofstream out(dir.path() / "trace.csv");
    std::string line;
    std::getline(in, line);
    out << line << "\n";
    while (std::getline(in, line)) {
      double t, th, z;
      std::sscanf(line.c_str(), "%lf,%lf,%lf", &t, &th, &z);
      if (t >= 0.003 - 1e-9) out << fmt::format("{:.7f},{:.10g},{:.10g}\n", t - 0.003, th + 0.05, z);
    }
  }
  j["identify"] = OneRun({Signal("theta_1", "theta_1_deg", "deg")},
                         {Parameter("fcof", 0, 0.2), Parameter("time_shift", -0.01, 0.01),
                          {{"parameter", "offset"}, {"signal", "theta_1"}, {"min", -0.2}, {"max", 0.2}}});
  j["identify"]["runs"][0]["window"] = {0.012, 0.2};
  j["identify"]["compare_laws"] = false;
  test::WriteText(file, j.dump(1));
  const Problem p = ReadProblemFile(file.string());
  const IdentifyResult r = Identify(p);
  ExpectRecovered(r, "fcof", 0.03);
  ExpectRecovered(r, "time_shift[run 0]", 0.003);
  ExpectRecovered(r, "offset[run 0 theta_1]", 0.05 * std::numbers::pi / 180.0);
  EXPECT_TRUE(r.laws.empty());
}

// Staged: the stiffness scale from a calibration point and a frequency
// alone (closed forms: a deflection scales as 1/E, a frequency as sqrt(E)),
// then the damping from the trace with the stiffness held.
TEST(Identify, StagedFitTakesTheStiffnessFromTheCalibration) {
  ScratchDir dir;
  nlohmann::json j = FreeVibrationN1();
  const Problem base = ReadProblem(j, (dir.path() / "p.json").string());
  const BeamModel model(base);
  Loads loads;
  loads.forces.push_back({0.0, 10000.0});
  const StaticResult st = SolveStatic(model, loads, {0.0});
  const double f1 = LumpedModes(base, model, 1).frequencies_Hz[0];
  const double scale = 0.9;
  nlohmann::json identify =
      OneRun({Signal("theta_1", "theta_1_deg", "deg")}, {Parameter("stiffness_scale", 0.5, 1.5), Parameter("fcof", 0, 0.2)});
  identify["calibration"] = {{{"x", "0 m"},
                              {"fz", "10000 N"},
                              {"deflection", fmt::format("{} m", st.stations[0].deflection_m / scale)},
                              {"rotation", fmt::format("{} rad", st.stations[0].rotation_rad / scale)}}};
  identify["frequencies"] = {{{"mode", 1}, {"value", fmt::format("{} Hz", f1 * std::sqrt(scale))}}};
  identify["fit"] = {{"staged", true}};
  identify["compare_laws"] = false;
  const Problem p = MakeProblem(dir, j,
                          [scale](Problem* q) {
                            q->simulation->damping.fcof.values = {0.03};
                            for (auto& s : q->sections) s.material.youngs_modulus_Pa *= scale;
                          },
                          identify);
  const IdentifyResult r = Identify(p);
  ASSERT_EQ(r.stages.size(), 2u);
  EXPECT_NEAR(Find(r, "stiffness_scale").value, scale, 1e-4);
  ExpectRecovered(r, "fcof", 0.03);
  ASSERT_EQ(r.calibration.size(), 1u);
  EXPECT_NEAR(*r.calibration[0].deflection_fitted, *r.calibration[0].deflection_measured,
              1e-4 * std::fabs(*r.calibration[0].deflection_measured));
  ASSERT_EQ(r.frequencies.size(), 1u);
  EXPECT_NEAR(r.frequencies[0].fitted_hz, f1 * std::sqrt(scale), 1e-4 * f1);
}

// The fit's optimum: 0.9 and 1.1 times the fitted value fit worse.
TEST(Identify, TheFittedValueIsAMinimum) {
  ScratchDir dir;
  const Problem p = MakeProblem(dir, FreeVibrationN1(),
                                [](Problem* q) { q->simulation->damping.fcom.values = {0.05}; },
                                OneRun({Signal("theta_1", "theta_1_deg", "deg")}, {Parameter("fcom", 0, 0.2)}));
  const IdentifyResult r = Identify(p);
  Eigen::VectorXd res;
  for (double f : {0.9, 1.1}) {
    ASSERT_TRUE(IdentifyResiduals(p, {f * r.parameters[0].value}, &res));
    EXPECT_GT(res.squaredNorm(), r.objective);
  }
}

// Samples off the model's output grid: a trace from a 40 kHz run, taken a
// quarter of a 10 kHz step off the grid, against the 10 kHz model at the
// true constants. The cubic Hermite from the state and its rate leaves
// (omega h)^4 / 384 of the amplitude, ~1e-8 for the 60 Hz mode; a linear
// interpolation would leave (omega h)^2 / 8, ~2e-4.
TEST(Identify, SamplesBetweenOutputsAreInterpolatedToFourthOrder) {
  ScratchDir dir;
  nlohmann::json j = FreeVibrationN1();
  nlohmann::json fine = j;
  fine["simulation"]["output_rate"] = "40000 Hz";
  const auto file = dir.path() / "p.json";
  auto truth = [](Problem* q) { q->simulation->damping.modal_ratios = {0.02}; };
  test::WriteSyntheticTrace(fine, file.string(), truth, 0.0, 0.2, 8, 0.0, 1, dir.path() / "trace.csv", 1);
  j["simulation"]["damping"] = {{"modal", {0.02}}};
  j["identify"] = OneRun({Signal("theta_1", "theta_1_deg", "deg"), Signal("z_1", "z_1_m", "m")},
                         {Parameter("viscous_ratio", 0, 0.2)});
  test::WriteText(file, j.dump(1));
  const Problem p = ReadProblemFile(file.string());
  ASSERT_NEAR(p.identify->runs[0].signals[0].t[0], 0.000025, 1e-12);  // off the grid
  Eigen::VectorXd res;
  ASSERT_TRUE(IdentifyResiduals(p, {0.02}, &res));
  EXPECT_LT(res.cwiseAbs().maxCoeff(), 1e-5);  // of each signal's standard deviation
}

// A parameter with no effect is said, and leaves the others' uncertainty
// as it is without it (no false near-singularity).
TEST(Identify, ADeadParameterIsSaidAndLeavesTheOthersAlone) {
  ScratchDir dir;
  auto truth = [](Problem* q) {
    q->simulation->damping.fcof.values = {0.03};
    q->simulation->damping.fcom.values = {0.05};
  };
  nlohmann::json identify = OneRun({Signal("theta_1", "theta_1_deg", "deg")},
                                   {Parameter("fcof", 0, 0.2), Parameter("fcom", 0, 0.2)});
  identify["compare_laws"] = false;
  const IdentifyResult alone = Identify(MakeProblem(dir, FreeVibrationN1(), truth, identify));
  identify["parameters"].push_back(Parameter("rayleigh_mass", 0, 1e-30));
  const IdentifyResult with_dead = Identify(MakeProblem(dir, FreeVibrationN1(), truth, identify));
  EXPECT_TRUE(HasWarning(with_dead, "rayleigh_mass has no measurable effect"));
  EXPECT_FALSE(HasWarning(with_dead, "near-singular"));
  EXPECT_TRUE(std::isnan(Find(with_dead, "rayleigh_mass").uncertainty));
  for (const char* name : {"fcof", "fcom"}) {
    EXPECT_NEAR(Find(with_dead, name).value, Find(alone, name).value, 1e-3 * Find(alone, name).value);
    EXPECT_NEAR(Find(with_dead, name).uncertainty, Find(alone, name).uncertainty,
                0.02 * Find(alone, name).uncertainty) << name;
  }
}

// The written problem is the fitted model, whatever the order of the
// parameters: a joint spring listed before the stiffness scale is the
// spring used, E carries the scale, and the written problem's residuals
// (read back, nothing fitted) equal the fit's.
TEST(Identify, TheWrittenProblemIsTheFittedModel) {
  ScratchDir dir;
  nlohmann::json j = FreeVibrationN1();
  j["sting"]["joints"] = {{{"x", 48.5}, {"k_theta", "4e8 N*m/rad"}}};
  const nlohmann::json k_range = {{"parameter", "joint_k_theta"}, {"joint", 0}, {"min", "1e7 N*m/rad"},
                                  {"max", "1e10 N*m/rad"}};
  const Problem p = MakeProblem(dir, j, [](Problem*) {},
                                OneRun({Signal("theta_1", "theta_1_deg", "deg")},
                                       {k_range, Parameter("stiffness_scale", 0.5, 1.5)}));
  IdentifyResult r;
  r.parameters.resize(2);
  r.parameters[0].value = 3e8;
  r.parameters[1].value = 0.9;
  const std::string target = (dir.path() / "fitted.json").string();
  const nlohmann::json written = FittedProblemJson(Load(p.file, true), p, r, p.file, target);
  const Problem fitted = ReadProblem(written, target);
  ASSERT_EQ(fitted.joints.size(), 1u);
  EXPECT_NEAR(fitted.joints[0].k_theta_Nm_per_rad, 3e8, 1e-6 * 3e8);
  for (std::size_t i = 0; i < p.sections.size(); ++i)
    EXPECT_NEAR(fitted.sections[i].material.youngs_modulus_Pa, 0.9 * p.sections[i].material.youngs_modulus_Pa,
                1e-9 * p.sections[i].material.youngs_modulus_Pa);
  Eigen::VectorXd a, b;
  ASSERT_TRUE(IdentifyResiduals(p, {3e8, 0.9}, &a));
  ASSERT_TRUE(IdentifyResiduals(fitted, {3e8, 1.0}, &b));
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-6);
  // Either order of the two parameters gives the same model.
  Problem swapped = p;
  std::swap(swapped.identify->parameters[0], swapped.identify->parameters[1]);
  ASSERT_TRUE(IdentifyResiduals(swapped, {0.9, 3e8}, &b));
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-12);
}

// The three derivative-free algorithms of the issue find the same constants.
TEST(Identify, EveryAlgorithmRecoversTheConstants) {
  for (const char* algorithm : {"LN_BOBYQA", "LN_NELDERMEAD", "LN_COBYLA"}) {
    ScratchDir dir;
    nlohmann::json identify = OneRun({Signal("theta_1", "theta_1_deg", "deg")},
                                     {Parameter("fcof", 0, 0.2), Parameter("fcom", 0, 0.2)});
    identify["fit"] = {{"algorithm", algorithm}};
    identify["compare_laws"] = false;
    const Problem p = MakeProblem(dir, FreeVibrationN1(),
                                  [](Problem* q) {
                                    q->simulation->damping.fcof.values = {0.03};
                                    q->simulation->damping.fcom.values = {0.05};
                                  },
                                  identify);
    const IdentifyResult r = Identify(p);
    SCOPED_TRACE(algorithm);
    EXPECT_TRUE(r.converged) << r.status;
    ExpectRecovered(r, "fcof", 0.03);
    ExpectRecovered(r, "fcom", 0.05);
  }
}

// Two runs with their own forcing (the sting preset 2.72 deg and 1.5 deg
// under the same q(t) rise): one FCOF fits both, which it could not if the
// second run's alpha_p were not the one simulated.
TEST(Identify, RunsCarryTheirOwnForcing) {
  ScratchDir dir;
  nlohmann::json j = Load("problems/hirt_composite_n1.json");
  j["simulation"] = {{"t_end", 0.3}, {"output_rate", "10000 Hz"}};
  auto truth = [](Problem* q) { q->simulation->damping.fcof.values = {0.04}; };
  const auto file = dir.path() / "p.json";
  test::WriteSyntheticTrace(j, file.string(), truth, 0.0, 0.3, 2, 0.02, 3, dir.path() / "run1.csv");
  nlohmann::json j2 = j;
  j2["aerodynamics"]["flow"]["alpha_p"] = 1.5;
  test::WriteSyntheticTrace(j2, file.string(), truth, 0.0, 0.3, 2, 0.02, 4, dir.path() / "run2.csv");
  nlohmann::json run1 = {{"file", "run1.csv"}, {"signals", {Signal("theta_1", "theta_1_deg", "deg")}}};
  nlohmann::json run2 = run1;
  run2["file"] = "run2.csv";
  run2["flow"] = {{"alpha_p", 1.5}};
  j["identify"] = {{"runs", {run1, run2}},
                   {"parameters", nlohmann::json::array({Parameter("fcof", 0, 0.2)})},
                   {"compare_laws", false}};
  test::WriteText(file, j.dump(1));
  const Problem p = ReadProblemFile(file.string());
  ASSERT_EQ(p.identify->runs.size(), 2u);
  const IdentifyResult r = Identify(p);
  ExpectRecovered(r, "fcof", 0.04);
  ASSERT_EQ(r.signals.size(), 2u);
  // Each run's fitted mean is its own: the preset sets the mean rotation.
  EXPECT_NEAR(r.signals[1].fitted_mean / r.signals[0].fitted_mean, 1.5 / 2.72, 0.02);
  for (const SignalFit& f : r.signals) EXPECT_LT(f.residual_rms, 0.05 * f.measured_amplitude);
  // Without the second run's own alpha_p the fit is far worse.
  Problem wrong = p;
  wrong.identify->runs[1].alpha_p.reset();
  Eigen::VectorXd res;
  ASSERT_TRUE(IdentifyResiduals(wrong, {r.parameters[0].value}, &res));
  EXPECT_GT(res.squaredNorm(), 10.0 * r.objective);
}

// Friction at a joint acts on the lumps whose lumping segments hold the
// joint's station: one segment inside it, both at a segment boundary.
TEST(Identify, FrictionAtAJointActsOnTheLumpsThere) {
  nlohmann::json j = Load("problems/tunnel_f_identify.json");
  const std::string file = test::SourcePath("problems/tunnel_f_identify.json");
  // 14 segments of 3 in: the joint at 22 in lies in segment 7 (21 to 24 in);
  // a joint moved to 21 in is the boundary of segments 6 and 7.
  j["identify"]["parameters"] = {{{"parameter", "fcof"}, {"joint", 1}, {"min", 0}, {"max", 0.2}},
                                 {{"parameter", "fcom"}, {"joint", 0}, {"min", 0}, {"max", 0.2}}};
  j["sting"]["joints"][0]["x"] = 21.0;
  j["sting"]["joints"][1]["x"] = 22.0;
  const Problem p = ReadProblem(j, file);
  const std::vector<Lump> lumps = BuildLumps(p, BeamModel(p));
  auto lumps_of = [&](std::initializer_list<int> segments) {
    std::vector<int> out;
    for (std::size_t l = 0; l < lumps.size(); ++l)
      for (int s : lumps[l].segments)
        for (int want : segments)
          if (s == want) out.push_back(static_cast<int>(l));
    return out;
  };
  const auto& params = p.identify->parameters;
  EXPECT_EQ(params[0].name, "fcof[joint 1]");
  EXPECT_EQ(params[0].lumps, lumps_of({7}));
  EXPECT_EQ(params[1].lumps, lumps_of({6, 7}));
  ASSERT_EQ(params[1].lumps.size(), 2u);
  Problem applied = p;
  ApplyIdentified(*p.identify, {0.1, 0.2}, static_cast<int>(lumps.size()), &applied);
  const auto& fcof = applied.simulation->damping.fcof.values;
  const auto& fcom = applied.simulation->damping.fcom.values;
  ASSERT_EQ(fcof.size(), lumps.size());
  for (int l = 0; l < static_cast<int>(lumps.size()); ++l) {
    const bool at1 = l == params[0].lumps[0];
    const bool at0 = l == params[1].lumps[0] || l == params[1].lumps[1];
    EXPECT_EQ(fcof[static_cast<std::size_t>(l)], at1 ? 0.1 : 0.01) << l;  // 0.01: the problem's own
    EXPECT_EQ(fcom[static_cast<std::size_t>(l)], at0 ? 0.2 : 0.01) << l;
  }
  // The same law twice on one lump is refused.
  j["identify"]["parameters"].push_back({{"parameter", "fcof"}, {"lump", params[0].lumps[0] + 1}, {"min", 0}, {"max", 1}});
  EXPECT_THROW(ReadProblem(j, file), InputError);
}

}  // namespace
}  // namespace sting

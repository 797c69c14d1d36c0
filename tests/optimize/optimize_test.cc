// The optimiser against closed forms and against itself:
// - the minimum-compliance solid cantilever under a tip load at fixed
//   volume, whose continuous optimum r ~ x^(1/3) (x from the tip) has the
//   tip deflection delta* = 108 pi F L^5 / (125 E V^2) (derivation below);
// - Ipopt, SLSQP and COBYLA on the same smooth problem;
// - the finite-difference gradients against analytic derivatives of a
//   hollow cylinder's tip deflection, mass and root stress;
// - material enumeration against a brute-force loop; threads against one.
//
// Closed form. With M = m = x (unit tip load, x from the tip), I = pi r^4/4:
//   delta = (4 F / (E pi)) int_0^L x^2 / r^4 dx,  V = pi int_0^L r^2 dx.
// Stationarity of delta + lambda V in r(x): x^2 / r^5 ~ r, r = c x^(1/3);
// V = (3/5) pi c^2 L^(5/3), and delta* = 108 pi F L^5 / (125 E V^2): 0.648
// of the uniform cylinder's 4 pi F L^5 / (3 E V^2) of the same volume.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "sting/beam/beam_model.h"
#include "sting/beam/statics.h"
#include "sting/io/problem_reader.h"
#include "sting/optimize/evaluator.h"
#include "sting/optimize/optimizer.h"
#include "optimize/gradient_samples.h"

namespace sting {
namespace {

constexpr double kPi = std::numbers::pi;

// A solid steel cantilever of `n` equal frustums, L = 1 m, a 1 kN tip load,
// its n + 1 node radii free in [r_min, 0.08 m] and continuous, the volume of
// a 30 mm cylinder as the mass budget; minimise the tip deflection.
nlohmann::json CantileverProblem(int n, const std::string& library, const std::string& algorithm,
                                 double r_min = 0.002) {
  nlohmann::json sections = nlohmann::json::array();
  for (int k = 0; k < n; ++k)
    sections.push_back({{"length", 1.0 / n}, {"r_start", 0.03}, {"r_end", 0.03}, {"material", "steel"}});
  nlohmann::json vars = nlohmann::json::array(), links = nlohmann::json::array();
  for (int k = 0; k < n; ++k)
    vars.push_back({{"section", k}, {"field", "r_start"}, {"min", r_min}, {"max", 0.08}});
  vars.push_back({{"section", n - 1}, {"field", "r_end"}, {"min", r_min}, {"max", 0.08}});
  for (int k = 0; k + 1 < n; ++k)
    links.push_back({{"section", k}, {"field", "r_end"},
                     {"equals", {{"section", k + 1}, {"field", "r_start"}}}});
  const double rho = 0.281 * 4.4482216152605 / std::pow(0.0254, 3) / 9.80665;  // steel, kg/m^3
  const double V = kPi * 0.03 * 0.03 * 1.0;
  nlohmann::json solver = {{"library", library}, {"tolerance", 1e-10}, {"max_evaluations", 5000}};
  if (library == "nlopt") solver["algorithm"] = algorithm;
  return {{"units", "SI"},
          {"sting", {{"sections", sections}}},
          {"load_cases", {{{"name", "tip"}, {"forces", {{{"x", 0.0}, {"fz", 1000.0}}}}}}},
          {"lumping", {{"segments", 4}}},
          {"optimize",
           {{"variables", vars},
            {"links", links},
            {"objective", {{"type", "tip_deflection"}, {"load_case", "tip"}}},
            {"constraints", {{"max_mass", rho * V}}},
            {"solver", solver}}}};
}

double ClosedFormOptimum(const Problem& p) {
  const double E = p.sections[0].material.youngs_modulus_Pa;
  const double V = kPi * 0.03 * 0.03;
  return 108.0 * kPi * 1000.0 / (125.0 * E * V * V);
}

CandidateResult SolveOnly(const Problem& p) {
  return SolveCandidate(p, OwnMaterials(p), ObjectiveScales(p));
}

TEST(Optimize, MinimumComplianceCantileverApproachesTheContinuousOptimum) {
  const Problem p = ReadProblem(CantileverProblem(32, "nlopt", "LD_SLSQP"), "cantilever");
  const CandidateResult r = SolveOnly(p);
  ASSERT_TRUE(r.feasible) << r.status << " " << r.error;
  const double delta = r.evaluation.tip_deflection_m;
  const double star = ClosedFormOptimum(p);
  // No design of the family beats the continuous optimum; 32 frustums come
  // within 0.5 % of it.
  EXPECT_GT(delta, star * (1 - 1e-9));
  EXPECT_LT(delta / star - 1.0, 5e-3) << delta << " vs " << star;
  RecordProperty("delta_over_closed_form", std::to_string(delta / star));
  // The uniform start was 1/0.648 = 1.54 times worse.
  const double E = p.sections[0].material.youngs_modulus_Pa, V = kPi * 0.03 * 0.03;
  EXPECT_NEAR(star / (4 * kPi * 1000.0 / (3 * E * V * V)), 0.648, 1e-12);
  // The profile follows c x^(1/3) away from the tip (within 2 % beyond 0.25 L).
  const double c = std::sqrt(5.0 * V / (3.0 * kPi));
  const DesignSpace space(p, r.materials);
  const Problem design = space.Apply(r.x);
  for (std::size_t k = 8; k < design.sections.size(); ++k) {
    const double x = static_cast<double>(k) / 32.0;
    EXPECT_NEAR(design.sections[k].r_start_m / (c * std::cbrt(x)), 1.0, 0.02) << "x = " << x;
  }
  // The volume budget is active.
  EXPECT_NEAR(r.evaluation.constraints.back().value, 0.0, 1e-7);
}

TEST(Optimize, IpoptSlsqpAndCobylaReachTheSameOptimum) {
  const Problem slsqp = ReadProblem(CantileverProblem(8, "nlopt", "LD_SLSQP"), "c8");
  const Problem ipopt = ReadProblem(CantileverProblem(8, "ipopt", ""), "c8");
  const Problem cobyla = ReadProblem(CantileverProblem(8, "nlopt", "LN_COBYLA"), "c8");
  const CandidateResult a = SolveOnly(slsqp), b = SolveOnly(ipopt), c = SolveOnly(cobyla);
  ASSERT_TRUE(a.feasible && b.feasible && c.feasible) << a.status << b.status << c.status;
  EXPECT_NEAR(b.evaluation.objective / a.evaluation.objective, 1.0, 1e-4)
      << a.status << " / " << b.status;
  EXPECT_NEAR(c.evaluation.objective / a.evaluation.objective, 1.0, 1e-2) << c.status;
  EXPECT_EQ(b.multipliers.size(), b.evaluation.constraints.size())
      << b.status << " " << b.error << " " << b.evaluation.max_violation << " " << b.feasible;
  EXPECT_TRUE(a.multipliers.empty());
  // Ipopt's multiplier of the active volume budget is positive.
  EXPECT_GT(b.multipliers.back(), 0.0);
}

// One hollow steel cylinder (L = 1.2 m, hole 5 mm, its radius free and
// r_end linked to it) under a 2 kN tip load, with mass and stress budgets.
Problem HollowCylinder(double r) {
  nlohmann::json j = {
      {"units", "SI"},
      {"sting", {{"sections", {{{"length", 1.2}, {"r_start", r}, {"r_end", r}, {"r_hole", 0.005},
                                {"material", "steel"}}}}}},
      {"load_cases", {{{"name", "tip"}, {"forces", {{{"x", 0.0}, {"fz", 2000.0}}}}}}},
      {"optimize",
       {{"variables", {{{"section", 0}, {"field", "r_start"}, {"min", 0.01}, {"max", 0.05}}}},
        {"links", {{{"section", 0}, {"field", "r_end"}, {"equals", {{"section", 0}, {"field", "r_start"}}}}}},
        {"objective", {{"type", "tip_deflection"}, {"scale", 1.0}}},
        {"constraints", {{"stress", true}, {"max_mass", 30.0}}}}}};
  return ReadProblem(j, "hollow");
}

TEST(Optimize, FiniteDifferenceGradientsMatchAnalyticDerivatives) {
  for (double r : {0.013, 0.021, 0.0337, 0.046}) {
    const Problem p = HollowCylinder(r);
    const DesignSpace space(p, {});
    Evaluator ev(space, {1.0});
    Eigen::VectorXd x(1);
    x << r;
    const Evaluation e = ev.Evaluate(x);
    ASSERT_TRUE(e.ok) << e.error;
    Eigen::VectorXd g;
    Eigen::MatrixXd J;
    ev.Gradients(x, e, &g, &J);
    const Material& m = p.sections[0].material;
    const double L = 1.2, F = 2000.0, rh = 0.005;
    const double I = kPi / 4 * (std::pow(r, 4) - std::pow(rh, 4)), dI = kPi * r * r * r;
    const double delta = F * L * L * L / (3 * m.youngs_modulus_Pa * I);
    EXPECT_NEAR(e.tip_deflection_m / delta, 1.0, 1e-12);
    EXPECT_NEAR(g(0) / (-delta * dI / I), 1.0, 1e-6) << "r = " << r;
    // The constraints: wall, stress at the root, mass.
    ASSERT_EQ(e.constraints.size(), 3u);
    const double allow = m.yield_stress_Pa;
    const double dsigma = F * L * (I - r * dI) / (I * I);
    EXPECT_EQ(e.constraints[1].kind, ConstraintKind::kStress);
    EXPECT_NEAR(e.constraints[1].quantity / (F * L * r / I), 1.0, 1e-12);
    EXPECT_NEAR(J(1, 0) / (dsigma / allow), 1.0, 1e-6);
    const double dm = m.density_kg_per_m3 * 2 * kPi * r * L;
    EXPECT_EQ(e.constraints[2].kind, ConstraintKind::kMass);
    EXPECT_NEAR(J(2, 0) / (dm / 30.0), 1.0, 1e-6);
  }
}

Problem Sizing() {
  return ReadProblemFile(std::string(STING_SOURCE_DIR) + "/problems/hirt_sizing.json");
}

TEST(Optimize, EnumerationReturnsTheBruteForceWinner) {
  Problem p = Sizing();
  p.optimize->solver.threads = 2;
  const OptimizeResult r = Optimize(p);
  ASSERT_EQ(r.candidates.size(), 8u);
  EXPECT_EQ(r.method, "enumeration");
  const std::vector<double> scales = ObjectiveScales(p);
  int best = -1;
  double best_f = 0.0;
  std::vector<int> best_m;
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b)
      for (int c = 0; c < 2; ++c) {
        const CandidateResult s = SolveCandidate(p, {a, b, c}, scales);
        if (s.feasible && (best < 0 || s.evaluation.objective < best_f)) {
          best = 4 * a + 2 * b + c;
          best_f = s.evaluation.objective;
          best_m = s.materials;
        }
      }
  ASSERT_GE(best, 0);
  const CandidateResult& w = r.candidates[static_cast<std::size_t>(r.winner)];
  EXPECT_TRUE(w.feasible);
  EXPECT_EQ(w.materials, best_m);
  EXPECT_NEAR(w.evaluation.objective, best_f, 1e-12 * std::fabs(best_f));
  // One thread gives the same candidates.
  p.optimize->solver.threads = 1;
  const OptimizeResult one = Optimize(p);
  for (std::size_t i = 0; i < one.candidates.size(); ++i) {
    EXPECT_EQ(one.candidates[i].materials, r.candidates[i].materials);
    EXPECT_DOUBLE_EQ(one.candidates[i].evaluation.objective, r.candidates[i].evaluation.objective);
  }
}

TEST(Optimize, CoordinateDescentBeyondTheEnumerationLimit) {
  Problem p = Sizing();
  p.optimize->solver.max_enumeration = 4;
  // Start from the all-carbide sting (infeasible: its root cannot meet the
  // weight budget): the descent must move.
  for (Section& s : p.sections) s.material = p.optimize->materials[0].candidates[1];
  ASSERT_EQ(p.sections[2].material.name, "carbide");
  const OptimizeResult r = Optimize(p);
  EXPECT_EQ(r.method, "coordinate descent");
  EXPECT_EQ(r.candidates.front().material_names, (std::vector<std::string>{"carbide", "carbide", "carbide"}));
  EXPECT_FALSE(r.candidates.front().feasible);
  EXPECT_GT(r.candidates.size(), 3u);
  // No assignment is solved twice, and the winner is the best of those tried.
  for (std::size_t i = 0; i < r.candidates.size(); ++i)
    for (std::size_t j = 0; j < i; ++j) EXPECT_NE(r.candidates[i].materials, r.candidates[j].materials);
  const CandidateResult& w = r.candidates[static_cast<std::size_t>(r.winner)];
  ASSERT_TRUE(w.feasible);
  EXPECT_EQ(w.material_names[2], "steel");
  for (const auto& c : r.candidates)
    if (c.feasible) {
      EXPECT_LE(w.evaluation.objective, c.evaluation.objective);
    }
}

// The converged finite-element reference frequency of a uniform solid
// cylinder (no masses) against Euler-Bernoulli's (beta L)^2 = 3.5160 within
// the rotary-inertia correction, (r/L)^2 small.
TEST(Optimize, ReferenceFrequencyConstraint) {
  nlohmann::json j = {
      {"units", "SI"},
      {"sting", {{"sections", {{{"length", 1.0}, {"r_start", 0.02}, {"r_end", 0.02}, {"material", "steel"}}}}}},
      {"load_cases", {{{"name", "tip"}, {"forces", {{{"x", 0.0}, {"fz", 100.0}}}}}}},
      {"optimize",
       {{"variables", {{{"section", 0}, {"field", "r_start"}, {"min", 0.01}, {"max", 0.05}}}},
        {"links", {{{"section", 0}, {"field", "r_end"}, {"equals", {{"section", 0}, {"field", "r_start"}}}}}},
        {"constraints", {{"min_frequency", 10.0}, {"frequency_model", "reference"}}}}}};
  const Problem p = ReadProblem(j, "reference");
  const DesignSpace space(p, {});
  Evaluator ev(space, ObjectiveScales(p));
  const Evaluation e = ev.Evaluate(space.initial());
  ASSERT_TRUE(e.ok) << e.error;
  const Material& m = p.sections[0].material;
  const double EI = m.youngs_modulus_Pa * kPi / 4 * std::pow(0.02, 4);
  const double mu = m.density_kg_per_m3 * kPi * 0.02 * 0.02;
  const double f_eb = 3.5160152561 / (2 * kPi) * std::sqrt(EI / mu);
  const ConstraintValue& c = e.constraints.back();
  ASSERT_EQ(c.name, "frequency");
  EXPECT_NEAR(c.quantity / f_eb, 1.0, 1e-3);
  EXPECT_LT(c.quantity, f_eb);  // rotary inertia lowers it
  EXPECT_NEAR(c.value, 1.0 - c.quantity / 10.0, 1e-15);
}

TEST(Optimize, StressConstraintIsTheContinuousMaximum) {
  // The stress constraint of each section equals the largest stress found
  // on a fine grid of stations (never below it), at the optimum.
  Problem p = Sizing();
  const CandidateResult r = SolveCandidate(p, {1, 0, 0}, ObjectiveScales(p));
  const DesignSpace space(p, r.materials);
  const Problem design = space.Apply(r.x);
  const BeamModel model(design);
  StaticOptions so;
  for (int i = 1; i < 4000; ++i) so.extra_stations_m.push_back(design.Length() * i / 4000.0);
  const StaticResult s = SolveLoadCase(design, model, design.load_cases[0], so);
  std::vector<double> grid(design.sections.size(), 0.0);
  for (const auto& st : s.stations)
    if (st.on_sting) grid[static_cast<std::size_t>(st.section)] = std::max(grid[static_cast<std::size_t>(st.section)], st.stress_Pa);
  int checked = 0;
  for (const auto& c : r.evaluation.constraints) {
    if (c.kind != ConstraintKind::kStress) continue;
    const auto k = static_cast<std::size_t>(c.section);
    EXPECT_GE(c.quantity, grid[k] * (1 - 1e-12));
    EXPECT_LT(c.quantity, grid[k] * (1 + 2e-3));
    ++checked;
  }
  EXPECT_EQ(checked, 3);
}

// Two solid steel cylinders (r1 = 20 mm at the tip, r2 = 35 mm at the
// root) of total length L = 1.5 m under a tip load F; the split a (the tip
// cylinder's length) trades deflection against mass:
//   delta(a) = F/(3E) [a^3/I1 + (L^3 - a^3)/I2],
//   m(a) = rho pi [r1^2 a + r2^2 (L - a)],
// and J = w1 delta/s1 + w2 m/s2 is least where dJ/da = 0:
//   a* = sqrt(w2 rho pi (r2^2 - r1^2) E s1 / (w1 s2 F (1/I1 - 1/I2))).
nlohmann::json SplitProblem(const std::string& library, const std::string& algorithm) {
  nlohmann::json solver = {{"library", library}, {"tolerance", 1e-12}};
  if (!algorithm.empty()) solver["algorithm"] = algorithm;
  return {{"units", "SI"},
          {"sting", {{"sections", {{{"length", 0.5}, {"r_start", 0.02}, {"r_end", 0.02}, {"material", "steel"}},
                                   {{"length", 1.0}, {"r_start", 0.035}, {"r_end", 0.035}, {"material", "steel"}}}}}},
          {"load_cases", {{{"name", "tip"}, {"forces", {{{"x", 0.0}, {"fz", 500.0}}}}}}},
          {"optimize",
           {{"variables", {{{"section", 0}, {"field", "length"}, {"min", 0.05}, {"max", 1.45}},
                           {{"section", 1}, {"field", "length"}, {"min", 0.05}, {"max", 1.45}}}},
            {"objective", {{{"type", "tip_deflection"}, {"weight", 1.0}, {"scale", 0.01}},
                           {{"type", "mass"}, {"weight", 2.0}, {"scale", 30.0}}}},
            {"constraints", {{"total_length", 1.5}}},
            {"solver", solver}}}};
}

TEST(Optimize, LengthSplitUnderTotalLengthMatchesTheClosedForm) {
  for (const auto& [library, algorithm] :
       std::vector<std::pair<std::string, std::string>>{{"nlopt", "LD_SLSQP"}, {"ipopt", ""},
                                                        {"nlopt", "LN_COBYLA"}}) {
    const Problem p = ReadProblem(SplitProblem(library, algorithm), "split");
    const CandidateResult r = SolveOnly(p);
    ASSERT_TRUE(r.feasible) << library << " " << algorithm << " " << r.status;
    const Material& m = p.sections[0].material;
    const double E = m.youngs_modulus_Pa, rho = m.density_kg_per_m3, F = 500.0;
    const double I1 = kPi / 4 * std::pow(0.02, 4), I2 = kPi / 4 * std::pow(0.035, 4);
    const double a_star = std::sqrt(2.0 * rho * kPi * (0.035 * 0.035 - 0.02 * 0.02) * E * 0.01 /
                                    (30.0 * F * (1 / I1 - 1 / I2)));
    ASSERT_GT(a_star, 0.1);
    ASSERT_LT(a_star, 1.4);
    const double tol = algorithm == "LN_COBYLA" ? 1e-3 : 1e-5;
    EXPECT_NEAR(r.x(0) / a_star, 1.0, tol) << library << " " << algorithm;
    EXPECT_NEAR(r.x(0) + r.x(1), 1.5, 1e-8);
    const double delta = F / (3 * E) * (std::pow(a_star, 3) / I1 + (std::pow(1.5, 3) - std::pow(a_star, 3)) / I2);
    const double mass = rho * kPi * (0.02 * 0.02 * a_star + 0.035 * 0.035 * (1.5 - a_star));
    EXPECT_NEAR(r.evaluation.objective / (delta / 0.01 + 2.0 * mass / 30.0), 1.0, 10 * tol * tol + 1e-9);
    ASSERT_EQ(r.evaluation.constraints.back().name, "total_length");
  }
}

// A massless solid steel sting (L = 1 m) carrying a 50 kg model of pitch
// inertia 0.4 kg m^2 at its tip: the first lumped frequency solves
// det(K - w^2 diag(m, I)) = 0 with the tip stiffness EI/L^3 [12 6L; 6L 4L^2]
// -- the frequency of the one lump. Maximised with the sting's own mass at
// most 20 kg, the radius goes to the budget: r* = sqrt(20 / (rho pi L)).
TEST(Optimize, MaximumFrequencyUnderAMassBudget) {
  for (const std::string algorithm : {"LD_SLSQP", "LD_MMA", "LD_CCSAQ", "GN_ISRES"}) {
    nlohmann::json j = {
        {"units", "SI"},
        {"sting", {{"sections", {{{"length", 1.0}, {"r_start", 0.02}, {"r_end", 0.02}, {"material", "steel"}}}}}},
        {"masses", {{{"name", "model"}, {"x", 0.0}, {"mass", 50.0}, {"Iy_cg", 0.4}}}},
        {"lumping", {{"segments", 0}}},
        {"optimize",
         {{"variables", {{{"section", 0}, {"field", "r_start"}, {"min", 0.01}, {"max", 0.06}}}},
          {"links", {{{"section", 0}, {"field", "r_end"}, {"equals", {{"section", 0}, {"field", "r_start"}}}}}},
          {"objective", "frequency"},
          {"constraints", {{"max_mass", 20.0}}},
          {"solver", {{"algorithm", algorithm}, {"tolerance", 1e-10},
                      {"max_evaluations", algorithm == "GN_ISRES" ? 3000 : 500}}}}}};
    const Problem p = ReadProblem(j, "frequency");
    const CandidateResult r = SolveOnly(p);
    ASSERT_TRUE(r.feasible) << algorithm << " " << r.status;
    const Material& m = p.sections[0].material;
    const double r_star = std::sqrt(20.0 / (m.density_kg_per_m3 * kPi));
    const double tol = algorithm == "GN_ISRES" ? 1e-3 : 1e-7;
    EXPECT_NEAR(r.x(0) / r_star, 1.0, tol) << algorithm;
    const double EI = m.youngs_modulus_Pa * kPi / 4 * std::pow(r_star, 4);
    const double k11 = 12 * EI, k12 = 6 * EI, k22 = 4 * EI, M = 50.0, I = 0.4;  // L = 1
    // (k11 - l M)(k22 - l I) - k12^2 = 0: M I l^2 - (k11 I + k22 M) l + k11 k22 - k12^2 = 0.
    const double b = k11 * I + k22 * M, c = k11 * k22 - k12 * k12;
    const double lambda = (b - std::sqrt(b * b - 4 * M * I * c)) / (2 * M * I);
    EXPECT_NEAR(r.evaluation.frequency_Hz / (std::sqrt(lambda) / (2 * kPi)), 1.0, 4 * tol) << algorithm;
    // Maximised: the objective is minus the frequency over its initial value.
    EXPECT_LT(r.evaluation.objective, -1.0);
  }
}

TEST(Optimize, BrittleSafetyFactorSetsTheCarbideAllowable) {
  nlohmann::json j = nlohmann::json::parse(
      R"({"units": "US", "sting": {"sections": [
            {"length": 40, "r_start": 1.5, "r_end": 1.5, "material": "carbide"},
            {"length": 40, "r_start": 2.0, "r_end": 2.0, "material": "steel"}]},
          "load_cases": [{"name": "c", "forces": [{"x": 0, "fz": 5000}]}],
          "optimize": {"variables": [{"section": 0, "field": "r_start", "min": 1, "max": 2}],
                       "constraints": {"stress": true, "brittle_safety_factor": 1.5}}})");
  const Problem p = ReadProblem(j, "brittle");
  const DesignSpace space(p, {});
  Evaluator ev(space, ObjectiveScales(p));
  const Evaluation e = ev.Evaluate(space.initial());
  ASSERT_TRUE(e.ok) << e.error;
  int found = 0;
  for (const auto& c : e.constraints) {
    if (c.kind != ConstraintKind::kStress) continue;
    const bool carbide = c.name.find("section 0") != std::string::npos;
    const double yield = (carbide ? 124e3 : 250e3) * 6894.757293168361;
    EXPECT_NEAR(c.limit / (carbide ? yield / 1.5 : yield), 1.0, 1e-12) << c.name;
    ++found;
  }
  EXPECT_EQ(found, 2);
}

TEST(Optimize, MultistartKeepsTheBestStart) {
  Problem p = ReadProblem(CantileverProblem(6, "nlopt", "LD_SLSQP"), "c6");
  const CandidateResult one = SolveOnly(p);
  p.optimize->solver.multistart = 3;
  const CandidateResult four = SolveOnly(p);
  EXPECT_EQ(four.starts, 4);
  ASSERT_TRUE(four.feasible);
  EXPECT_LE(four.evaluation.objective, one.evaluation.objective * (1 + 1e-6));
  EXPECT_NEAR(four.evaluation.objective / one.evaluation.objective, 1.0, 1e-4);
}

// The analytic sensitivities (sensitivities.cc) against central finite
// differences of the exact analyses, on random designs of the HIRT sizing
// study (stress, lumped frequency, mass, envelope, wall, divergence) and of
// a hollow tapered sting with the hole free and
// a frequency objective: 1e-6 relative to the row's scale.
void CompareGradients(const Problem& p, const std::vector<int>& materials, unsigned seed,
                      int designs, int* analytic_rows) {
  const DesignSpace space(p, materials);
  Evaluator ev(space, ObjectiveScales(p));
  std::mt19937 rng(seed);
  for (int trial = 0; trial < designs; ++trial) {
    const GradientSample g = SampleGradients(ev, space, rng);
    ASSERT_TRUE(g.e.ok) << g.e.error;
    const Evaluation& e = g.e;
    const Eigen::VectorXd &ga = g.ga, &gf = g.gf;
    const Eigen::MatrixXd &Ja = g.Ja, &Jf = g.Jf;
    const auto& done = g.done;
    const double gs = std::max(gf.cwiseAbs().maxCoeff(), 1e-12);
    for (int i = 0; i < space.size(); ++i) {
      if (done[static_cast<std::size_t>(i)][0]) ++*analytic_rows;
      EXPECT_NEAR(ga(i), gf(i), 1e-6 * gs) << "objective, variable " << i;
      for (std::size_t j = 0; j < e.constraints.size(); ++j) {
        const auto jj = static_cast<Eigen::Index>(j);
        if (done[static_cast<std::size_t>(i)][j + 1]) ++*analytic_rows;
        const double rs = std::max(Jf.row(jj).cwiseAbs().maxCoeff(), 1e-12);
        EXPECT_NEAR(Ja(jj, i), Jf(jj, i), 1e-6 * rs) << e.constraints[j].name << ", variable " << i;
      }
    }
  }
}

TEST(Optimize, AnalyticGradientsAgreeWithCentralDifferences) {
  const Problem sizing = Sizing();
  int rows = 0;
  for (int a = 0; a < 2; ++a) CompareGradients(sizing, {a, 1 - a, 0}, 11u + static_cast<unsigned>(a), 4, &rows);
  // Every row is analytic: 3 variables x (objective + 3 walls + 4 envelope
  // nodes + 3 stresses + frequency + mass + divergence) per design.
  EXPECT_EQ(rows, 2 * 4 * 3 * 14);
  nlohmann::json j = nlohmann::json::parse(R"({
    "units": "SI",
    "sting": {"sections": [
      {"length": 0.6, "r_start": 0.02, "r_end": 0.03, "r_hole": 0.006, "material": "steel"},
      {"length": 0.9, "r_start": 0.03, "r_end": 0.045, "r_hole": 0.006, "material": "carbide"}]},
    "masses": [{"name": "model", "x": 0, "mass": 30, "Iy_cg": 0.5, "cg": [-0.1, 0.01]}],
    "load_cases": [{"name": "c", "forces": [{"x": 0, "fz": 3000}, {"x": 0.4, "fz": -500}],
                    "moments": [{"x": 0.2, "my": 150}]}],
    "lumping": {"segments": 6},
    "optimize": {
      "variables": [{"section": 0, "field": "r_start", "min": 0.015, "max": 0.03},
                    {"section": 0, "field": "r_end", "min": 0.02, "max": 0.04},
                    {"section": 0, "field": "r_hole", "min": 0.002, "max": 0.01},
                    {"section": 1, "field": "r_end", "min": 0.035, "max": 0.06}],
      "links": [{"section": 1, "field": "r_start", "equals": {"section": 0, "field": "r_end"}},
                {"section": 1, "field": "r_hole", "equals": {"section": 0, "field": "r_hole"}}],
      "objective": [{"type": "frequency"}, {"type": "tip_rotation", "weight": 0.5}, {"type": "mass", "weight": 0.1}],
      "constraints": {"stress": true, "min_frequency": 5, "max_mass": 40, "min_wall": 0.004,
                      "envelope": [{"x": 0, "r_max": 0.035}, {"x": 1.0, "r_max": 0.05}, {"x": 1.5, "r_max": 0.07}],
                      "max_tip_deflection": 0.05, "max_tip_rotation": {"value": 5, "load_case": "c"}}}})");
  rows = 0;
  CompareGradients(ReadProblem(j, "tapered"), {}, 5u, 6, &rows);
  // All analytic: 4 variables x (objective + 2 walls + 3 envelope nodes and
  // 1 envelope point + 2 stresses + 2 tip limits + frequency + mass) per
  // design.
  EXPECT_EQ(rows, 6 * 4 * 13);
}

// The lightest uniform solid cylinder (L = 1 m, steel) whose tip under a
// 1 kN tip force moves at most delta, or turns at most theta: with
// I = pi r^4 / 4, delta = F L^3 / (3 E I) and theta = F L^2 / (2 E I), so
//   r*(delta) = (4 F L^3 / (3 pi E delta))^(1/4),
//   r*(theta) = (2 F L^2 / (pi E theta))^(1/4),
// the mass falls with r and the limit is active there. A second load case
// (a tip moment) bends it the other way and further: the limit given
// {"value", "load_case"} holds under the named case only.
nlohmann::json TipLimitedCylinder(const nlohmann::json& constraints, const std::string& library) {
  nlohmann::json solver = {{"library", library}, {"tolerance", 1e-10}, {"max_evaluations", 2000}};
  if (library == "nlopt") solver["algorithm"] = "LD_SLSQP";
  return {{"units", "SI"},
          {"sting", {{"sections", {{{"length", 1.0}, {"r_start", 0.04}, {"r_end", 0.04}, {"material", "steel"}}}}}},
          {"load_cases",
           {{{"name", "tip"}, {"forces", {{{"x", 0.0}, {"fz", 1000.0}}}}},
            {{"name", "moment"}, {"moments", {{{"x", 0.0}, {"my", -5000.0}}}}}}},
          {"optimize",
           {{"variables", {{{"section", 0}, {"field", "r_start"}, {"min", 0.005}, {"max", 0.08}}}},
            {"links", {{{"section", 0}, {"field", "r_end"}, {"equals", {{"section", 0}, {"field", "r_start"}}}}}},
            {"objective", "mass"},
            {"constraints", constraints},
            {"solver", solver}}}};
}

// The names of the rows that are not the walls' (always there).
std::vector<std::string> NonWallRows(const Evaluation& e) {
  std::vector<std::string> names;
  for (const auto& c : e.constraints)
    if (c.kind != ConstraintKind::kWall) names.push_back(c.name);
  return names;
}

const ConstraintValue& Row(const Evaluation& e, const std::string& name) {
  for (const auto& c : e.constraints)
    if (c.name == name) return c;
  throw std::runtime_error("no row " + name);
}

TEST(Optimize, TipLimitsAreActiveAtTheirClosedFormRadius) {
  const double F = 1000.0, L = 1.0, delta = 0.005, theta = 0.5 * kPi / 180.0;
  for (const std::string library : {"nlopt", "ipopt"}) {
    SCOPED_TRACE(library);
    const Problem pd = ReadProblem(
        TipLimitedCylinder({{"max_tip_deflection", {{"value", delta}, {"load_case", "tip"}}}}, library), "d");
    const double E = pd.sections[0].material.youngs_modulus_Pa;
    const CandidateResult d = SolveOnly(pd);
    ASSERT_TRUE(d.feasible) << d.status;
    EXPECT_NEAR(d.x(0) / std::pow(4.0 * F * L * L * L / (3.0 * kPi * E * delta), 0.25), 1.0, 1e-6);
    EXPECT_EQ(NonWallRows(d.evaluation), std::vector<std::string>{"tip_deflection[tip]"});
    EXPECT_NEAR(Row(d.evaluation, "tip_deflection[tip]").value, 0.0, 1e-6);
    EXPECT_NEAR(Row(d.evaluation, "tip_deflection[tip]").quantity, delta, 1e-6 * delta);

    const Problem pt = ReadProblem(
        TipLimitedCylinder({{"max_tip_rotation", {{"value", "0.5 deg"}, {"load_case", "tip"}}}}, library), "t");
    const CandidateResult t = SolveOnly(pt);
    ASSERT_TRUE(t.feasible) << t.status;
    EXPECT_NEAR(t.x(0) / std::pow(2.0 * F * L * L / (kPi * E * theta), 0.25), 1.0, 1e-6);
    EXPECT_EQ(NonWallRows(t.evaluation), std::vector<std::string>{"tip_rotation[tip]"});
    EXPECT_NEAR(Row(t.evaluation, "tip_rotation[tip]").value, 0.0, 1e-6);
  }
  // A bare number holds under every load case: the moment case, theta =
  // M L / (E I) and delta = M L^2 / (2 E I) in magnitude, governs both.
  const Problem all = ReadProblem(
      TipLimitedCylinder({{"max_tip_deflection", delta}, {"max_tip_rotation", 0.5}}, "nlopt"), "all");
  const double E = all.sections[0].material.youngs_modulus_Pa, M = 5000.0;
  const CandidateResult a = SolveOnly(all);
  ASSERT_TRUE(a.feasible) << a.status;
  EXPECT_EQ(NonWallRows(a.evaluation),
            (std::vector<std::string>{"tip_deflection[tip]", "tip_deflection[moment]", "tip_rotation[tip]",
                                      "tip_rotation[moment]"}));
  const double r_delta = std::pow(4.0 * M * L * L / (2.0 * kPi * E * delta), 0.25);
  const double r_theta = std::pow(4.0 * M * L / (kPi * E * theta), 0.25);
  EXPECT_NEAR(a.x(0) / std::max(r_delta, r_theta), 1.0, 1e-6);
}

}  // namespace
}  // namespace sting

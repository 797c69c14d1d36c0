// The max_failure_probability constraint: its analytic gradient against
// central differences of the exact analyses, and its value against the
// statics' failure probability and the constraint's definition.
#include "sting/optimize/failure_constraint.h"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <random>

#include "sting/beam/statics.h"
#include "sting/io/problem_reader.h"
#include "sting/optimize/evaluator.h"
#include "optimize/gradient_samples.h"

namespace sting {
namespace {

// Two brittle sections (volume and surface flaws, different moduli) and a
// steel one; radii and the hole free, linked across the joints; a load case
// whose moment changes sign, one with self-weight (differences decide its
// row) and a length variable (differences decide its column).
nlohmann::json Problem3(bool with_length) {
  nlohmann::json j = nlohmann::json::parse(R"({
    "units": "SI",
    "materials": {"define": [
      {"name": "carbide", "weibull": {"modulus": 10.3, "characteristic_strength": "2000 MPa",
                                      "effective_volume": "3.1 mm^3"}},
      {"name": "ceramic", "E": "300 GPa", "density": 3900, "yield_stress": "400 MPa",
       "brittle": true,
       "weibull": {"flaws": "surface", "modulus": 6.5, "characteristic_strength": "450 MPa",
                   "effective_area": "20 mm^2"}}]},
    "sting": {"sections": [
      {"length": 0.6, "r_start": 0.02, "r_end": 0.03, "r_hole": 0.006, "material": "carbide"},
      {"length": 0.4, "r_start": 0.03, "r_end": 0.04, "r_hole": 0.006, "material": "ceramic"},
      {"length": 0.5, "r_start": 0.04, "r_end": 0.04, "r_hole": 0.006, "material": "steel"}]},
    "masses": [{"name": "model", "x": 0, "mass": 30, "Iy_cg": 0.5}],
    "load_cases": [
      {"name": "c", "forces": [{"x": 0, "fz": 9000}], "moments": [{"x": 0, "my": -1500}]},
      {"name": "weight", "self_weight": true, "forces": [{"x": 0, "fz": 4000}]}],
    "lumping": {"segments": 6},
    "optimize": {
      "variables": [{"section": 0, "field": "r_start", "min": 0.015, "max": 0.03},
                    {"section": 0, "field": "r_end", "min": 0.025, "max": 0.04},
                    {"section": 0, "field": "r_hole", "min": 0.002, "max": 0.01},
                    {"section": 1, "field": "r_end", "min": 0.035, "max": 0.06}],
      "links": [{"section": 1, "field": "r_start", "equals": {"section": 0, "field": "r_end"}},
                {"section": 1, "field": "r_hole", "equals": {"section": 0, "field": "r_hole"}}],
      "objective": "mass",
      "constraints": {"max_failure_probability": 1e-4}}})");
  if (with_length)
    j["optimize"]["variables"].push_back(
        {{"section", 1}, {"field", "length"}, {"min", 0.3}, {"max", 0.5}});
  return j;
}

TEST(FailureConstraint, AnalyticGradientAgreesWithCentralDifferences) {
  for (const bool with_length : {false, true}) {
    const Problem p = ReadProblem(Problem3(with_length), "failure.json");
    const DesignSpace space(p, {});
    Evaluator ev(space, ObjectiveScales(p));
    std::mt19937 rng(3);
    int analytic = 0, rows = 0;
    double worst = 0.0;
    for (int trial = 0; trial < 5; ++trial) {
      const GradientSample g = SampleGradients(ev, space, rng);
      ASSERT_TRUE(g.e.ok) << g.e.error;
      const Evaluation& e = g.e;
      const Eigen::MatrixXd &Ja = g.Ja, &Jf = g.Jf, &J0 = g.J0;
      const auto& done = g.done;
      for (std::size_t j = 0; j < e.constraints.size(); ++j) {
        if (e.constraints[j].kind != ConstraintKind::kFailureProbability) continue;
        ++rows;
        const auto jj = static_cast<Eigen::Index>(j);
        const double scale = std::max(Jf.row(jj).cwiseAbs().maxCoeff(), 1e-12);
        for (int i = 0; i < space.size(); ++i) {
          if (done[static_cast<std::size_t>(i)][j + 1]) {
            ++analytic;
            worst = std::max(worst, std::fabs(J0(jj, i) - Jf(jj, i)) / scale);
          }
          EXPECT_NEAR(Ja(jj, i), Jf(jj, i), 1e-6 * scale)
              << e.constraints[j].name << ", variable " << i << ", design " << trial;
        }
      }
    }
    // Two rows per design; the self-weight case by differences, the length
    // variable too: 4 analytic columns of the first row each time.
    EXPECT_EQ(rows, 5 * 2);
    EXPECT_EQ(analytic, 5 * 4);
    EXPECT_LT(worst, 1e-6);
    RecordProperty(with_length ? "worst_with_length" : "worst", std::to_string(worst));
  }
}

// The row's quantity is the statics' failure probability of the design and
// g = (ln(1 - P_f) / ln(1 - P_max))^(1/m) - 1, m the smallest modulus.
TEST(FailureConstraint, ValueIsTheStaticsFailureProbability) {
  const Problem p = ReadProblem(Problem3(false), "failure.json");
  const BeamModel model(p);
  const auto rows = FailureProbabilityConstraint(p, model, p.optimize->constraints);
  ASSERT_EQ(rows.size(), 2u);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const StaticResult r = SolveLoadCase(p, model, p.load_cases[k]);
    ASSERT_TRUE(r.failure_probability);
    const double pf = r.failure_probability->value;
    EXPECT_NEAR(rows[k].value.quantity, pf, 1e-12 * pf);
    EXPECT_NEAR(rows[k].value.value + 1.0,
                std::pow(std::log1p(-pf) / std::log1p(-1e-4), 1.0 / 6.5), 1e-10);
    EXPECT_EQ(rows[k].value.name, "failure_probability[" + p.load_cases[k].name + "]");
  }
}

}  // namespace
}  // namespace sting

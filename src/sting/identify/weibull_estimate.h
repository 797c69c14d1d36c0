// Weibull parameters from specimen fracture strengths (ASTM C1239: maximum
// likelihood, unbiasing, confidence bounds by pivotal quantities) and the
// effective volume and area of flexure specimens (ASTM C1683 forms).
//
// Maximum likelihood. For N specimens of strengths x_i, r of them failures
// (F) and the others suspended (they enter as survivors to x_i), the
// two-parameter Weibull log-likelihood
//   ln L = sum_F [ln m - m ln s + (m - 1) ln x_i] - sum_all (x_i / s)^m
// is stationary in s at s^m = sum_all x_i^m / r, and then in m where
//   h(m) = sum_all x_i^m ln x_i / sum_all x_i^m - 1/m - (1/r) sum_F ln x_i = 0.
// h' = Var_w(ln x) + 1/m^2 > 0 (the weights w_i = x_i^m), h -> -inf as
// m -> 0 and h -> max ln x - mean_F ln x as m -> inf: one root exactly when
// the largest strength exceeds the failures' geometric mean (not all
// failures equal). It is found by Newton's method safeguarded by a bracket,
// on y_i = ln(x_i / max x) so that no power overflows.
//
// Pivots. For a complete sample (and for a censoring pattern held at the same
// ranks) the distributions of m_hat / m and m_hat ln(s_hat / s) do not
// depend on m and s (Thoman, Bain and Antle 1969): they are simulated once,
// with m = s = 1 (unit exponential strengths), from a seeded generator.
// Then with the quantiles q_p of each,
//   unbiased m = m_hat / E[m_hat / m],
//   m in [m_hat / q_(1+c)/2, m_hat / q_(1-c)/2],
//   s in [s_hat exp(-t_(1+c)/2 / m_hat), s_hat exp(-t_(1-c)/2 / m_hat)]
// with probability c each (c = 0.9: 90 % bounds).
//
// Flexure specimens (outer span L_o, inner span L_i, 0 in three-point
// bending). The moment rises linearly over each outer part and is constant
// between the inner loads, so along the span
//   int (M / M_max)^m dx = L_i + (L_o - L_i)/(m + 1) = (L_o + m L_i)/(m + 1).
// Across a rectangular bar b wide and d deep, the tensile half gives
// int (2y/d)^m dA = b d / (2 (m + 1)); its tensile surface is the bottom face,
// b wide, and the halves of the side faces, 2 (d/2)/(m + 1). So
//   V_eff = b d (L_o + m L_i) / (2 (m + 1)^2),
//   A_eff = (L_o + m L_i) (b (m + 1) + d) / (m + 1)^2.
// Across a round rod of radius R (weibull.h: S_m = int_0^pi sin^m):
//   int (y/R)^m dA = S_m R^2 / (m + 2), int (y/R)^m over the surface = S_m R,
//   V_eff = S_m R^2 (L_o + m L_i) / ((m + 1)(m + 2)),
//   A_eff = S_m R (L_o + m L_i) / (m + 1).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace sting {

struct WeibullFit {
  double modulus = 0.0;
  double characteristic_strength = 0.0;  // in the unit of the strengths
  int count = 0, failures = 0;
  int iterations = 0;
};

// The maximum-likelihood estimate. `suspended` may be empty (all failed).
// Throws std::invalid_argument when it does not exist (fewer than two
// failures, a non-positive strength, all failures equal).
WeibullFit FitWeibull(const std::vector<double>& strengths, const std::vector<bool>& suspended = {});

// The simulated pivot distributions for samples of `count` specimens, the
// specimens at `suspended_ranks` (0-based ranks in increasing strength)
// suspended.
struct PivotDistribution {
  int count = 0;
  std::vector<int> suspended_ranks;
  int replicates = 0;
  std::uint64_t seed = 0;
  double mean_modulus_ratio = 0.0;        // E[m_hat / m]
  std::vector<double> modulus_ratio;      // m_hat / m, sorted
  std::vector<double> strength_pivot;     // m_hat ln(s_hat / s), sorted
  double ModulusQuantile(double p) const;
  double StrengthQuantile(double p) const;
};
PivotDistribution SimulatePivots(int count, const std::vector<int>& suspended_ranks,
                                 int replicates, std::uint64_t seed);

struct WeibullEstimate {
  WeibullFit fit;
  double confidence = 0.9;
  double unbiasing_factor = 1.0;  // 1 / E[m_hat / m]
  double unbiased_modulus = 0.0;
  double modulus_lower = 0.0, modulus_upper = 0.0;
  double strength_lower = 0.0, strength_upper = 0.0;
};
WeibullEstimate BoundEstimate(const WeibullFit& fit, const PivotDistribution& pivots,
                              double confidence);

// The ranks (0-based, in increasing strength; ties in file order) of the
// suspended specimens.
std::vector<int> SuspendedRanks(const std::vector<double>& strengths,
                                const std::vector<bool>& suspended);

// Fit, pivots and bounds in one.
WeibullEstimate EstimateWeibull(const std::vector<double>& strengths,
                                const std::vector<bool>& suspended, double confidence,
                                int replicates, std::uint64_t seed);

enum class SpecimenKind { kRound3pt, kRound4pt, kRect3pt, kRect4pt };
const char* ToString(SpecimenKind kind);
std::optional<SpecimenKind> SpecimenKindFromString(const std::string& text);
bool IsRound(SpecimenKind kind);
bool IsFourPoint(SpecimenKind kind);

struct Specimen {
  SpecimenKind kind = SpecimenKind::kRect4pt;
  double outer_span = 0.0, inner_span = 0.0;  // inner 0 for three-point
  double radius = 0.0;                         // round
  double width = 0.0, depth = 0.0;             // rectangular (depth in the load's direction)
};
double EffectiveVolume(const Specimen& s, double m);
double EffectiveArea(const Specimen& s, double m);

// Median-rank plotting positions of the failures, (i - 0.5)/N for a
// complete sample and Johnson's adjusted ranks with suspensions: for each
// failure (in increasing strength) its strength and F.
struct PlotPosition {
  double strength = 0.0, probability = 0.0;
};
std::vector<PlotPosition> PlotPositions(const std::vector<double>& strengths,
                                        const std::vector<bool>& suspended);

}  // namespace sting

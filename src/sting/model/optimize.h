// The validated `optimize` block (docs/commands/optimize.md): design
// variables, the objective, the constraints, the material choice and the
// solver. Plain data in SI units; io/optimize_reader.h builds it.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "sting/core/enum_names.h"
#include "sting/model/material.h"

namespace sting {

enum class DesignField { kRStart, kREnd, kRHole, kLength };
// The fields by the names the problem file gives them.
inline constexpr std::pair<const char*, DesignField> kDesignFields[] = {
    {"r_start", DesignField::kRStart},
    {"r_end", DesignField::kREnd},
    {"r_hole", DesignField::kRHole},
    {"length", DesignField::kLength},
};

// A section's field, free between bounds (SI: metres).
struct DesignVariable {
  int section = 0;
  DesignField field = DesignField::kRStart;
  double lower = 0.0, upper = 0.0;
  std::string pointer;  // JSON pointer of the entry, for messages
};

// A field that follows another (e.g. r_start of section k+1 equals r_end of
// section k: continuity of the radius at a joint). The source is a variable
// or another link's target that is resolved first; a source that is neither
// keeps its problem value.
struct DesignLink {
  int section = 0;
  DesignField field = DesignField::kRStart;
  int source_section = 0;
  DesignField source_field = DesignField::kREnd;
  std::string pointer;
};

enum class ObjectiveKind {
  kTipDeflection,  // |z(0)| under a load case (minimised)
  kTipRotation,    // |theta(0)| under a load case (minimised)
  kFrequency,      // first natural frequency (maximised)
  kMass,           // sting mass (minimised)
  kTransientPeak,  // peak |theta_1| of the transient (minimised)
  kSettlingTime,   // settling time of theta_1 (minimised)
};

enum class FrequencyModel { kLumped, kReference };

// One term of the objective. The minimised function is the sum of
// weight * value / scale over the terms, with value = -f for a frequency.
// scale (SI) defaults to the term's value at the initial design.
struct ObjectiveTerm {
  ObjectiveKind kind = ObjectiveKind::kTipDeflection;
  std::string load_case;  // tip deflection / rotation
  FrequencyModel frequency_model = FrequencyModel::kLumped;
  double weight = 1.0;
  std::optional<double> scale;
};

struct EnvelopePoint {
  double x_m = 0.0, r_max_m = 0.0;
};

struct OptimizeConstraints {
  // Maximum bending stress over the whole length <= allowable, per section
  // and per load case (all load cases when empty).
  bool stress = false;
  std::vector<std::string> stress_load_cases;
  // The safety factor of brittle materials (carbide) in the optimisation,
  // overriding the material's and the problem's.
  std::optional<double> brittle_safety_factor;
  std::optional<double> min_divergence_margin;  // q_D / q_max - 1 >= this
  std::optional<double> min_frequency_Hz;
  FrequencyModel frequency_model = FrequencyModel::kLumped;
  std::optional<double> max_mass_kg;
  std::vector<EnvelopePoint> envelope;  // r <= r_max(x), linear between points
  std::optional<double> min_wall_m;     // r - r_hole >= this everywhere
  std::optional<double> total_length_m;  // sum of the lengths (an equality)
  // Run-time constraints from the transient (the simulation block).
  bool settle_before_window = false;  // theta_1 settles before the window opens
  bool transient_stress = false;      // transient peak stress <= allowable
  // The Weibull failure probability of the whole sting (beam/weibull.h)
  // under each of these load cases (all when empty) at most this.
  std::optional<double> max_failure_probability;
  std::vector<std::string> failure_probability_load_cases;
  // |z(0)| and |theta(0)| at the tip at most these, under the named load
  // case or every load case (tip_load_case empty).
  std::optional<double> max_tip_deflection_m;
  std::string tip_deflection_load_case;
  std::optional<double> max_tip_rotation_rad;
  std::string tip_rotation_load_case;
};

// Per-section material candidates, resolved from the library (with the
// file's overrides) in the order given.
struct MaterialChoice {
  int section = 0;
  std::vector<Material> candidates;
  std::string pointer;
};

enum class OptimizerLibrary { kIpopt, kNlopt };
inline constexpr EnumName<OptimizerLibrary> kOptimizerLibraryNames[] = {{OptimizerLibrary::kNlopt, "nlopt"},
                                                                        {OptimizerLibrary::kIpopt, "ipopt"}};

struct OptimizerSettings {
  OptimizerLibrary library = OptimizerLibrary::kNlopt;
  std::string algorithm = "LD_SLSQP";  // NLopt's name; ignored by Ipopt
  double tolerance = 1e-8;             // relative, on the objective and x
  int max_evaluations = 3000;          // analyses per continuous solve
  int multistart = 0;                  // extra random starts (0: the initial design only)
  bool gradient_check = false;
  // Analytic sensitivities where they exist (else central differences).
  bool analytic_gradients = true;
  int threads = 0;                     // candidate solves in parallel (0: hardware)
  long max_enumeration = 729;          // above: the coordinate-descent heuristic
  unsigned seed = 1;
};

struct OptimizeSettings {
  std::vector<DesignVariable> variables;
  std::vector<DesignLink> links;
  std::vector<ObjectiveTerm> objective;
  OptimizeConstraints constraints;
  std::vector<MaterialChoice> materials;
  OptimizerSettings solver;
};

std::string ToString(DesignField field);
// "r_start", "r_end", "r_hole", "length"; nullopt for anything else.
std::optional<DesignField> DesignFieldFromString(std::string_view text);

}  // namespace sting

// The analyses by name and their settings, as plain data: what a study file
// names in its responses and sets in its `modes` block, and what the
// command line sets with `sting modes --count/--tolerance/--theory`. The
// analyses themselves are in app/analyses.h.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "sting/core/enum_names.h"

namespace sting {

enum class BeamTheory {
  kEulerBernoulli,  // bending only, no cross-section rotary inertia
  kRayleigh,        // bending with the cross-sections' rotary inertia rho I
  kTimoshenko,      // rotary inertia and shear deformation
};
inline constexpr EnumName<BeamTheory> kBeamTheoryNames[] = {{BeamTheory::kEulerBernoulli, "euler-bernoulli"},
                                                            {BeamTheory::kRayleigh, "rayleigh"},
                                                            {BeamTheory::kTimoshenko, "timoshenko"}};
std::string ToString(BeamTheory theory);
// Throws std::invalid_argument listing the valid spellings.
BeamTheory BeamTheoryFromString(const std::string& text);

// `sting modes` options.
struct ModesSettings {
  int count = 6;
  double tolerance = 1e-6;
  BeamTheory theory = BeamTheory::kRayleigh;
  // The Timoshenko estimate beside a reference without shear deformation
  // (reference.shear); a study computes it only when a response asks.
  bool shear = true;
};

// The analyses a study can ask for, by the name that starts a response.
enum class Analysis { kStatic, kModes, kDivergence, kTrim, kSimulate, kOptimize };
inline constexpr const char* kAnalysisNames[] = {"static", "modes", "divergence",
                                                 "trim", "simulate", "optimize"};
std::optional<Analysis> AnalysisFromName(const std::string& name);
const char* ToString(Analysis a);

// The keys a response may start with after the analysis name: the command's
// top-level JSON keys and, where a response is resolved inside one object
// first, that object's keys (static: the first load case; divergence:
// "divergence"; trim: "trim"; simulate: "summary").
const std::vector<std::string>& ResponseKeys(Analysis a);

struct AnalysisSettings {
  ModesSettings modes;
  int optimize_threads = 1;  // a study runs its cases in parallel instead
};

}  // namespace sting

// A structural material (Table 1 of the report; materials/standard.json).
#pragma once

#include <optional>
#include <string>

#include "sting/core/enum_names.h"

namespace sting {

// The two-parameter Weibull strength of a brittle material, from specimen
// tests (`sting weibull`): specimens of effective volume (or, for surface
// flaws, effective area) `effective_size` fail with probability 1 - 1/e when
// their largest stress is `characteristic_strength_Pa`. The failure
// probability of a sting section follows by the weakest link
// (beam/weibull.h).
struct WeibullStrength {
  enum class Flaws { kVolume, kSurface };
  static constexpr EnumName<Flaws> kFlawsNames[] = {{Flaws::kVolume, "volume"}, {Flaws::kSurface, "surface"}};
  double modulus = 0.0;  // m
  double characteristic_strength_Pa = 0.0;  // sigma_theta of the specimens
  Flaws flaws = Flaws::kVolume;
  double effective_size = 0.0;  // m^3 (volume flaws) or m^2 (surface flaws)
  std::string source;
};

struct Material {
  std::string name;
  double youngs_modulus_Pa = 0.0;
  double density_kg_per_m3 = 0.0;
  double yield_stress_Pa = 0.0;
  // For the shear modulus G = E / (2 (1 + nu)) of the Timoshenko reference.
  // Table 1 gives none; 0.3 unless a material says otherwise.
  double poisson_ratio = 0.3;
  bool brittle = false;
  // A material's own safety factor wins over the problem's (brittle carbide).
  std::optional<double> safety_factor;
  std::string source;  // where the figures come from
  // A brittle material's Weibull strength: its sections then have a
  // failure probability; without one they contribute none.
  std::optional<WeibullStrength> weibull;
};

}  // namespace sting

// A structural material (Table 1 of the report; materials/standard.json).
#pragma once

#include <optional>
#include <string>

namespace sting {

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
};

}  // namespace sting

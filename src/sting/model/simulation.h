// The `simulation` block of a problem: the run window, the integrator, the
// initial state, the damping laws and the stop criteria of the transient
// (`sting simulate`). Plain data in SI.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sting/core/enum_names.h"

namespace sting {

// Per-lump values: one number for every lump, or one per lump (checked
// against the lump count when the system is built).
struct PerLump {
  std::vector<double> values;  // empty: none
  std::string pointer;         // for messages
  bool Any() const {
    for (double v : values)
      if (v != 0.0) return true;
    return false;
  }
};

struct DampingSettings {
  // The report's Coulomb-like law (Eq. 34): a friction force opposing the
  // lump's velocity of magnitude FCOF_i |(K q)_i| (the elastic restoring
  // force), and a moment FCOM_i |(K q)_{i+n}|.
  PerLump fcof, fcom;
  // Plain Coulomb friction: constant force and moment magnitudes per lump.
  PerLump coulomb_force, coulomb_moment;
  // Viscous modal damping: the ratio of each mode of the lumped system
  // (the last value applies to the higher modes).
  std::vector<double> modal_ratios;
  // Rayleigh damping C = a M + b K.
  double rayleigh_mass = 0.0;       // a, 1/s
  double rayleigh_stiffness = 0.0;  // b, s
};

struct SimulationSettings {
  double t_start_s = 0.0;
  double t_end_s = 0.0;
  double output_rate_Hz = 10000.0;
  enum class Integrator { kDopri5, kRk4 };
  static constexpr EnumName<Integrator> kIntegratorNames[] = {{Integrator::kDopri5, "dopri5"},
                                                              {Integrator::kRk4, "rk4"}};
  Integrator integrator = Integrator::kDopri5;
  double tolerance = 1e-8;  // relative; absolute 1e-3 of it on z/L and theta
  double rk4_step_s = 0.0;  // 0: a twentieth of the highest lumped period
  // At rest and undeflected; in static equilibrium under the loads at
  // t_start; or given deflections (at rest), one per lump.
  enum class Initial { kRest, kStatic, kGiven };
  // The initial states named in a file (a given state is an object).
  static constexpr EnumName<Initial> kInitialNames[] = {{Initial::kRest, "rest"}, {Initial::kStatic, "static"}};
  Initial initial = Initial::kRest;
  PerLump initial_z, initial_theta;
  bool self_weight = false;
  std::optional<double> nose_x_m;  // for z_nose (Fig. 17); default the model lump
  std::optional<std::pair<double, double>> window_s;  // the data window
  std::optional<double> settling_amplitude_rad;
  double stop_rotation_rad = 0.7853981633974483;  // 45 deg
  double stop_stress_factor = 2.0;                // x yield
  DampingSettings damping;
  // Modal reduction (the stiff-capable option): keep the lumped modes up to
  // this frequency (0: all, the full 2n-DOF model) or this many modes.
  double modal_cutoff_Hz = 0.0;
  int modal_count = 0;
  // The most integrator steps a run may take before it is abandoned as a
  // numerical failure (a stiff full model, an enormous damping).
  static constexpr long kDefaultMaxSteps = 1000000;
  long max_steps = kDefaultMaxSteps;
};

}  // namespace sting

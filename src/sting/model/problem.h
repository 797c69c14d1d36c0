// The validated problem: plain data in SI units (m, kg, s, N, Pa, rad).
// The reader (io/problem_reader.h) builds it and enforces every rule listed
// in docs/problem-file.md; the analyses read it and never modify it.
//
// Geometry and signs (docs/problem-file.md, "Units and sign conventions"): x runs along the undeflected centreline
// from the model attachment (x = 0) to the clamped root (x = L). z is up,
// theta is nose-up (theta = -dz/dx), a moment my is nose-up, gravity is -z.
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "sting/model/aerodynamics.h"
#include "sting/model/identify.h"
#include "sting/model/material.h"
#include "sting/model/optimize.h"
#include "sting/model/simulation.h"
#include "sting/model/units.h"

namespace sting {

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();


// A cylinder (r_start == r_end) or a linear cone frustum with a concentric
// constant hole. r_start is at the model-side end, r_end at the root side.
struct Section {
  double length_m = 0.0;
  double r_start_m = 0.0;
  double r_end_m = 0.0;
  double r_hole_m = 0.0;
  Material material;
};

// Lumped springs at a station; an infinite stiffness is a rigid connection.
struct Joint {
  double x_m = 0.0;
  double k_theta_Nm_per_rad = kInfinity;
  double k_z_N_per_m = kInfinity;
};

// A concentrated mass (the model, the balance, a clamp) attached rigidly at
// station x; its mass centre is offset by (cg_dx, cg_dz) in the local axes.
struct Mass {
  std::string name;
  double x_m = 0.0;
  double mass_kg = 0.0;
  double inertia_cg_kgm2 = 0.0;  // pitch inertia about the mass centre
  double cg_dx_m = 0.0;
  double cg_dz_m = 0.0;
  // Pitch inertia about the station: Iy_cg + m (dx^2 + dz^2).
  double InertiaAboutStation() const {
    return inertia_cg_kgm2 + mass_kg * (cg_dx_m * cg_dx_m + cg_dz_m * cg_dz_m);
  }
};

struct PointForce {
  double x_m = 0.0;
  double fz_N = 0.0;  // positive up
};

struct PointMoment {
  double x_m = 0.0;
  double my_Nm = 0.0;  // positive nose-up
};

struct LoadCase {
  std::string name;
  bool self_weight = false;  // sting weight and the masses' weights
  std::vector<PointForce> forces;
  std::vector<PointMoment> moments;
};

struct Problem {
  std::string name;
  std::string file;  // where it was read from ("" if built in code)
  std::string source_sha256;  // SHA-256 of the file's bytes as read ("" if not read from a file)
  UnitSystem units = UnitSystem::kSI;
  // The units of the results ("output_units", a command's --units): the
  // file's system unless chosen.
  DisplayUnits display;
  std::vector<Section> sections;  // model end to root
  std::optional<double> pitch_center_m;
  std::vector<Joint> joints;
  std::vector<Mass> masses;
  std::vector<LoadCase> load_cases;
  // Lumping boundaries, strictly increasing from 0 to L; empty for a
  // massless sting (`"segments": 0`: only the masses are lumps).
  std::vector<double> lump_boundaries_m;
  std::size_t LumpSegmentCount() const {
    return lump_boundaries_m.empty() ? 0 : lump_boundaries_m.size() - 1;
  }
  double safety_factor = 1.0;
  std::optional<Aerodynamics> aerodynamics;
  std::optional<SimulationSettings> simulation;
  std::optional<OptimizeSettings> optimize;
  std::optional<IdentifySettings> identify;

  double Length() const {
    double total = 0.0;
    for (const auto& s : sections) total += s.length_m;
    return total;
  }
};

}  // namespace sting

// Lumped-mass representation of the sting and its masses (report Section 2.2
// item 4 and Fig. 6a). Each lumping segment [b_i, b_{i+1}] of the sting
// becomes a lump at its own mass centre x_c = int x mu / int mu, with mass
// m = int mu and pitch inertia about x_c
//   Iy = int (x - x_c)^2 mu dx + int rho I dx
// (the distribution of mass along the segment plus the cross-sections' own
// rotary inertia). Every concentrated mass is a further lump at its station,
// carrying its cg offset and its pitch inertia about the station (a mass on a
// clamped root does not move and is left out). Lumps at the
// same station merge; so do all lumps on the rigid extension x <= 0, into one
// lump at the station of the first mass listed there (one rigid body has one
// translation and one rotation). Lumps are numbered by increasing x: the model
// (at x = 0) is lump 1. Integrals are exact (4-point Gauss on polynomials of
// degree <= 6, split at section ends).
#pragma once

#include <string>
#include <vector>

#include "sting/beam/beam_model.h"
#include "sting/model/problem.h"

namespace sting {

struct Lump {
  double x_m = 0.0;  // station: where the lump's DOFs z_i, theta_i are
  double mass_kg = 0.0;
  double inertia_station_kgm2 = 0.0;  // pitch inertia about the station
  double cg_dx_m = 0.0;               // mass centre offset from the station
  double cg_dz_m = 0.0;
  std::string label;  // "segment 3", "model", "model + balance"
  // What merged into the lump: lumping segments (0-based, from the model end)
  // and entries of problem.masses.
  std::vector<int> segments;
  std::vector<int> masses;
  double InertiaAboutCg() const {
    return inertia_station_kgm2 -
           mass_kg * (cg_dx_m * cg_dx_m + cg_dz_m * cg_dz_m);
  }
};

struct SegmentIntegrals {
  double mass_kg = 0.0;
  double centroid_m = 0.0;
  double inertia_cg_kgm2 = 0.0;  // about the centroid, rotary part included
};

// Mass, centroid and pitch inertia of the sting between a and b.
SegmentIntegrals IntegrateSegment(const BeamModel& model, double a, double b);

// All lumps, ordered by increasing x.
std::vector<Lump> BuildLumps(const Problem& problem, const BeamModel& model);

}  // namespace sting

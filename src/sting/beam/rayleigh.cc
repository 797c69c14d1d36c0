#include "sting/beam/rayleigh.h"

#include <cmath>
#include <numbers>

#include "sting/beam/statics.h"

namespace sting {

double RayleighOmegaSquared(const Problem& problem, const BeamModel& model,
                            bool include_masses) {
  const Loads loads = GravityLoads(problem, include_masses);
  std::vector<double> stations;
  if (include_masses)
    for (const auto& m : problem.masses) stations.push_back(m.x_m);
  const DeflectionField field = ComputeDeflectionField(model, loads, stations);
  const Discretization& d = field.discretization;
  double strain = 0.0, kinetic = 0.0;
  for (std::size_t p = 0; p < d.pieces.size(); ++p) {
    const Piece& piece = d.pieces[p];
    for (std::size_t q = 0; q < piece.x.size(); ++q) {
      const double m = field.moment_node[p][q];
      const double z = field.z_node[p][q];
      strain += piece.weight[q] * m * m * piece.inv_EI[q];  // Eq. 4's numerator, int M^2 dx / EI
      kinetic += piece.weight[q] * z * z * piece.mass_per_length[q];  // Eq. 4's int z^2 dm
    }
  }
  for (const auto& j : model.joints()) {
    const int i = FindBreakpoint(d, j.x_m, model.length());
    if (i < 0) continue;  // every joint is a breakpoint of the field
    const double mj = field.moment_plus[i], vj = field.shear_plus[i];
    strain += mj * mj / j.k_theta_Nm_per_rad + vj * vj / j.k_z_N_per_m;  // joint springs, an addition to Eq. 4
  }
  if (include_masses) {
    for (const auto& m : problem.masses) {
      double z, theta;
      EvaluateAt(field, model.length(), m.x_m, &z, &theta);
      // Eq. 4's (W_i / g) z_i^2, with the cg offset and pitch inertia terms
      kinetic += m.mass_kg * z * z - 2.0 * m.mass_kg * m.cg_dx_m * z * theta +
                 m.InertiaAboutStation() * theta * theta;
    }
  }
  return strain / kinetic;  // Eq. 4: omega_1^2
}

RayleighResult RayleighFrequency(const Problem& problem,
                                 const BeamModel& model) {
  RayleighResult r;
  const double two_pi = 2.0 * std::numbers::pi;
  r.frequency_Hz = std::sqrt(RayleighOmegaSquared(problem, model, true)) / two_pi;
  r.frequency_without_masses_Hz =
      std::sqrt(RayleighOmegaSquared(problem, model, false)) / two_pi;
  return r;
}

}  // namespace sting

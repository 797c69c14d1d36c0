// Influence coefficients against the uniform-cantilever closed forms, the
// static solver, and the properties of C and K (report Eqs. 6 to 10).
#include "sting/beam/influence.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sting/beam/lumping.h"
#include "sting/beam/statics.h"
#include "sting/core/errors.h"
#include "test_support.h"

namespace sting {
namespace {

using test::Frustum;
using test::kPi;
using test::OneSection;
using test::Relative;

TEST(Influence, UniformCantileverClosedForms) {
  const double L = 3.0, r = 0.05;
  const Problem p = OneSection(Frustum(L, r, r));
  const BeamModel model(p);
  const std::vector<double> a = {0.0, 0.8, 1.7, 2.6};
  const Eigen::MatrixXd C = FlexibilityMatrix(model, a);
  const double EI = p.sections[0].material.youngs_modulus_Pa * kPi * std::pow(r, 4) / 4;
  const int n = 4;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      // Distances from the root; deflection at u of a unit force at v.
      const double ui = L - a[i], uj = L - a[j];
      const double lo = std::min(ui, uj), hi = std::max(ui, uj);
      const double ctf = lo * lo * (3 * hi - lo) / (6 * EI);
      // Rotation at i of a unit force at j (theta = dz/du).
      const double caf = ui <= uj ? ui * (2 * uj - ui) / (2 * EI) : uj * uj / (2 * EI);
      // Deflection at i of a unit moment at j: z = u^2/(2EI) for u <= v.
      const double ctm = ui <= uj ? ui * ui / (2 * EI) : uj * (2 * ui - uj) / (2 * EI);
      const double cam = lo / EI;
      EXPECT_LT(Relative(C(i, j), ctf), 1e-12) << i << "," << j;
      EXPECT_LT(Relative(C(n + i, j), caf), 1e-12) << i << "," << j;
      EXPECT_LT(Relative(C(i, n + j), ctm), 1e-12) << i << "," << j;
      EXPECT_LT(Relative(C(n + i, n + j), cam), 1e-12) << i << "," << j;
    }
  }
}

Problem HirtLike() {
  Material carbide = test::Steel();
  carbide.youngs_modulus_Pa *= 3.0;
  Problem p;
  const double in = test::kInch;
  p.sections = {Frustum(48.5 * in, 1.9 * in, 2.3 * in, 0.5 * in, carbide),
                Frustum(19.0 * in, 2.3 * in, 3.25 * in, 0.5 * in),
                Frustum(60.0 * in, 3.25 * in, 3.25 * in, 0.5 * in)};
  Mass model;
  model.name = "model";
  model.mass_kg = 180.0;
  model.cg_dx_m = -0.15;
  model.inertia_cg_kgm2 = 14.0;
  p.masses = {model};
  p.joints = {{48.5 * in, 5.0e8, 2.0e10}};
  test::SetSegments(&p, 14);
  return p;
}

TEST(Influence, FifteenLumpsSymmetricAndInverse) {
  const Problem p = HirtLike();
  const BeamModel model(p);
  std::vector<double> stations;
  for (const auto& l : BuildLumps(p, model)) stations.push_back(l.x_m);
  ASSERT_EQ(stations.size(), 15u);
  const InfluenceResult r = ComputeInfluence(model, stations);
  EXPECT_LE(r.symmetry_error, 1e-12);
  EXPECT_LE(r.identity_error, 1e-9);
  EXPECT_LE(r.stiffness_symmetry_error, 1e-9);
  // K is positive definite.
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (r.K + r.K.transpose()));
  EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
}

TEST(Influence, ColumnsReproduceTheStaticSolver) {
  const Problem p = HirtLike();
  const BeamModel model(p);
  const std::vector<double> a = {-0.1, 0.4, 1.2, 2.0, 3.0};
  const Eigen::MatrixXd C = FlexibilityMatrix(model, a);
  const int n = static_cast<int>(a.size());
  for (int j = 0; j < n; ++j) {
    Loads force, moment;
    force.forces.push_back({a[j], 1.0});
    moment.moments.push_back({a[j], 1.0});
    const StaticResult rf = SolveStatic(model, force, a);
    const StaticResult rm = SolveStatic(model, moment, a);
    for (int i = 0; i < n; ++i) {
      EXPECT_LT(Relative(C(i, j), rf.stations[i].deflection_m), 1e-12) << i << "," << j;
      EXPECT_LT(Relative(C(n + i, j), rf.stations[i].rotation_rad), 1e-12);
      EXPECT_LT(Relative(C(i, n + j), rm.stations[i].deflection_m), 1e-12);
      EXPECT_LT(Relative(C(n + i, n + j), rm.stations[i].rotation_rad), 1e-12);
    }
  }
}

TEST(Influence, RejectsSingularStationSets) {
  const Problem p = HirtLike();
  const BeamModel model(p);
  const double L = model.length();
  EXPECT_THROW(CheckInfluenceStations(model, {0.0, -0.1}), std::invalid_argument);
  EXPECT_THROW(CheckInfluenceStations(model, {0.5, 0.5}), std::invalid_argument);
  EXPECT_THROW(CheckInfluenceStations(model, {0.5, L}), std::invalid_argument);
  EXPECT_THROW(CheckInfluenceStations(model, {0.5, L * 1.1}), std::invalid_argument);
  EXPECT_NO_THROW(CheckInfluenceStations(model, {0.0, 0.5, 2.0}));
}

}  // namespace
}  // namespace sting

// DOFs without inertia in the transient: a point mass without pitch inertia
// leaves its rotation massless. Checked against the closed form of the
// statically condensed system (a single-DOF oscillator whose rotation
// follows by statics), against the small-inertia limit, and for the
// refusals of what has no defined motion.
#include <gtest/gtest.h>

#include <cmath>

#include "sting/dynamics/transient.h"
#include "sting/core/errors.h"
#include "test_support.h"

namespace sting {
namespace {

using test::kPi;

// The 50 kg point mass at x = 0 of pitch inertia `inertia` (no cg offset)
// on the 2 m steel sting; `segments` 0 is a massless sting.
Problem PointMassOnSting(int segments, double inertia) {
  return test::ModelOnSting(segments, 50.0, inertia, 0.0);
}

// Measured loads at the model; no moment history at all when `moment` is
// not given.
void Load(Problem* p, TimeHistory N, std::optional<TimeHistory> M) {
  Aerodynamics a;
  a.flow.q = TimeHistory::Constant(0.0);
  a.q_max_Pa = 1.0;
  a.measured_normal = std::move(N);
  a.measured_moment = std::move(M);
  p->aerodynamics = a;
}

SimulationSettings RunFor(double t_end, double tol = 1e-11) {
  SimulationSettings s;
  s.t_end_s = t_end;
  s.output_rate_Hz = 20000.0;
  s.tolerance = tol;
  return s;
}

TEST(Massless, StepForceOnAPointMassIsTheCondensedOscillator) {
  // theta_1 has no inertia and no load: z_1 is a single-DOF oscillator of
  // stiffness 1 / C_zz, z = C_zz F (1 - cos w t), and theta follows by
  // statics, theta = C_theta_z F (1 - cos w t).
  Problem p = PointMassOnSting(0, 0.0);
  const double F = 2000.0;
  Load(&p, TimeHistory::Step(0.0, F, 0.0), std::nullopt);
  const BeamModel model(p);
  const TransientModel tm(p, model, RunFor(0.05));
  ASSERT_EQ(tm.massless_dofs(), std::vector<int>{1});
  EXPECT_TRUE(tm.reduced());
  const Eigen::MatrixXd& C = tm.C();
  const double w = std::sqrt(1.0 / (C(0, 0) * 50.0));
  EXPECT_NEAR(tm.lowest_frequency_hz(), w / (2 * kPi), 1e-9 * w);
  EXPECT_NEAR(tm.highest_frequency_hz(), w / (2 * kPi), 1e-9 * w);
  const TransientResult r = tm.Simulate();
  ASSERT_FALSE(r.diverged) << r.message;
  ASSERT_EQ(r.t.size(), 1001u);
  double worst_z = 0.0, worst_theta = 0.0, worst_rate = 0.0;
  for (std::size_t k = 0; k < r.t.size(); ++k) {
    const double shape = 1.0 - std::cos(w * r.t[k]);
    worst_z = std::max(worst_z, std::fabs(r.q[k](0) - C(0, 0) * F * shape));
    worst_theta = std::max(worst_theta, std::fabs(r.q[k](1) - C(1, 0) * F * shape));
    worst_rate = std::max(worst_rate,
                          std::fabs(r.v[k](1) - C(1, 0) * F * w * std::sin(w * r.t[k])));
  }
  EXPECT_LT(worst_z, 1e-7 * C(0, 0) * F);
  EXPECT_LT(worst_theta, 1e-7 * std::fabs(C(1, 0)) * F);
  EXPECT_LT(worst_rate, 1e-6 * std::fabs(C(1, 0)) * F * w);
}

TEST(Massless, AMomentOnTheMasslessRotationGivesItsStaticCorrection) {
  // With a moment M on the massless rotation as well, z is the same
  // oscillator about z_s = C_zz F + C_z_theta M, and theta balances the
  // moment at every instant: theta = (M - K_theta_z z) / K_theta_theta.
  Problem p = PointMassOnSting(0, 0.0);
  const double F = 2000.0, M = -900.0;
  Load(&p, TimeHistory::Step(0.0, F, 0.0), TimeHistory::Step(0.0, M, 0.0));
  const BeamModel model(p);
  const TransientModel tm(p, model, RunFor(0.05));
  const Eigen::MatrixXd& C = tm.C();
  const Eigen::Matrix2d K = Eigen::Matrix2d(C).inverse();
  const double w = std::sqrt(1.0 / (C(0, 0) * 50.0));
  const double zs = C(0, 0) * F + C(0, 1) * M;
  const TransientResult r = tm.Simulate();
  ASSERT_FALSE(r.diverged) << r.message;
  double worst_z = 0.0, worst_theta = 0.0, worst_rate = 0.0, theta_scale = 0.0;
  for (std::size_t k = 0; k < r.t.size(); ++k) {
    const double z = zs * (1.0 - std::cos(w * r.t[k])), zd = zs * w * std::sin(w * r.t[k]);
    const double theta = (M - K(1, 0) * z) / K(1, 1);
    worst_z = std::max(worst_z, std::fabs(r.q[k](0) - z));
    worst_theta = std::max(worst_theta, std::fabs(r.q[k](1) - theta));
    worst_rate = std::max(worst_rate, std::fabs(r.v[k](1) + K(1, 0) / K(1, 1) * zd));
    theta_scale = std::max(theta_scale, std::fabs(theta));
  }
  EXPECT_LT(worst_z, 1e-7 * std::fabs(zs));
  EXPECT_LT(worst_theta, 1e-7 * theta_scale);
  EXPECT_LT(worst_rate, 1e-5 * theta_scale * w);
}

// The largest difference of theta_1 between two runs, over the run.
double ThetaDifference(const TransientResult& a, const TransientResult& b) {
  double worst = 0.0;
  for (std::size_t k = 0; k < a.t.size() && k < b.t.size(); ++k)
    worst = std::max(worst, std::fabs(a.q[k](a.n) - b.q[k](b.n)));
  return worst;
}

TEST(Massless, SmallInertiaConvergesToTheCondensedModel) {
  // A 4-segment sting; smooth force and moment ramps at the model. As the
  // model's pitch inertia goes to zero, the full model's answer goes to the
  // condensed one, the difference falling with the inertia.
  const double tau = 0.02;
  auto run = [&](double inertia, double t_end) {
    Problem p = PointMassOnSting(4, inertia);
    Load(&p, TimeHistory::Ramp(0.0, 3000.0, 0.0, tau), TimeHistory::Ramp(0.0, 400.0, 0.0, tau));
    const BeamModel model(p);
    return TransientModel(p, model, RunFor(t_end, 1e-10)).Simulate();
  };
  const TransientResult condensed = run(0.0, 0.06);
  ASSERT_FALSE(condensed.diverged) << condensed.message;
  double theta_scale = 0.0;
  for (std::size_t k = 0; k < condensed.t.size(); ++k)
    theta_scale = std::max(theta_scale, std::fabs(condensed.q[k](condensed.n)));
  std::vector<double> errors;
  for (double inertia : {2e-2, 2e-3, 2e-4}) {
    const TransientResult r = run(inertia, 0.06);
    ASSERT_FALSE(r.diverged) << r.message;
    errors.push_back(ThetaDifference(r, condensed) / theta_scale);
  }
  EXPECT_LT(errors[0], 0.1);
  for (std::size_t i = 1; i < errors.size(); ++i)
    EXPECT_LT(errors[i], 0.5 * errors[i - 1]) << i;
  EXPECT_LT(errors.back(), 5e-3);
}

TEST(Massless, FrictionOnAMasslessDofIsRefused) {
  Problem p = PointMassOnSting(2, 0.0);
  Load(&p, TimeHistory::Step(0.0, 100.0, 0.0), std::nullopt);
  const BeamModel model(p);
  SimulationSettings s = RunFor(0.01);
  s.damping.fcom.values = {0.01};
  s.damping.fcom.pointer = "/simulation/damping/fcom";
  try {
    TransientModel(p, model, s).Simulate();
    FAIL() << "friction on a rotation without inertia was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.pointer(), "/simulation/damping/fcom");
    EXPECT_NE(std::string(e.what()).find("no inertia"), std::string::npos) << e.what();
  }
  // Friction on the other lumps' rotations, which have inertia, is fine.
  s.damping.fcom.values = {0.0, 0.01, 0.01};
  const TransientModel tm(p, model, s);
  EXPECT_FALSE(tm.Simulate().diverged);
}

TEST(Massless, StiffnessDampingOfALoadedMasslessDofIsRefused) {
  Problem p = PointMassOnSting(0, 0.0);
  Load(&p, TimeHistory::Step(0.0, 100.0, 0.0), TimeHistory::Step(0.0, 10.0, 0.0));
  const BeamModel model(p);
  SimulationSettings s = RunFor(0.01);
  s.damping.rayleigh_stiffness = 1e-4;
  EXPECT_THROW(TransientModel(p, model, s).Simulate(), InputError);
  // Without the moment the rotation carries no load, and the damping
  // (which vanishes on it in the condensed motion) is accepted.
  Load(&p, TimeHistory::Step(0.0, 100.0, 0.0), std::nullopt);
  EXPECT_FALSE(TransientModel(p, model, s).Simulate().diverged);
}

}  // namespace
}  // namespace sting

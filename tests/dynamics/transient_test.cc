// The transient against independent answers: a load shaped to excite one
// mode (single-degree-of-freedom closed form), modal superposition of the
// lumped modes, energy conservation, the analytic Coulomb decay with
// sticking, Newton-Euler with finite-difference kinematics under pitch and
// support motion, a slow ramp against the static trim, and the integrators'
// order of convergence.
#include <gtest/gtest.h>

#include <cmath>

#include "sting/aero/static_aeroelastic.h"
#include "sting/beam/modes.h"
#include "sting/dynamics/transient.h"
#include "sting/core/errors.h"
#include "test_support.h"

namespace sting {
namespace {

using test::kPi;
using test::Relative;

constexpr double kDeg = kPi / 180.0;

// The 50 kg model (cg 0.1 m ahead, Iy_cg 2 kg m^2) on the 2 m steel sting;
// `segments` 0 is a massless sting (n = 1).
Problem ModelOnSting(int segments) { return test::ModelOnSting(segments, 50.0, 2.0, -0.1); }

// Measured loads as forcing (no body): a force and a moment at the model.
void ApplyMeasured(Problem* p, TimeHistory N, TimeHistory M) {
  Aerodynamics a;
  a.flow.q = TimeHistory::Constant(0.0);
  a.q_max_Pa = 1.0;
  a.measured_normal = std::move(N);
  a.measured_moment = std::move(M);
  p->aerodynamics = a;
}

SimulationSettings RunFor(double t_end, double rate = 10000.0, double tol = 1e-10) {
  SimulationSettings s;
  s.t_end_s = t_end;
  s.output_rate_Hz = rate;
  s.tolerance = tol;
  return s;
}

TEST(Transient, LoadShapedToOneModeGivesTheSingleDofResponse) {
  // F = c M phi_1 excites mode 1 alone: q(t) = C F (1 - cos w1 t), the peak
  // twice the static deflection at half the period.
  Problem p = ModelOnSting(0);
  const BeamModel model(p);
  TransientModel probe(p, model, RunFor(0.1));
  const ModalResult modes =
      SolveLumpedModes(probe.C(), probe.mass_matrix(), {0.0}, 2);
  const Eigen::VectorXd F = probe.mass_matrix() * modes.shapes.col(0);
  ApplyMeasured(&p, TimeHistory::Step(0.0, F(0), 0.0), TimeHistory::Step(0.0, F(1), 0.0));
  const double f1 = modes.frequencies_Hz[0], w1 = 2 * kPi * f1;
  SimulationSettings s = RunFor(5.0 / f1);
  s.window_s = {0.0, s.t_end_s};
  const TransientModel tm(p, model, s);
  const TransientResult r = tm.Simulate();
  ASSERT_FALSE(r.diverged) << r.message;
  const Eigen::VectorXd qs = probe.C() * F;
  double worst = 0.0;
  for (std::size_t k = 0; k < r.t.size(); ++k) {
    const Eigen::VectorXd exact = qs * (1 - std::cos(w1 * r.t[k]));
    worst = std::max(worst, (r.q[k] - exact).cwiseQuotient(qs).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-6);
  EXPECT_LT(Relative(r.z_1.peak, 2 * qs(0)), 1e-6);
  // Every peak is at an odd multiple of half the period.
  const double phase = std::fmod(r.z_1.time_of_peak * f1, 1.0);
  EXPECT_NEAR(phase, 0.5, 0.5 * f1 / s.output_rate_Hz);
  // The frequency measured from the trace is the modal solver's.
  EXPECT_LT(Relative(r.theta_1.frequency_hz, f1), 1e-6);
  EXPECT_LT(Relative(r.z_1.frequency_hz, f1), 1e-6);
}

TEST(Transient, StepLoadMatchesModalSuperposition) {
  Problem p = ModelOnSting(6);
  const BeamModel model(p);
  ApplyMeasured(&p, TimeHistory::Step(0.0, 200.0, 0.0), TimeHistory::Constant(0.0));
  SimulationSettings s = RunFor(1.0);
  s.window_s = {0.0, 1.0};
  const TransientModel tm(p, model, s);
  const int n = tm.lumps(), N = 2 * n;
  std::vector<double> stations;
  for (const auto& l : tm.lump_list()) stations.push_back(l.x_m);
  const ModalResult modes = SolveLumpedModes(tm.C(), tm.mass_matrix(), stations, N);
  Eigen::VectorXd F = Eigen::VectorXd::Zero(N);
  F(0) = 200.0;
  const TransientResult r = tm.Simulate();
  ASSERT_FALSE(r.diverged) << r.message;
  double worst = 0.0, scale = 0.0;
  for (std::size_t k = 0; k < r.t.size(); ++k) {
    Eigen::VectorXd exact = Eigen::VectorXd::Zero(N);
    for (int m = 0; m < N; ++m) {
      const double w = 2 * kPi * modes.frequencies_Hz[static_cast<std::size_t>(m)];
      const Eigen::VectorXd phi = modes.shapes.col(m);
      exact += phi * (phi.dot(F) / (w * w)) * (1 - std::cos(w * r.t[k]));
    }
    worst = std::max(worst, (r.q[k] - exact).head(n).cwiseAbs().maxCoeff());
    scale = std::max(scale, exact.head(n).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst / scale, 1e-6);
  EXPECT_LT(Relative(r.z_1.frequency_hz, modes.frequencies_Hz[0]), 2e-3);
}

TEST(Transient, EnergyIsConservedWithoutDampingOrForcing) {
  // A short pulse, then 100 periods of free motion of a lumped sting whose
  // model has both cg offsets (theta-dependent mass matrix).
  Problem p = ModelOnSting(4);
  p.masses[0].cg_dz_m = 0.05;
  const BeamModel model(p);
  const auto pulse = TimeHistory::Table({0.0, 0.002, 0.004}, {0.0, 4000.0, 0.0},
                                        Interpolation::kLinear);
  ApplyMeasured(&p, pulse, TimeHistory::Constant(0.0));
  TransientModel probe(p, model, RunFor(0.1));
  const double T = 1.0 / probe.lowest_frequency_hz();
  SimulationSettings long_run = RunFor(100 * T, 2000.0, 1e-11);
  long_run.max_steps = 10000000;  // 100 periods at 1e-11 take about 1.8e6 steps
  const TransientModel tm(p, model, long_run);
  const TransientResult r = tm.Simulate();
  ASSERT_FALSE(r.diverged) << r.message;
  double e0 = -1.0, worst = 0.0;
  for (std::size_t k = 0; k < r.t.size(); ++k) {
    if (r.t[k] < 0.005) continue;
    const double e = tm.Energy(r.q[k], r.v[k]);
    if (e0 < 0) e0 = e;
    worst = std::max(worst, std::fabs(e - e0) / e0);
  }
  EXPECT_GT(e0, 0.0);
  EXPECT_LT(worst, 1e-7);
}

TEST(Transient, CoulombFrictionGivesTheAnalyticDecayAndSticks) {
  // m = 1 kg, k = 1e4 N/m, F = 1 N, x0 = 0.85 mm: turning points -0.65,
  // +0.45, -0.25, +0.05 mm, then it sticks (|k x| = 0.5 N < F). The lump's
  // rotation is held by a friction moment it never overcomes, so z is a
  // single degree of freedom of stiffness K_zz = 12 EI / L^3 (theta fixed).
  const double L = 1.0, k = 1e4;
  Problem p = test::OneSection(test::Frustum(L, 0.01, 0.01), 1);
  const double E = p.sections[0].material.youngs_modulus_Pa;
  const double r = std::pow(4.0 * k * L * L * L / 12.0 / (kPi * E), 0.25);
  p.sections[0].r_start_m = p.sections[0].r_end_m = r;
  p.lump_boundaries_m.clear();
  Mass m;
  m.name = "mass";
  m.mass_kg = 1.0;
  m.inertia_cg_kgm2 = 1e-3;
  p.masses = {m};
  const BeamModel model(p);
  SimulationSettings s = RunFor(0.2, 20000.0, 1e-11);
  s.initial = SimulationSettings::Initial::kGiven;
  s.initial_z.values = {0.85e-3};
  s.initial_theta.values = {0.0};
  s.damping.coulomb_force.values = {1.0};
  s.damping.coulomb_moment.values = {1e9};
  const TransientModel tm(p, model, s);
  ASSERT_LT(Relative(tm.K()(0, 0), k), 1e-9);
  const TransientResult res = tm.Simulate();
  ASSERT_FALSE(res.diverged) << res.message;
  // Turning points: local extrema of z in the sampled trace, refined by the
  // parabola through the three samples around each.
  std::vector<double> turns;
  for (std::size_t i = 1; i + 1 < res.t.size(); ++i) {
    const double a = res.q[i - 1](0), b = res.q[i](0), c = res.q[i + 1](0);
    if ((b < a && b <= c) || (b > a && b >= c)) {
      const double den = a - 2 * b + c;
      turns.push_back(den != 0.0 ? b - (a - c) * (a - c) / (8 * den) : b);
      if (b == c) break;  // stuck
    }
  }
  const double expected[] = {-0.65e-3, 0.45e-3, -0.25e-3, 0.05e-3};
  ASSERT_GE(turns.size(), 4u);
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(turns[static_cast<std::size_t>(i)], expected[i], 1e-9) << i;
  // Stuck for good at +0.05 mm: the rest of the run does not move.
  EXPECT_NEAR(res.q.back()(0), 0.05e-3, 1e-9);
  EXPECT_EQ(res.v.back()(0), 0.0);
  EXPECT_GE(res.friction_events, 4);
}

TEST(Transient, NewtonEulerHoldsUnderPitchAndSupportMotion) {
  // Accelerations from the model against Newton's second law for the cg and
  // Euler's for the rotation, with the cg's inertial acceleration from
  // finite differences of its position r = P + s e_x + z e_z + dx b_x + dz b_z
  // along the trajectory the accelerations define.
  Problem p = ModelOnSting(0);
  p.masses[0].cg_dz_m = 0.07;
  p.pitch_center_m = 1.5;
  Aerodynamics a;
  a.flow.q = TimeHistory::Constant(0.0);
  a.q_max_Pa = 1.0;
  a.flow.alpha_p = TimeHistory::Polynomial({0.1, 2.0, 30.0}, 0.0);  // rad, rad/s, rad/s^2/2
  a.flow.x_o = TimeHistory::Polynomial({0.0, 1.5, -40.0}, 0.0);
  a.flow.z_o = TimeHistory::Polynomial({0.0, -0.7, 25.0}, 0.0);
  p.aerodynamics = a;
  const BeamModel model(p);
  const TransientModel tm(p, model, RunFor(0.01));
  const Mass& m = p.masses[0];
  const double t0 = 0.013;
  Eigen::VectorXd q(2), v(2), acc;
  q << 0.004, 0.03;
  v << 0.2, -1.1;
  tm.Accelerations(t0, q, v, {1, 1}, &acc);
  auto position = [&](double t) {
    const double dt = t - t0;
    const double z = q(0) + v(0) * dt + 0.5 * acc(0) * dt * dt;
    const double th = q(1) + v(1) * dt + 0.5 * acc(1) * dt * dt;
    const double al = a.flow.alpha_p.Value(t), f = al + th;
    const Eigen::Vector2d ex(std::cos(al), -std::sin(al)), ez(std::sin(al), std::cos(al));
    const Eigen::Vector2d bx(std::cos(f), -std::sin(f)), bz(std::sin(f), std::cos(f));
    const Eigen::Vector2d P(a.flow.x_o.Value(t), a.flow.z_o.Value(t));
    const Eigen::Vector2d O = P + (0.0 - 1.5) * ex + z * ez;
    return std::make_pair(O, Eigen::Vector2d(O + m.cg_dx_m * bx + m.cg_dz_m * bz));
  };
  // Central second differences with Richardson extrapolation (error h^4).
  auto second = [&](double h) {
    return Eigen::Vector2d((position(t0 + h).second - 2 * position(t0).second +
                            position(t0 - h).second) / (h * h));
  };
  const double h = 2e-5;
  const Eigen::Vector2d a_cg = (4.0 * second(0.5 * h) - second(h)) / 3.0;
  const auto [O0, C0] = position(t0);
  const double al = a.flow.alpha_p.Value(t0);
  const Eigen::Vector2d ez(std::sin(al), std::cos(al));
  const Eigen::VectorXd Q = -(tm.K() * q);
  // Newton along e_z (the constraint force of the rigid sting acts along e_x).
  EXPECT_NEAR(m.mass_kg * a_cg.dot(ez), Q(0), 1e-6 * std::fabs(Q(0)));
  // Euler about the station: (r_cg - r_O) x m a_cg + I_cg phi'' = M_O, with
  // the 2-D cross product a x b = a_x b_z - a_z b_x taken nose-up positive:
  // nose-up is a rotation from +X toward -Z... e_x x e_z = +1 here.
  const double phi_dd = a.flow.alpha_p.At(t0).acceleration + acc(1);
  const Eigen::Vector2d d = C0 - O0;
  const Eigen::Vector2d F = m.mass_kg * a_cg;
  const double cross = d(1) * F(0) - d(0) * F(1);  // sign fixed by the check below
  EXPECT_NEAR(cross + m.inertia_cg_kgm2 * phi_dd, Q(1), 1e-6 * std::fabs(Q(1)));
}

TEST(Transient, SlowLoadFollowsTheStaticTrim) {
  // q(t) ramps to half the divergence pressure over 40 first-mode periods;
  // at the end theta_1 is the trim at that q to 1e-3.
  Problem p = ModelOnSting(6);
  Aerodynamics a;
  AeroBody b;
  b.mass = "model";
  b.area_m2 = 0.1;
  b.normal.slope_per_rad = 3.0;
  a.bodies = {b};
  a.flow.alpha_p = TimeHistory::Constant(1.0 * kDeg);
  a.flow.q = TimeHistory::Constant(1.0);
  a.q_max_Pa = 1.0;
  p.aerodynamics = a;
  const BeamModel model(p);
  const TransientModel probe(p, model, RunFor(0.1));
  std::vector<double> stations;
  for (const auto& l : probe.lump_list()) stations.push_back(l.x_m);
  const AeroSystem sys = BuildAeroSystem(p, model, probe.lump_list(), probe.K());
  const double qD = SolveDivergence(sys, probe.C(), probe.K(), 0.0, 1.0).q_divergence_Pa;
  const double T = 1.0 / probe.lowest_frequency_hz();
  p.aerodynamics->flow.q = TimeHistory::Ramp(0.0, 0.5 * qD, 0.0, 40 * T);
  SimulationSettings s = RunFor(45 * T, 2000.0, 1e-9);
  s.damping.modal_ratios = {0.05};
  const TransientModel tm(p, model, s);
  const TransientResult r = tm.Simulate();
  ASSERT_FALSE(r.diverged) << r.message;
  TrimRequest req;
  req.q_inf_Pa = 0.5 * qD;
  req.alpha_p_rad = 1.0 * kDeg;
  const AeroSystem sys2 = BuildAeroSystem(p, model, tm.lump_list(), tm.K());
  const TrimResult trim = SolveTrim(p, model, sys2, tm.C(), req);
  EXPECT_LT(Relative(r.q.back()(tm.lumps()), trim.x(tm.lumps())), 1e-3);
  EXPECT_LT(Relative(r.q.back()(0), trim.x(0)), 1e-3);
}

TEST(Transient, ModalReductionConvergesToTheFullModel) {
  // A smooth load on a 6-segment sting: keeping more modes brings the model
  // rotation to the full 14-DOF answer, and keeping them all is the full
  // model.
  Problem p = ModelOnSting(6);
  ApplyMeasured(&p, TimeHistory::Ramp(0.0, 2000.0, 0.0, 0.02), TimeHistory::Constant(0.0));
  const BeamModel model(p);
  const SimulationSettings full = RunFor(0.1, 2000.0, 1e-11);
  const TransientResult ref = TransientModel(p, model, full).Simulate();
  const int N = 2 * TransientModel(p, model, full).lumps();
  double previous = 1.0;
  for (int modes : {1, 2, 4, N}) {
    SimulationSettings s = full;
    s.modal_count = modes;
    const TransientModel tm(p, model, s);
    EXPECT_EQ(tm.reduced(), modes < N);
    const TransientResult r = tm.Simulate();
    double worst = 0.0, scale = 0.0;
    for (std::size_t k = 0; k < r.t.size(); ++k) {
      worst = std::max(worst, std::fabs(r.q[k](N / 2) - ref.q[k](N / 2)));
      scale = std::max(scale, std::fabs(ref.q[k](N / 2)));
    }
    const double error = worst / scale;
    if (modes == N)
      EXPECT_LT(error, 1e-9);
    else
      EXPECT_LT(error, previous) << modes;
    previous = error;
  }
}

TEST(Transient, AReusedResultEqualsAFreshOne) {
  // A long run, then a shorter one into the same result: the second keeps
  // none of the first.
  Problem p = ModelOnSting(3);
  ApplyMeasured(&p, TimeHistory::Step(0.0, 300.0, 0.0), TimeHistory::Constant(0.0));
  const BeamModel model(p);
  TransientResult reused;
  TransientModel(p, model, RunFor(0.2)).Simulate(&reused);
  const TransientModel tm(p, model, RunFor(0.05));
  tm.Simulate(&reused);
  const TransientResult fresh = tm.Simulate();
  ASSERT_EQ(reused.t.size(), fresh.t.size());
  ASSERT_EQ(reused.q.size(), fresh.q.size());
  for (std::size_t k = 0; k < fresh.t.size(); ++k)
    EXPECT_EQ((reused.q[k] - fresh.q[k]).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(reused.theta_1.peak, fresh.theta_1.peak);
  EXPECT_EQ(reused.steps, fresh.steps);
  EXPECT_EQ(reused.peak_stress, fresh.peak_stress);
}

TEST(Transient, IntegratorsConvergeAtTheirOrder) {
  Problem p = ModelOnSting(3);
  ApplyMeasured(&p, TimeHistory::Ramp(0.0, 500.0, 0.0, 0.01), TimeHistory::Constant(0.0));
  const BeamModel model(p);
  SimulationSettings ref = RunFor(0.05, 1000.0, 1e-13);
  const double z_ref = TransientModel(p, model, ref).Simulate().q.back()(0);
  // Fixed-step RK4: the error falls 16-fold per halving of the step.
  const TransientModel probe(p, model, ref);
  const double h0 = 0.05 / probe.highest_frequency_hz();
  std::vector<double> errors;
  for (double h : {h0, h0 / 2, h0 / 4}) {
    SimulationSettings s = ref;
    s.integrator = SimulationSettings::Integrator::kRk4;
    s.rk4_step_s = h;
    errors.push_back(std::fabs(TransientModel(p, model, s).Simulate().q.back()(0) - z_ref));
  }
  for (int i = 1; i < 3; ++i) {
    const double ratio = errors[static_cast<std::size_t>(i - 1)] / errors[static_cast<std::size_t>(i)];
    EXPECT_GT(ratio, 12.0) << i;
    EXPECT_LT(ratio, 20.0) << i;
  }
  // Dormand-Prince: the error shrinks with the tolerance.
  double previous = 1.0;
  for (double tol : {1e-5, 1e-7, 1e-9}) {
    SimulationSettings s = ref;
    s.tolerance = tol;
    const double e = std::fabs(TransientModel(p, model, s).Simulate().q.back()(0) - z_ref);
    EXPECT_LT(e, previous) << tol;
    EXPECT_LT(e, 100 * tol * std::fabs(z_ref)) << tol;
    previous = e;
  }
}

}  // namespace
}  // namespace sting

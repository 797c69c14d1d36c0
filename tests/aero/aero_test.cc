// Static aeroelasticity against closed forms: divergence of a rigid model on
// a uniform cantilever, linear trim theta = lambda alpha_p / (1 - lambda),
// sting airloads by superposition, the Newtonian estimate, a nonlinear
// C_N table against a scalar root, and the axial follower force against
// the beam-column solution.
#include <gtest/gtest.h>

#include <cmath>

#include "sting/aero/aero_system.h"
#include "sting/aero/static_aeroelastic.h"
#include "sting/beam/influence.h"
#include "sting/beam/lumping.h"
#include "sting/core/errors.h"
#include "test_support.h"

namespace sting {
namespace {

using test::kPi;
using test::Relative;
using test::UniformBeam;

constexpr double kDeg = kPi / 180.0;

struct Case {
  Problem problem;
  std::unique_ptr<BeamModel> model;
  std::vector<Lump> lumps;
  InfluenceResult influence;
  AeroSystem system;

  void Build() {
    model = std::make_unique<BeamModel>(problem);
    lumps = BuildLumps(problem, *model);
    std::vector<double> stations;
    for (const auto& l : lumps) stations.push_back(l.x_m);
    influence = ComputeInfluence(*model, stations);
    system = BuildAeroSystem(problem, *model, lumps, influence.K);
  }
  DivergenceResult Divergence(bool full = false) const {
    return SolveDivergence(system, influence.C, influence.K, 0.0,
                           problem.aerodynamics->q_max_Pa, full);
  }
  TrimResult Trim(double q, std::optional<double> alpha_p, std::optional<double> target) const {
    TrimRequest r;
    r.q_inf_Pa = q;
    r.alpha_p_rad = alpha_p;
    r.target_alpha_T_rad = target;
    return SolveTrim(problem, *model, system, influence.C, r);
  }
};

// A 2 m, r = 5 cm steel cantilever with a 50 kg model at x_model carrying
// S = 0.1 m^2, C_N_alpha = 3 /rad.
Case ModelOnUniformSting(double x_model, int segments = 8) {
  UniformBeam u(2.0, 0.05);
  Case c;
  c.problem = u.problem;
  test::SetSegments(&c.problem, segments);
  Mass m;
  m.name = "model";
  m.x_m = x_model;
  m.mass_kg = 50.0;
  m.inertia_cg_kgm2 = 2.0;
  c.problem.masses = {m};
  Aerodynamics a;
  a.flow.q = TimeHistory::Constant(5e4);
  a.q_max_Pa = 5e4;
  AeroBody b;
  b.mass = "model";
  b.area_m2 = 0.1;
  b.length_m = 0.5;
  b.normal.slope_per_rad = 3.0;
  a.bodies = {b};
  c.problem.aerodynamics = a;
  return c;
}

double UniformEI() { return UniformBeam(2.0, 0.05).EI(); }

TEST(Divergence, RigidModelOnUniformStingMatchesClosedForm) {
  const double L = 2.0, EI = UniformEI(), S = 0.1, CNa = 3.0;
  // Centre of pressure at the station: q_D = 2 EI / (S C_N_alpha L^2).
  {
    Case c = ModelOnUniformSting(0.0);
    c.Build();
    const DivergenceResult d = c.Divergence();
    ASSERT_TRUE(d.diverges);
    EXPECT_LT(Relative(d.q_divergence_Pa, EI / (S * CNa * L * L / 2)), 1e-10);
    EXPECT_EQ(d.reduced_size, 1);
    EXPECT_LT(d.residual, 1e-10);
    EXPECT_NEAR(d.margin, d.q_divergence_Pa / 5e4 - 1, 1e-12);
  }
  // Centre of pressure e = 0.3 m ahead, once as C_m_alpha = C_N_alpha e / d
  // and once as a body standing at x = -e on the rigid extension.
  const double e = 0.3;
  const double expected = EI / (S * CNa * (L * L / 2 + e * L));
  {
    Case c = ModelOnUniformSting(0.0);
    c.problem.aerodynamics->bodies[0].pitching.slope_per_rad = CNa * e / 0.5;
    c.Build();
    EXPECT_LT(Relative(c.Divergence().q_divergence_Pa, expected), 1e-10);
  }
  {
    Case c = ModelOnUniformSting(-e);
    c.Build();
    const DivergenceResult d = c.Divergence();
    EXPECT_LT(Relative(d.q_divergence_Pa, expected), 1e-10);
    // The full 2n eigenproblem agrees with the reduction.
    const DivergenceResult f = c.Divergence(true);
    EXPECT_EQ(f.reduced_size, 2 * c.system.n);
    EXPECT_LT(Relative(f.q_divergence_Pa, expected), 1e-9);
    // The divergent shape is the static shape under a force at -e: at the
    // model z / theta = (L^3/3 + e L^2/2) / (L^2/2 + e L) + e, and it is
    // scaled to theta_1 = +1 deg.
    EXPECT_NEAR(d.shape(c.system.n), 1.0 * kDeg, 1e-15);
    const double ratio = (L * L * L / 3 + e * L * L / 2) / (L * L / 2 + e * L) + e;
    EXPECT_LT(Relative(d.shape(0) / d.shape(c.system.n), ratio), 1e-10);
  }
  // A centre of pressure far enough behind the station (e < -L/2) gives
  // no divergence at all.
  {
    Case c = ModelOnUniformSting(0.0);
    c.problem.aerodynamics->bodies[0].pitching.slope_per_rad = CNa * -1.2 / 0.5;
    c.Build();
    EXPECT_FALSE(c.Divergence().diverges);
    EXPECT_TRUE(std::isinf(c.Divergence().q_divergence_Pa));
  }
}

TEST(Divergence, ReductionAgreesWithFullProblemForTwoBodies) {
  // A second body on a balance at x = 0.6 m: two loaded rotations.
  Case c = ModelOnUniformSting(0.0, 6);
  Mass balance;
  balance.name = "balance";
  balance.x_m = 0.6;
  balance.mass_kg = 5.0;
  c.problem.masses.push_back(balance);
  AeroBody b;
  b.mass = "balance";
  b.area_m2 = 0.05;
  b.length_m = 0.2;
  b.normal.slope_per_rad = 2.0;
  b.pitching.slope_per_rad = 0.5;
  b.mass_index = 1;
  c.problem.aerodynamics->bodies.push_back(b);
  c.problem.aerodynamics->bodies[0].pitching.slope_per_rad = 0.9;
  c.Build();
  const DivergenceResult reduced = c.Divergence(), full = c.Divergence(true);
  EXPECT_EQ(reduced.reduced_size, 2);
  ASSERT_TRUE(reduced.diverges);
  EXPECT_LT(Relative(reduced.q_divergence_Pa, full.q_divergence_Pa), 1e-12);
  EXPECT_LT((reduced.shape - full.shape).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT(reduced.residual, 1e-9);
}

TEST(Trim, LinearTrimMatchesClosedFormBothWays) {
  Case c = ModelOnUniformSting(0.0);
  c.Build();
  const double q_D = c.Divergence().q_divergence_Pa;
  for (double lambda : {0.2, 0.6, 0.925}) {
    const double q = lambda * q_D;
    const double alpha_p = 0.6 * kDeg;
    const TrimResult t = c.Trim(q, alpha_p, std::nullopt);
    const int th = c.system.n + c.system.bodies[0].lump;
    EXPECT_LT(Relative(t.x(th), lambda * alpha_p / (1 - lambda)), 1e-10) << lambda;
    EXPECT_NEAR(t.stability, lambda, 1e-9);
    // The static solution under the trim loads has the same tip rotation.
    EXPECT_LT(Relative(t.structure.tip_rotation_rad, t.x(th)), 1e-10);
    // The inverse: alpha_p = alpha_T (1 - lambda).
    const TrimResult inv = c.Trim(q, std::nullopt, 8.0 * kDeg);
    EXPECT_LT(Relative(inv.alpha_p_rad, 8.0 * kDeg * (1 - lambda)), 1e-10) << lambda;
    EXPECT_NEAR(inv.forces.bodies[0].alpha_T_rad, 8.0 * kDeg, 1e-13);
  }
  // Past divergence there is no stable equilibrium: an outcome of
  // TrySolveTrim, which SolveTrim throws with the same message; a trim
  // below it has none.
  EXPECT_THROW(c.Trim(1.05 * q_D, 0.6 * kDeg, std::nullopt), NumericalError);
  TrimRequest past;
  past.q_inf_Pa = 1.05 * q_D;
  past.alpha_p_rad = 0.6 * kDeg;
  const TrimResult none = TrySolveTrim(c.problem, *c.model, c.system, c.influence.C, past);
  EXPECT_NE(none.failure.find("statically unstable"), std::string::npos) << none.failure;
  EXPECT_GT(none.stability, 1.0);
  try {
    SolveTrim(c.problem, *c.model, c.system, c.influence.C, past);
  } catch (const NumericalError& e) {
    EXPECT_EQ(std::string(e.what()), none.failure);
  }
  EXPECT_TRUE(c.Trim(0.5 * q_D, 0.6 * kDeg, std::nullopt).failure.empty());
}

TEST(Trim, StingAirloadsAddByInfluenceSuperposition) {
  // Given C_j on the segments of a uniform sting: the rotation at the tip
  // per unit force at a is (L - a)^2 / (2 EI), so
  //   q_D = EI / (S C_N_alpha [L^2/2 + sum C_j (L - a_j)^2 / 2]).
  const double L = 2.0, EI = UniformEI();
  Case c = ModelOnUniformSting(0.0, 4);
  c.problem.aerodynamics->sting.mode = StingAirloads::Mode::kGiven;
  c.problem.aerodynamics->sting.given = {0.0, 0.5, 0.8, 1.1};
  c.Build();
  EXPECT_NEAR(c.system.sum_C, 2.4, 1e-15);
  double flex = L * L / 2;
  for (int j = 0; j < 4; ++j) {
    const double a = (j + 0.5) * L / 4;  // segment centroids
    flex += c.problem.aerodynamics->sting.given[static_cast<std::size_t>(j)] * (L - a) * (L - a) / 2;
  }
  const double q_D = EI / (0.1 * 3.0 * flex);
  EXPECT_LT(Relative(c.Divergence().q_divergence_Pa, q_D), 1e-10);
  const TrimResult t = c.Trim(0.5 * q_D, 1.0 * kDeg, std::nullopt);
  EXPECT_LT(Relative(t.x(c.system.n), 1.0 * kDeg), 1e-10);  // lambda = 1/2
  EXPECT_LT(Relative(t.forces.sting_normal_N[4], 1.1 * t.forces.bodies[0].normal_N), 1e-14);
}

TEST(StingAirloads, NewtonianEstimateMatchesHandCalculation) {
  // Cylindrical sting of radius 5 cm, 4 segments of 0.5 m, the first 0.7 m
  // inside the model. Model: S = 0.1 m^2, planform 0.2 m^2, C_N_alpha = 3.
  Case c = ModelOnUniformSting(0.0, 4);
  auto& st = c.problem.aerodynamics->sting;
  st.mode = StingAirloads::Mode::kEstimated;
  st.model_planform_m2 = 0.2;
  st.alpha_ref_rad = 16.0 * kDeg;
  st.cp_max = 1.84;
  st.shielded_to_m = 0.7;
  c.Build();
  const double sin2 = std::pow(std::sin(16.0 * kDeg), 2);
  const double cn_cyl = 2.0 / 3.0 * 1.84 * sin2;
  const double cn_model = 3.0 * 16.0 * kDeg * 0.1 / 0.2;  // on its planform
  const double per_length = 2 * 0.05 / 0.2 * cn_cyl / cn_model;
  // Lump 1 is the model; segment 1 (lump 2) lies inside the model.
  EXPECT_EQ(c.system.sting_C[0], 0.0);
  EXPECT_EQ(c.system.sting_C[1], 0.0);
  EXPECT_NEAR(c.system.sting_C[2], 0.3 * per_length, 1e-14);
  EXPECT_NEAR(c.system.sting_C[3], 0.5 * per_length, 1e-14);
  EXPECT_NEAR(c.system.sum_C, 1.3 * per_length, 1e-14);
  // A conical sting section counts its planform ratio alone (Eq. 41b).
  Case cone = ModelOnUniformSting(0.0, 1);
  cone.problem.sections[0].r_end_m = 0.07;
  cone.problem.aerodynamics->sting = st;
  cone.problem.aerodynamics->sting.shielded_to_m = 0.0;
  cone.Build();
  EXPECT_NEAR(cone.system.sum_C, (0.05 + 0.07) * 2.0 / 0.2, 1e-13);
}

TEST(StingAirloads, PlanformDistributionFollowsTheExposedPlanform) {
  // C_i = sum_C E_i / sum E, E the planform behind shielded_to. A cylinder
  // of r = 5 cm, 4 segments of 0.5 m, shielded to 0.7 m: exposed lengths
  // 0, 0.3, 0.5, 0.5 m.
  Case c = ModelOnUniformSting(0.0, 4);
  auto& st = c.problem.aerodynamics->sting;
  st.mode = StingAirloads::Mode::kPlanform;
  st.sum_C = 2.6;
  st.shielded_to_m = 0.7;
  st.cylinder_factor = 0.4;  // one shape: the factor cancels
  c.Build();
  EXPECT_EQ(c.system.sting_C[0], 0.0);  // the model
  EXPECT_EQ(c.system.sting_C[1], 0.0);
  EXPECT_NEAR(c.system.sting_C[2], 2.6 * 0.3 / 1.3, 1e-14);
  EXPECT_NEAR(c.system.sting_C[3], 2.6 * 0.5 / 1.3, 1e-14);
  EXPECT_NEAR(c.system.sting_C[4], 2.6 * 0.5 / 1.3, 1e-14);
  EXPECT_NEAR(c.system.sum_C, 2.6, 1e-14);
  EXPECT_NEAR(c.system.sting_planform_m2[2], 0.1 * 0.3, 1e-15);
  // A cylinder (1 m, r = 5 cm) then a frustum (1 m, 5 to 7 cm), one segment
  // each: planforms 0.1 and 0.12 m^2, the cylinder's weighted by the
  // factor (Eq. 41a against 41b).
  auto cylinder_and_cone = [&] {
    Case c2 = ModelOnUniformSting(0.0, 1);
    c2.problem.sections[0].length_m = 1.0;
    c2.problem.sections.push_back(test::Frustum(1.0, 0.05, 0.07));
    test::SetSegments(&c2.problem, 2);
    c2.problem.aerodynamics->sting = st;
    c2.problem.aerodynamics->sting.shielded_to_m = 0.0;
    return c2;
  };
  Case two = cylinder_and_cone();
  two.Build();
  const double e_cyl = 0.4 * 0.1, e_cone = 0.12;
  EXPECT_NEAR(two.system.sting_C[1], 2.6 * e_cyl / (e_cyl + e_cone), 1e-14);
  EXPECT_NEAR(two.system.sting_C[2], 2.6 * e_cone / (e_cyl + e_cone), 1e-14);
  // With the estimate's own C_N_cyl / C_N_1 and total, the planform form is
  // the estimate (Eq. 41 with A_P_1 = sum E / sum_C).
  Case estimate = cylinder_and_cone();
  auto& es = estimate.problem.aerodynamics->sting;
  es = StingAirloads{};
  es.mode = StingAirloads::Mode::kEstimated;
  es.model_planform_m2 = 0.2;
  es.alpha_ref_rad = 16.0 * kDeg;
  es.shielded_to_m = 0.3;
  estimate.Build();
  const double cn_cyl = 2.0 / 3.0 * 2.0 * std::pow(std::sin(16.0 * kDeg), 2);
  const double cn_model = 3.0 * 16.0 * kDeg * 0.1 / 0.2;
  Case planform = cylinder_and_cone();
  auto& ps = planform.problem.aerodynamics->sting;
  ps.cylinder_factor = cn_cyl / cn_model;
  ps.sum_C = estimate.system.sum_C;
  ps.shielded_to_m = 0.3;
  planform.Build();
  for (int i = 0; i < estimate.system.n; ++i)
    EXPECT_NEAR(planform.system.sting_C[static_cast<std::size_t>(i)],
                estimate.system.sting_C[static_cast<std::size_t>(i)], 1e-14)
        << i;
}

// The uniform cantilever of ModelOnUniformSting with the model at its tip
// carrying the axial force C_A as well: the closed form of the follower
// beam-column (static_aeroelastic.cc, SolveDivergenceRefined) diverges at
//   cos kL = 1 - C_A / C_N_alpha,  q_D = (kL)^2 EI / (L^2 S C_A),
// and not at all for C_A > 2 C_N_alpha.
TEST(Divergence, AxialForceRootConvergesToTheBeamColumn) {
  const double L = 2.0, EI = UniformEI(), S = 0.1, CNa = 3.0, CA = 1.5;
  const double kL = std::acos(1.0 - CA / CNa);  // pi / 3
  const double q_D = kL * kL * EI / (L * L * S * CA);
  double previous_error = 1.0;
  for (int segments : {4, 8, 16, 32}) {
    Case c = ModelOnUniformSting(0.0, segments);
    c.problem.aerodynamics->bodies[0].CA = CA;
    c.Build();
    const DivergenceResult d = c.Divergence();
    ASSERT_TRUE(d.diverges) << segments;
    const double error = Relative(d.q_divergence_Pa, q_D);
    std::printf("axial divergence, %d segments: q_D error %.3e\n", segments, error);
    if (segments > 4) {
      EXPECT_LT(error, previous_error / 8) << segments;  // fourth order: 16
    }
    previous_error = error;
    // The refinement check accepts the root and refines it, down to the
    // round-off of the refined eigenproblem: at 64 segments (2n = 128) the
    // root comes out about 1.5e-9 from q_D (1.6e-9 on one machine, under
    // 1.45e-9 on another), where fourth order alone would give 9e-11.
    const double round_off = 1e-8;
    const DivergenceResult r = SolveDivergenceRefined(c.problem, *c.model, c.lumps, c.system,
                                                      c.influence, 0.0, 5e4);
    EXPECT_EQ(r.refinement.status, DivergenceRefinement::Status::kConverged) << segments;
    ASSERT_TRUE(r.diverges);
    EXPECT_LT(Relative(r.q_divergence_Pa, q_D), std::max(round_off, error)) << segments;
    EXPECT_NEAR(r.refinement.levels.back().kL, kL, kL * std::max(round_off, error));
    EXPECT_NEAR(r.shape(c.system.n), 1.0 * kDeg, 1e-15);
  }
  EXPECT_LT(previous_error, 1e-6);
}

TEST(Divergence, RefinementKeepsALumpAtAnElasticRoot) {
  // An elastic root (both springs) with a mass on it: that lump stands at
  // x = L and nothing is inserted beyond it. The springs in series with the
  // beam lower q_D below the clamped closed form.
  const double L = 2.0, EI = UniformEI(), S = 0.1, CNa = 3.0, CA = 1.5;
  const double kL = std::acos(1.0 - CA / CNa);
  Case c = ModelOnUniformSting(0.0, 4);
  c.problem.aerodynamics->bodies[0].CA = CA;
  c.problem.joints = {Joint{L, 1e9, 1e10}};
  Mass root;
  root.name = "root";
  root.x_m = L;
  root.mass_kg = 10.0;
  c.problem.masses.push_back(root);
  c.Build();
  ASSERT_NEAR(c.lumps.back().x_m, L, 1e-12);
  const DivergenceResult r =
      SolveDivergenceRefined(c.problem, *c.model, c.lumps, c.system, c.influence, 0.0, 5e4);
  EXPECT_EQ(r.refinement.status, DivergenceRefinement::Status::kConverged);
  ASSERT_TRUE(r.diverges);
  EXPECT_LT(r.q_divergence_Pa, kL * kL * EI / (L * L * S * CA));
  EXPECT_LT(Relative(r.q_divergence_Pa, c.Divergence().q_divergence_Pa), 1e-3);
}

TEST(Divergence, NoBeamColumnRootIsNoDivergence) {
  // C_A = 3 C_N_alpha: beta = (C_N_alpha / C_A)(1 - cos kL) <= 2/3 < 1 for
  // every q. The lumped model still has real roots at kL of tens of
  // radians, which move as the lumping changes; refined, they are rejected.
  const double CA = 9.0;
  int lumped_roots = 0;
  for (int segments : {4, 8, 16}) {
    Case c = ModelOnUniformSting(0.0, segments);
    c.problem.aerodynamics->bodies[0].CA = CA;
    c.Build();
    const DivergenceResult lumped = c.Divergence();
    if (lumped.diverges) {
      ++lumped_roots;
      const double k = std::sqrt(lumped.q_divergence_Pa * 0.1 * CA / UniformEI());
      EXPECT_GT(k * 2.0, 10.0) << segments;  // far beyond what the lumps resolve
    }
    const DivergenceResult r = SolveDivergenceRefined(c.problem, *c.model, c.lumps, c.system,
                                                      c.influence, 0.0, 1e12);
    EXPECT_FALSE(r.diverges) << segments;
    EXPECT_TRUE(std::isinf(r.q_divergence_Pa));
    EXPECT_NE(r.refinement.status, DivergenceRefinement::Status::kExact);
    EXPECT_GE(r.refinement.levels.size(), 2u);
    EXPECT_EQ(r.refinement.levels.front().q_Pa, lumped.q_divergence_Pa);
  }
  EXPECT_GT(lumped_roots, 0);  // the artefact the check exists for
  // Without the axial force nothing is refined: the lumped root is exact.
  Case plain = ModelOnUniformSting(0.0, 4);
  plain.Build();
  const DivergenceResult p = SolveDivergenceRefined(plain.problem, *plain.model, plain.lumps,
                                                    plain.system, plain.influence, 0.0, 5e4);
  EXPECT_EQ(p.refinement.status, DivergenceRefinement::Status::kExact);
  EXPECT_EQ(p.refinement.levels.size(), 1u);
  EXPECT_EQ(p.q_divergence_Pa, plain.Divergence().q_divergence_Pa);
}

TEST(Trim, NonlinearTableMatchesScalarRoot) {
  // C_N(alpha) tabulated with a stall-like bend; the centre of pressure at
  // the station, so theta solves theta = q S C_N(alpha_p + theta) L^2/(2 EI).
  Case c = ModelOnUniformSting(0.0);
  auto& cn = c.problem.aerodynamics->bodies[0].normal;
  cn.slope_per_rad = 0.0;
  for (int i = -4; i <= 20; ++i) {
    const double a = i * kDeg;
    cn.alpha_rad.push_back(a);
    cn.value.push_back(3.0 * a - 4.0 * a * a * a);
  }
  cn.pointer = "/aerodynamics/bodies/0/CN";
  c.Build();
  const double flex = 4.0 / (2 * UniformEI());
  const double q = 0.7 * UniformEI() / (0.1 * 3.0 * 2.0);
  auto CN = [&](double a) {  // the same piecewise-linear table
    const double u = a / kDeg + 4.0;
    const int k = std::min(static_cast<int>(std::floor(u)), 23);
    const double f = u - k;
    return (1 - f) * cn.value[static_cast<std::size_t>(k)] + f * cn.value[static_cast<std::size_t>(k) + 1];
  };
  const double alpha_p = 3.0 * kDeg;
  double lo = 0.0, hi = 15.0 * kDeg;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (mid - q * 0.1 * CN(alpha_p + mid) * flex > 0 ? hi : lo) = mid;
  }
  const TrimResult t = c.Trim(q, alpha_p, std::nullopt);
  EXPECT_LT(Relative(t.x(c.system.n), 0.5 * (lo + hi)), 1e-10);
  EXPECT_GT(t.iterations, 1);
  // Beyond the table: an error naming it.
  try {
    c.Trim(q, 12.0 * kDeg, std::nullopt);
    ADD_FAILURE() << "no error outside the table";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("/aerodynamics/bodies/0/CN"), std::string::npos);
  }
}

TEST(Trim, InverseTrimOnAFlatteningTable) {
  // A monotone-cubic C_N that flattens above 14 deg, on a sting at 0.8 q_D
  // of its linear slope: the inverse trim finds the preset for 16 deg and
  // the forward trim there returns 16 deg; a forward trim whose first Newton
  // step would leave the table still converges.
  Case c = ModelOnUniformSting(0.0);
  auto& cn = c.problem.aerodynamics->bodies[0].normal;
  cn.slope_per_rad = 0.0;
  const double a_deg[] = {-5, 0, 5, 10, 14, 18, 22, 26};
  const double v[] = {-0.26, 0.0, 0.26, 0.52, 0.70, 0.78, 0.80, 0.80};
  for (int i = 0; i < 8; ++i) {
    cn.alpha_rad.push_back(a_deg[i] * kDeg);
    cn.value.push_back(v[i]);
  }
  cn.interpolation = Interpolation::kMonotoneCubic;
  cn.pointer = "/aerodynamics/bodies/0/CN";
  c.Build();
  const double slope = 0.26 / (5 * kDeg);
  const double q = 0.8 * UniformEI() / (0.1 * slope * 2.0);  // lambda 0.8 on the slope
  const TrimResult inv = c.Trim(q, std::nullopt, 16.0 * kDeg);
  EXPECT_NEAR(inv.forces.bodies[0].alpha_T_rad, 16.0 * kDeg, 1e-12);
  const TrimResult fwd = c.Trim(q, inv.alpha_p_rad, std::nullopt);
  EXPECT_NEAR(fwd.forces.bodies[0].alpha_T_rad, 16.0 * kDeg, 1e-10);
  // theta_1 = q S C_N(alpha_T) L^2 / (2 EI) at the equilibrium.
  const double cn16 = cn.Interpolant().Value(16.0 * kDeg);
  EXPECT_LT(Relative(fwd.x(c.system.n), q * 0.1 * cn16 * 4.0 / (2 * UniformEI())), 1e-10);
  // From alpha_p = 10 deg Newton's first step overshoots past 26 deg.
  const TrimResult high = c.Trim(q, 10.0 * kDeg, std::nullopt);
  const double aT = high.forces.bodies[0].alpha_T_rad;
  EXPECT_LT(aT, 26.0 * kDeg);
  EXPECT_NEAR(aT - 10.0 * kDeg, q * 0.1 * cn.Interpolant().Value(aT) * 4.0 / (2 * UniformEI()),
              1e-12);
}

TEST(Trim, SelfWeightAloneIsTheStaticSelfWeight) {
  Case c = ModelOnUniformSting(0.0);
  c.problem.masses[0].cg_dz_m = 0.05;
  c.Build();
  for (double alpha_p : {0.0, 10.0 * kDeg}) {
    TrimRequest r;
    r.q_inf_Pa = 0.0;
    r.alpha_p_rad = alpha_p;
    r.self_weight = true;
    const TrimResult t = SolveTrim(c.problem, *c.model, c.system, c.influence.C, r);
    // The static solution under the weights pitched by alpha_p: the sting's
    // own weight and the model's at its cg, W cos(a) normal to the sting and
    // the moment W (dx cos a + dz sin a).
    Loads g;
    g.self_weight_gravity_m_per_s2 = kStandardGravity * std::cos(alpha_p);
    const Mass& m = c.problem.masses[0];
    const double W = m.mass_kg * kStandardGravity;
    g.forces.push_back({0.0, -W * std::cos(alpha_p)});
    g.moments.push_back({0.0, W * (m.cg_dx_m * std::cos(alpha_p) + m.cg_dz_m * std::sin(alpha_p))});
    const StaticResult st = SolveStatic(*c.model, g, {0.0});
    EXPECT_LT(Relative(t.x(c.system.n), st.tip_rotation_rad), 1e-10) << alpha_p;
    EXPECT_LT(Relative(t.x(0), st.tip_deflection_m), 1e-10) << alpha_p;
  }
}

TEST(Trim, AxialFollowerForceConvergesToBeamColumn) {
  // Tip force F and aft follower force P on a uniform cantilever:
  // EI z'' + P z = (F - P theta_1) x + P z_1 gives, with k^2 = P/EI,
  //   theta_1 = F (1 - cos kL) / P,  z_1 = F [sin(kL)/k - L cos kL] / P.
  // With F = q S C_N_alpha (alpha_p + theta_1) and P = q S C_A:
  //   theta_1 = beta alpha_p / (1 - beta),  beta = C_N_alpha (1 - cos kL) / C_A.
  const double L = 2.0, EI = UniformEI(), S = 0.1, CNa = 3.0, CA = 1.5;
  const double q = EI / (L * L * S * CA);  // P = EI / L^2: kL = 1
  const double P = q * S * CA, k = std::sqrt(P / EI);
  const double beta = CNa * (1 - std::cos(k * L)) / CA;
  const double alpha_p = 0.5 * kDeg;
  const double theta_exact = beta * alpha_p / (1 - beta);
  const double F = q * S * CNa * (alpha_p + theta_exact);
  const double z_exact = F * (std::sin(k * L) / k - L * std::cos(k * L)) / P;
  double previous_error = 1.0;
  for (int segments : {4, 8, 16, 32}) {
    Case c = ModelOnUniformSting(0.0, segments);
    c.problem.aerodynamics->bodies[0].CA = CA;
    c.Build();
    const TrimResult t = c.Trim(q, alpha_p, std::nullopt);
    const double error = Relative(t.x(c.system.n), theta_exact);
    std::printf("axial follower, %d segments: theta_1 error %.3e, z_1 error %.3e\n", segments,
                error, Relative(t.x(0), z_exact));
    // Fourth order in the segment length (measured: 4.7e-5, 3.4e-6,
    // 2.3e-7, 1.4e-8 for 4 to 32 segments).
    if (segments > 4) {
      EXPECT_GT(previous_error / error, 12.0) << segments;
    }
    previous_error = error;
    if (segments == 32) {
      EXPECT_LT(error, 3e-8);
      EXPECT_LT(Relative(t.x(0), z_exact), 3e-8);
    }
  }
  // Without the follower term the axial force would be a plain
  // beam-column load; check the sign of the net effect: C_A stabilises.
  Case plain = ModelOnUniformSting(0.0, 16);
  plain.Build();
  Case axial = ModelOnUniformSting(0.0, 16);
  axial.problem.aerodynamics->bodies[0].CA = CA;
  axial.Build();
  const int th = axial.system.n;
  EXPECT_LT(axial.Trim(0.5 * q, alpha_p, std::nullopt).x(th),
            plain.Trim(0.5 * q, alpha_p, std::nullopt).x(th));
  EXPECT_GT(axial.Divergence().q_divergence_Pa, plain.Divergence().q_divergence_Pa);
}

}  // namespace
// The angle of attack of a normal force (trim --target-normal-force):
// N = q S C_N(alpha). Linear form: N / (q S C_N_alpha). A table of linear
// pieces: the root within its piece, a table's end value itself, the root
// nearest zero where two exist, and no root beyond the table's range.
TEST(AlphaForNormalForce, InvertsTheNormalForceCurve) {
  constexpr double kDegree = 3.14159265358979323846 / 180.0;
  AeroBody b;
  b.area_m2 = 0.5;
  b.normal.slope_per_rad = 2.0;
  const double q = 1000.0;
  EXPECT_NEAR(AlphaForNormalForce(b, q, 100.0, UnitSystem::kSI), 100.0 / (q * 0.5 * 2.0), 1e-15);
  EXPECT_THROW(AlphaForNormalForce(b, q, 1e6, UnitSystem::kSI), NumericalError);
  b.normal.alpha_rad = {-10 * kDegree, 0.0, 30 * kDegree};
  b.normal.value = {-0.4, 0.0, 1.2};
  EXPECT_NEAR(AlphaForNormalForce(b, q, q * 0.5 * 0.6, UnitSystem::kSI), 15 * kDegree, 1e-12);
  EXPECT_NEAR(AlphaForNormalForce(b, q, q * 0.5 * 1.2, UnitSystem::kSI), 30 * kDegree, 1e-12);
  EXPECT_NEAR(AlphaForNormalForce(b, q, q * 0.5 * -0.4, UnitSystem::kSI), -10 * kDegree, 1e-12);
  EXPECT_NEAR(AlphaForNormalForce(b, q, 0.0, UnitSystem::kSI), 0.0, 1e-15);
  EXPECT_THROW(AlphaForNormalForce(b, q, q * 0.5 * 1.3, UnitSystem::kSI), NumericalError);
  // A stall: C_N rises to 1.2 at 30 deg, falls to 0.6 at 60 deg; 0.9 is
  // reached at 22.5 and 45 deg, and the trim takes the nearer.
  b.normal.alpha_rad = {0.0, 30 * kDegree, 60 * kDegree};
  b.normal.value = {0.0, 1.2, 0.6};
  EXPECT_NEAR(AlphaForNormalForce(b, q, q * 0.5 * 0.9, UnitSystem::kSI), 22.5 * kDegree, 1e-12);
}

}  // namespace sting

// Natural frequencies against textbook values (Blevins, Formulas for Natural
// Frequency and Mode Shape, Tables 8-1 and 8-8 and Section 8.5; the values
// quoted in the issue), convergence of the reference and of the lumped model,
// and orthonormality.
#include "sting/beam/modes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

#include "sting/beam/fem.h"
#include "sting/beam/influence.h"
#include "sting/beam/rayleigh.h"
#include "test_support.h"

namespace sting {
namespace {

using test::Frustum;
using test::kPi;
using test::OneSection;
using test::Relative;

struct Uniform : test::UniformBeam {
  Uniform() : UniformBeam(2.0, 0.03) {}
};

ReferenceOptions EulerBernoulli(int count) {
  ReferenceOptions o;
  o.count = count;
  o.theory = BeamTheory::kEulerBernoulli;
  return o;
}

TEST(Reference, UniformCantilever) {
  Uniform u;
  const ReferenceModes ref = ConvergedReference(u.problem, BeamModel(u.problem), EulerBernoulli(3));
  ASSERT_TRUE(ref.converged);
  // (beta L)^2 from cos(bL) cosh(bL) = -1.
  const double exact[3] = {3.51601527, 22.0344916, 61.6972144};
  for (int k = 0; k < 3; ++k)
    EXPECT_LT(Relative(u.Omega(ref.solution.frequencies_Hz[k]), exact[k]), 1e-6) << k;
}

TEST(Reference, HermiteElementsConvergeAtFourthOrder) {
  Uniform u;
  const BeamModel model(u.problem);
  const double exact = 22.0344916;  // mode 2 has a clear asymptotic range
  const auto coarse = SolveFiniteElement(u.problem, model, u.L / 4, 2, BeamTheory::kEulerBernoulli);
  const auto fine = SolveFiniteElement(u.problem, model, u.L / 8, 2, BeamTheory::kEulerBernoulli);
  const double ratio = (u.Omega(coarse.frequencies_Hz[1]) - exact) / (u.Omega(fine.frequencies_Hz[1]) - exact);
  EXPECT_GT(ratio, 13.0);
  EXPECT_LT(ratio, 19.0);
}

TEST(Reference, SolidConeFrustumHalfRadius) {
  const double L = 1.5, r_root = 0.06;
  const Problem p = OneSection(Frustum(L, 0.5 * r_root, r_root));
  const ReferenceModes ref = ConvergedReference(p, BeamModel(p), EulerBernoulli(2));
  const Material& m = p.sections[0].material;
  const double A0 = kPi * r_root * r_root, I0 = kPi * std::pow(r_root, 4) / 4;
  auto omega = [&](double f) { return 2 * kPi * f * L * L * std::sqrt(m.density_kg_per_m3 * A0 / (m.youngs_modulus_Pa * I0)); };
  EXPECT_LT(Relative(omega(ref.solution.frequencies_Hz[0]), 4.625), 1e-3);
  EXPECT_LT(Relative(omega(ref.solution.frequencies_Hz[1]), 19.548), 1e-3);
}

TEST(Reference, TipMassAndTipRotaryInertia) {
  for (double j : {0.0, 0.1}) {
    Uniform u;
    Mass tip;
    tip.name = "tip";
    tip.mass_kg = u.mu() * u.L;
    tip.inertia_cg_kgm2 = j * u.mu() * std::pow(u.L, 3);
    u.problem.masses.push_back(tip);
    const ReferenceModes ref = ConvergedReference(u.problem, BeamModel(u.problem), EulerBernoulli(3));
    ASSERT_TRUE(ref.converged);
    const double expected[2][3] = {{1.5573, 16.250, 50.896}, {1.4297, 6.2753, 24.752}};
    for (int k = 0; k < 3; ++k)
      EXPECT_LT(Relative(u.Omega(ref.solution.frequencies_Hz[k]), expected[j > 0][k]), 1e-4)
          << "J=" << j << " mode " << k;
  }
}

// Exact Timoshenko frequencies of a uniform cantilever: y = (w, psi, M, V),
// y' = A(omega) y with w' = psi + V/kGA, psi' = M/EI, M' = -V - rho I omega^2
// psi, V' = -rho A omega^2 w; free at x = 0 (M = V = 0), so y(L) =
// exp(A L) y(0) with y(0) spanned by (1,0,0,0) and (0,1,0,0), and the clamp
// at L needs det [w, psi](L) = 0 (the same roots as SciPy's expm gives).
std::vector<double> ExactTimoshenko(double L, double EI, double kGA, double rhoA, double rhoI,
                                    int count) {
  auto det = [&](double omega) {
    Eigen::Matrix4d A = Eigen::Matrix4d::Zero();
    A(0, 1) = 1;
    A(0, 3) = 1 / kGA;
    A(1, 2) = 1 / EI;
    A(2, 1) = -rhoI * omega * omega;
    A(2, 3) = -1;
    A(3, 0) = -rhoA * omega * omega;
    // Scaled to dimensionless variables (w/L, psi, M L/EI, V L^2/EI) and
    // x/L: the raw A spans twenty decades and defeats the Pade exponential.
    const Eigen::Vector4d s(1 / L, 1.0, L / EI, L * L / EI);
    const Eigen::Matrix4d B = L * s.asDiagonal() * A * s.cwiseInverse().asDiagonal();
    const Eigen::Matrix4d T = B.exp();
    return T(0, 0) * T(1, 1) - T(0, 1) * T(1, 0);
  };
  std::vector<double> roots;
  const double scale = std::sqrt(EI / (rhoA * std::pow(L, 4)));
  double lo = 0.5 * scale, flo = det(lo);
  for (double hi = lo * 1.01; roots.size() < static_cast<std::size_t>(count); hi *= 1.01) {
    const double fhi = det(hi);
    if ((flo < 0) != (fhi < 0)) {
      double a = hi / 1.01, b = hi, fa = flo;
      for (int i = 0; i < 200; ++i) {
        const double mid = 0.5 * (a + b), fm = det(mid);
        if ((fm < 0) == (fa < 0)) { a = mid; fa = fm; } else { b = mid; }
      }
      roots.push_back(0.5 * (a + b));
    }
    flo = fhi;
  }
  return roots;
}

// The exact Timoshenko frequencies (rad/s) of the one-section tube p of
// length L, radius r and hole radius h, with Cowper's shear coefficient.
std::vector<double> ExactTimoshenkoTube(const Problem& p, double L, double r, double h, int count) {
  const Material& m = p.sections[0].material;
  const double A = kPi * (r * r - h * h), I = kPi * (std::pow(r, 4) - std::pow(h, 4)) / 4;
  const double kappa = CowperShearCoefficient(m.poisson_ratio, h / r);
  const double G = m.youngs_modulus_Pa / (2 * (1 + m.poisson_ratio));
  return ExactTimoshenko(L, m.youngs_modulus_Pa * I, kappa * G * A, m.density_kg_per_m3 * A,
                         m.density_kg_per_m3 * I, count);
}

TEST(Reference, TimoshenkoCantileverAgainstTheExactSolution) {
  // A short solid cantilever (L/r = 10) and a slender hollow one (L/r = 40,
  // r_hole / r = 0.4): shear lowers the first frequency by more than 1 % in
  // the first and less than 1 % in the second (the report, Section 2.1).
  struct Case { double L, r, h; bool shear_matters; };
  for (const Case c : {Case{0.3, 0.03, 0.0, true}, Case{1.2, 0.03, 0.012, false}}) {
    Problem p = OneSection(Frustum(c.L, c.r, c.r, c.h));
    const auto exact = ExactTimoshenkoTube(p, c.L, c.r, c.h, 3);
    ReferenceOptions o;
    o.count = 3;
    o.theory = BeamTheory::kTimoshenko;
    const ReferenceModes ref = ConvergedReference(p, BeamModel(p), o);
    ASSERT_TRUE(ref.converged);
    for (int k = 0; k < 3; ++k)
      EXPECT_LT(Relative(2 * kPi * ref.solution.frequencies_Hz[k], exact[k]), 2e-6)
          << k << " fe " << 2 * kPi * ref.solution.frequencies_Hz[k] << " exact " << exact[k];
    o.theory = BeamTheory::kRayleigh;
    const ReferenceModes bending = ConvergedReference(p, BeamModel(p), o);
    const double effect = 1 - ref.solution.frequencies_Hz[0] / bending.solution.frequencies_Hz[0];
    EXPECT_GT(effect, 0.0);
    EXPECT_EQ(effect > 0.01, c.shear_matters) << effect;
  }
}

TEST(Reference, TimoshenkoFrequenciesConvergeAsHSquaredAndExtrapolateToTheExactSolution) {
  // The shear remark of `sting modes` extrapolates the Timoshenko element's
  // frequencies with an error c h^2 (ReferenceOptions::extrapolate). That
  // order, measured against the exact solution: each halving of the mesh
  // divides the error of the higher modes by about 4. The extrapolated
  // frequencies then meet the exact ones on a mesh several times coarser
  // than plain refinement needs; also for the same tube cut into two
  // sections of 1/3 and 2/3 of its length, whose mesh is no simple halving.
  struct Case { double L, r, h; bool split; };
  for (const Case c : {Case{0.3, 0.03, 0.0, false}, Case{1.2, 0.03, 0.012, false}, Case{0.3, 0.03, 0.0, true}}) {
    Problem p = OneSection(Frustum(c.L, c.r, c.r, c.h));
    const auto exact = ExactTimoshenkoTube(p, c.L, c.r, c.h, 6);
    if (c.split) {
      const Section whole = p.sections[0];
      p.sections = {whole, whole};
      p.sections[0].length_m = c.L / 3;
      p.sections[1].length_m = 2 * c.L / 3;
    }
    const BeamModel model(p);
    ASSERT_NEAR(model.length(), c.L, 1e-15);
    if (!c.split) {
      const auto coarse = SolveFiniteElement(p, model, c.L / 32, 6, BeamTheory::kTimoshenko, 1e-11);
      const auto fine = SolveFiniteElement(p, model, c.L / 64, 6, BeamTheory::kTimoshenko, 1e-11);
      for (int k = 3; k < 6; ++k) {
        const double ratio = Relative(2 * kPi * coarse.frequencies_Hz[k], exact[k]) /
                             Relative(2 * kPi * fine.frequencies_Hz[k], exact[k]);
        EXPECT_GT(ratio, 3.6) << k;
        EXPECT_LT(ratio, 4.4) << k;
      }
    }
    ReferenceOptions o;
    o.count = 6;
    o.theory = BeamTheory::kTimoshenko;
    const ReferenceModes plain = ConvergedReference(p, model, o);
    o.extrapolate = true;
    const ReferenceModes extrapolated = ConvergedReference(p, model, o);
    // (Plain refinement of the cut tube, whose meshes are not nested, stops
    // short of 1e-6 when its change grows again; the extrapolation, on
    // nested meshes, converges.)
    if (!c.split) {
      ASSERT_TRUE(plain.converged);
      EXPECT_LE(4 * extrapolated.solution.elements, plain.solution.elements);
    }
    ASSERT_TRUE(extrapolated.converged);
    EXPECT_TRUE(extrapolated.extrapolated);
    for (int k = 0; k < 6; ++k)
      EXPECT_LT(Relative(2 * kPi * extrapolated.solution.frequencies_Hz[k], exact[k]), 1e-6)
          << k << " extrapolated " << 2 * kPi * extrapolated.solution.frequencies_Hz[k] << " exact " << exact[k]
          << " on " << extrapolated.solution.elements << " elements (plain refinement: "
          << plain.solution.elements << ")";
  }
}

TEST(Reference, TaperedTimoshenkoConvergesAndStaysBelowRayleigh) {
  Problem p;
  p.sections = {Frustum(0.6, 0.02, 0.03, 0.008), Frustum(0.4, 0.03, 0.04, 0.008)};
  ReferenceOptions o;
  o.count = 3;
  o.theory = BeamTheory::kTimoshenko;
  const ReferenceModes t = ConvergedReference(p, BeamModel(p), o);
  ASSERT_TRUE(t.converged);
  o.theory = BeamTheory::kRayleigh;
  const ReferenceModes r = ConvergedReference(p, BeamModel(p), o);
  for (int k = 0; k < 3; ++k) EXPECT_LT(t.solution.frequencies_Hz[k], r.solution.frequencies_Hz[k]) << k;
}

TEST(Lumped, ConvergesTowardTheReferenceAndRayleighBoundsIt) {
  Uniform u;
  Mass tip;
  tip.name = "model";
  tip.mass_kg = 0.5 * u.mu() * u.L;
  tip.cg_dx_m = -0.1;
  tip.inertia_cg_kgm2 = 0.02 * u.mu() * std::pow(u.L, 3);
  u.problem.masses.push_back(tip);
  ReferenceOptions o;
  o.count = 3;
  const BeamModel model(u.problem);
  const ReferenceModes ref = ConvergedReference(u.problem, model, o);
  double previous = 1.0;
  for (int segments : {1, 2, 4, 8, 16, 32}) {
    test::SetSegments(&u.problem, segments);
    const ModalResult lumped = LumpedModes(u.problem, BeamModel(u.problem), 3);
    const double error = std::fabs(lumped.frequencies_Hz[0] / ref.solution.frequencies_Hz[0] - 1);
    EXPECT_LT(error, previous) << segments;
    previous = error;
  }
  EXPECT_LT(previous, 1e-4);
  const double rayleigh = RayleighFrequency(u.problem, model).frequency_Hz;
  EXPECT_GE(rayleigh, ref.solution.frequencies_Hz[0]);
}

TEST(Lumped, ShapesAreMassOrthonormal) {
  Uniform u;
  Mass tip;
  tip.name = "model";
  tip.mass_kg = 3.0;
  tip.cg_dx_m = -0.1;  // no inertia: its rotation alone would be massless
  u.problem.masses.push_back(tip);
  test::SetSegments(&u.problem, 14);
  const BeamModel model(u.problem);
  const auto lumps = BuildLumps(u.problem, model);
  std::vector<double> stations;
  for (const auto& l : lumps) stations.push_back(l.x_m);
  const InfluenceResult inf = ComputeInfluence(model, stations);
  const Eigen::MatrixXd M = LumpedMassMatrix(lumps);
  const ModalResult modes = SolveLumpedModes(inf.C, M, stations, 30);
  const auto n = static_cast<Eigen::Index>(modes.frequencies_Hz.size());
  EXPECT_EQ(n, 29);  // the point mass off its station leaves one direction massless
  const Eigen::MatrixXd gram = modes.shapes.transpose() * M * modes.shapes;
  EXPECT_LT((gram - Eigen::MatrixXd::Identity(n, n)).cwiseAbs().maxCoeff(), 1e-10);
  // K-orthogonal with omega^2 on the diagonal.
  const Eigen::MatrixXd kk = modes.shapes.transpose() * inf.K * modes.shapes;
  for (Eigen::Index k = 0; k < n; ++k) {
    const double w2 = std::pow(2 * kPi * modes.frequencies_Hz[k], 2);
    EXPECT_LT(std::fabs(kk(k, k) / w2 - 1), 1e-9);
  }
  // The effective masses of all modes add up to the total mass.
  double sum = 0.0;
  for (double m : modes.effective_mass_kg) sum += m;
  EXPECT_LT(Relative(sum, modes.total_mass_kg), 1e-9);
}

TEST(Lumped, NearlyCoincidentStationsCostNoAccuracy) {
  // A mass 1e-7 L from a segment centroid makes C nearly singular; the
  // frequencies must still be continuous with the merged case.
  Uniform u;
  test::SetSegments(&u.problem, 7);
  const double centroid = u.L / 14;
  Mass clamp;
  clamp.name = "clamp";
  clamp.mass_kg = 2.0;
  clamp.x_m = centroid;
  u.problem.masses = {clamp};
  const ModalResult merged = LumpedModes(u.problem, BeamModel(u.problem), 3);
  u.problem.masses[0].x_m = centroid * (1 + 1e-7 * 14);
  const ModalResult near = LumpedModes(u.problem, BeamModel(u.problem), 3);
  for (int k = 0; k < 3; ++k)
    EXPECT_LT(Relative(near.frequencies_Hz[k], merged.frequencies_Hz[k]), 1e-6) << k;
}

TEST(Reference, JointsThatChangeNothingChangeNothing) {
  // A rotational spring at the free end carries no moment, and a spring
  // stiffer than 1e12 times the sting is rigid: both equal the plain beam.
  Uniform plain;
  ReferenceOptions o;
  o.count = 3;
  const ReferenceModes base = ConvergedReference(plain.problem, BeamModel(plain.problem), o);
  for (const Joint joint : {Joint{0.0, 1.0e5, kInfinity}, Joint{1.0, 1.0e30, 1.0e30}}) {
    Uniform u;
    u.problem.joints = {joint};
    const ReferenceModes ref = ConvergedReference(u.problem, BeamModel(u.problem), o);
    ASSERT_TRUE(ref.converged);
    for (int k = 0; k < 3; ++k)
      EXPECT_LT(Relative(ref.solution.frequencies_Hz[k], base.solution.frequencies_Hz[k]), 1e-6) << k;
  }
}

TEST(Reference, RootJointWithOneSpringAgreesWithTheLumpedModel) {
  for (const Joint joint : {Joint{2.0, 2.0e5, kInfinity}, Joint{2.0, kInfinity, 5.0e6}}) {
    Uniform u;
    u.problem.joints = {joint};
    test::SetSegments(&u.problem, 40);
    ReferenceOptions o;
    o.count = 2;
    const ReferenceModes ref = ConvergedReference(u.problem, BeamModel(u.problem), o);
    ASSERT_TRUE(ref.converged);
    const ModalResult lumped = LumpedModes(u.problem, BeamModel(u.problem), 2);
    EXPECT_LT(Relative(lumped.frequencies_Hz[0], ref.solution.frequencies_Hz[0]), 1e-4);
  }
}

TEST(Translational, TwoPointMassesAgainstTheirOwnEigenproblem) {
  // One segment (a point at the beam's mid-length) and a tip mass: the 2 x 2
  // [CTF m] from closed-form flexibilities.
  Uniform u;
  Mass tip;
  tip.name = "model";
  tip.mass_kg = 7.0;
  u.problem.masses.push_back(tip);
  test::SetSegments(&u.problem, 1);
  const ModalResult t = TranslationalModes(u.problem, BeamModel(u.problem), 2);
  const double L = u.L, EI = u.EI(), m1 = 7.0, m2 = u.mu() * L;
  const double c11 = L * L * L / (3 * EI), u2 = L / 2;
  const double c22 = u2 * u2 * u2 / (3 * EI), c12 = u2 * u2 * (3 * L - u2) / (6 * EI);
  // Lambda^2 - (c11 m1 + c22 m2) Lambda + m1 m2 (c11 c22 - c12^2) = 0.
  const double b = c11 * m1 + c22 * m2, c = m1 * m2 * (c11 * c22 - c12 * c12);
  const double lambda1 = 0.5 * (b + std::sqrt(b * b - 4 * c));
  const double lambda2 = 0.5 * (b - std::sqrt(b * b - 4 * c));
  EXPECT_LT(Relative(t.frequencies_Hz[0], 1 / std::sqrt(lambda1) / (2 * kPi)), 1e-12);
  EXPECT_LT(Relative(t.frequencies_Hz[1], 1 / std::sqrt(lambda2) / (2 * kPi)), 1e-12);
}

}  // namespace
}  // namespace sting

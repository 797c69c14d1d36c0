// The stick-slip pieces of the transient alone (friction_events.h), and
// the model/data split: one TransientModel run from two threads at once.
#include "sting/dynamics/friction_events.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <thread>

#include "sting/beam/beam_model.h"
#include "sting/dynamics/transient.h"
#include "sting/io/problem_reader.h"

namespace sting {
namespace {

TEST(FrictionModes, HeldWithinTheCapacityElseSlippingAgainstTheReaction) {
  EXPECT_EQ(ModeAtRest(0.5, 1.0), 0);
  EXPECT_EQ(ModeAtRest(-1.0, 1.0), 0);  // exactly at the capacity: held
  EXPECT_EQ(ModeAtRest(2.0, 1.0), -1);  // the friction would push +: it moves -
  EXPECT_EQ(ModeAtRest(-2.0, 1.0), 1);
  EXPECT_EQ(ModeAtRest(1e-300, 0.0), -1);  // no capacity: any force moves it
  EXPECT_EQ(SlipDirection(3.0), -1);
  EXPECT_EQ(SlipDirection(-3.0), 1);
  EXPECT_EQ(SlipDirection(0.0), 1);
}

TEST(FrictionModes, EventsFire) {
  // Slipping: a velocity that reaches zero is a stop.
  EXPECT_TRUE(EventFired(1, 0.0));
  EXPECT_TRUE(EventFired(-1, -1e-12));
  EXPECT_FALSE(EventFired(1, 1e-12));
  // Held: a reaction exactly at the capacity still holds.
  EXPECT_FALSE(EventFired(0, 0.0));
  EXPECT_TRUE(EventFired(0, -1e-300));
}

TEST(EarliestEvent, LocatesTheEarliestRootWhateverTheOrder) {
  // Three DOFs whose events fire at t >= root_k within the step (0, 1].
  const std::vector<double> root = {0.3, 0.7, 0.5};
  int calls = 0;
  auto fired = [&](int k, double t) {
    ++calls;
    return t >= root[static_cast<std::size_t>(k)];
  };
  for (const std::vector<int>& order :
       {std::vector<int>{0, 1, 2}, std::vector<int>{2, 1, 0}, std::vector<int>{1, 0, 2}}) {
    calls = 0;
    const FrictionEvent e = EarliestEvent(0.0, 1.0, order, fired);
    EXPECT_EQ(e.dof, 0);
    EXPECT_NEAR(e.t, 0.3, 1e-11);
    EXPECT_GE(e.t, 0.3);  // located from above: the event has happened at t
    EXPECT_LE(calls, 3 * 40);
  }
  // Candidates after the earliest are skipped with one evaluation each.
  calls = 0;
  EarliestEvent(0.0, 1.0, {0, 1, 2}, fired);
  const int first = calls;
  calls = 0;
  EarliestEvent(0.0, 1.0, {0}, fired);
  EXPECT_EQ(first, calls + 2);
}

TEST(EarliestEvent, NoCandidatesIsTheStepsEnd) {
  const FrictionEvent e =
      EarliestEvent(0.25, 0.5, {}, [](int, double) -> bool { ADD_FAILURE(); return true; });
  EXPECT_EQ(e.dof, -1);
  EXPECT_EQ(e.t, 0.5);
}

TEST(EarliestEvent, AStopOfASlippingDofAtTheVelocitysZero) {
  // v(t) = cos(w t) slipping forward stops at pi / (2 w); a held DOF whose
  // capacity minus reaction is 1 - 4 t breaks away at 0.25, the earlier.
  const double w = 5.0;
  auto g = [&](int k, double t) { return k == 0 ? std::cos(w * t) : 1.0 - 4.0 * t; };
  const std::vector<int> mode = {1, 0};
  auto fired = [&](int k, double t) { return EventFired(mode[static_cast<std::size_t>(k)], g(k, t)); };
  const FrictionEvent stop = EarliestEvent(0.0, 0.5, {0}, fired);
  EXPECT_NEAR(stop.t, std::numbers::pi / (2.0 * w), 1e-11);
  const FrictionEvent both = EarliestEvent(0.0, 0.5, {0, 1}, fired);
  EXPECT_EQ(both.dof, 1);
  EXPECT_NEAR(both.t, 0.25, 1e-11);
  EXPECT_GT(both.t, 0.25);  // strictly past: capacity - |r| < 0
}

TEST(HeldRates, TheOrthogonalProjectionThatStopsTheHeldDofs) {
  Eigen::MatrixXd G(2, 5);
  G << 1.0, 2.0, 0.0, -1.0, 0.5, 0.0, 1.0, 1.0, 3.0, -2.0;
  Eigen::VectorXd rate(5);
  rate << 0.3, -1.2, 0.7, 2.0, 0.1;
  const Eigen::VectorXd held = HeldRates(G, rate);
  EXPECT_LT((G * held).norm(), 1e-13);               // the held DOFs stop
  EXPECT_NEAR(held.dot(rate - held), 0.0, 1e-13);    // orthogonal: the least change
  EXPECT_LT((HeldRates(G, held) - held).norm(), 1e-13);  // a projection
  // The change lies in the rows' span: G^T (G G^T)^-1 G rate.
  const Eigen::VectorXd change = G.transpose() * (G * G.transpose()).ldlt().solve(G * rate);
  EXPECT_LT((rate - held - change).norm(), 1e-13);
  // Dependent rows (the same DOF twice, a reduced model's case) are fine.
  Eigen::MatrixXd G2(3, 5);
  G2 << G, G.row(0);
  EXPECT_LT((HeldRates(G2, rate) - held).norm(), 1e-13);
}

// The Tunnel F problem (friction on every DOF, stick-slip events, sting
// airloads) simulated on one model from two threads at once: each run has
// its own workspace, so both equal the run made alone, bit for bit.
TEST(TransientModel, OneModelRunsOnTwoThreadsAtOnce) {
  Problem p = ReadProblemFile(std::string(STING_SOURCE_DIR) + "/problems/tunnel_f.json");
  ASSERT_TRUE(p.simulation);
  const BeamModel beam(p);
  const TransientModel model(p, beam, *p.simulation);
  const TransientResult alone = model.Simulate();
  ASSERT_GT(alone.friction_events, 0);
  ASSERT_GT(alone.t.size(), 100u);
  TransientResult a, b;
  std::thread ta([&] { model.Simulate(&a); });
  std::thread tb([&] { model.Simulate(&b); });
  ta.join();
  tb.join();
  for (const TransientResult* r : {&a, &b}) {
    ASSERT_EQ(r->t.size(), alone.t.size());
    EXPECT_EQ(r->friction_events, alone.friction_events);
    EXPECT_EQ(r->rhs_evaluations, alone.rhs_evaluations);
    for (std::size_t k = 0; k < alone.t.size(); ++k) {
      ASSERT_EQ(r->q[k], alone.q[k]) << "sample " << k;
      ASSERT_EQ(r->max_stress[k], alone.max_stress[k]) << "sample " << k;
    }
  }
}

}  // namespace
}  // namespace sting

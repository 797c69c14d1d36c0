// The NLopt adapter shared by optimize and identify (nlopt_solve.h), on
// problems whose solutions are known in closed form.
#include "sting/optimize/nlopt_solve.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "sting/core/errors.h"

namespace sting {
namespace {

TEST(SolveNlopt, DerivativeFreeMinimumOfAQuadratic) {
  // (u0 - 0.3)^2 + 2 (u1 - 0.8)^2 on the unit box: the minimum at (0.3, 0.8).
  for (const char* algorithm : {"LN_SBPLX", "LN_BOBYQA", "LN_NELDERMEAD", "LN_COBYLA"}) {
    NloptProblem p;
    p.algorithm = algorithm;
    p.dimension = 2;
    p.objective = [](const double* u, double*) {
      return (u[0] - 0.3) * (u[0] - 0.3) + 2.0 * (u[1] - 0.8) * (u[1] - 0.8);
    };
    p.xtol_rel = 1e-10;
    p.max_evaluations = 5000;
    std::vector<double> u = {0.9, 0.1};
    const SolveTermination end = SolveNlopt(p, u);
    EXPECT_TRUE(end.IsSolutionUsable()) << algorithm << ": " << end.status;
    EXPECT_NEAR(u[0], 0.3, 1e-6) << algorithm;
    EXPECT_NEAR(u[1], 0.8, 1e-6) << algorithm;
  }
}

TEST(SolveNlopt, GradientBasedWithAnActiveInequality) {
  // min -(u0 + u1) subject to u0^2 + u1^2 <= 0.5: the optimum at
  // u0 = u1 = 0.5, where the constraint is active.
  NloptProblem p;
  p.algorithm = "LD_SLSQP";
  p.dimension = 2;
  p.objective = [](const double* u, double* g) {
    if (g) g[0] = g[1] = -1.0;
    return -(u[0] + u[1]);
  };
  p.inequality = NloptProblem::ConstraintSet{1, [](double* c, const double* u, double* g) {
                                               c[0] = u[0] * u[0] + u[1] * u[1] - 0.5;
                                               if (g) {
                                                 g[0] = 2.0 * u[0];
                                                 g[1] = 2.0 * u[1];
                                               }
                                             }};
  p.xtol_rel = 1e-12;
  p.ftol_rel = 1e-14;
  p.max_evaluations = 500;
  std::vector<double> u = {0.1, 0.2};
  const SolveTermination end = SolveNlopt(p, u);
  EXPECT_TRUE(end.IsSolutionUsable()) << end.status;
  EXPECT_NEAR(u[0], 0.5, 1e-7);
  EXPECT_NEAR(u[1], 0.5, 1e-7);
}

TEST(SolveNlopt, AnExhaustedBudgetIsNoSolution) {
  NloptProblem p;
  p.algorithm = "LN_SBPLX";
  p.dimension = 3;
  p.objective = [](const double* u, double*) {
    return std::pow(u[0] - 0.1, 2) + std::pow(u[1] - 0.2, 2) + std::pow(u[2] - 0.3, 2);
  };
  p.xtol_rel = 1e-14;
  p.max_evaluations = 5;
  std::vector<double> u = {0.9, 0.9, 0.9};
  const SolveTermination end = SolveNlopt(p, u);
  EXPECT_EQ(end.status, "NLOPT_MAXEVAL_REACHED");
  EXPECT_FALSE(end.IsSolutionUsable());
}

TEST(SolveNlopt, ACallbacksFailureAndItsReason) {
  NloptProblem p;
  p.algorithm = "LN_SBPLX";
  p.dimension = 1;
  int calls = 0;
  p.objective = [&](const double* u, double*) {
    if (++calls == 3) throw NumericalError("the analysis failed");
    return u[0];
  };
  p.max_evaluations = 100;
  std::vector<double> u = {0.5};
  SolveTermination end = SolveNlopt(p, u);
  EXPECT_EQ(end.status, "NLOPT_FAILURE");
  EXPECT_FALSE(end.IsSolutionUsable());
  EXPECT_FALSE(end.error.empty());
  // The reason the callback kept wins over NLopt's bare message.
  calls = 0;
  p.callback_error = [] { return std::string("stress analysis: no equilibrium"); };
  end = SolveNlopt(p, u);
  EXPECT_EQ(end.error, "stress analysis: no equilibrium");
}

TEST(SolveNlopt, ADefectOfTheProgramIsNotAFailedEvaluation) {
  // Anything but an Error from a callback is a defect: thrown again after
  // the solve, whichever callback it came from.
  NloptProblem p;
  p.algorithm = "LD_SLSQP";
  p.dimension = 1;
  p.objective = [](const double* u, double* g) {
    if (g) g[0] = 1.0;
    return u[0];
  };
  p.inequality = NloptProblem::ConstraintSet{1, [](double*, const double*, double*) {
                                               std::vector<int> none;
                                               (void)none.at(3);  // std::out_of_range
                                             }};
  p.max_evaluations = 50;
  std::vector<double> u = {0.5};
  EXPECT_THROW(SolveNlopt(p, u), std::out_of_range);
  NloptProblem q = p;
  q.inequality.reset();
  q.objective = [](const double*, double*) -> double { throw std::logic_error("a defect"); };
  EXPECT_THROW(SolveNlopt(q, u), std::logic_error);
}

TEST(SolveNlopt, AnInterruptStopsTheSolve) {
  NloptProblem p;
  p.algorithm = "LN_SBPLX";
  p.dimension = 1;
  int calls = 0;
  p.objective = [&](const double* u, double*) {
    if (++calls == 4) RequestInterrupt();
    return (u[0] - 0.25) * (u[0] - 0.25);
  };
  p.max_evaluations = 1000;
  p.stop_on_interrupt = true;
  std::vector<double> u = {0.9};
  const SolveTermination end = SolveNlopt(p, u);
  ClearInterrupt();
  EXPECT_EQ(end.status, "NLOPT_FORCED_STOP (interrupted)");
  EXPECT_FALSE(end.IsSolutionUsable());
  EXPECT_EQ(calls, 4);  // no evaluation after the interrupt
}

TEST(SolveNlopt, AnUnknownAlgorithmIsRefused) {
  NloptProblem p;
  p.algorithm = "LD_NOSUCH";
  p.dimension = 1;
  p.objective = [](const double*, double*) { return 0.0; };
  std::vector<double> u = {0.5};
  EXPECT_THROW(SolveNlopt(p, u), std::invalid_argument);
  EXPECT_EQ(NloptStatus(4), "NLOPT_XTOL_REACHED");
  EXPECT_EQ(NloptStatus(-5), "NLOPT_FORCED_STOP");
}

}  // namespace
}  // namespace sting

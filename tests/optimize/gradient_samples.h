// Random designs of a design space with the gradients the tests compare:
// the evaluator's (analytic where it can, differences elsewhere), central
// differences of the exact analyses, and the analytic part alone with the
// rows and columns it computed (`done`: [variable][0 objective, j + 1
// constraint j]).
#pragma once

#include <Eigen/Core>
#include <random>
#include <vector>

#include "sting/optimize/evaluator.h"

namespace sting {

struct GradientSample {
  Eigen::VectorXd x;
  Evaluation e;
  Eigen::VectorXd ga, gf, g0;
  Eigen::MatrixXd Ja, Jf, J0;
  std::vector<std::vector<char>> done;
};

// A design drawn uniformly from the middle 90 % of each variable's range;
// the gradients only when its analyses succeed (e.ok).
inline GradientSample SampleGradients(Evaluator& ev, const DesignSpace& space, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.05, 0.95);
  GradientSample s;
  s.x.resize(space.size());
  for (int i = 0; i < space.size(); ++i)
    s.x(i) = space.lower()(i) + u(rng) * (space.upper()(i) - space.lower()(i));
  s.e = ev.Evaluate(s.x);
  if (!s.e.ok) return s;
  ev.Gradients(s.x, s.e, &s.ga, &s.Ja);
  ev.FiniteDifferenceGradients(s.x, s.e, &s.gf, &s.Jf);
  s.done.assign(static_cast<std::size_t>(space.size()),
                std::vector<char>(s.e.constraints.size() + 1, 0));
  s.g0.setZero(space.size());
  s.J0.setZero(static_cast<Eigen::Index>(s.e.constraints.size()), space.size());
  ev.AnalyticGradients(s.x, s.e, &s.g0, &s.J0, &s.done);
  return s;
}

}  // namespace sting

#include "sting/beam/quadrature.h"

#include <array>
#include <cmath>
#include <memory>
#include <mutex>
#include <numbers>
#include <stdexcept>

namespace sting {
namespace {

using Real = long double;

// P_0..P_{kmax}(t) by the three-term recurrence.
std::vector<Real> Legendre(int kmax, Real t) {
  std::vector<Real> p(static_cast<std::size_t>(kmax) + 1);
  p[0] = 1;
  if (kmax >= 1) p[1] = t;
  for (int k = 1; k < kmax; ++k)
    p[k + 1] = ((2 * k + 1) * t * p[k] - k * p[k - 1]) / (k + 1);
  return p;
}

GaussRule Build(int n) {
  GaussRule rule;
  rule.n = n;
  std::vector<Real> t(n), w(n);
  for (int i = 0; i < n; ++i) {
    // Newton on P_n from the Chebyshev-like initial guess (A&S 22.16.6).
    Real x = std::cos(std::numbers::pi_v<Real> * (n - i - 0.25L) / (n + 0.5L));
    for (int iter = 0; iter < 100; ++iter) {
      const auto p = Legendre(n, x);
      const Real dp = n * (x * p[n] - p[n - 1]) / (x * x - 1);
      const Real dx = p[n] / dp;
      x -= dx;
      if (std::fabs(dx) < 1e-19L) break;
    }
    const auto p = Legendre(n, x);
    const Real dp = n * (x * p[n] - p[n - 1]) / (x * x - 1);
    t[i] = x;
    w[i] = 2 / ((1 - x * x) * dp * dp);
  }
  // First and second antiderivatives of P_k from -1, at t and at 1.
  auto f1 = [](int k, const std::vector<Real>& p, Real tt) -> Real {
    if (k == 0) return tt + 1;
    return (p[k + 1] - p[k - 1]) / (2 * k + 1);
  };
  auto f2 = [&](int k, const std::vector<Real>& p, Real tt) -> Real {
    if (k == 0) return (tt + 1) * (tt + 1) / 2;
    if (k == 1) return ((p[3] - p[1]) / 5 - (tt + 1)) / 3;
    return ((p[k + 2] - p[k]) / (2 * k + 3) - (p[k] - p[k - 2]) / (2 * k - 1)) /
           (2 * k + 1);
  };
  const auto p_one = Legendre(n + 2, 1);
  std::vector<std::vector<Real>> p_node(n);
  for (int i = 0; i < n; ++i) p_node[i] = Legendre(n + 2, t[i]);

  // The antiderivatives at 1 and at each node, once (they do not depend on
  // the node j of the sums below).
  std::vector<Real> f1_one(n), f2_one(n);
  std::vector<std::vector<Real>> f1_t(n, std::vector<Real>(n)), f2_t(n, std::vector<Real>(n));
  for (int k = 0; k < n; ++k) {
    f1_one[k] = f1(k, p_one, 1);
    f2_one[k] = f2(k, p_one, 1);
    for (int i = 0; i < n; ++i) {
      f1_t[i][k] = f1(k, p_node[i], t[i]);
      f2_t[i][k] = f2(k, p_node[i], t[i]);
    }
  }
  rule.nodes.resize(n);
  rule.weights.resize(n);
  rule.right_integral.assign(static_cast<std::size_t>(n) * n, 0.0);
  rule.right_moment.assign(static_cast<std::size_t>(n) * n, 0.0);
  for (int i = 0; i < n; ++i) {
    rule.nodes[i] = static_cast<double>(t[i]);
    rule.weights[i] = static_cast<double>(w[i]);
    for (int j = 0; j < n; ++j) {
      Real ri = 0, rm = 0;
      for (int k = 0; k < n; ++k) {
        const Real coeff = (2 * k + 1) / Real(2) * w[j] * p_node[j][k];
        ri += coeff * (f1_one[k] - f1_t[i][k]);
        rm += coeff * ((1 - t[i]) * f1_one[k] - f2_one[k] + f2_t[i][k]);
      }
      rule.right_integral[static_cast<std::size_t>(i) * n + j] =
          static_cast<double>(ri);
      rule.right_moment[static_cast<std::size_t>(i) * n + j] =
          static_cast<double>(rm);
    }
  }
  return rule;
}

}  // namespace

const GaussRule& GaussLegendre(int n) {
  if (n < 1 || n > 64) throw std::invalid_argument("Gauss rule size 1..64");
  static std::array<std::unique_ptr<GaussRule>, 65> cache;
  static std::array<std::once_flag, 65> once;
  std::call_once(once[n], [n] { cache[n] = std::make_unique<GaussRule>(Build(n)); });
  return *cache[n];
}

}  // namespace sting

// Gauss-Legendre quadrature on [-1, 1], with the integration matrices used to
// obtain a function's first and second integrals at the nodes themselves.
//
// For f sampled at the n nodes t_j, let p be its interpolating polynomial of
// degree n - 1. Then, exactly for such p,
//   (right_integral * f)_i = integral_{t_i}^{1} p(s) ds,
//   (right_moment   * f)_i = integral_{t_i}^{1} (s - t_i) p(s) ds.
// They are built from the Legendre expansion p = sum_k c_k P_k, with
// c_k = (2k+1)/2 sum_j w_j P_k(t_j) f_j (exact, the rule being exact to degree
// 2n - 1), and the antiderivatives (Abramowitz & Stegun 22.13.9)
//   int_{-1}^t P_k = (P_{k+1} - P_{k-1}) / (2k + 1)             (k >= 1),
//   int_{-1}^t int_{-1}^u P_k = [F1_{k+1} - F1_{k-1}] / (2k + 1) (k >= 2),
// and int_t^1 (s - t) p ds = (1 - t) F1(1) - F2(1) + F2(t) (by parts).
#pragma once

#include <vector>

namespace sting {

struct GaussRule {
  int n = 0;
  std::vector<double> nodes;    // ascending, on [-1, 1]
  std::vector<double> weights;  // sum to 2
  std::vector<double> right_integral;  // n x n, row-major
  std::vector<double> right_moment;    // n x n, row-major
};

// The n-point rule, 1 <= n <= 64, computed once and cached (thread-safe).
const GaussRule& GaussLegendre(int n);

}  // namespace sting

// Gauss-Legendre rules and their integration matrices, checked on
// polynomials whose integrals are known exactly.
#include "sting/beam/quadrature.h"

#include <gtest/gtest.h>

#include <cmath>

namespace sting {
namespace {

TEST(Quadrature, RuleIsExactToDegree2nMinus1) {
  for (int n : {1, 4, 12, 16}) {
    const GaussRule& g = GaussLegendre(n);
    for (int k = 0; k <= 2 * n - 1; ++k) {
      double sum = 0.0;
      for (int i = 0; i < n; ++i) sum += g.weights[i] * std::pow(g.nodes[i], k);
      const double exact = k % 2 == 0 ? 2.0 / (k + 1) : 0.0;
      EXPECT_NEAR(sum, exact, 1e-14) << "n=" << n << " k=" << k;
    }
  }
}

TEST(Quadrature, IntegrationMatricesAreExactForDegreeNMinus1) {
  const int n = 16;
  const GaussRule& g = GaussLegendre(n);
  for (int k = 0; k < n; ++k) {
    for (int i = 0; i < n; ++i) {
      const double t = g.nodes[i];
      double ri = 0.0, rm = 0.0;
      for (int j = 0; j < n; ++j) {
        const double f = std::pow(g.nodes[j], k);
        ri += g.right_integral[i * n + j] * f;
        rm += g.right_moment[i * n + j] * f;
      }
      // int_t^1 s^k ds and int_t^1 (s - t) s^k ds.
      const double exact_ri = (1.0 - std::pow(t, k + 1)) / (k + 1);
      const double exact_rm = (1.0 - std::pow(t, k + 2)) / (k + 2) - t * exact_ri;
      EXPECT_NEAR(ri, exact_ri, 1e-13) << "k=" << k << " i=" << i;
      EXPECT_NEAR(rm, exact_rm, 1e-13) << "k=" << k << " i=" << i;
    }
  }
}

}  // namespace
}  // namespace sting

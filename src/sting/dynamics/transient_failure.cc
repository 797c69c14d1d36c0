// The Weibull failure probability of a run (transient.h, RunFailure).
//
// At a recorded sample the lumped structure's bending moment is that of the
// elastic forces K q at the lump stations a_j (as the stress scan has it):
//   M(x) = sum_{a_j <= x} [(K q)_j (x - a_j) + (K q)_(n+j)],
// linear between stations, so the instantaneous failure probability is the
// statics' integral (weibull.h) of this piecewise-linear field.
//
// The envelope. A flaw at height z of the section at x sees the stress
// M(x, t) z / I over the run; with a strength that does not depend on time
// it fails if the largest of these exceeds its strength, so the run's
// failure probability is that of the pointwise envelope of the stress: the
// upper fibres under E+(x) = max_t M(x, t), the lower ones under
// E-(x) = max_t (-M(x, t)), each where positive:
//   B = (1/V_s) int [ (E+ z/I)_+^m over z > 0  +  (E- |z|/I)_+^m over z < 0 ] dV.
// It bounds every instantaneous value from above. Between two stations every
// sample's M is a line, so E+ is the upper envelope of lines, convex and
// piecewise linear: its vertices (the intersections of the lines of the
// upper hull, sorted by slope) become breakpoints of the quadrature, and the
// integral is exact for the recorded samples.
#include <algorithm>
#include <cmath>

#include "sting/beam/statics.h"
#include "sting/beam/weibull.h"
#include "sting/dynamics/transient.h"

namespace sting {
namespace {

// The moment of point loads (sorted stations, forces f, moments c).
struct PointLoadMoment {
  const std::vector<double>& a;
  const Eigen::VectorXd& load;  // forces 0..n-1, moments n..2n-1
  double operator()(double x, bool root_side) const {
    const auto n = static_cast<Eigen::Index>(a.size());
    double m = 0.0;
    for (Eigen::Index j = 0; j < n; ++j) {
      const double aj = a[static_cast<std::size_t>(j)];
      if (aj < x || (root_side && aj == x)) m += load(j) * (x - aj) + load(n + j);
    }
    return m;
  }
};

// The upper envelope over u in [0, 1] of lines y = A_t + (B_t - A_t) u, as
// its vertices (u, y), u from 0 to 1.
void UpperEnvelope(const std::vector<double>& A, const std::vector<double>& B,
                   std::vector<double>* u, std::vector<double>* y) {
  std::vector<std::size_t> order(A.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  auto slope = [&](std::size_t i) { return B[i] - A[i]; };
  std::sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) {
    return slope(i) < slope(j) || (slope(i) == slope(j) && A[i] < A[j]);
  });
  std::vector<std::size_t> hull;
  auto cross = [&](std::size_t i, std::size_t j) {  // where lines i and j meet
    return (A[i] - A[j]) / (slope(j) - slope(i));
  };
  for (std::size_t i : order) {
    if (!hull.empty() && slope(hull.back()) == slope(i)) hull.pop_back();  // A[i] is larger
    while (hull.size() >= 2 &&
           cross(hull[hull.size() - 2], i) <= cross(hull[hull.size() - 2], hull.back()))
      hull.pop_back();
    hull.push_back(i);
  }
  u->assign(1, 0.0);
  for (std::size_t k = 0; k + 1 < hull.size(); ++k) {
    const double c = cross(hull[k], hull[k + 1]);
    if (c > u->back() && c < 1.0) u->push_back(c);
  }
  u->push_back(1.0);
  y->clear();
  for (double uu : *u) {
    double best = -INFINITY;
    for (std::size_t i : hull) best = std::max(best, A[i] + slope(i) * uu);
    y->push_back(best);
  }
}

// A piecewise-linear moment: per interval [b_i, b_(i+1)] its vertices.
struct PiecewiseLinear {
  std::vector<double> b;                    // interval ends
  std::vector<std::vector<double>> x, y;    // per interval: vertices
  double tol = 0.0;
  double operator()(double xx, bool root_side) const {
    const std::size_t n = b.size() - 1;
    auto it = std::upper_bound(b.begin(), b.end(), xx);
    std::size_t i = it == b.begin() ? 0 : static_cast<std::size_t>(it - b.begin()) - 1;
    // At an interval end: the value of the side asked for.
    for (std::size_t j : {i, i + 1})
      if (j <= n && std::fabs(xx - b[j]) <= tol) {
        if (j == 0) return y[0].front();
        if (j == n) return y[n - 1].back();
        return root_side ? y[j].front() : y[j - 1].back();
      }
    i = std::min(i, n - 1);
    const auto& xs = x[i];
    const auto& ys = y[i];
    auto v = std::upper_bound(xs.begin(), xs.end(), xx);
    std::size_t k = v == xs.begin() ? 0 : static_cast<std::size_t>(v - xs.begin()) - 1;
    k = std::min(k, xs.size() - 2);
    const double f = (xx - xs[k]) / (xs[k + 1] - xs[k]);
    return ys[k] + f * (ys[k + 1] - ys[k]);
  }
};

}  // namespace

std::optional<RunFailureProbability> RunFailure(const BeamModel& model,
                                                const std::vector<Lump>& lumps,
                                                const Eigen::MatrixXd& K,
                                                const std::vector<double>& t,
                                                const StateSeries& q) {
  if (!HasWeibullSections(model) || q.size() == 0) return std::nullopt;
  const double L = model.length();
  std::vector<double> stations;
  for (const Lump& l : lumps) stations.push_back(l.x_m);
  const Discretization d = Discretize(model, stations);
  for (double& a : stations) a = SnapToBreakpoint(d, a, L);
  const std::vector<double>& b = d.breakpoints;
  const std::size_t intervals = b.size() - 1;
  // Per interval, the moment at its ends for every sample.
  std::vector<std::vector<double>> at_start(intervals), at_end(intervals);
  RunFailureProbability out;
  out.value = -1.0;
  std::vector<WeibullNode> nodes;
  Eigen::VectorXd load;
  for (std::size_t k = 0; k < q.size() && k < t.size(); ++k) {
    if (!q[k].allFinite()) continue;
    load.noalias() = K * q[k];  // Eq. 8: Q = K q
    const PointLoadMoment moment{stations, load};
    nodes.clear();
    AppendWeibullNodes(model, d, moment, MomentPart::kMagnitude, &nodes);
    const double p = EvaluateFailure(model, nodes).value;
    if (p > out.value) {
      out.value = p;
      out.time = t[k];
    }
    for (std::size_t i = 0; i < intervals; ++i) {
      at_start[i].push_back(moment(b[i], true));
      at_end[i].push_back(moment(b[i + 1], false));
    }
  }
  if (out.value < 0.0) return std::nullopt;
  // The envelopes of M (upper fibres) and of -M (lower fibres).
  std::vector<WeibullNode> envelope_nodes;
  for (const double sign : {1.0, -1.0}) {
    PiecewiseLinear e;
    e.b = b;
    e.tol = 1e-12 * L;
    e.x.resize(intervals);
    e.y.resize(intervals);
    std::vector<double> kinks = stations, A, B, u;
    for (std::size_t i = 0; i < intervals; ++i) {
      A = at_start[i];
      B = at_end[i];
      if (sign < 0.0) {
        for (double& v : A) v = -v;
        for (double& v : B) v = -v;
      }
      UpperEnvelope(A, B, &u, &e.y[i]);
      e.x[i].clear();
      for (double uu : u) e.x[i].push_back(b[i] + uu * (b[i + 1] - b[i]));
      e.x[i].front() = b[i];
      e.x[i].back() = b[i + 1];
      for (std::size_t v = 1; v + 1 < e.x[i].size(); ++v) kinks.push_back(e.x[i][v]);
    }
    const Discretization de = Discretize(model, kinks);
    AppendWeibullNodes(model, de, e, MomentPart::kPositive, &envelope_nodes);
  }
  out.envelope = EvaluateFailure(model, envelope_nodes).value;
  return out;
}

}  // namespace sting

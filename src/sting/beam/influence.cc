#include "sting/beam/influence.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "sting/core/errors.h"
#include "sting/core/station.h"

namespace sting {

void CheckInfluenceStations(const BeamModel& model,
                            const std::vector<double>& stations) {
  const double L = model.length();
  const double tol = StationTolerance(L);
  if (stations.empty()) throw std::invalid_argument("no stations");
  int on_extension = 0;
  for (std::size_t i = 0; i < stations.size(); ++i) {
    const double a = stations[i];
    if (!std::isfinite(a)) throw std::invalid_argument("a station is not finite");
    if (a > L + tol)
      throw std::invalid_argument("station " + std::to_string(i + 1) +
                                  " lies beyond the root");
    if (a <= tol) ++on_extension;
    for (std::size_t j = 0; j < i; ++j)
      if (std::fabs(stations[j] - a) <= 1e-9 * L)
        throw std::invalid_argument("stations " + std::to_string(j + 1) +
                                    " and " + std::to_string(i + 1) +
                                    " coincide");
    if (a >= L - tol) {
      if (!model.RootIsElastic())
        throw std::invalid_argument(
            "station " + std::to_string(i + 1) +
            " is at the clamped root, where nothing deflects");
    }
  }
  if (on_extension > 1)
    throw std::invalid_argument(
        "more than one station at or ahead of x = 0: the extension is rigid, "
        "so their deflections are not independent");
}

Eigen::MatrixXd FlexibilityMatrix(const BeamModel& model,
                                  const std::vector<double>& a) {
  return WeightedFlexibility(model, a, nullptr);
}

Eigen::MatrixXd WeightedFlexibility(
    const BeamModel& model, const std::vector<double>& a,
    const std::function<double(int section, double x, double inv_EI)>& weight) {
  const int n = static_cast<int>(a.size());
  const Discretization d = Discretize(model, a);
  const std::size_t np = d.pieces.size();
  std::vector<double> mu0(np), mu1(np), mu2(np);
  for (std::size_t p = 0; p < np; ++p) {
    const Piece& piece = d.pieces[p];
    double s0 = 0.0, s1 = 0.0, s2 = 0.0;
    for (std::size_t q = 0; q < piece.x.size(); ++q) {
      const double u = piece.x[q] - piece.a;
      const double w = piece.weight[q] * (weight ? weight(piece.section, piece.x[q], piece.inv_EI[q])
                                                 : piece.inv_EI[q]);
      s0 += w;
      s1 += w * u;
      s2 += w * u * u;
    }
    mu0[p] = s0;
    mu1[p] = s1;
    mu2[p] = s2;
  }
  const double tol = StationTolerance(model.length());
  Eigen::MatrixXd C(2 * n, 2 * n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const double m = std::max(a[i], a[j]);
      double ctf = 0.0, ctm = 0.0, caf = 0.0, cam = 0.0;
      for (std::size_t p = 0; p < np; ++p) {
        const double xk = d.pieces[p].a;
        if (xk < m - tol) continue;
        const double di = xk - a[i], dj = xk - a[j];
        ctf += mu2[p] + (di + dj) * mu1[p] + di * dj * mu0[p];
        ctm += mu1[p] + di * mu0[p];
        caf += mu1[p] + dj * mu0[p];
        cam += mu0[p];
      }
      for (const auto& joint : model.joints()) {
        if (weight || joint.x_m < m - tol) continue;
        const double di = joint.x_m - a[i], dj = joint.x_m - a[j];
        const double ct = 1.0 / joint.k_theta_Nm_per_rad;
        ctf += di * dj * ct + 1.0 / joint.k_z_N_per_m;
        ctm += di * ct;
        caf += dj * ct;
        cam += ct;
      }
      C(i, j) = ctf;  // Eq. 7: C = [CTF CTM; CAF CAM]
      C(i, n + j) = ctm;
      C(n + i, j) = caf;
      C(n + i, n + j) = cam;
    }
  }
  return C;
}

Eigen::MatrixXd RotationInfluence(const BeamModel& model,
                                  const std::vector<double>& a,
                                  const std::vector<double>& points) {
  const double L = model.length();
  std::vector<double> all = a;
  for (double x : points) all.push_back(std::clamp(x, 0.0, L));
  const Discretization d = Discretize(model, all);
  // Suffix sums from the root: S0(b) = int_b^L 1/EI, S1(b) = int_b^L x/EI at
  // every breakpoint b.
  const std::size_t nb = d.breakpoints.size();
  std::vector<double> S0(nb, 0.0), S1(nb, 0.0);
  for (std::size_t k = nb - 1; k-- > 0;) {
    double s0 = 0.0, s1 = 0.0;
    for (int p = d.first_piece[k]; p < d.first_piece[k + 1]; ++p) {
      const Piece& piece = d.pieces[static_cast<std::size_t>(p)];
      for (std::size_t q = 0; q < piece.x.size(); ++q) {
        const double w = piece.weight[q] * piece.inv_EI[q];
        s0 += w;
        s1 += w * piece.x[q];
      }
    }
    S0[k] = S0[k + 1] + s0;
    S1[k] = S1[k + 1] + s1;
  }
  auto index_of = [&](double x) {
    const int k = FindBreakpoint(d, std::clamp(x, 0.0, L), L);
    if (k < 0) throw std::logic_error("RotationInfluence: a point is no breakpoint");
    return static_cast<std::size_t>(k);
  };
  const int n = static_cast<int>(a.size());
  const double tol = StationTolerance(L);
  Eigen::MatrixXd R(static_cast<Eigen::Index>(points.size()), 2 * n);
  for (std::size_t p = 0; p < points.size(); ++p) {
    const double x = std::max(points[p], 0.0);
    for (int j = 0; j < n; ++j) {
      const double aj = std::max(a[static_cast<std::size_t>(j)], 0.0);
      const double m = std::max(x, aj);
      const std::size_t k = index_of(m);
      // int_m^L (s - a_j)/EI ds and int_m^L 1/EI ds, plus the joints.
      double force = S1[k] - a[static_cast<std::size_t>(j)] * S0[k], moment = S0[k];
      for (const auto& joint : model.joints()) {
        if (joint.x_m < m - tol) continue;
        force += (joint.x_m - a[static_cast<std::size_t>(j)]) / joint.k_theta_Nm_per_rad;
        moment += 1.0 / joint.k_theta_Nm_per_rad;
      }
      R(static_cast<Eigen::Index>(p), j) = force;
      R(static_cast<Eigen::Index>(p), n + j) = moment;
    }
  }
  return R;
}

InfluenceResult ComputeInfluence(const BeamModel& model,
                                 const std::vector<double>& stations) {
  CheckInfluenceStations(model, stations);
  InfluenceResult r;
  r.stations_m = stations;
  r.C = FlexibilityMatrix(model, stations);
  const int N = static_cast<int>(r.C.rows());
  // Equilibrate before factorising: z and theta rows differ in scale by the
  // sting's length squared.
  const Eigen::VectorXd s = r.C.diagonal().cwiseSqrt().cwiseInverse();
  Eigen::MatrixXd scaled = r.C;
  for (int j = 0; j < N; ++j)
    for (int i = 0; i < N; ++i) scaled(i, j) *= s(i) * s(j);
  const Eigen::LLT<Eigen::MatrixXd> llt(scaled);
  if (llt.info() != Eigen::Success)
    throw NumericalError(
        "the flexibility matrix C is not positive definite (stations too close "
        "together, or a near-rigid sting)");
  r.rcond = llt.rcond();
  r.K = Eigen::MatrixXd::Identity(N, N);
  llt.solveInPlace(r.K);  // Eq. 9: K = C^-1 (scaled back below)
  for (int j = 0; j < N; ++j)
    for (int i = 0; i < N; ++i) r.K(i, j) *= s(i) * s(j);
  const double cmax = r.C.cwiseAbs().maxCoeff();
  const double kmax = r.K.cwiseAbs().maxCoeff();
  r.symmetry_error = (r.C - r.C.transpose()).cwiseAbs().maxCoeff() / cmax;
  r.stiffness_symmetry_error =
      (r.K - r.K.transpose()).cwiseAbs().maxCoeff() / kmax;
  Eigen::MatrixXd product(N, N);
  product.noalias() = r.C * r.K;  // Eq. 10: the check C K = I
  product.diagonal().array() -= 1.0;
  r.identity_error = product.cwiseAbs().maxCoeff();
  return r;
}

}  // namespace sting

#include "sting/beam/modes.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "sting/beam/influence.h"
#include "sting/core/constants.h"
#include "sting/core/errors.h"

namespace sting {
namespace {

// Normalises columns to phi^T M phi = 1 with the largest |z| positive, and
// fills participation and effective mass for the translation vector r.
void Finish(const Eigen::MatrixXd& M, const Eigen::VectorXd& r, int n_z,
            ModalResult* result) {
  for (Eigen::Index k = 0; k < result->shapes.cols(); ++k) {
    Eigen::VectorXd phi = result->shapes.col(k);
    phi /= std::sqrt(phi.dot(M * phi));
    Eigen::Index imax = 0;
    phi.head(n_z).cwiseAbs().maxCoeff(&imax);
    if (phi(imax) < 0) phi = -phi;
    result->shapes.col(k) = phi;
    const double gamma = phi.dot(M * r);
    result->participation.push_back(gamma);
    result->effective_mass_kg.push_back(gamma * gamma);
  }
  result->total_mass_kg = r.dot(M * r);
}

}  // namespace

Eigen::MatrixXd LumpedMassMatrix(const std::vector<Lump>& lumps) {
  const int n = static_cast<int>(lumps.size());
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  for (int i = 0; i < n; ++i) {
    const Lump& l = lumps[i];
    M(i, i) = l.mass_kg;  // m_i (Eq. 17a)
    M(i, n + i) = M(n + i, i) = -l.mass_kg * l.cg_dx_m;  // the first-moment coupling (Eq. 17b)
    M(n + i, n + i) = l.inertia_station_kgm2;  // I_y_i about the station (Eq. 17d)
  }
  return M;
}

ModalResult SolveLumpedModes(const Eigen::MatrixXd& C, const Eigen::MatrixXd& M,
                             const std::vector<double>& stations, int count) {
  const int N = static_cast<int>(C.rows());
  const int n = N / 2;
  // C M phi = lambda phi. With C = F F^T (pivoted LDL^T, F = P^T L D^1/2)
  // and phi = F y: F^T M F y = lambda y, symmetric and positive
  // semi-definite. K = C^-1 is never formed, so nearly coincident stations
  // (C nearly singular) cost no accuracy.
  // Equilibrated first (z and theta rows differ in scale by L^2), so that
  // the pivots compare like with like.
  const Eigen::VectorXd scale = C.diagonal().cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd Cs = scale.asDiagonal() * C * scale.asDiagonal();
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(Cs);
  // Round-off may leave tiny negative pivots of a nearly singular C.
  if (!ldlt.vectorD().allFinite() || (ldlt.vectorD().array() < -1e-10).any())
    throw NumericalError("lumped modes: the flexibility matrix C is not positive definite");
  const Eigen::VectorXd d = ldlt.vectorD().cwiseMax(0.0).cwiseSqrt();
  Eigen::MatrixXd F = Eigen::MatrixXd(ldlt.matrixL()) * d.asDiagonal();
  F = ldlt.transpositionsP().transpose() * F;
  F = scale.cwiseInverse().asDiagonal() * F;
  const Eigen::MatrixXd A = F.transpose() * M * F;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (A + A.transpose()));
  if (eig.info() != Eigen::Success)
    throw NumericalError("lumped modes: the eigen-solution failed");
  ModalResult result;
  result.stations_m = stations;
  const Eigen::VectorXd& lambda = eig.eigenvalues();  // ascending, 1/omega^2
  const double lambda_max = lambda(N - 1);
  std::vector<int> modes;
  for (int k = N - 1; k >= 0 && static_cast<int>(modes.size()) < count; --k) {
    if (!(lambda(k) > 1e-12 * lambda_max)) break;  // massless direction
    modes.push_back(k);
  }
  result.shapes.resize(N, static_cast<Eigen::Index>(modes.size()));
  for (std::size_t j = 0; j < modes.size(); ++j) {
    result.frequencies_Hz.push_back(1.0 / std::sqrt(lambda(modes[j])) / kTwoPi);
    result.shapes.col(static_cast<Eigen::Index>(j)) = F * eig.eigenvectors().col(modes[j]);
  }
  Eigen::VectorXd r = Eigen::VectorXd::Zero(N);
  r.head(n).setOnes();
  Finish(M, r, n, &result);
  return result;
}

ModalResult LumpedModes(const Problem& problem, const BeamModel& model, int count) {
  const std::vector<Lump> lumps = BuildLumps(problem, model);
  std::vector<double> stations;
  for (const auto& l : lumps) stations.push_back(l.x_m);
  CheckInfluenceStations(model, stations);
  return SolveLumpedModes(FlexibilityMatrix(model, stations), LumpedMassMatrix(lumps), stations,
                          count);
}

std::vector<PointMass> TranslationalMasses(const std::vector<Lump>& lumps,
                                           double length) {
  std::vector<PointMass> points;
  PointMass extension;
  double extension_moment = 0.0;
  for (const auto& l : lumps) {
    const double x = l.x_m + l.cg_dx_m;
    if (x <= 0.0) {
      extension.mass_kg += l.mass_kg;
      extension_moment += l.mass_kg * x;
    } else if (x < length * (1 - 1e-12)) {
      points.push_back({x, l.mass_kg});
    }  // a mass centre at the clamped root does not move
  }
  if (extension.mass_kg > 0.0) {
    extension.x_m = extension_moment / extension.mass_kg;
    points.push_back(extension);
  }
  std::sort(points.begin(), points.end(),
            [](const PointMass& a, const PointMass& b) { return a.x_m < b.x_m; });
  std::vector<PointMass> merged;
  for (const auto& p : points) {
    if (!merged.empty() && p.x_m - merged.back().x_m <= 1e-9 * length) {
      merged.back().mass_kg += p.mass_kg;
    } else {
      merged.push_back(p);
    }
  }
  return merged;
}

ModalResult TranslationalModes(const Problem& problem, const BeamModel& model,
                               int count) {
  const auto points = TranslationalMasses(BuildLumps(problem, model), model.length());
  const int n = static_cast<int>(points.size());
  std::vector<double> stations;
  Eigen::VectorXd m(n);
  for (int i = 0; i < n; ++i) {
    stations.push_back(points[i].x_m);
    m(i) = points[i].mass_kg;
  }
  const Eigen::MatrixXd ctf = FlexibilityMatrix(model, stations).topLeftCorner(n, n);
  const Eigen::VectorXd s = m.cwiseSqrt();
  const Eigen::MatrixXd sym = s.asDiagonal() * ctf * s.asDiagonal();  // Eq. 11, symmetric form
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(sym);
  if (eig.info() != Eigen::Success || !(eig.eigenvalues().maxCoeff() > 0.0))
    throw NumericalError("translational modes: the eigenproblem of [CTF m] failed");
  ModalResult result;
  result.stations_m = stations;
  const int available = std::min(count, n);
  result.shapes.resize(n, available);
  for (int j = 0; j < available; ++j) {
    const double lambda = eig.eigenvalues()(n - 1 - j);  // Lambda = 1/omega^2 (Eq. 11)
    result.frequencies_Hz.push_back(1.0 / std::sqrt(lambda) / kTwoPi);
    result.shapes.col(j) = s.cwiseInverse().asDiagonal() * eig.eigenvectors().col(n - 1 - j);
  }
  const Eigen::MatrixXd M = m.asDiagonal();
  Finish(M, Eigen::VectorXd::Ones(n), n, &result);
  return result;
}

}  // namespace sting

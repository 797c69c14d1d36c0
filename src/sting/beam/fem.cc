#include "sting/beam/fem.h"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "sting/beam/quadrature.h"
#include "sting/core/constants.h"
#include "sting/core/random.h"
#include "sting/core/errors.h"
#include "sting/core/station.h"

namespace sting {
namespace {

using Triplets = std::vector<Eigen::Triplet<double>>;

struct NodeDofs {
  int w_model = -1, s_model = -1;  // model side (elements ahead of the node)
  int w_root = -1, s_root = -1;    // root side (elements behind the node)
};

struct Mesh {
  std::vector<double> x;       // nodes
  std::vector<NodeDofs> dofs;
  int ndof = 0;
};

// A spring whose compliance is below 1e-12 of the whole sting's is rigid:
// putting it into K as a number would only add round-off.
bool EffectivelyRigid(const BeamModel& model, const Joint& joint, bool rotational) {
  const double k = rotational ? joint.k_theta_Nm_per_rad : joint.k_z_N_per_m;
  if (!std::isfinite(k)) return true;
  const int section = model.SectionAt(std::min(joint.x_m, model.length()));
  const double EI = model.PropertiesAt(section, std::min(joint.x_m, model.length()))
                        .bending_stiffness_Nm2;
  const double L = model.length();
  const double beam = rotational ? EI / L : 3.0 * EI / (L * L * L);
  return k > 1e12 * beam;
}

// Every interval between nodes (section ends, masses, joints) divided into
// equal elements no longer than h, each of them then into `subdivide`
// (a nested refinement: every element halves when subdivide doubles).
Mesh BuildMesh(const Problem& problem, const BeamModel& model, double h, int subdivide = 1) {
  const double L = model.length();
  const double tol = StationTolerance(L);
  std::vector<double> points;
  for (int k = 0; k <= model.section_count(); ++k) points.push_back(model.section_start(k));
  for (const auto& m : problem.masses)
    if (m.x_m > 0.0) points.push_back(m.x_m);
  for (const auto& j : model.joints()) points.push_back(j.x_m);
  std::sort(points.begin(), points.end());
  std::vector<double> unique;
  for (double p : points)
    if (unique.empty() || p - unique.back() > tol) unique.push_back(p);
  unique.back() = L;
  Mesh mesh;
  for (std::size_t i = 0; i + 1 < unique.size(); ++i) {
    const double a = unique[i], b = unique[i + 1];
    const int n = subdivide * std::max(1, static_cast<int>(std::ceil((b - a) / h - 1e-9)));
    for (int e = 0; e < n; ++e) mesh.x.push_back(a + (b - a) * e / n);
  }
  mesh.x.push_back(L);
  mesh.dofs.resize(mesh.x.size());
  int next = 0;
  for (std::size_t i = 0; i < mesh.x.size(); ++i) {
    NodeDofs& d = mesh.dofs[i];
    const bool root = i + 1 == mesh.x.size();
    const Joint* joint = model.JointAt(mesh.x[i]);
    const bool split_w = joint != nullptr && !EffectivelyRigid(model, *joint, false);
    const bool split_s = joint != nullptr && !EffectivelyRigid(model, *joint, true);
    if (root) {
      // Clamped, except through the springs of a joint at the root.
      if (split_w) d.w_model = next++;
      if (split_s) d.s_model = next++;
      continue;
    }
    d.w_model = next++;
    d.s_model = next++;
    d.w_root = split_w ? next++ : d.w_model;
    d.s_root = split_s ? next++ : d.s_model;
  }
  mesh.ndof = next;
  return mesh;
}

void Add(Triplets* t, int i, int j, double v) {
  if (i >= 0 && j >= 0 && v != 0.0) t->emplace_back(i, j, v);
}

// Shear stiffness kappa G A at x.
double ShearStiffness(const BeamModel& model, int section, double x) {
  const Section& s = model.section(section);
  const SectionProperties p = model.PropertiesAt(section, x);
  const double nu = s.material.poisson_ratio;
  const double G = s.material.youngs_modulus_Pa / (2.0 * (1.0 + nu));
  return CowperShearCoefficient(nu, s.r_hole_m / p.outer_radius_m) * G * p.area_m2;
}

// Exact stiffness of a tapered element from its flexibility (the unit-load
// integrals of statics.h). Clamped at its root end b and loaded at a by a
// force F and a nose-up moment Mo, M(u) = F u + Mo and V = F (u from a), so
//   [delta_z, delta_theta] = f [F, Mo],
//   f = int_0^l [[u^2, u], [u, 1]] / EI du + [[1, 0], [0, 0]] int 1/(kappa G A),
// the shear term for Timoshenko theory only. With DOFs (w, s = -theta) the
// deformation relative to the rigid motion of b is
//   delta_z = w_a - w_b + l s_b,  delta_theta = s_b - s_a,
// and k_e = T^T f^-1 T. For a uniform Euler-Bernoulli element this is the
// Hermite stiffness; for a frustum it is exact, not interpolated.
Eigen::Matrix4d FlexibilityStiffness(const BeamModel& model, double a, double b, bool shear) {
  const GaussRule& g = GaussLegendre(16);
  const double l = b - a;
  const int section = model.SectionAt(0.5 * (a + b));
  Eigen::Matrix2d f = Eigen::Matrix2d::Zero();
  for (int q = 0; q < g.n; ++q) {
    const double u = 0.5 * l * (1.0 + g.nodes[q]);
    const double w = 0.5 * l * g.weights[q];
    const double inv_ei = 1.0 / model.PropertiesAt(section, a + u).bending_stiffness_Nm2;
    f(0, 0) += w * u * u * inv_ei;
    f(0, 1) += w * u * inv_ei;
    f(1, 1) += w * inv_ei;
    if (shear) f(0, 0) += w / ShearStiffness(model, section, a + u);
  }
  f(1, 0) = f(0, 1);
  Eigen::Matrix<double, 2, 4> T;
  T << 1.0, 0.0, -1.0, l,
       0.0, -1.0, 0.0, 1.0;
  const Eigen::Matrix4d k = T.transpose() * f.inverse() * T;
  return 0.5 * (k + k.transpose());
}

// Timoshenko element (see fem.h): shape functions from the static solution
// for the midpoint properties, written with c = (a0, b0, b1, c3) as
//   w = a0 + b0 x + b1 x^2/2 - c3 x^3/6 + c3 e x,   psi = b0 + b1 x - c3 x^2/2,
// e = EI / (kappa G A), x from the element's model end.
void AssembleTimoshenko(const BeamModel& model, double a, double b, const int dof[4],
                        Triplets* kt, Triplets* mt) {
  const GaussRule& g = GaussLegendre(6);
  const double l = b - a;
  const int section = model.SectionAt(0.5 * (a + b));
  const double e = model.PropertiesAt(section, 0.5 * (a + b)).bending_stiffness_Nm2 /
                   ShearStiffness(model, section, 0.5 * (a + b));
  auto w_row = [&](double x) {
    return Eigen::RowVector4d(1.0, x, x * x / 2, -x * x * x / 6 + e * x);
  };
  auto psi_row = [&](double x) { return Eigen::RowVector4d(0.0, 1.0, x, -x * x / 2); };
  Eigen::Matrix4d A;
  A.row(0) = w_row(0.0);
  A.row(1) = psi_row(0.0);
  A.row(2) = w_row(l);
  A.row(3) = psi_row(l);
  const Eigen::Matrix4d Ainv = A.inverse();
  const Eigen::Matrix4d k = FlexibilityStiffness(model, a, b, true);
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  for (int q = 0; q < g.n; ++q) {
    const double x = 0.5 * l * (1.0 + g.nodes[q]);
    const double w = 0.5 * l * g.weights[q];
    const SectionProperties p = model.PropertiesAt(section, a + x);
    const Eigen::RowVector4d Nw = w_row(x) * Ainv;
    const Eigen::RowVector4d Npsi = psi_row(x) * Ainv;
    m += w * (p.mass_per_length_kg_per_m * Nw.transpose() * Nw +
              p.rotary_inertia_per_length_kgm * Npsi.transpose() * Npsi);
  }
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      Add(kt, dof[i], dof[j], k(i, j));
      Add(mt, dof[i], dof[j], 0.5 * (m(i, j) + m(j, i)));
    }
}

void AssembleElement(const BeamModel& model, double a, double b, const int dof[4],
                     BeamTheory theory, Triplets* kt, Triplets* mt) {
  if (theory == BeamTheory::kTimoshenko) return AssembleTimoshenko(model, a, b, dof, kt, mt);
  const GaussRule& g = GaussLegendre(6);
  const double l = b - a;
  const int section = model.SectionAt(0.5 * (a + b));
  const Eigen::Matrix4d k = FlexibilityStiffness(model, a, b, false);
  double m[4][4] = {};
  for (int q = 0; q < g.n; ++q) {
    const double xi = 0.5 * (1.0 + g.nodes[q]);
    const double w = 0.5 * l * g.weights[q];
    const SectionProperties p = model.PropertiesAt(section, a + xi * l);
    const double xi2 = xi * xi, xi3 = xi2 * xi;
    const double N[4] = {1 - 3 * xi2 + 2 * xi3, l * (xi - 2 * xi2 + xi3), 3 * xi2 - 2 * xi3,
                         l * (xi3 - xi2)};
    const double d1[4] = {(-6 * xi + 6 * xi2) / l, 1 - 4 * xi + 3 * xi2, (6 * xi - 6 * xi2) / l,
                          3 * xi2 - 2 * xi};
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 4; ++j) {
        m[i][j] += w * p.mass_per_length_kg_per_m * N[i] * N[j];
        if (theory == BeamTheory::kRayleigh)
          m[i][j] += w * p.rotary_inertia_per_length_kgm * d1[i] * d1[j];
      }
    }
  }
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      Add(kt, dof[i], dof[j], k(i, j));
      Add(mt, dof[i], dof[j], m[i][j]);
    }
}

// Number of eigenvalues of K x = mu M x below sigma: the negative pivots of
// the LDL^T factorisation of K - sigma M (Sylvester's law of inertia; the
// Sturm sequence check of Bathe, Section 11.4.3).
int EigenvaluesBelow(const Eigen::SparseMatrix<double>& K,
                     const Eigen::SparseMatrix<double>& M, double sigma) {
  const Eigen::SparseMatrix<double> shifted = K - sigma * M;
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(shifted);
  if (ldlt.info() != Eigen::Success) return -1;
  return static_cast<int>((ldlt.vectorD().array() < 0.0).count());
}

// Subspace iteration for the `count` lowest eigenpairs of K x = mu M x,
// with a Sturm-sequence check that none was missed. Returns why it failed,
// or an empty string: a mesh too fine for the round-off of K is an outcome
// the reference expects (ConvergedReference), not an exception.
std::string Subspace(const Eigen::SparseMatrix<double>& K, const Eigen::SparseMatrix<double>& M,
                     int count, double ritz_tolerance, Eigen::VectorXd* mu, Eigen::MatrixXd* X) {
  const int n = static_cast<int>(K.rows());
  if (n <= 40) {  // small: dense, as M x = lambda K x (M may be singular)
    const Eigen::MatrixXd Kd(K), Md(M);
    const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(Md, Kd);
    if (eig.info() != Eigen::Success) return "the stiffness matrix is not positive definite";
    const Eigen::VectorXd lambda = eig.eigenvalues();  // ascending
    const int available = static_cast<int>((lambda.array() > 1e-12 * lambda(n - 1)).count());
    const int m = std::min(count, available);
    *mu = Eigen::VectorXd(m);
    *X = Eigen::MatrixXd(n, m);
    for (int k = 0; k < m; ++k) {
      (*mu)(k) = 1.0 / lambda(n - 1 - k);
      X->col(k) = eig.eigenvectors().col(n - 1 - k);
    }
    return "";
  }
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(K);
  if (solver.info() != Eigen::Success || (solver.vectorD().array() <= 0.0).any())
    return "the stiffness matrix is not positive definite";
  for (int extra = 8; extra <= 64; extra *= 2) {
    const int p = std::min(n, std::max(2 * count, count + extra));
    Random random(12345);
    Eigen::MatrixXd x(n, p);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < p; ++j) x(i, j) = j == 0 ? 1.0 : 2.0 * random.Uniform() - 1.0;
    Eigen::VectorXd ritz = Eigen::VectorXd::Constant(p, -1.0);
    bool converged = false;
    for (int iter = 0; iter < 300 && !converged; ++iter) {
      const Eigen::MatrixXd y = M * x;
      const Eigen::MatrixXd xb = solver.solve(y);
      Eigen::MatrixXd kr = xb.transpose() * y;
      Eigen::MatrixXd mr = xb.transpose() * (M * xb);
      kr = 0.5 * (kr + kr.transpose()).eval();
      mr = 0.5 * (mr + mr.transpose()).eval();
      const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(kr, mr);
      if (eig.info() != Eigen::Success) return "subspace iteration broke down";
      x = xb * eig.eigenvectors();
      const Eigen::VectorXd current = eig.eigenvalues();
      converged = ((current.head(count) - ritz.head(count)).array().abs() /
                   current.head(count).array())
                      .maxCoeff() < ritz_tolerance;
      ritz = current;
    }
    if (!converged) continue;
    const double upper = p > count ? ritz(count) : 2.0 * ritz(count - 1);
    const double sigma = 0.5 * (ritz(count - 1) + upper);
    if (EigenvaluesBelow(K, M, sigma) == count) {
      *mu = ritz.head(count);
      *X = x.leftCols(count);
      return "";
    }
  }
  return "subspace iteration did not converge to the lowest modes";
}

}  // namespace

double CowperShearCoefficient(double nu, double m) {
  const double m2 = m * m, q = (1.0 + m2) * (1.0 + m2);
  return 6.0 * (1.0 + nu) * q / ((7.0 + 6.0 * nu) * q + (20.0 + 12.0 * nu) * m2);
}

namespace {

// SolveFiniteElement, with why it failed in `failure` (empty when it did not).
FiniteElementSolution TrySolveFiniteElement(const Problem& problem, const BeamModel& model,
                                            double h, int count, BeamTheory theory,
                                            double ritz_tolerance, std::string* failure,
                                            int subdivide = 1) {
  const Mesh mesh = BuildMesh(problem, model, h, subdivide);
  Triplets kt, mt;
  for (std::size_t i = 0; i + 1 < mesh.x.size(); ++i) {
    const int dof[4] = {mesh.dofs[i].w_root, mesh.dofs[i].s_root, mesh.dofs[i + 1].w_model,
                        mesh.dofs[i + 1].s_model};
    AssembleElement(model, mesh.x[i], mesh.x[i + 1], dof, theory, &kt, &mt);
  }
  for (std::size_t i = 0; i < mesh.x.size(); ++i) {
    if (const Joint* joint = model.JointAt(mesh.x[i])) {
      const Joint& j = *joint;
      const NodeDofs& d = mesh.dofs[i];
      auto spring = [&](int a, int b, double k) {
        if (!std::isfinite(k) || a == b || a < 0) return;
        Add(&kt, a, a, k);
        Add(&kt, b, b, k);
        Add(&kt, a, b, -k);
        Add(&kt, b, a, -k);
      };
      spring(d.w_model, d.w_root, j.k_z_N_per_m);
      spring(d.s_model, d.s_root, j.k_theta_Nm_per_rad);
    }
  }
  for (const auto& m : problem.masses) {
    std::size_t node = 0;
    double dx = m.cg_dx_m;
    if (m.x_m > 0.0) {
      node = static_cast<std::size_t>(
          std::lower_bound(mesh.x.begin(), mesh.x.end(), m.x_m - StationTolerance(model.length())) - mesh.x.begin());
    } else {
      dx = m.x_m + m.cg_dx_m;
    }
    const NodeDofs& d = mesh.dofs[node];
    const double iy = m.inertia_cg_kgm2 + m.mass_kg * (dx * dx + m.cg_dz_m * m.cg_dz_m);
    Add(&mt, d.w_model, d.w_model, m.mass_kg);
    Add(&mt, d.w_model, d.s_model, m.mass_kg * dx);
    Add(&mt, d.s_model, d.w_model, m.mass_kg * dx);
    Add(&mt, d.s_model, d.s_model, iy);
  }
  Eigen::SparseMatrix<double> K(mesh.ndof, mesh.ndof), M(mesh.ndof, mesh.ndof);
  K.setFromTriplets(kt.begin(), kt.end());
  M.setFromTriplets(mt.begin(), mt.end());
  const int modes = std::min(count, mesh.ndof);
  Eigen::VectorXd mu;
  Eigen::MatrixXd X;
  *failure = Subspace(K, M, modes, ritz_tolerance, &mu, &X);
  if (!failure->empty()) return {};
  const int found = static_cast<int>(mu.size());

  FiniteElementSolution s;
  s.elements = static_cast<int>(mesh.x.size()) - 1;
  s.dofs = mesh.ndof;
  s.node_x_m = mesh.x;
  Eigen::VectorXd r = Eigen::VectorXd::Zero(mesh.ndof);
  for (const auto& d : mesh.dofs) {
    if (d.w_model >= 0) r(d.w_model) = 1.0;
    if (d.w_root >= 0) r(d.w_root) = 1.0;
  }
  s.total_mass_kg = r.dot(M * r);
  s.z_shapes.resize(static_cast<Eigen::Index>(mesh.x.size()), found);
  s.theta_shapes.resize(static_cast<Eigen::Index>(mesh.x.size()), found);
  for (int k = 0; k < found; ++k) {
    if (!(mu(k) > 0.0)) {
      *failure = "a non-positive eigenvalue";
      return {};
    }
    s.frequencies_Hz.push_back(std::sqrt(mu(k)) / kTwoPi);
    Eigen::VectorXd phi = X.col(k);
    phi /= std::sqrt(phi.dot(M * phi));
    Eigen::Index imax = 0;
    double zmax = 0.0;
    for (std::size_t i = 0; i < mesh.x.size(); ++i) {
      const int w = mesh.dofs[i].w_model;
      if (w >= 0 && std::fabs(phi(w)) > zmax) {
        zmax = std::fabs(phi(w));
        imax = w;
      }
    }
    if (phi(imax) < 0) phi = -phi;
    for (std::size_t i = 0; i < mesh.x.size(); ++i) {
      const NodeDofs& d = mesh.dofs[i];
      s.z_shapes(static_cast<Eigen::Index>(i), k) = d.w_model >= 0 ? phi(d.w_model) : 0.0;
      s.theta_shapes(static_cast<Eigen::Index>(i), k) = d.s_model >= 0 ? -phi(d.s_model) : 0.0;
    }
    const double gamma = phi.dot(M * r);
    s.participation.push_back(gamma);
    s.effective_mass_kg.push_back(gamma * gamma);
  }
  return s;
}

}  // namespace

FiniteElementSolution SolveFiniteElement(const Problem& problem, const BeamModel& model,
                                         double h, int count, BeamTheory theory,
                                         double ritz_tolerance) {
  std::string failure;
  FiniteElementSolution s =
      TrySolveFiniteElement(problem, model, h, count, theory, ritz_tolerance, &failure);
  if (!failure.empty()) throw NumericalError("finite-element modes: " + failure);
  return s;
}

namespace {

// Richardson's extrapolation of the frequencies of a mesh from the mesh
// before it, each of whose elements it halves (nested meshes: BuildMesh's
// `subdivide` doubled): with an error c h^p, f(h) = f* + c h^p, and
// f* = f + (f - f0) / (2^p - 1).
std::vector<double> Extrapolated(const FiniteElementSolution& fine, const FiniteElementSolution& coarse, double p) {
  const double factor = std::pow(2.0, p) - 1.0;
  std::vector<double> f = fine.frequencies_Hz;
  for (std::size_t k = 0; k < std::min(f.size(), coarse.frequencies_Hz.size()); ++k)
    f[k] += (fine.frequencies_Hz[k] - coarse.frequencies_Hz[k]) / factor;
  return f;
}

double LargestChange(const std::vector<double>& now, const std::vector<double>& before) {
  double change = 0.0;
  for (std::size_t k = 0; k < std::min(now.size(), before.size()); ++k)
    change = std::max(change, std::fabs(now[k] - before[k]) / now[k]);
  return change;
}

}  // namespace

ReferenceModes ConvergedReference(const Problem& problem, const BeamModel& model,
                                  const ReferenceOptions& options) {
  ReferenceModes ref;
  ref.theory = options.theory;
  const double ritz = std::clamp(options.tolerance * 1e-3, 1e-11, 1e-8);
  double h = model.length() / options.initial_elements;
  FiniteElementSolution previous =
      SolveFiniteElement(problem, model, h, options.count, options.theory, ritz);
  ref.solution = previous;
  ref.relative_change = INFINITY;
  double last_change = INFINITY;
  // The values compared from one mesh to the next: the frequencies, or
  // their extrapolation from the mesh before.
  std::vector<double> last_values = previous.frequencies_Hz;
  // Extrapolation needs nested meshes: h stays, every element is halved.
  int subdivide = 1;
  for (;;) {
    if (previous.elements * 2 > options.max_elements) break;
    if (options.extrapolate) {
      subdivide *= 2;
    } else {
      h /= 2;
    }
    std::string failure;
    FiniteElementSolution current =
        TrySolveFiniteElement(problem, model, h, options.count, options.theory, ritz, &failure, subdivide);
    if (!failure.empty()) break;  // the finer mesh is beyond what round-off allows: keep the last
    ++ref.refinements;
    std::vector<double> values = current.frequencies_Hz;
    if (options.extrapolate) values = Extrapolated(current, previous, options.extrapolation_order);
    // (An extrapolation needs two meshes, its change three.)
    const double change = options.extrapolate && ref.refinements < 2 ? INFINITY : LargestChange(values, last_values);
    // A change that grows again after two changes is round-off in K (it
    // grows some 16-fold per halving), not discretisation: stop at the best
    // mesh rather than refine into noise. (Extrapolated, the first change
    // comes one refinement later.)
    if (ref.refinements > (options.extrapolate ? 3 : 2) && change > last_change) break;
    ref.relative_change = change;
    ref.extrapolated = options.extrapolate;
    last_values = values;
    current.frequencies_Hz.swap(values);
    ref.solution = current;
    current.frequencies_Hz.swap(values);
    last_change = change;
    if (change < options.tolerance) {
      ref.converged = true;
      break;
    }
    previous = std::move(current);
  }
  return ref;
}

}  // namespace sting

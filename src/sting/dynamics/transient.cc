#include "sting/dynamics/transient.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "sting/aero/static_aeroelastic.h"
#include "sting/beam/influence.h"
#include "sting/beam/modes.h"
#include "sting/core/errors.h"
#include "sting/core/station.h"

namespace sting {
namespace {


// A per-lump setting expanded to every lump. The problem reader refuses a
// count that is neither 1 nor n (simulation_reader.cc, CheckPerLump), so
// another count here is a defect of the caller.
std::vector<double> Expand(const PerLump& p, int n) {
  if (p.values.empty()) return std::vector<double>(static_cast<std::size_t>(n), 0.0);
  if (p.values.size() == 1) return std::vector<double>(static_cast<std::size_t>(n), p.values[0]);
  if (static_cast<int>(p.values.size()) != n)
    throw std::invalid_argument(
        fmt::format("{}: {} values for {} lumps", p.pointer, p.values.size(), n));
  return p.values;
}

// Prescribed motion and flow at time t.
struct Flow {
  double a = 0, ad = 0, add = 0;     // alpha_p and its rates
  double Ppx = 0, Ppz = 0;           // P'' on e_x, e_z
  double Zd = 0, Zdd = 0;            // z_o', z_o'' (normal to the tunnel axis)
  double q = 0, V = 0, Vd = 0;
  double ca = 1, sa = 0;             // cos, sin of alpha_p
  bool has_V = false;
};

Flow FlowAt(const Problem& p, double t) {
  Flow f;
  if (!p.aerodynamics) return f;
  const FlowHistories& h = p.aerodynamics->flow;
  const HistorySample al = h.alpha_p.At(t), xo = h.x_o.At(t), zo = h.z_o.At(t);
  f.a = al.value;
  f.ad = al.rate;
  f.add = al.acceleration;
  const double ca = std::cos(f.a), sa = std::sin(f.a);
  f.ca = ca;
  f.sa = sa;
  f.Ppx = xo.acceleration * ca - zo.acceleration * sa;
  f.Ppz = xo.acceleration * sa + zo.acceleration * ca;
  f.Zd = zo.rate;
  f.Zdd = zo.acceleration;
  f.q = h.q.Value(t);
  const HistorySample V = h.V.At(t);
  f.has_V = V.value > 0.0;
  f.V = V.value;
  f.Vd = V.rate;
  return f;
}

// The plunge part of alpha_T at a body point s_b from the pitch centre with
// deflection z_b and rate z_b' (PlungeKinematics, aerodynamics.h), its time
// derivative without the z_b'' term, and the coefficient of z_b'' in that
// derivative (which the C_N_alphadot term moves to the left side). With the
// normal velocity w = z_b' - s_b a' in the sting frame:
//  report  p = -w / (V cos a) - z_o'/V                                (Eq. 29)
//          p' = -w'/(V cos a) + w (V' cos a - V a' sin a)/(V cos a)^2
//               - z_o''/V + z_o' V'/V^2,  w' = z_b'' - s_b a''        (Eq. 30)
//  exact   the body point's velocity normal to the stream over V: with
//          v = P' + z_b a' e_x + w e_z and Z = -sin a e_x + cos a e_z,
//          u = v.Z = z_o' + w cos a - z_b a' sin a,  p = -u / V,
//          p' = -u'/V + u V'/V^2,
//          u' = z_o'' + w' cos a - w a' sin a - (z_b' a' + z_b a'') sin a
//               - z_b a'^2 cos a.
// A support velocity along the tunnel axis (x_o') enters neither: it changes
// the airspeed, not the flow angle.
struct PlungeTerms {
  double angle = 0.0, rate = 0.0, per_acceleration = 0.0;
};

PlungeTerms Plunge(const Flow& f, PlungeKinematics kind, double s_b, double z_b, double zb_dot) {
  PlungeTerms p;
  const double w = zb_dot - s_b * f.ad, w_dot0 = -s_b * f.add;  // w' without z_b''
  if (kind == PlungeKinematics::kReport) {
    const double Vc = f.V * f.ca;
    p.angle = -w / Vc - f.Zd / f.V;  // Eq. 29
    p.rate = -w_dot0 / Vc + w * (f.Vd * f.ca - f.V * f.ad * f.sa) / (Vc * Vc) - f.Zdd / f.V +  // Eq. 30
             f.Zd * f.Vd / (f.V * f.V);
    p.per_acceleration = -1.0 / Vc;  // Eq. 30's -q_i'' / (V cos a)
  } else {
    const double u = f.Zd + w * f.ca - z_b * f.ad * f.sa;
    const double u_dot0 = f.Zdd + w_dot0 * f.ca - w * f.ad * f.sa -
                          (zb_dot * f.ad + z_b * f.add) * f.sa - z_b * f.ad * f.ad * f.ca;
    p.angle = -u / f.V;
    p.rate = -u_dot0 / f.V + u * f.Vd / (f.V * f.V);
    p.per_acceleration = -f.ca / f.V;
  }
  return p;
}

}  // namespace

TransientModel::TransientModel(const Problem& problem, const BeamModel& model,
                               const SimulationSettings& settings)
    : problem_(problem), model_(model), settings_(settings) {
  lumps_ = BuildLumps(problem, model);
  n_ = static_cast<int>(lumps_.size());
  const int N = 2 * n_;
  std::vector<double> stations;
  for (const auto& l : lumps_) stations.push_back(l.x_m);
  const InfluenceResult inf = ComputeInfluence(model, stations);
  C_ = inf.C;
  K_ = inf.K;
  M0_ = LumpedMassMatrix(lumps_);
  length_ = model.length();
  x_pc_ = problem.pitch_center_m.value_or(length_);
  const ModalResult modes = SolveLumpedModes(C_, M0_, stations, N);
  // A DOF without inertia (a point mass given without Iy_cg or cg offset
  // leaves its rotation massless) has a zero row and column of M and no
  // mode: the lumped system has `finite` < 2n modes, and its equation is
  // algebraic. It is eliminated by static condensation (CondenseMassless
  // below): the motion runs in the finite modes, whose massless components
  // are those of the stiffness condensation -K_mm^-1 K_ms q_s.
  for (int k = 0; k < N; ++k)
    if (M0_(k, k) == 0.0) massless_.push_back(k);
  if (modes.frequencies_Hz.empty()) throw NumericalError("the lumped system has no mass: no motion to simulate");
  RetainModes(modes);
  BuildDamping(modes);
  BuildFriction();
  // Aerodynamics.
  aero_ = BuildAeroSystem(problem, model, lumps_, K_);
  if (!aero_.bodies.empty()) model_lump_ = aero_.bodies.front().lump;
  if (problem.aerodynamics && !problem.aerodynamics->bodies.empty()) {
    const AeroBody& b = problem.aerodynamics->bodies.front();
    coupled_ = aero_.sum_C != 0.0 && (b.CN_alphadot != 0.0) &&
               !problem.aerodynamics->measured_normal.has_value();
  }
  if (!massless_.empty()) CheckMassless(settings.damping);
  BuildStressMaps(stations);
}

// All finite modes, or the first modal_count, or those up to the cutoff
// (at least one); a reduced model runs in their basis.
void TransientModel::RetainModes(const ModalResult& modes) {
  const int N = 2 * n_;
  const int finite = static_cast<int>(modes.frequencies_Hz.size());
  f_min_ = modes.frequencies_Hz.front();
  f_max_ = modes.frequencies_Hz.back();
  int retained = finite;
  if (settings_.modal_count > 0) retained = std::min(settings_.modal_count, finite);
  if (settings_.modal_cutoff_Hz > 0.0) {
    retained = 0;
    while (retained < finite &&
           modes.frequencies_Hz[static_cast<std::size_t>(retained)] <= settings_.modal_cutoff_Hz)
      ++retained;
    retained = std::max(retained, 1);
  }
  reduced_ = retained < N;
  basis_ = reduced_ ? Eigen::MatrixXd(modes.shapes.leftCols(retained))
                    : Eigen::MatrixXd(Eigen::MatrixXd::Identity(N, N));
  f_retained_ = modes.frequencies_Hz[static_cast<std::size_t>(retained - 1)];
}

// Viscous damping: Rayleigh a M + b K, and modal M Phi diag(2 zeta w) Phi^T M
// (Phi mass-normalised), which gives mode k exactly the ratio zeta_k.
void TransientModel::BuildDamping(const ModalResult& modes) {
  const DampingSettings& d = settings_.damping;
  damping_ = d.rayleigh_mass * M0_ + d.rayleigh_stiffness * K_;
  if (d.modal_ratios.empty()) return;
  const int finite = static_cast<int>(modes.frequencies_Hz.size());
  Eigen::VectorXd g(finite);
  for (int k = 0; k < finite; ++k) {
    const double zeta =
        d.modal_ratios[std::min<std::size_t>(static_cast<std::size_t>(k), d.modal_ratios.size() - 1)];
    g(k) = 2.0 * zeta * 2.0 * std::numbers::pi * modes.frequencies_Hz[static_cast<std::size_t>(k)];
  }
  const Eigen::MatrixXd MP = M0_ * modes.shapes;
  damping_ += MP * g.asDiagonal() * MP.transpose();
}

// Friction per DOF: a constant level (kind 1) or a fraction of the
// internal load (kind 2, the report's FCOF/FCOM), never both on one kind.
void TransientModel::BuildFriction() {
  const DampingSettings& d = settings_.damping;
  const int N = 2 * n_;
  friction_kind_.assign(static_cast<std::size_t>(N), 0);
  friction_value_.assign(static_cast<std::size_t>(N), 0.0);
  // The reader refuses a level and a fraction on the same DOFs
  // (simulation_reader.cc, CheckPerLump): both here are a caller's defect.
  auto set = [&](const PerLump& constant, const PerLump& fraction, int offset) {
    if (constant.Any() && fraction.Any())
      throw std::invalid_argument(fmt::format("{}: a friction level and a fraction on the same DOFs",
                                              fraction.pointer));
    const auto c = Expand(constant, n_);
    const auto f = Expand(fraction, n_);
    for (int i = 0; i < n_; ++i) {
      const auto k = static_cast<std::size_t>(offset + i);
      if (c[static_cast<std::size_t>(i)] > 0.0) {
        friction_kind_[k] = 1;
        friction_value_[k] = c[static_cast<std::size_t>(i)];
      } else if (f[static_cast<std::size_t>(i)] > 0.0) {
        friction_kind_[k] = 2;
        friction_value_[k] = f[static_cast<std::size_t>(i)];
      }
    }
  };
  set(d.coulomb_force, d.fcof, 0);
  set(d.coulomb_moment, d.fcom, n_);
}

// Stress samples: lump stations, section ends (both sides) and three
// interior points of every interval between them; the bending moment there
// is a row of S K q (S the lever arms of the lumps outboard), the root's of
// root K q.
void TransientModel::BuildStressMaps(const std::vector<double>& stations) {
  const BeamModel& model = model_;
  const int N = 2 * n_;
  std::vector<double> breaks = {0.0, length_};
  for (int k = 1; k < model.section_count(); ++k) breaks.push_back(model.section_start(k));
  for (double a : stations)
    if (a > 0.0 && a < length_) breaks.push_back(a);
  std::sort(breaks.begin(), breaks.end());
  breaks.erase(std::unique(breaks.begin(), breaks.end(),
                           [&](double u, double w) { return SameStation(u, w, length_); }),
               breaks.end());
  auto add = [&](double x, int section) {
    const SectionProperties sp = model.PropertiesAt(section, x);
    Sample s;
    s.x = x;
    s.section = section;
    s.c_over_I = sp.outer_radius_m / sp.second_moment_m4;  // the c / I of Eq. 2
    s.allowable = model.AllowableStress(section);
    s.yield = model.section(section).material.yield_stress_Pa;
    samples_.push_back(s);
  };
  for (std::size_t i = 0; i < breaks.size(); ++i) {
    const double x = breaks[i];
    const int k = model.SectionAt(x);
    add(x, k);
    if (k > 0 && SameStation(model.section_start(k), x, length_)) add(x, k - 1);
    if (i + 1 < breaks.size())
      for (int j = 1; j <= 3; ++j) {
        const double xi = x + (breaks[i + 1] - x) * j / 4.0;
        add(xi, model.SectionAt(xi));
      }
  }
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(samples_.size()), N);
  Eigen::RowVectorXd root = Eigen::RowVectorXd::Zero(N);
  for (std::size_t s = 0; s < samples_.size(); ++s) {
    for (int j = 0; j < n_; ++j) {
      const double a = stations[static_cast<std::size_t>(j)];
      if (a > samples_[s].x + StationTolerance(length_)) continue;
      S(static_cast<Eigen::Index>(s), j) = samples_[s].x - a;
      S(static_cast<Eigen::Index>(s), n_ + j) = 1.0;
    }
  }
  for (int j = 0; j < n_; ++j) {
    root(j) = length_ - stations[static_cast<std::size_t>(j)];
    root(n_ + j) = 1.0;
  }
  stress_map_ = S * K_;  // moments of the forces K q (Eq. 8)
  root_map_ = root * K_;
}

double TransientModel::FrictionCapacity(int k, const Eigen::VectorXd& q) const {
  const auto u = static_cast<std::size_t>(k);
  if (friction_kind_[u] == 1) return friction_value_[u];
  if (friction_kind_[u] == 2) return friction_value_[u] * std::fabs(K_.row(k).dot(q));  // Eq. 34 with |K q| for |K q'|
  return 0.0;
}

namespace {

// "lump 1 (model)" and, where the lump holds entries of `masses`, the
// pointer of the first, whose Iy_cg would give the DOF its inertia.
std::string LumpName(const Lump& l, int i) {
  std::string s = fmt::format("lump {} ({})", i + 1, l.label);
  if (!l.masses.empty()) s += fmt::format(", /masses/{}", l.masses.front());
  return s;
}

}  // namespace

// The loads a DOF without inertia may carry. In the transient its equation
// 0 = f_m(t, q, v) is solved for q_m at every instant, so f_m must not
// depend on the velocity of a massless DOF (that would make it a
// first-order equation) and nothing else may either: friction, a body's
// rate terms or an offset body (the plunge of its point) on a massless
// rotation, and Rayleigh stiffness damping of a loaded massless DOF are
// refused by Simulate (a linear analysis of the same model, which solves the
// first-order equation as such, may use it). Position-dependent loads (a
// body's pitching moment or axial force, a measured moment, sting airloads)
// are allowed: they give the static correction of CondenseMassless.
void TransientModel::CheckMassless(const DampingSettings& d) {
  auto refuse = [&](const std::string& pointer, std::string message) {
    if (!massless_refusal_) massless_refusal_ = std::make_pair(pointer, std::move(message));
  };
  auto massless = [&](int k) {
    return std::find(massless_.begin(), massless_.end(), k) != massless_.end();
  };
  auto name = [&](int k) {
    const int i = k % n_;
    return fmt::format("the {} of {}", k < n_ ? "translation" : "rotation",
                       LumpName(lumps_[static_cast<std::size_t>(i)], i));
  };
  const char* remedy = "has no inertia (a point mass without Iy_cg or cg offset)";
  for (int k : massless_)
    if (HasFriction(k)) {
      const PerLump& given = k < n_ ? (d.fcof.Any() ? d.fcof : d.coulomb_force)
                                    : (d.fcom.Any() ? d.fcom : d.coulomb_moment);
      refuse(given.pointer, fmt::format("{} {}, so friction on it defines no motion: give the "
                                        "mass an inertia or no friction on that lump",
                                        name(k), remedy));
    }
  const Aerodynamics* aero = problem_.aerodynamics ? &*problem_.aerodynamics : nullptr;
  if (aero == nullptr) return;
  for (std::size_t k = 0; k < aero_.bodies.size(); ++k) {
    const BodyOnLump& on = aero_.bodies[k];
    const AeroBody& b = aero->bodies[static_cast<std::size_t>(on.body)];
    const int z = on.lump, th = n_ + on.lump;
    if (massless(th)) {
      const bool rates = b.CN_alphadot != 0.0 || b.CN_q != 0.0 || b.Cm_alphadot != 0.0 ||
                         b.Cm_q != 0.0;
      if (rates || on.offset_m != 0.0)
        refuse(b.pointer, fmt::format("{} {}: the body's {} would make its equation a "
                                      "differential one; give the mass an inertia",
                                      name(th), remedy,
                                      rates ? "rate derivatives" : "offset from the lump station"));
      if (b.pitching.IsTable() || b.pitching.slope_per_rad != 0.0) massless_loaded_ = true;
    }
    if (massless(z)) massless_loaded_ = true;
    if (b.CA != 0.0) massless_loaded_ = true;
  }
  if (aero->measured_moment && massless(n_ + model_lump_)) massless_loaded_ = true;
  if (aero->measured_normal && massless(model_lump_)) massless_loaded_ = true;
  for (int j = 0; j < n_; ++j)
    if (aero_.sting_C[static_cast<std::size_t>(j)] != 0.0 && massless(j)) massless_loaded_ = true;
  if (massless_loaded_ && d.rayleigh_stiffness != 0.0)
    refuse("/simulation/damping/rayleigh/stiffness",
           fmt::format("{} {} and carries aerodynamic load: stiffness-proportional damping "
                       "would make its equation a differential one; give the mass an inertia, "
                       "or use modal damping",
                       name(massless_.front()), remedy));
  if (massless_loaded_) {
    const auto m = static_cast<Eigen::Index>(massless_.size());
    Eigen::MatrixXd Kmm(m, m);
    for (Eigen::Index r = 0; r < m; ++r)
      for (Eigen::Index c = 0; c < m; ++c)
        Kmm(r, c) = K_(massless_[static_cast<std::size_t>(r)], massless_[static_cast<std::size_t>(c)]);
    massless_K_.compute(Kmm);
  }
}

// Static condensation of the DOFs without inertia (index set m, the others
// s). Their rows of M are zero, so their equations are algebraic,
//   0 = f_m(t, q, v) = -(K q)_m + g_m(t, q, v),
// g the non-elastic generalized forces. The retained modes satisfy
// K phi = omega^2 M phi, whose m rows give (K phi)_m = 0: every q~ = Phi eta
// has the massless components of the stiffness condensation,
// q~_m = -K_mm^-1 K_ms q~_s, and the equations hold when g_m = 0. Loads on
// the massless DOFs add the static correction c (q = q~ + E_m c) with
//   K_mm c = g_m(t, q~ + E_m c, v),
// since (K q~)_m = 0. It leaves the projected equations unchanged but for g
// evaluated at the corrected q: Phi^T K E_m c = ((K Phi)_m)^T c = 0. Solved
// by chord Newton steps on f_m with a difference Jacobian (one step when g
// is linear in q_m). Leaves f, block and coupling assembled at the result.
void TransientModel::CondenseMassless(TransientWorkspace& w, double t, Eigen::VectorXd& q,
                                      const Eigen::VectorXd& v,
                                      const std::vector<int>& modes) const {
  const auto m = static_cast<Eigen::Index>(massless_.size());
  Eigen::VectorXd& f = w.f;
  auto assemble = [&](Eigen::VectorXd& fm) {
    Assemble(w, t, q, v, modes, &f, &w.block, &w.coupling);
    for (Eigen::Index j = 0; j < m; ++j) fm(j) = f(massless_[static_cast<std::size_t>(j)]);
  };
  Eigen::VectorXd fm(m), fp(m);
  assemble(fm);
  // The first step with K_mm alone (exact when g_m does not depend on q_m).
  Eigen::VectorXd step = massless_K_.solve(fm);
  Eigen::PartialPivLU<Eigen::MatrixXd> jacobian;
  for (int it = 0; it < 30; ++it) {
    double size = 0.0, change = 0.0;
    for (Eigen::Index j = 0; j < m; ++j) {
      size = std::max(size, std::fabs(q(massless_[static_cast<std::size_t>(j)])));
      change = std::max(change, std::fabs(step(j)));
    }
    if (change <= 1e-13 * std::max(size, 1e-3) || !std::isfinite(change)) {
      if (!std::isfinite(change)) break;
      return;
    }
    for (Eigen::Index j = 0; j < m; ++j) q(massless_[static_cast<std::size_t>(j)]) += step(j);
    if (it == 0) {
      // The Jacobian d f_m / d q_m, by differences, once.
      assemble(fm);
      Eigen::MatrixXd J(m, m);
      for (Eigen::Index c = 0; c < m; ++c) {
        const int k = massless_[static_cast<std::size_t>(c)];
        const double h = 1e-7 * std::max(std::fabs(q(k)), 1e-3);
        q(k) += h;
        assemble(fp);
        q(k) -= h;
        J.col(c) = (fp - fm) / h;
      }
      jacobian.compute(J);
    }
    assemble(fm);
    step = -jacobian.solve(fm);
  }
  throw NumericalError(fmt::format(
      "at t = {:.6g} s the DOFs without inertia find no static equilibrium (the aerodynamic "
      "load on them outgrows their stiffness)",
      t));
}

void TransientModel::ModalState(TransientWorkspace& w, double t, const Eigen::VectorXd& eta,
                                const Eigen::VectorXd& eta_dot, const std::vector<int>& modes,
                                Eigen::VectorXd* q, Eigen::VectorXd* v) const {
  q->noalias() = basis_ * eta;
  v->noalias() = basis_ * eta_dot;
  if (massless_loaded_) CondenseMassless(w, t, *q, *v, modes);
}

double TransientModel::AlphaT(int i, double t, const Eigen::VectorXd& q,
                              const Eigen::VectorXd& v, double* plunge) const {
  const Flow f = FlowAt(problem_, t);
  const double s = lumps_[static_cast<std::size_t>(i)].x_m - x_pc_;
  const double p = f.has_V ? Plunge(f, problem_.aerodynamics->plunge, s, q(i), v(i)).angle : 0.0;
  if (plunge) *plunge = p;
  return f.a + q(n_ + i) + p;  // Eq. 29 (Eq. 43 at the model)
}

void TransientModel::Assemble(TransientWorkspace& w, double t, const Eigen::VectorXd& q,
                              const Eigen::VectorXd& v, const std::vector<int>& modes,
                              Eigen::VectorXd* f_out,
                              std::vector<Eigen::Matrix2d>* block_out,
                              Eigen::MatrixXd* coupling_out) const {
  const int n = n_, N = 2 * n;
  const Flow fl = FlowAt(problem_, t);
  Eigen::VectorXd& f = *f_out;
  Eigen::VectorXd& Kq = w.Kq;
  Kq.noalias() = K_ * q;  // Eq. 21: dU/dq = K q
  f = -Kq;  // the -sum K_ij q_j of Eqs. 36c, 36f
  if (damping_.size() > 0) f.noalias() -= damping_ * v;
  // Block mass matrix (2 x 2 per lump) plus the aerodynamic coupling.
  std::vector<Eigen::Matrix2d>& block = *block_out;
  block.resize(static_cast<std::size_t>(n));
  const double g = settings_.self_weight ? kStandardGravity : 0.0;
  const double ca = fl.ca, sa = fl.sa;
  for (int i = 0; i < n; ++i) {
    const Lump& l = lumps_[static_cast<std::size_t>(i)];
    const double m = l.mass_kg, I = l.inertia_station_kgm2;
    const double th = q(n + i), ct = std::cos(th), st = std::sin(th);
    const double p = l.cg_dx_m * ct + l.cg_dz_m * st;  // the bracket of Eq. 36b
    const double r = l.cg_dz_m * ct - l.cg_dx_m * st;  // the bracket of Eq. 36c
    const double s = l.x_m - x_pc_;
    const double z = q(i), zd = v(i), fd = fl.ad + v(n + i);
    const double az0 = fl.Ppz - s * fl.add - z * fl.ad * fl.ad;
    const double Ax0 = fl.Ppx + 2.0 * zd * fl.ad + z * fl.add - s * fl.ad * fl.ad;
    // RHSF (Eq. 36c) and RHSM (Eq. 36f, corrected: the support's acceleration projected on
    // the sting frame, as 36c has it), less m12 a'' and m22 a'' (moved here), plus the weight.
    f(i) += -m * az0 + m * p * fl.add + m * r * fd * fd - m * g * ca;
    f(n + i) += -m * r * Ax0 + m * p * az0 - I * fl.add + m * g * (r * sa + p * ca);
    block[static_cast<std::size_t>(i)] << m, -m * p, -m * p, I;  // Eqs. 36a, 36b, 36d, 36e
  }
  Eigen::MatrixXd& coupling = *coupling_out;  // dense extra mass terms across lumps
  if (coupled_) coupling.setZero(N, N);
  if (problem_.aerodynamics) {
    const Aerodynamics& aero = *problem_.aerodynamics;
    const double qS_unit = fl.q;
    double N_model = 0.0, kN_model = 0.0, delta_model = 0.0;
    for (std::size_t k = 0; k < aero_.bodies.size(); ++k) {
      const BodyOnLump& on = aero_.bodies[k];
      const AeroBody& body = aero.bodies[static_cast<std::size_t>(on.body)];
      const int i = on.lump;
      const double delta = -on.offset_m;  // x_b - x_i
      const double th = q(n + i);
      double Nb = 0.0, Mb = 0.0, kN = 0.0, kM = 0.0;
      if (k == 0 && aero.measured_normal) {
        Nb = aero.measured_normal->Value(t);
        if (aero.measured_moment) Mb = aero.measured_moment->Value(t);
      } else {
        const double sb = on.x_b - x_pc_;
        const double zbd = v(i) - delta * v(n + i);
        double alpha = fl.a + th, alpha_dot = fl.ad + v(n + i), qr = fl.ad + v(n + i);  // Eqs. 29-31
        double rate_scale = 0.0;  // d / (2 V)
        if (fl.has_V) {
          const PlungeTerms pl = Plunge(fl, aero.plunge, sb, q(i) - delta * th, zbd);
          alpha += pl.angle;  // Eq. 29: the plunge
          // alpha_T' without the accelerations z_b'': those go left.
          alpha_dot += pl.rate;  // Eq. 30
          rate_scale = body.length_m / (2.0 * fl.V);  // the d / (2 V) of Eqs. 23, 27
          const double qS = qS_unit * body.area_m2;
          kN = -qS * rate_scale * body.CN_alphadot * pl.per_acceleration;  // into m11 (Eq. 37a)
          kM = -qS * body.length_m * rate_scale * body.Cm_alphadot * pl.per_acceleration;  // m21 (Eq. 37d)
        }
        const CurvePoint cn = EvaluateCurve(body.normal, alpha, body.mass, "C_N");
        const CurvePoint cm = EvaluateCurve(body.pitching, alpha, body.mass, "C_m");
        const double CN = cn.value + rate_scale * (body.CN_alphadot * alpha_dot + body.CN_q * qr);  // Eq. 23
        const double Cm = cm.value + rate_scale * (body.Cm_alphadot * alpha_dot + body.Cm_q * qr);  // Eq. 27
        const double qS = qS_unit * body.area_m2;
        Nb = qS * CN;  // Eq. 22
        Mb = qS * body.length_m * Cm;  // Eq. 26
      }
      f(i) += Nb;
      f(n + i) += Mb - delta * Nb;
      // N = Nb - kN (z'' - delta theta''), M = Mb - kM (z'' - delta theta'').
      Eigen::Matrix2d& B = block[static_cast<std::size_t>(i)];
      B(0, 0) += kN;
      B(0, 1) -= kN * delta;
      B(1, 0) += kM - delta * kN;
      B(1, 1) -= (kM - delta * kN) * delta;
      if (body.CA != 0.0) {
        const double AF = qS_unit * body.area_m2 * body.CA;  // Eq. 32
        f += AF * (aero_.shortening[k] * q);  // Eq. 25's AF term, by virtual work (aero_system.h)
        f(i) -= AF * th;
        f(n + i) -= AF * th * on.offset_m;
      }
      if (k == 0) {
        N_model = Nb;
        kN_model = kN;
        delta_model = delta;
      }
    }
    if (aero_.bodies.empty() && aero.measured_normal) {
      // Measured loads and no body: they act at the model lump.
      N_model = aero.measured_normal->Value(t);
      f(model_lump_) += N_model;
      if (aero.measured_moment) f(n + model_lump_) += aero.measured_moment->Value(t);
    }
    // Sting airloads follow the model's normal force (measured or modelled).
    for (int j = 0; j < n && aero_.sum_C != 0.0; ++j) {
      const double c = aero_.sting_C[static_cast<std::size_t>(j)];
      if (c == 0.0) continue;
      f(j) += c * N_model;  // Eq. 41c: N_T_j = C_j N_T_1
      if (coupled_) {
        coupling(j, model_lump_) += c * kN_model;
        coupling(j, n + model_lump_) -= c * kN_model * delta_model;
      }
    }
  }
  // Friction of slipping DOFs (the capacity from K q computed above).
  for (int k = 0; k < N; ++k) {
    const auto u = static_cast<std::size_t>(k);
    if (friction_kind_[u] == 0 || modes[u] == 0) continue;
    const double cap = friction_kind_[u] == 1 ? friction_value_[u]
                                              : friction_value_[u] * std::fabs(Kq(k));
    f(k) -= modes[u] * cap;  // Eq. 34 (with |K q| for the printed |K q'|)
  }
}

void TransientModel::Accelerations(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                   const std::vector<int>& modes, Eigen::VectorXd* acc,
                                   Eigen::VectorXd* reaction) const {
  TransientWorkspace w;
  Accelerations(w, t, q, v, modes, acc, reaction);
}

void TransientModel::Accelerations(TransientWorkspace& w, double t, const Eigen::VectorXd& q,
                                   const Eigen::VectorXd& v, const std::vector<int>& modes,
                                   Eigen::VectorXd* acc, Eigen::VectorXd* reaction) const {
  const int n = n_, N = 2 * n;
  // The workspace keeps the right-hand side free of allocations.
  Eigen::VectorXd& f = w.f;
  std::vector<Eigen::Matrix2d>& block = w.block;
  Eigen::MatrixXd& coupling = w.coupling;
  Assemble(w, t, q, v, modes, &f, &block, &coupling);
  bool any_stuck = false;
  for (int k = 0; k < N; ++k)
    any_stuck = any_stuck || (HasFriction(k) && modes[static_cast<std::size_t>(k)] == 0);
  Eigen::VectorXd& a = *acc;
  a.resize(N);
  auto stuck = [&](int k) { return HasFriction(k) && modes[static_cast<std::size_t>(k)] == 0; };
  if (!coupled_) {
    for (int i = 0; i < n; ++i) {
      const Eigen::Matrix2d& B = block[static_cast<std::size_t>(i)];
      const bool sz = stuck(i), st = stuck(n + i);
      double az = 0.0, at = 0.0;
      if (!sz && !st) {
        const double det = B(0, 0) * B(1, 1) - B(0, 1) * B(1, 0);
        az = (B(1, 1) * f(i) - B(0, 1) * f(n + i)) / det;  // Eq. 38a
        at = (B(0, 0) * f(n + i) - B(1, 0) * f(i)) / det;  // Eq. 38b, corrected: RHSF where the print repeats RHSM
      } else if (sz && !st) {
        at = f(n + i) / B(1, 1);
      } else if (!sz && st) {
        az = f(i) / B(0, 0);
      }
      a(i) = az;
      a(n + i) = at;
    }
  } else {
    Eigen::MatrixXd M = coupling;
    for (int i = 0; i < n; ++i) {
      const Eigen::Matrix2d& B = block[static_cast<std::size_t>(i)];
      M(i, i) += B(0, 0);
      M(i, n + i) += B(0, 1);
      M(n + i, i) += B(1, 0);
      M(n + i, n + i) += B(1, 1);
    }
    std::vector<int> free;
    for (int k = 0; k < N; ++k)
      if (!stuck(k)) free.push_back(k);
    const auto nf = static_cast<Eigen::Index>(free.size());
    Eigen::MatrixXd Mf(nf, nf);
    Eigen::VectorXd ff(nf);
    for (Eigen::Index r = 0; r < nf; ++r) {
      ff(r) = f(free[static_cast<std::size_t>(r)]);
      for (Eigen::Index c = 0; c < nf; ++c)
        Mf(r, c) = M(free[static_cast<std::size_t>(r)], free[static_cast<std::size_t>(c)]);
    }
    const Eigen::VectorXd af = Mf.partialPivLu().solve(ff);
    a.setZero();
    for (Eigen::Index r = 0; r < nf; ++r) a(free[static_cast<std::size_t>(r)]) = af(r);
    if (reaction && any_stuck) {
      *reaction = M * a - f;
      return;
    }
  }
  if (reaction) {
    // r = M a - f on the stuck rows (the force the friction must supply).
    reaction->setZero(N);
    for (int i = 0; i < n && any_stuck; ++i) {
      const Eigen::Matrix2d& B = block[static_cast<std::size_t>(i)];
      (*reaction)(i) = B(0, 0) * a(i) + B(0, 1) * a(n + i) - f(i);
      (*reaction)(n + i) = B(1, 0) * a(i) + B(1, 1) * a(n + i) - f(n + i);
    }
  }
}

void TransientModel::MassAndForce(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                  Eigen::MatrixXd* M, Eigen::VectorXd* f) const {
  TransientWorkspace w;
  MassAndForce(w, t, q, v, M, f);
}

void TransientModel::MassAndForce(TransientWorkspace& w, double t, const Eigen::VectorXd& q,
                                  const Eigen::VectorXd& v, Eigen::MatrixXd* M,
                                  Eigen::VectorXd* f) const {
  const int n = n_;
  // Friction acts only on slipping DOFs (modes +-1): all zero leaves it out.
  const std::vector<int> no_friction(static_cast<std::size_t>(2 * n), 0);
  Assemble(w, t, q, v, no_friction, f, &w.block, &w.coupling);
  *M = coupled_ ? w.coupling : Eigen::MatrixXd(Eigen::MatrixXd::Zero(2 * n, 2 * n));
  for (int i = 0; i < n; ++i) {
    const Eigen::Matrix2d& B = w.block[static_cast<std::size_t>(i)];
    (*M)(i, i) += B(0, 0);
    (*M)(i, n + i) += B(0, 1);
    (*M)(n + i, i) += B(1, 0);
    (*M)(n + i, n + i) += B(1, 1);
  }
}

void TransientModel::ModalAccelerations(TransientWorkspace& w, double t,
                                        const Eigen::VectorXd& eta,
                                        const Eigen::VectorXd& eta_dot,
                                        const std::vector<int>& modes, Eigen::VectorXd* acc,
                                        Eigen::VectorXd* reaction) const {
  // Galerkin projection on the retained modes: q = Phi eta,
  //   Phi^T M(q) Phi eta'' = Phi^T f + G lambda,  G^T eta'' = 0,
  // G = Phi^T E_s the rows of Phi of the stuck DOFs, lambda their holding
  // forces (the full problem is the case Phi = I).
  const int n = n_, N = 2 * n;
  const auto r = basis_.cols();
  Eigen::VectorXd& q = w.q;
  Eigen::VectorXd& v = w.v;
  q.noalias() = basis_ * eta;
  v.noalias() = basis_ * eta_dot;
  Eigen::VectorXd& f = w.f;
  std::vector<Eigen::Matrix2d>& block = w.block;
  Eigen::MatrixXd& coupling = w.coupling;
  if (massless_loaded_)
    CondenseMassless(w, t, q, v, modes);  // assembles at the corrected q
  else
    Assemble(w, t, q, v, modes, &f, &block, &coupling);
  Eigen::MatrixXd& MPhi = w.MPhi;
  MPhi.resize(N, r);
  for (int i = 0; i < n; ++i) {
    const Eigen::Matrix2d& B = block[static_cast<std::size_t>(i)];
    MPhi.row(i) = B(0, 0) * basis_.row(i) + B(0, 1) * basis_.row(n + i);
    MPhi.row(n + i) = B(1, 0) * basis_.row(i) + B(1, 1) * basis_.row(n + i);
  }
  if (coupled_) MPhi.noalias() += coupling * basis_;
  std::vector<int>& stuck = w.stuck_now;
  stuck.clear();
  for (int k = 0; k < N; ++k)
    if (HasFriction(k) && modes[static_cast<std::size_t>(k)] == 0) stuck.push_back(k);
  const auto s = static_cast<Eigen::Index>(stuck.size());
  Eigen::MatrixXd& Mr = w.Mr;
  Eigen::VectorXd& fr = w.fr;
  Mr.noalias() = basis_.transpose() * MPhi;
  fr.noalias() = basis_.transpose() * f;
  if (s == 0) {
    w.lu.compute(Mr);
    *acc = w.lu.solve(fr);
    if (reaction) reaction->setZero(N);
    return;
  }
  // The stuck DOFs' rows of Phi, G^T (s x r), may outnumber the modes or
  // be dependent: accelerate in the null space of G^T, and take the holding
  // forces as the least-squares (minimum-norm) solution of G lambda =
  // Mr eta'' - fr. Both depend on the stuck set alone, which changes only
  // at friction events: they are kept until it does.
  if (stuck != w.stuck) {
    w.stuck = stuck;
    Eigen::MatrixXd Gt(s, r);
    for (Eigen::Index j = 0; j < s; ++j) Gt.row(j) = basis_.row(stuck[static_cast<std::size_t>(j)]);
    w.null_space = NullSpace(Gt);
    w.reaction_map = Gt.transpose().completeOrthogonalDecomposition().pseudoInverse();
  }
  const Eigen::MatrixXd& Z = w.null_space;
  if (Z.cols() == 0) {
    acc->setZero(r);
  } else {
    w.MZ.noalias() = Z.transpose() * Mr * Z;
    w.zf.noalias() = Z.transpose() * fr;
    w.lu.compute(w.MZ);
    acc->noalias() = Z * w.lu.solve(w.zf);
  }
  if (reaction) {
    reaction->setZero(N);
    fr.noalias() -= Mr * (*acc);
    for (Eigen::Index j = 0; j < s; ++j)
      (*reaction)(stuck[static_cast<std::size_t>(j)]) = -w.reaction_map.row(j).dot(fr);
  }
}

Eigen::MatrixXd NullSpace(const Eigen::MatrixXd& A) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  const double tol = 1e-12 * std::max(1.0, svd.singularValues().maxCoeff());
  Eigen::Index rank = 0;
  for (Eigen::Index j = 0; j < svd.singularValues().size(); ++j)
    if (svd.singularValues()(j) > tol) ++rank;
  return svd.matrixV().rightCols(A.cols() - rank);
}

double TransientModel::Energy(const Eigen::VectorXd& q, const Eigen::VectorXd& v) const {
  double T = 0.0;
  for (int i = 0; i < n_; ++i) {
    const Lump& l = lumps_[static_cast<std::size_t>(i)];
    const double th = q(n_ + i);
    const double p = l.cg_dx_m * std::cos(th) + l.cg_dz_m * std::sin(th);
    const double zd = v(i), td = v(n_ + i);
    T += 0.5 * l.mass_kg * zd * zd - l.mass_kg * p * zd * td +  // Eq. 15 with the frame at rest
         0.5 * l.inertia_station_kgm2 * td * td;
  }
  return T + 0.5 * q.dot(K_ * q);
}

void TransientModel::ScanStress(TransientWorkspace& w, const Eigen::VectorXd& q,
                                StressScan* out) const {
  Eigen::VectorXd& M = w.moments;
  M.noalias() = stress_map_ * q;
  out->max_stress = -1.0;
  out->min_margin = std::numeric_limits<double>::infinity();
  for (std::size_t s = 0; s < samples_.size(); ++s) {
    const double sigma = std::fabs(M(static_cast<Eigen::Index>(s))) * samples_[s].c_over_I;  // Eq. 2
    if (sigma > out->max_stress) {
      out->max_stress = sigma;
      out->max_x = samples_[s].x;
      out->max_section = samples_[s].section;
    }
    const double margin = sigma > 0 ? samples_[s].allowable / sigma - 1.0
                                    : std::numeric_limits<double>::infinity();
    if (margin < out->min_margin) {
      out->min_margin = margin;
      out->margin_x = samples_[s].x;
      out->margin_section = samples_[s].section;
    }
  }
}

double TransientModel::RootMoment(const Eigen::VectorXd& q) const { return root_map_.dot(q); }

TransientResult Simulate(const Problem& problem, const BeamModel& model,
                         const SimulationSettings& settings) {
  return TransientModel(problem, model, settings).Simulate();
}

}  // namespace sting

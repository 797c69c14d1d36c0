#include "sting/dynamics/aeroelastic.h"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>

#include "sting/aero/static_aeroelastic.h"
#include "sting/core/constants.h"
#include "sting/core/errors.h"
#include "sting/dynamics/transient.h"

namespace sting {
namespace {

constexpr double kMinMac = 0.8;
constexpr int kMaxHalvings = 8;
using cd = std::complex<double>;

// The linearised system at one dynamic pressure.
struct Linear {
  double q = 0.0;
  bool trimmed = false;
  Eigen::VectorXd x;
  Eigen::MatrixXd Fq, Fv, M;
  double residual = kNaN;
};

// The transient with the flow frozen at (q, V, alpha_p): a copy of the
// problem with constant histories, no support motion and no measured loads
// (those force the model; they are no feedback), and the settings without
// friction and modal reduction (all 2n DOFs are linearised).
class FrozenFlow {
 public:
  FrozenFlow(const Problem& problem, const BeamModel& model, const AeroSystem& system,
             const Eigen::MatrixXd& C, const AeroelasticRequest& r)
      : problem_(problem), model_(model), system_(system), C_(C), request_(r) {
    base_ = problem;
    FlowHistories& f = base_.aerodynamics->flow;
    f.V = TimeHistory::Constant(r.V_mps);
    f.alpha_p = TimeHistory::Constant(r.alpha_p_rad);
    f.x_o = TimeHistory::Constant(0.0);
    f.z_o = TimeHistory::Constant(0.0);
    base_.aerodynamics->measured_normal.reset();
    base_.aerodynamics->measured_moment.reset();
    settings_ = r.settings;
    DampingSettings& d = settings_.damping;
    d.fcof = d.fcom = d.coulomb_force = d.coulomb_moment = PerLump{};
    settings_.modal_cutoff_Hz = 0.0;
    settings_.modal_count = 0;
    n_ = 0;
  }

  // Linearisation about the trim at q (or the undeflected sting where there
  // is none); `jacobian_v` false skips F_v (for the divergence scan).
  Linear At(double q, bool jacobian_v = true) const {
    Problem p = base_;
    p.aerodynamics->flow.q = TimeHistory::Constant(q);
    const TransientModel tm(p, model_, settings_);
    const int N = 2 * tm.lumps();
    n_ = tm.lumps();
    const double wl = tm.lowest_frequency_hz() > 0.0 && std::isfinite(tm.lowest_frequency_hz())
                          ? kTwoPi * tm.lowest_frequency_hz()
                          : 1.0;
    Eigen::VectorXd h(N);
    h.head(n_).setConstant(1e-6 * model_.length());
    h.tail(n_).setConstant(1e-6);
    Eigen::MatrixXd M;
    Eigen::VectorXd f;
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(N);
    auto force = [&](const Eigen::VectorXd& x, const Eigen::VectorXd& v) {
      tm.MassAndForce(0.0, x, v, &M, &f);
      return Eigen::VectorXd(f);
    };
    auto jacobian_q = [&](const Eigen::VectorXd& x) {
      Eigen::MatrixXd J(N, N);
      for (int j = 0; j < N; ++j) {
        Eigen::VectorXd a = x, b = x;
        a(j) += h(j);
        b(j) -= h(j);
        J.col(j) = (force(a, zero) - force(b, zero)) / (2.0 * h(j));
      }
      return J;
    };
    Linear L;
    L.q = q;
    L.x = zero;
    TrimRequest t;
    t.q_inf_Pa = q;
    t.alpha_p_rad = request_.alpha_p_rad;
    t.self_weight = settings_.self_weight;
    // Past divergence there is no trim: the system is linearised about the
    // undeflected sting instead.
    const TrimResult trim = TrySolveTrim(problem_, model_, system_, C_, t);
    L.trimmed = trim.failure.empty();
    if (L.trimmed) {
      L.x = trim.x;
      // Newton on the transient's own static force: the trim's gravity is
      // the continuous statics', the transient's the lumps'.
      Eigen::VectorXd r = force(L.x, zero);
      const Eigen::MatrixXd& K = tm.K();
      for (int it = 0; it < 8; ++it) {
        const double scale = std::max((K * L.x).norm(), 1e-300);
        if (r.norm() <= 1e-12 * scale || !L.x.allFinite()) break;
        const Eigen::VectorXd dx = jacobian_q(L.x).partialPivLu().solve(r);
        const Eigen::VectorXd x1 = L.x - dx;
        const Eigen::VectorXd r1 = force(x1, zero);
        if (!(r1.norm() < r.norm())) break;
        L.x = x1;
        r = r1;
      }
      const double scale = (K * L.x).norm();
      L.residual = scale > 0.0 ? r.norm() / scale : r.norm();
    }
    L.Fq = jacobian_q(L.x);
    if (jacobian_v) {
      L.Fv.resize(N, N);
      for (int j = 0; j < N; ++j) {
        Eigen::VectorXd a = zero, b = zero;
        a(j) += h(j) * wl;
        b(j) -= h(j) * wl;
        L.Fv.col(j) = (force(L.x, a) - force(L.x, b)) / (2.0 * h(j) * wl);
      }
    }
    force(L.x, zero);
    L.M = M;
    return L;
  }

 private:
  const Problem& problem_;
  const BeamModel& model_;
  const AeroSystem& system_;
  const Eigen::MatrixXd& C_;
  AeroelasticRequest request_;
  Problem base_;
  SimulationSettings settings_;
  mutable int n_ = 0;
};

// One root of the first-order form with its displacement eigenvector.
struct Root {
  cd lambda;
  Eigen::VectorXcd x;
};

struct Spectrum {
  std::vector<Root> complex;  // Im > 0, one per conjugate pair
  std::vector<Root> real;
  int infinite = 0;
  bool generalized = false;
};

Spectrum Solve(const Linear& L) {
  const auto N = L.M.rows();
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * N, 2 * N);
  A.topRightCorner(N, N).setIdentity();  // Eq. 40a: x' = v
  A.bottomLeftCorner(N, N) = L.Fq;  // Eq. 40b, linearised (with F_v)
  A.bottomRightCorner(N, N) = L.Fv;
  Spectrum s;
  Eigen::VectorXcd lambda;
  Eigen::MatrixXcd Y;
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(L.M);
  const Eigen::VectorXd pivots = lu.matrixLU().diagonal().cwiseAbs();
  const bool invertible = pivots.maxCoeff() > 0.0 && pivots.minCoeff() > 1e-12 * pivots.maxCoeff();
  std::vector<bool> finite;
  if (invertible) {
    A.bottomRows(N) = lu.solve(A.bottomRows(N));
    const Eigen::EigenSolver<Eigen::MatrixXd> es(A, true);
    if (es.info() != Eigen::Success)
      throw NumericalError(fmt::format("the eigenvalue solver failed at q = {:.6g} Pa", L.q));
    lambda = es.eigenvalues();
    Y = es.eigenvectors();
    finite.assign(static_cast<std::size_t>(2 * N), true);
  } else {
    s.generalized = true;
    Eigen::MatrixXd B = Eigen::MatrixXd::Identity(2 * N, 2 * N);
    B.bottomRightCorner(N, N) = L.M;
    const Eigen::GeneralizedEigenSolver<Eigen::MatrixXd> ges(A, B, true);
    if (ges.info() != Eigen::Success)
      throw NumericalError(fmt::format("the QZ eigenvalue solver failed at q = {:.6g} Pa", L.q));
    // omega_ref^2: the largest stiffness-to-inertia ratio of a DOF.
    double w2 = 0.0;
    for (Eigen::Index i = 0; i < N; ++i)
      if (L.M(i, i) > 0.0) w2 = std::max(w2, std::fabs(L.Fq(i, i)) / L.M(i, i));
    const double limit = 1e4 * std::sqrt(w2);
    lambda.resize(2 * N);
    for (Eigen::Index i = 0; i < 2 * N; ++i) {
      const double beta = ges.betas()(i);
      const bool ok = beta != 0.0 && std::abs(ges.alphas()(i) / beta) <= limit;
      finite.push_back(ok);
      lambda(i) = ok ? cd(ges.alphas()(i) / beta) : cd(0.0);
    }
    Y = ges.eigenvectors();
  }
  for (Eigen::Index i = 0; i < 2 * N; ++i) {
    if (!finite[static_cast<std::size_t>(i)]) {
      ++s.infinite;
      continue;
    }
    const cd l = lambda(i);
    if (!std::isfinite(l.real()) || !std::isfinite(l.imag()) || !Y.col(i).allFinite())
      throw NumericalError(fmt::format("a non-finite eigenvalue at q = {:.6g} Pa", L.q));
    if (l.imag() < 0.0) continue;
    Root r{l, Y.col(i).head(N)};
    (l.imag() > 0.0 ? s.complex : s.real).push_back(r);
  }
  return s;
}

double Mac(const Eigen::VectorXcd& a, const Eigen::VectorXcd& b, const Eigen::MatrixXd& K) {
  const cd ab = a.dot(K * b);  // a^H K b
  const double aa = a.dot(K * a).real(), bb = b.dot(K * b).real();
  return aa > 0.0 && bb > 0.0 ? std::norm(ab) / (aa * bb) : 0.0;
}

// A tracked mode: a complex pair (b = conj a), two real roots, or a single
// real root (a first-order motion: a DOF without inertia but with damping).
struct Track {
  bool complex = true;
  Root a, b;
  bool single = false;
};

double NaturalFrequency(const Track& t) {
  if (t.complex) return std::abs(t.a.lambda);
  if (t.single) return std::fabs(t.a.lambda.real());
  const double p = t.a.lambda.real() * t.b.lambda.real();
  return p > 0.0 ? std::sqrt(p) : 0.0;
}

// Matches the candidates of `s` to the tracks `previous`; false when a
// match falls below kMinMac (unless `force`) or the roots do not pair up.
bool Match(const std::vector<Track>& previous, const Spectrum& s, const Eigen::MatrixXd& K,
           bool force, std::vector<Track>* out) {
  struct Score {
    double mac;
    std::size_t mode, candidate;
  };
  const std::size_t nc = s.complex.size();
  auto candidate = [&](std::size_t c) -> const Root& {
    return c < nc ? s.complex[c] : s.real[c - nc];
  };
  const std::size_t total = nc + s.real.size();
  std::vector<Score> scores;
  for (std::size_t k = 0; k < previous.size(); ++k)
    for (std::size_t c = 0; c < total; ++c) {
      const Track& t = previous[k];
      double m = Mac(t.a.x, candidate(c).x, K);
      if (!t.complex) m = std::max(m, Mac(t.b.x, candidate(c).x, K));
      scores.push_back({m, k, c});
    }
  std::stable_sort(scores.begin(), scores.end(),
                   [](const Score& u, const Score& v) { return u.mac > v.mac; });
  std::vector<int> free_slots;
  for (const Track& t : previous) free_slots.push_back(t.single ? 1 : 2);
  std::vector<bool> used(total, false);
  std::vector<std::vector<std::size_t>> got(previous.size());
  double worst = 1.0;
  for (const Score& sc : scores) {
    if (used[sc.candidate]) continue;
    const int need = sc.candidate < nc ? 2 : 1;
    if (free_slots[sc.mode] < need) continue;
    if (need == 2 && free_slots[sc.mode] != 2) continue;
    used[sc.candidate] = true;
    free_slots[sc.mode] -= need;
    got[sc.mode].push_back(sc.candidate);
    worst = std::min(worst, sc.mac);
  }
  for (int f : free_slots)
    if (f != 0) return false;
  if (!force && worst < kMinMac) return false;
  out->assign(previous.size(), Track{});
  // Roots that no mode took have come in from infinity (a rate term that
  // vanished at the previous pressure): new modes.
  for (std::size_t cand = 0; cand < total; ++cand)
    if (!used[cand]) {
      const Root& r = candidate(cand);
      if (cand < nc)
        out->push_back({true, r, Root{std::conj(r.lambda), r.x.conjugate()}, false});
      else
        out->push_back({false, r, r, true});
    }
  for (std::size_t k = 0; k < previous.size(); ++k) {
    Track& t = (*out)[k];
    if (previous[k].single) {
      t.complex = false;
      t.single = true;
      t.a = t.b = candidate(got[k][0]);
    } else if (got[k].size() == 1) {
      t.complex = true;
      t.a = candidate(got[k][0]);
      t.b = Root{std::conj(t.a.lambda), t.a.x.conjugate()};
    } else {
      t.complex = false;
      t.a = candidate(got[k][0]);
      t.b = candidate(got[k][1]);
      if (t.b.lambda.real() > t.a.lambda.real()) std::swap(t.a, t.b);
    }
  }
  return true;
}

// The modes at the first pressure: complex pairs, and real roots paired by
// their eigenvectors, ordered by natural frequency.
std::vector<Track> InitialTracks(const Spectrum& s, const Eigen::MatrixXd& K) {
  std::vector<Track> t;
  for (const Root& r : s.complex)
    t.push_back({true, r, Root{std::conj(r.lambda), r.x.conjugate()}, false});
  std::vector<bool> used(s.real.size(), false);
  for (std::size_t i = 0; i < s.real.size(); ++i) {
    if (used[i]) continue;
    used[i] = true;
    std::size_t best = i;
    double m = -1.0;
    for (std::size_t j = 0; j < s.real.size(); ++j)
      if (!used[j] && Mac(s.real[i].x, s.real[j].x, K) > m) {
        m = Mac(s.real[i].x, s.real[j].x, K);
        best = j;
      }
    if (best == i) {  // unpaired: a first-order motion
      t.push_back({false, s.real[i], s.real[i], true});
      continue;
    }
    used[best] = true;
    Track tr{false, s.real[i], s.real[best], false};
    if (tr.b.lambda.real() > tr.a.lambda.real()) std::swap(tr.a, tr.b);
    t.push_back(tr);
  }
  std::stable_sort(t.begin(), t.end(), [](const Track& u, const Track& v) {
    return NaturalFrequency(u) < NaturalFrequency(v);
  });
  return t;
}

// Sign of det(-F_q) by LU (no overflow).
int DetSign(const Eigen::MatrixXd& Fq) {
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(-Fq);
  double s = static_cast<double>(lu.permutationP().determinant());
  for (Eigen::Index i = 0; i < Fq.rows(); ++i) s *= lu.matrixLU()(i, i) > 0.0 ? 1.0 : -1.0;
  return s > 0.0 ? 1 : -1;
}

bool Flutters(const Spectrum& s) {
  for (const Root& r : s.complex)
    if (r.lambda.real() > 1e-9 * std::abs(r.lambda)) return true;
  return false;
}

// The first q in (lo, hi] where `bad` becomes true (bad(lo) false,
// bad(hi) true), to 1e-10 relative.
double Bisect(double lo, double hi, const std::function<bool(double)>& bad) {
  for (int it = 0; it < 200 && hi - lo > 1e-10 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (bad(mid) ? hi : lo) = mid;
  }
  return hi;
}

// The tracking grid from q = 0: it holds every output pressure, with at
// most 40 steps between outputs.
std::vector<double> TrackingGrid(const std::vector<double>& outputs) {
  std::vector<double> grid = {0.0};
  for (double q : outputs) {
    const double last = grid.back();
    const int steps =
        q > last ? std::max(1, static_cast<int>(std::ceil(40.0 * (q - last) / std::max(q, 1e-300)))) : 0;
    for (int k = 1; k <= steps; ++k) grid.push_back(last + (q - last) * k / steps);
  }
  return grid;
}

// One output pressure's roots of the first `count` tracked modes: the
// damped and undamped frequencies and damping ratio of a complex pair, or
// of two real roots (omega_n^2 = la lb, zeta = -(la + lb) / (2 omega_n)).
void RecordModes(double q, const Linear& lin, const std::vector<Track>& t, std::size_t count,
                 AeroelasticResult& res) {
  res.q_Pa.push_back(q);
  res.trimmed.push_back(lin.trimmed);
  res.equilibrium_residual.push_back(lin.trimmed ? lin.residual : kNaN);
  const std::size_t before = res.q_Pa.size() - 1;
  for (std::size_t k = 0; k < std::min(count, t.size()); ++k) {
    const Track& tr = t[k];
    if (k == res.modes.size()) {  // a mode that came in at a higher q
      AeroelasticMode fresh;
      fresh.structural_frequency_Hz = kNaN;
      fresh.frequency_Hz.assign(before, kNaN);
      fresh.undamped_frequency_Hz.assign(before, kNaN);
      fresh.damping_ratio.assign(before, kNaN);
      fresh.real_part.assign(before, kNaN);
      fresh.overdamped.assign(before, false);
      fresh.roots.assign(before, {cd(kNaN), cd(kNaN)});
      res.modes.push_back(fresh);
    }
    AeroelasticMode& m = res.modes[k];
    m.roots.emplace_back(tr.a.lambda, tr.b.lambda);
    m.overdamped.push_back(!tr.complex && !tr.single);
    if (tr.single) {
      m.frequency_Hz.push_back(0.0);
      m.undamped_frequency_Hz.push_back(kNaN);
      m.damping_ratio.push_back(kNaN);
      m.real_part.push_back(tr.a.lambda.real());
    } else if (tr.complex) {
      const double wn = std::abs(tr.a.lambda);
      m.frequency_Hz.push_back(std::fabs(tr.a.lambda.imag()) / kTwoPi);
      m.undamped_frequency_Hz.push_back(wn / kTwoPi);
      m.damping_ratio.push_back(-tr.a.lambda.real() / wn);
      m.real_part.push_back(tr.a.lambda.real());
    } else {
      const double la = tr.a.lambda.real(), lb = tr.b.lambda.real();
      // A root within roundoff of zero (at q_D itself) is zero: omega_n = 0
      // and no damping ratio, rather than the ratio of two roundoffs.
      const double small = std::min(std::fabs(la), std::fabs(lb));
      const double p = small <= 1e-7 * std::max(std::fabs(la), std::fabs(lb)) ? 0.0 : la * lb;
      m.frequency_Hz.push_back(0.0);
      m.undamped_frequency_Hz.push_back(p > 0.0 ? std::sqrt(p) / kTwoPi : p == 0.0 ? 0.0 : kNaN);
      m.damping_ratio.push_back(p > 0.0 ? -(la + lb) / (2.0 * std::sqrt(p)) : kNaN);
      m.real_part.push_back(std::max(la, lb));
    }
  }
}

// Follows the tracks from q0 to q1, halving the step (at most kMaxHalvings
// times) where the roots cannot be matched; `lin` and `sp` end as q1's.
std::vector<Track> AdvanceTracks(const FrozenFlow& flow, const Eigen::MatrixXd& K, double q0,
                                 const std::vector<Track>& t0, double q1, int depth, Linear* lin, Spectrum* sp,
                                 int& evaluations) {
  *lin = flow.At(q1);
  ++evaluations;
  *sp = Solve(*lin);
  std::vector<Track> t1;
  if (Match(t0, *sp, K, depth >= kMaxHalvings, &t1)) return t1;
  if (depth >= kMaxHalvings)
    throw NumericalError(fmt::format("the modes could not be followed from q = {:.6g} to "
                                     "{:.6g} Pa (fewer finite roots: the mass matrix with the "
                                     "aerodynamic acceleration terms may turn singular)",
                                     q0, q1));
  const double mid = 0.5 * (q0 + q1);
  Linear lm;
  Spectrum sm;
  const std::vector<Track> tm = AdvanceTracks(flow, K, q0, t0, mid, depth + 1, &lm, &sm, evaluations);
  return AdvanceTracks(flow, K, mid, tm, q1, depth + 1, lin, sp, evaluations);
}

// Divergence: the first sign change of det(-F_q) on [0, q_search], found
// on 64 intervals and bisected.
void FindDivergence(const FrozenFlow& flow, double q_search, AeroelasticResult& res) {
  res.q_search_Pa = q_search;
  if (!(q_search > 0.0)) return;
  auto diverged = [&](double q) { return DetSign(flow.At(q, false).Fq) < 0; };
  constexpr int kScan = 64;
  if (diverged(0.0)) {
    res.q_divergence_Pa = 0.0;
    return;
  }
  double lo = 0.0;
  for (int k = 1; k <= kScan; ++k) {
    const double q = q_search * k / kScan;
    if (diverged(q)) {
      res.q_divergence_Pa = Bisect(lo, q, diverged);
      return;
    }
    lo = q;
  }
}

}  // namespace

AeroelasticResult SolveAeroelastic(const Problem& problem, const BeamModel& model,
                                   const AeroSystem& system, const Eigen::MatrixXd& C,
                                   const AeroelasticRequest& request) {
  AeroelasticResult res;
  res.alpha_p_rad = request.alpha_p_rad;
  res.V_mps = request.V_mps;
  const DampingSettings& d = request.settings.damping;
  res.friction_ignored = d.fcof.Any() || d.fcom.Any() || d.coulomb_force.Any() ||
                         d.coulomb_moment.Any();
  const FrozenFlow flow(problem, model, system, C, request);
  const Eigen::MatrixXd K = C.inverse();

  const std::vector<double> grid = TrackingGrid(request.q_Pa);
  Linear L = flow.At(0.0);
  ++res.tracking_points;
  Spectrum s = Solve(L);
  res.generalized = s.generalized;
  res.infinite_roots = s.infinite;
  std::vector<Track> tracks = InitialTracks(s, K);
  res.finite_modes = static_cast<int>(tracks.size());
  const auto count = static_cast<std::size_t>(request.count);
  for (std::size_t k = 0; k < std::min(count, tracks.size()); ++k) {
    res.modes.emplace_back();
    res.modes.back().structural_frequency_Hz = NaturalFrequency(tracks[k]) / kTwoPi;
  }
  auto is_output = [&](double q) {
    return std::find(request.q_Pa.begin(), request.q_Pa.end(), q) != request.q_Pa.end();
  };
  // The state's theta_1 is that of the model lump (the first body's).
  const int model_dof = system.n + (system.bodies.empty() ? 0 : system.bodies.front().lump);
  auto record_point = [&](double q, const Linear& lin, const std::vector<Track>& t) {
    RecordModes(q, lin, t, count, res);
    res.theta_1_rad.push_back(lin.x(model_dof));
  };
  if (is_output(0.0)) record_point(0.0, L, tracks);
  bool flutter_found = false;
  for (std::size_t g = 1; g < grid.size(); ++g) {
    Linear lin;
    Spectrum sp;
    const std::vector<Track> next =
        AdvanceTracks(flow, K, grid[g - 1], tracks, grid[g], 0, &lin, &sp, res.tracking_points);
    if (!flutter_found && Flutters(sp)) {
      flutter_found = true;
      res.q_flutter_Pa = Bisect(grid[g - 1], grid[g], [&](double q) {
        Linear l2 = flow.At(q);
        return Flutters(Solve(l2));
      });
      for (std::size_t k = 0; k < next.size(); ++k)
        if (next[k].complex && next[k].a.lambda.real() > 1e-9 * std::abs(next[k].a.lambda)) {
          res.flutter_mode = static_cast<int>(k);
          break;
        }
    }
    tracks = next;
    res.infinite_roots = sp.infinite;
    res.generalized = res.generalized || sp.generalized;
    if (is_output(grid[g])) record_point(grid[g], lin, tracks);
  }
  res.finite_modes = static_cast<int>(tracks.size());
  FindDivergence(flow, request.q_search_Pa, res);
  return res;
}

PeakFlow FlowAtPeakQ(const Problem& problem) {
  PeakFlow p;
  if (!problem.aerodynamics) return p;
  const FlowHistories& f = problem.aerodynamics->flow;
  double t0 = 0.0, t1 = 1.0;
  if (problem.simulation) {
    t0 = problem.simulation->t_start_s;
    t1 = problem.simulation->t_end_s;
  } else if (f.q.IsBounded()) {
    t0 = f.q.Span().first;
    t1 = f.q.Span().second;
  }
  std::vector<double> times;
  for (int i = 0; i <= 4096; ++i) times.push_back(t0 + (t1 - t0) * i / 4096.0);
  for (double t : f.q.times())
    if (t >= t0 && t <= t1) times.push_back(t);
  std::sort(times.begin(), times.end());
  p.t_s = times.front();
  p.q_Pa = f.q.Value(p.t_s);
  for (double t : times) {
    const double q = f.q.Value(t);
    if (q > p.q_Pa) {
      p.q_Pa = q;
      p.t_s = t;
    }
  }
  p.V_mps = f.V.Value(p.t_s);
  p.alpha_p_rad = f.alpha_p.Value(p.t_s);
  return p;
}

}  // namespace sting

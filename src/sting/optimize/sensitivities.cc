// Analytic sensitivities of the optimiser's responses to the radius
// variables (r_start, r_end, r_hole of a section, and the fields that links
// make follow them). A length variable moves every station and is left to
// central differences, as are the converged-reference frequency, the
// transient and any load case with self-weight (whose loads change with the
// design).
//
// Section k, x0 its start, xi = (x - x0)/length, r(x) = r_s + (r_e - r_s) xi:
//   I = pi/4 (r^4 - r_h^4):  dI/dr_s = pi r^3 (1 - xi),  dI/dr_e = pi r^3 xi,
//                            dI/dr_h = -pi r_h^3;
//   d(1/EI)/dp = -(1/EI)^2 E dI/dp.
// Flexibility: C_ij = int m_i m_j / EI dx (+ joint springs, fixed), linear in
// 1/EI, so dC/dp = int m_i m_j d(1/EI)/dp dx (WeightedFlexibility).
// Tip deflection and rotation under fixed loads: the tip row of C (stations
// 0 and the load points) times the loads, so dz = dC(0, .) loads; the same
// for the max_tip_deflection and max_tip_rotation rows |v| / limit - 1:
// d = sign(v) dv / limit.
// Stress at the section's maximum x* (envelope theorem: x* moves, but the
// maximum's derivative is the partial one there): sigma = |M| r / I with M
// fixed, d sigma / dp = sigma (dr/dp / r - dI/dp / I).
// Mass of a frustum: rho pi L [(r_s^2 + r_s r_e + r_e^2)/3 - r_h^2]:
//   dm/dr_s = rho pi L (2 r_s + r_e)/3, dm/dr_e = rho pi L (r_s + 2 r_e)/3,
//   dm/dr_h = -2 rho pi L r_h.
// Lumped first frequency: K phi = lambda M phi, lambda = omega^2,
//   d lambda = phi^T (dK - lambda dM) phi / phi^T M phi,  dK = -K dC K,
// and K phi = lambda M phi gives phi^T dK phi = -lambda^2 (M phi)^T dC (M phi)
// without forming K. dM (the lumps' masses, inertias and cg offsets are
// integrals over the lumping segments) and the part of dC from the lumps'
// stations moving (each sting lump stands at its segment's mass centre) are
// taken by central differences of the lumping alone (and of C at the moved
// stations on the same beam), which cost no structural re-analysis.
// Wall (r_h + t)/r_min - 1 and envelope r(x^)/r_max(x^) - 1 differentiate
// directly at the radius and point that bind.
// Divergence: mu = 1/q_D is the largest real eigenvalue of C A; with phi
// and psi its right and left eigenvectors, d mu = psi^T d(C A) phi / psi^T phi,
// d(C A) = dC A + C dA, dC as above (the lumps' station motion included) and
// dA (the quasi-steady loads per unit q move with the lumps' stations, and
// with K through the axial force) by differences of the aerodynamic matrix
// alone. No divergence: the row is -1 whatever the design, derivative 0.
#include <algorithm>
#include <cmath>
#include <complex>
#include <functional>
#include <numbers>
#include <optional>

#include "sting/aero/aero_system.h"
#include "sting/aero/static_aeroelastic.h"
#include "sting/beam/beam_model.h"
#include "sting/beam/influence.h"
#include "sting/beam/lumping.h"
#include "sting/beam/modes.h"
#include "sting/beam/statics.h"
#include "sting/core/constants.h"
#include "sting/core/station.h"
#include "sting/optimize/evaluator.h"
#include "sting/optimize/failure_constraint.h"

namespace sting {
namespace {

struct FieldDerivative {
  double dr = 0.0;  // d r(x) / dp
  double dI = 0.0;  // d I(x) / dp
};

FieldDerivative AtX(const BeamModel& model, int k, DesignField f, double x) {
  const Section& s = model.section(k);
  const double xi = std::clamp((x - model.section_start(k)) / s.length_m, 0.0, 1.0);
  const double r = s.r_start_m + (s.r_end_m - s.r_start_m) * xi;
  FieldDerivative d;
  switch (f) {
    case DesignField::kRStart: d.dr = 1.0 - xi; d.dI = kPi * r * r * r * (1.0 - xi); break;
    case DesignField::kREnd: d.dr = xi; d.dI = kPi * r * r * r * xi; break;
    case DesignField::kRHole: d.dI = -kPi * s.r_hole_m * s.r_hole_m * s.r_hole_m; break;
    case DesignField::kLength: break;
  }
  return d;
}

double MassDerivative(const Section& s, DesignField f) {
  const double c = s.material.density_kg_per_m3 * kPi * s.length_m;
  switch (f) {
    case DesignField::kRStart: return c * (2.0 * s.r_start_m + s.r_end_m) / 3.0;
    case DesignField::kREnd: return c * (s.r_start_m + 2.0 * s.r_end_m) / 3.0;
    case DesignField::kRHole: return -2.0 * c * s.r_hole_m;
    case DesignField::kLength: return 0.0;
  }
  return 0.0;
}

const LoadCase* FindLoadCase(const Problem& p, const std::string& name) {
  for (const LoadCase& c : p.load_cases)
    if (c.name == name) return &c;
  return nullptr;
}

// The stations and the load vector of a load case whose loads the design
// does not change (no self-weight, every load on the sting), with the tip
// at station 0; false otherwise.
bool TipLoads(const Problem& p, const LoadCase& lc, std::vector<double>* stations,
              Eigen::VectorXd* loads) {
  if (lc.self_weight) return false;
  const double L = p.Length(), tol = StationTolerance(L);
  stations->assign(1, 0.0);
  auto index = [&](double x) {
    for (std::size_t i = 0; i < stations->size(); ++i)
      if (std::fabs((*stations)[i] - x) <= tol) return static_cast<int>(i);
    stations->push_back(x);
    return static_cast<int>(stations->size() - 1);
  };
  std::vector<std::pair<int, double>> forces, moments;
  for (const auto& f : lc.forces) {
    if (f.x_m < -tol) return false;
    if (f.x_m < L - tol) forces.emplace_back(index(f.x_m), f.fz_N);
  }
  for (const auto& m : lc.moments) {
    if (m.x_m < -tol) return false;
    if (m.x_m < L - tol) moments.emplace_back(index(m.x_m), m.my_Nm);
  }
  const auto n = static_cast<Eigen::Index>(stations->size());
  loads->setZero(2 * n);
  for (const auto& [i, v] : forces) (*loads)(i) += v;
  for (const auto& [i, v] : moments) (*loads)(n + i) += v;
  return true;
}

// The derivative of a constraint row that follows from the geometry at one
// station (wall, envelope, length, a load case's stress) with respect to a
// variable that drives `fields`; false where it has none analytically (a
// stress under self-weight, whose loads move with the design: differences).
bool GeometricRow(const ConstraintValue& c, const Problem& p, const OptimizeConstraints& oc,
                  const BeamModel& model,
                  const std::vector<std::pair<int, DesignField>>& fields, double* v) {
  switch (c.kind) {
    case ConstraintKind::kWall: {
      const Section& s = p.sections[static_cast<std::size_t>(c.section)];
      const double r_min = std::min(s.r_start_m, s.r_end_m);
      const double t_min = oc.min_wall_m.value_or(0.0);
      // (r_h + t) / r_min - 1 with t = max(t_min, 1e-3 r_min).
      const double num = s.r_hole_m + (t_min > 1e-3 * r_min ? t_min : 0.0);
      for (const auto& [k, f] : fields) {
        if (k != c.section) continue;
        if (f == DesignField::kRHole) *v += 1.0 / r_min;
        if (f == (c.start_is_min ? DesignField::kRStart : DesignField::kREnd))
          *v -= num / (r_min * r_min);
      }
      return true;
    }
    case ConstraintKind::kEnvelope:
      for (const auto& [k, f] : fields)
        if (k == c.section) *v += AtX(model, k, f, c.at_x_m).dr / c.limit;
      return true;
    case ConstraintKind::kLength: *v = 0.0; return true;
    case ConstraintKind::kStress: {
      const LoadCase* lc = FindLoadCase(p, c.load_case);
      if (!lc || lc->self_weight) return false;
      if (c.quantity > 0.0) {
        const SectionProperties sp = model.PropertiesAt(c.section, c.at_x_m);
        for (const auto& [k, f] : fields) {
          if (k != c.section) continue;
          const FieldDerivative fd = AtX(model, k, f, c.at_x_m);
          *v += (c.quantity / c.limit) *
                (fd.dr / sp.outer_radius_m - fd.dI / sp.second_moment_m4);
        }
      }
      return true;
    }
    default: return false;
  }
}

using Fields = std::vector<std::pair<int, DesignField>>;
using InvEIWeight = std::function<double(int section, double x, double inv_EI)>;

// d(1/EI)/dp along the sting, for a variable that drives `fields`.
InvEIWeight InvEIDerivative(const BeamModel& model, const Fields& fields) {
  return [&model, &fields](int section, double xx, double inv_EI) {
    double dI = 0.0;
    for (const auto& [k, f] : fields)
      if (k == section) dI += AtX(model, k, f, xx).dI;
    return -inv_EI * inv_EI * model.section(section).material.youngs_modulus_Pa * dI;
  };
}

// The design moved by -h and +h in variable i, h = 1e-6 of its range.
struct Perturbed {
  double h;
  Problem plus, minus;
};

Perturbed Perturb(const DesignSpace& space, const Eigen::VectorXd& x, int i) {
  const double h = 1e-6 * (space.upper()(i) - space.lower()(i));
  Eigen::VectorXd xp = x, xm = x;
  xp(i) += h;
  xm(i) -= h;
  return {h, space.Apply(xp), space.Apply(xm)};
}

std::vector<double> Stations(const std::vector<Lump>& lumps) {
  std::vector<double> s;
  for (const auto& l : lumps) s.push_back(l.x_m);
  return s;
}

// A tip objective term's flexibility row: the tip response under fixed
// loads is C(0 or n, .) loads, with its derivative dC(0 or n, .) loads.
struct TipRow {
  std::vector<double> stations;
  Eigen::VectorXd loads;
  double z = 0.0, theta = 0.0;
  bool ok = false;  // the loads are fixed and the numbers those of the statics
};

// The tip row of `load_case` whose deflection (`is_z`) or rotation must
// have the magnitude `statics` (the evaluation's), else not ok: the loads
// move with the design, or the numbers are not the statics'.
TipRow SolveTipRow(const Problem& p, const BeamModel& model, const std::string& load_case, bool is_z,
                   double statics) {
  TipRow tip;
  const LoadCase* lc = FindLoadCase(p, load_case);
  if (!lc || !TipLoads(p, *lc, &tip.stations, &tip.loads)) return tip;
  const Eigen::MatrixXd C = FlexibilityMatrix(model, tip.stations);
  const auto ns = static_cast<Eigen::Index>(tip.stations.size());
  tip.z = C.row(0).dot(tip.loads);
  tip.theta = C.row(ns).dot(tip.loads);
  tip.ok = std::fabs(std::fabs(is_z ? tip.z : tip.theta) - statics) <= 1e-8 * std::max(std::fabs(statics), 1e-30);
  return tip;
}

// One row per tip objective term, in the terms' order.
std::vector<TipRow> TipRows(const Problem& p, const BeamModel& model, const OptimizeSettings& o,
                            const Evaluation& e) {
  std::vector<TipRow> tips;
  for (const auto& t : o.objective) {
    if (t.kind != ObjectiveKind::kTipDeflection && t.kind != ObjectiveKind::kTipRotation) continue;
    const bool is_z = t.kind == ObjectiveKind::kTipDeflection;
    tips.push_back(SolveTipRow(p, model, t.load_case, is_z, is_z ? e.tip_deflection_m : e.tip_rotation_rad));
  }
  return tips;
}

// The tip row of a max_tip_deflection / max_tip_rotation constraint row
// (not ok for other rows, or a load case whose loads move with the design).
TipRow ConstraintTip(const Problem& p, const BeamModel& model, const ConstraintValue& c) {
  if (c.kind != ConstraintKind::kTipDeflection && c.kind != ConstraintKind::kTipRotation) return {};
  return SolveTipRow(p, model, c.load_case, c.kind == ConstraintKind::kTipDeflection, c.quantity);
}

// The lumped first frequency f = sqrt(lambda)/(2 pi) and its derivative
// (the header's d lambda formula).
class LumpedFrequencySensitivity {
 public:
  // Solves the mode when `asked`; ok() when it matches the evaluation's.
  LumpedFrequencySensitivity(const Problem& p, const BeamModel& model, const Evaluation& e, bool asked) {
    if (!asked) return;
    const std::vector<Lump> lumps = BuildLumps(p, model);
    stations_ = Stations(lumps);
    const Eigen::MatrixXd M = LumpedMassMatrix(lumps);
    const ModalResult modes = SolveLumpedModes(FlexibilityMatrix(model, stations_), M, stations_, 1);
    if (modes.frequencies_Hz.empty()) return;
    phi_ = modes.shapes.col(0);
    Mphi_ = M * phi_;
    modal_mass_ = phi_.dot(Mphi_);
    const double w = 2.0 * kPi * modes.frequencies_Hz[0];
    lambda_ = w * w;
    ok_ = modal_mass_ > 0.0 && std::fabs(modes.frequencies_Hz[0] - e.frequency_Hz) <= 1e-9 * e.frequency_Hz;
  }

  // df/dx_i, or nothing where the lumping changes its number of DOFs.
  std::optional<double> Derivative(const DesignSpace& space, const Eigen::VectorXd& x, int i,
                                   const BeamModel& model, const InvEIWeight& weight) const {
    if (!ok_) return std::nullopt;
    Eigen::MatrixXd dC = WeightedFlexibility(model, stations_, weight);
    // dM, and the lumps' stations (each segment's mass centre) moving with
    // the radii, by central differences of the lumping alone.
    const Perturbed d = Perturb(space, x, i);
    const std::vector<Lump> lp = BuildLumps(d.plus, BeamModel(d.plus)), lm = BuildLumps(d.minus, BeamModel(d.minus));
    const Eigen::MatrixXd Mp = LumpedMassMatrix(lp), Mm = LumpedMassMatrix(lm);
    if (Mp.rows() != phi_.size() || Mm.rows() != phi_.size()) return std::nullopt;
    const Eigen::MatrixXd dM = (Mp - Mm) / (2.0 * d.h);
    const std::vector<double> sp = Stations(lp), sm = Stations(lm);
    if (sp != stations_ || sm != stations_)
      dC += (FlexibilityMatrix(model, sp) - FlexibilityMatrix(model, sm)) / (2.0 * d.h);
    const double dlambda = (-lambda_ * lambda_ * Mphi_.dot(dC * Mphi_) - lambda_ * phi_.dot(dM * phi_)) / modal_mass_;
    return dlambda / (4.0 * kPi * std::sqrt(lambda_));
  }

 private:
  bool ok_ = false;
  std::vector<double> stations_;
  Eigen::VectorXd phi_, Mphi_;
  double lambda_ = 0.0, modal_mass_ = 0.0;
};

// The divergence eigenvalue mu = 1/q_D of C A (right eigenvector phi_D,
// left psi_D): d mu = psi^T (dC A + C dA) phi / psi^T phi.
class DivergenceSensitivity {
 public:
  DivergenceSensitivity(const Problem& p, const BeamModel& model, bool asked) {
    if (!asked) return;
    const std::vector<Lump> lumps = BuildLumps(p, model);
    stations_ = Stations(lumps);
    const InfluenceResult inf = ComputeInfluence(model, stations_);
    const AeroSystem sys = BuildAeroSystem(p, model, lumps, inf.K);
    alpha_p_ = p.aerodynamics->flow.alpha_p.Value(0.0);
    const DivergenceResult d = SolveDivergence(sys, inf.C, inf.K, alpha_p_, p.aerodynamics->q_max_Pa);
    diverges_ = d.diverges;
    ok_ = !d.diverges;  // no divergence: g = -1 whatever the design
    if (!d.diverges) return;
    C_ = inf.C;
    A_ = d.A;
    phi_ = d.shape;
    const double mu = 1.0 / d.q_divergence_Pa;
    const Eigen::MatrixXd CA = inf.C * d.A;
    const Eigen::EigenSolver<Eigen::MatrixXd> es(CA.transpose(), true);
    if (es.info() != Eigen::Success) return;
    Eigen::Index best = 0;
    for (Eigen::Index k = 1; k < es.eigenvalues().size(); ++k)
      if (std::abs(es.eigenvalues()(k) - mu) < std::abs(es.eigenvalues()(best) - mu)) best = k;
    const std::complex<double> lam = es.eigenvalues()(best);
    const Eigen::VectorXcd v = es.eigenvectors().col(best);
    if (std::abs(lam - mu) <= 1e-8 * std::abs(mu) && v.imag().norm() <= 1e-10 * v.norm()) {
      psi_ = v.real();
      denominator_ = psi_.dot(phi_);
      ok_ = std::fabs(denominator_) > 1e-8 * psi_.norm() * phi_.norm();
    }
  }

  // dmu/dx_i: dC analytic (with the lumps' station motion), dA by
  // differences of the aerodynamic matrix alone; 0 without divergence.
  std::optional<double> Derivative(const DesignSpace& space, const Eigen::VectorXd& x, int i,
                                   const BeamModel& model, const InvEIWeight& weight) const {
    if (!ok_) return std::nullopt;
    if (!diverges_) return 0.0;
    const Perturbed d = Perturb(space, x, i);
    const BeamModel bp(d.plus), bm(d.minus);
    const std::vector<Lump> lp = BuildLumps(d.plus, bp), lm = BuildLumps(d.minus, bm);
    const std::vector<double> sp = Stations(lp), sm = Stations(lm);
    if (sp.size() != stations_.size() || sm.size() != stations_.size()) return std::nullopt;
    Eigen::MatrixXd dC = WeightedFlexibility(model, stations_, weight);
    if (sp != stations_ || sm != stations_)
      dC += (FlexibilityMatrix(model, sp) - FlexibilityMatrix(model, sm)) / (2.0 * d.h);
    const InfluenceResult ip = ComputeInfluence(bp, sp), im = ComputeInfluence(bm, sm);
    const AeroSystem ap = BuildAeroSystem(d.plus, bp, lp, ip.K), am = BuildAeroSystem(d.minus, bm, lm, im.K);
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(A_.rows());
    const Eigen::MatrixXd dA =
        (EvaluateStaticAero(ap, 1.0, alpha_p_, zero).dQdq - EvaluateStaticAero(am, 1.0, alpha_p_, zero).dQdq) /
        (2.0 * d.h);
    return psi_.dot((dC * A_ + C_ * dA) * phi_) / denominator_;
  }

 private:
  bool ok_ = false, diverges_ = false;
  std::vector<double> stations_;
  Eigen::MatrixXd C_, A_;
  Eigen::VectorXd phi_, psi_;
  double denominator_ = 0.0, alpha_p_ = 0.0;
};

// The derivatives one variable gives the families that need an analysis.
struct VariableDerivatives {
  double mass = 0.0;
  std::optional<double> frequency;   // the lumped first frequency's
  std::optional<double> divergence;  // of mu = 1/q_D
};

// The weighted objective's derivative, or nothing where a term has none
// analytically.
std::optional<double> ObjectiveDerivative(const OptimizeSettings& o, const std::vector<double>& scales,
                                          const std::vector<TipRow>& tips, const BeamModel& model,
                                          const InvEIWeight& weight, const VariableDerivatives& d) {
  double dJ = 0.0;
  std::size_t tip_index = 0;
  for (std::size_t k = 0; k < o.objective.size(); ++k) {
    const ObjectiveTerm& t = o.objective[k];
    const double c = t.weight / scales[k];
    switch (t.kind) {
      case ObjectiveKind::kTipDeflection:
      case ObjectiveKind::kTipRotation: {
        const TipRow& tip = tips[tip_index++];
        if (!tip.ok) return std::nullopt;
        const Eigen::MatrixXd dC = WeightedFlexibility(model, tip.stations, weight);
        const auto ns = static_cast<Eigen::Index>(tip.stations.size());
        const bool is_z = t.kind == ObjectiveKind::kTipDeflection;
        const double v = is_z ? tip.z : tip.theta;
        const double dv = dC.row(is_z ? 0 : ns).dot(tip.loads);
        dJ += c * (v < 0 ? -dv : dv);
        break;
      }
      case ObjectiveKind::kMass: dJ += c * d.mass; break;
      case ObjectiveKind::kFrequency:
        if (t.frequency_model != FrequencyModel::kLumped || !d.frequency) return std::nullopt;
        dJ -= c * *d.frequency;
        break;
      default: return std::nullopt;
    }
  }
  return dJ;
}

}  // namespace

void Evaluator::AnalyticGradients(const Eigen::VectorXd& x, const Evaluation& e,
                                  Eigen::VectorXd* grad, Eigen::MatrixXd* J,
                                  std::vector<std::vector<char>>* done) const {
  const OptimizeSettings& o = *space_.base().optimize;
  const OptimizeConstraints& oc = o.constraints;
  Problem p = space_.Apply(x);
  // The analyses kept a wall where a hole reached its radius: there the
  // responses no longer follow the design smoothly; differences decide.
  for (const Section& s : p.sections)
    if (s.r_hole_m >= (1.0 - 1e-3) * std::min(s.r_start_m, s.r_end_m)) return;
  const BeamModel model(p);
  const int n = space_.size();
  const std::size_t m = e.constraints.size();

  const std::vector<TipRow> tips = TipRows(p, model, o, e);
  const bool lumped_frequency =
      (oc.min_frequency_Hz && oc.frequency_model == FrequencyModel::kLumped) ||
      std::any_of(o.objective.begin(), o.objective.end(), [](const ObjectiveTerm& t) {
        return t.kind == ObjectiveKind::kFrequency && t.frequency_model == FrequencyModel::kLumped;
      });
  const LumpedFrequencySensitivity frequency(p, model, e, lumped_frequency);
  const DivergenceSensitivity divergence(p, model, oc.min_divergence_margin && p.aerodynamics);
  // The failure-probability rows, value and gradient together.
  std::vector<Fields> driven;
  for (int i = 0; i < n; ++i) driven.push_back(space_.driven(i));
  const std::vector<FailureConstraintRow> failure = FailureProbabilityConstraint(p, model, oc, &driven);
  std::vector<TipRow> constraint_tips;
  for (const ConstraintValue& c : e.constraints) constraint_tips.push_back(ConstraintTip(p, model, c));

  for (int i = 0; i < n; ++i) {
    const Fields& fields = space_.driven(i);
    if (std::any_of(fields.begin(), fields.end(), [](const auto& f) { return f.second == DesignField::kLength; }))
      continue;
    auto& d = (*done)[static_cast<std::size_t>(i)];
    const InvEIWeight weight = InvEIDerivative(model, fields);
    VariableDerivatives dv;
    for (const auto& [k, f] : fields) dv.mass += MassDerivative(p.sections[static_cast<std::size_t>(k)], f);
    dv.frequency = frequency.Derivative(space_, x, i, model, weight);
    dv.divergence = divergence.Derivative(space_, x, i, model, weight);
    if (const auto dJ = ObjectiveDerivative(o, scales_, tips, model, weight, dv)) {
      (*grad)(i) = *dJ;
      d[0] = 1;
    }
    for (std::size_t j = 0; j < m; ++j) {
      const ConstraintValue& c = e.constraints[j];
      double v = 0.0;
      bool ok = true;
      switch (c.kind) {
        case ConstraintKind::kWall:
        case ConstraintKind::kEnvelope:
        case ConstraintKind::kLength:
        case ConstraintKind::kStress: ok = GeometricRow(c, p, oc, model, fields, &v); break;
        case ConstraintKind::kFailureProbability: {
          const auto row = std::find_if(failure.begin(), failure.end(), [&](const auto& r) {
            return r.value.name == c.name;
          });
          ok = row != failure.end() && row->analytic[static_cast<std::size_t>(i)];
          if (ok) v = row->gradient[static_cast<std::size_t>(i)];
          break;
        }
        case ConstraintKind::kMass: v = dv.mass / c.limit; break;
        case ConstraintKind::kDivergence:
          ok = dv.divergence.has_value();
          if (ok) v = (1.0 + *oc.min_divergence_margin) * p.aerodynamics->q_max_Pa * *dv.divergence;
          break;
        case ConstraintKind::kFrequency:
          // Analytic for the lumped frequency; the reference's by differences.
          ok = oc.frequency_model == FrequencyModel::kLumped && dv.frequency.has_value();
          if (ok) v = -*dv.frequency / c.limit;
          break;
        case ConstraintKind::kSettling:
        case ConstraintKind::kTransientStress:
          ok = false;  // the transient's: by differences
          break;
        case ConstraintKind::kTipDeflection:
        case ConstraintKind::kTipRotation: {
          // g = |v| / limit - 1, v = C(tip, .) loads: dg = sign(v) dC(tip, .) loads / limit.
          const TipRow& tip = constraint_tips[j];
          ok = tip.ok;
          if (!ok) break;
          const Eigen::MatrixXd dC = WeightedFlexibility(model, tip.stations, weight);
          const bool is_z = c.kind == ConstraintKind::kTipDeflection;
          const double value = is_z ? tip.z : tip.theta;
          const double dvalue = dC.row(is_z ? 0 : static_cast<Eigen::Index>(tip.stations.size())).dot(tip.loads);
          v = (value < 0 ? -dvalue : dvalue) / c.limit;
          break;
        }
      }
      if (ok) {
        (*J)(static_cast<Eigen::Index>(j), i) = v;
        d[j + 1] = 1;
      }
    }
  }
}

}  // namespace sting

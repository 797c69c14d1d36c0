// Transient planar motion of the lumped sting-model system (the report's
// SMD2NDOF, Section 2.5): 2n coordinates q = (z_1..z_n, theta_1..theta_n)
// relative to a sting frame that pitches by alpha_p(t) about the pitch centre
// and translates with the support (x_o(t), z_o(t)).
//
// Derivation (Lagrange, Eq. 12). Inertial axes X (downstream, along the
// tunnel) and Z (up); the sting frame has e_x = (cos a, -sin a) and
// e_z = (sin a, cos a), a = alpha_p, so that a nose-up alpha_p raises the
// model end (x < x_pc). The pivot P(t) = P_0 + (x_o, z_o). Lump i stands at
// s_i = x_i - x_pc along e_x, deflects z_i along e_z and turns by theta_i; its
// particles sit at (xi, zeta) in body axes b_x = (cos f, -sin f),
// b_z = (sin f, cos f), f = a + theta_i:
//   r = P + s e_x + z e_z + xi b_x + zeta b_z.
// With de_x/dt = -a' e_z, de_z/dt = a' e_x (likewise for b with f'),
//   v_O = P' + z a' e_x + (z' - s a') e_z   (the station),
//   T_i = 1/2 m |v_O|^2 + f' v_O . c + 1/2 I f'^2,
//   c = m (zb b_x - xb b_z), d = m (xb b_x + zb b_z),
// with (xb, zb) the cg offset and I the pitch inertia about the station.
// Since dc/df = -d and dd/df = c, Lagrange's equations reduce to Newton's law
// for the cg along e_z and the moment equation about the station:
//   m a_O.e_z + f'' c.e_z - f'^2 d.e_z = Q_z,     a_O.c + I f'' = Q_theta,
//   a_O.e_x = P''.e_x + 2 z' a' + z a'' - s a'^2,
//   a_O.e_z = P''.e_z + z'' - s a'' - z a'^2.
// In sting-frame components c = m (r e_x - p e_z), d = m (p e_x + r e_z),
// p = xb cos(theta) + zb sin(theta), r = zb cos(theta) - xb sin(theta):
//   m z'' - m p theta'' = Q_z - m a_z0 + m p a'' + m r f'^2
//  -m p z'' + I theta'' = Q_theta - m r A_x0 + m p a_z0 - I a''
// with a_z0 = P''.e_z - s a'' - z a'^2 and A_x0 = a_O.e_x: the report's
// Eqs. 35, 36 (m12 = -(xb m cos + zb m sin), Eq. 36b), with the support
// accelerations projected on the pitched frame, which the printed Eq. 36f
// leaves unprojected, and RHSF used in Eq. 38b where the print has RHSM twice.
//
// Generalized forces Q: the elastic -K q; viscous damping -C_d q' (modal or
// Rayleigh); gravity when asked, -m g cos(a) and m g (r sin a + p cos a);
// the quasi-steady aerodynamics of aero_system.h with the rate terms of
// Eqs. 23, 27, 29 to 31:
//   u = z_b' - s_b a' + P'.e_z              (normal velocity of the body point)
//   alpha_T = a + theta - u / (V cos a)     (Eq. 29)
//   alpha_T' = a' + theta' - u'/(V cos a) + u (V' cos a - V a' sin a)/(V cos a)^2
//   u' = z_b'' - s_b a'' + P''.e_z + a' P'.e_x                       (Eq. 30)
//   q_r = a' + theta'                                                 (Eq. 31)
// The z_b'' inside alpha_T' multiplies C_N_alphadot: that part moves to the
// left (the report's Eqs. 37a, 37d), and with sting airloads C_j N_T1 it
// couples the sting lumps to the model's acceleration. Measured model loads
// N_T1(t), M_T1(t), when given, replace the model's quasi-steady N and M.
// Structural friction: per DOF, a plain Coulomb magnitude or the report's
// law (Eq. 34) FCOF_i |(K q)_i| (FCOM for moments), read as the issue asks:
// the printed q-dot inside the sums contradicts the text, which defines them
// as the elastic restoring force and moment. The sign function is treated
// exactly, as stick-slip: a slipping DOF feels -F sign(v) with the sign held
// through a step; a velocity reversal is located on the dense output and
// there the DOF sticks (v = 0, a = 0, the friction is the reaction) while the
// reaction stays within F, and breaks away when it exceeds F.
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "sting/aero/aero_system.h"
#include "sting/beam/beam_model.h"
#include "sting/beam/lumping.h"
#include "sting/model/problem.h"

namespace sting {

struct ModalResult;  // beam/modes.h

struct SeriesSummary {
  double peak = 0.0;          // the value of largest magnitude
  double time_of_peak = 0.0;
  double mean = 0.0;          // over the data window
  // Half the peak-to-peak of the signal less its least-squares line over the
  // window.
  double oscillation_amplitude = 0.0;
  // One over the median interval between upward zero crossings of the
  // detrended signal in the window (EstimateFrequency); NaN, and the
  // amplitude too, when the window holds less than two full cycles, with
  // the reason in oscillation_note.
  double frequency_hz = 0.0;
  double window_cycles = 0.0;  // the window's length over the period (NaN: none)
  std::string oscillation_note;
  // The last time |x - mean| exceeds the settling amplitude (t_start if
  // never; NaN if the last sample still does).
  double settling_time = 0.0;
  double window_worst_deviation = 0.0;  // max |x - mean| in the window
};

// Column k is the state at output k; r.q[k](i) reads like a vector of
// vectors, stored in one block (no allocation per sample).
class StateSeries {
 public:
  // Keeps the storage when it is large enough (a result reused run after run).
  void Reserve(Eigen::Index rows, Eigen::Index cols) {
    if (data_.rows() != rows || data_.cols() < cols) data_.resize(rows, cols);
    count_ = 0;
  }
  void Push(const Eigen::VectorXd& x) {
    if (count_ == data_.cols()) data_.conservativeResize(x.size(), std::max<Eigen::Index>(8, 2 * count_));
    data_.col(count_++) = x;
  }
  Eigen::MatrixXd::ConstColXpr operator[](std::size_t k) const {
    return data_.col(static_cast<Eigen::Index>(k));
  }
  Eigen::MatrixXd::ConstColXpr back() const { return data_.col(count_ - 1); }
  std::size_t size() const { return static_cast<std::size_t>(count_); }

 private:
  Eigen::MatrixXd data_;
  Eigen::Index count_ = 0;
};

// The Weibull failure probability over a run (transient_failure.cc): the
// largest instantaneous value over the recorded samples, its time, and the
// value of the pointwise stress envelope over the run (an upper bound, the
// run's failure probability for a strength that does not depend on time).
struct RunFailureProbability {
  double value = 0.0, time = 0.0, envelope = 0.0;
};

struct TransientResult {
  int n = 0;
  std::vector<double> t;
  StateSeries q;  // per output: z_1..z_n, theta_1..theta_n
  StateSeries v;  // their rates
  std::vector<double> alpha_T1, alpha_plunge1, z_nose, root_moment, max_stress;
  std::vector<double> max_stress_x;
  SeriesSummary theta_1, z_1;
  double peak_stress = 0.0, peak_stress_time = 0.0, peak_stress_x = 0.0;
  double peak_stress_margin = 0.0;
  int peak_stress_section = 0;
  // The smallest margin allowable / stress - 1 anywhere, any time (it
  // differs from the peak stress's where materials differ).
  double min_margin = std::numeric_limits<double>::infinity();
  double min_margin_time = 0.0, min_margin_x = 0.0;
  int min_margin_section = 0;
  std::pair<double, double> window;
  double settling_amplitude_rad = 0.0;
  bool diverged = false;
  std::string message;
  long steps = 0, rhs_evaluations = 0, friction_events = 0;
  // Empty when no section has a Weibull strength.
  std::optional<RunFailureProbability> failure_probability;
  // Back to the empty result, keeping the series' memory.
  void Reset();
};

// The scratch space of the right-hand side, so that an evaluation
// allocates nothing: one per simulation in progress. A TransientModel is
// immutable once built, so one model serves any number of threads at once,
// each with its own workspace (Simulate makes one per run; the overloads
// without one make a fresh one per call).
struct TransientWorkspace {
  Eigen::VectorXd q, v, f, fr, moments, Kq;
  std::vector<Eigen::Matrix2d> block;
  Eigen::MatrixXd coupling, MPhi, Mr, MZ;
  Eigen::VectorXd zf;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;
  // The stuck set of the last call, its null space and reaction map.
  std::vector<int> stuck_now, stuck = {-1};
  Eigen::MatrixXd null_space, reaction_map;
};

class TransientModel {
 public:
  // Builds lumps, C, K, the aerodynamic system, the damping matrix and the
  // stress samples. Throws InputError for per-lump settings of the wrong
  // length.
  TransientModel(const Problem& problem, const BeamModel& model,
                 const SimulationSettings& settings);

  int lumps() const { return n_; }
  const std::vector<Lump>& lump_list() const { return lumps_; }
  const Eigen::MatrixXd& K() const { return K_; }
  const Eigen::MatrixXd& C() const { return C_; }
  const Eigen::MatrixXd& mass_matrix() const { return M0_; }  // at theta = 0
  double highest_frequency_hz() const { return f_max_; }
  double lowest_frequency_hz() const { return f_min_; }
  double highest_retained_frequency_hz() const { return f_retained_; }

  // Accelerations at (t, q, v) with the friction modes given (+1/-1
  // slipping, 0 stuck; size 2n, ignored where there is no friction);
  // `reaction` (if not null) receives the holding force of stuck DOFs.
  void Accelerations(TransientWorkspace& w, double t, const Eigen::VectorXd& q,
                     const Eigen::VectorXd& v, const std::vector<int>& modes, Eigen::VectorXd* a,
                     Eigen::VectorXd* reaction = nullptr) const;
  void Accelerations(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                     const std::vector<int>& modes, Eigen::VectorXd* a,
                     Eigen::VectorXd* reaction = nullptr) const;
  // M(q) and f(t, q, v) of M(q) q'' = f as Accelerations assembles them (the
  // aerodynamic acceleration terms in M), all 2n DOFs, without friction: for
  // linearising the right-hand side (sting aeroelastic).
  void MassAndForce(TransientWorkspace& w, double t, const Eigen::VectorXd& q,
                    const Eigen::VectorXd& v, Eigen::MatrixXd* M, Eigen::VectorXd* f) const;
  void MassAndForce(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                    Eigen::MatrixXd* M, Eigen::VectorXd* f) const;
  // The same in the retained modal coordinates (q = Phi eta) of a reduced
  // model; `reaction` receives the holding forces of the stuck physical DOFs.
  void ModalAccelerations(TransientWorkspace& w, double t, const Eigen::VectorXd& eta,
                          const Eigen::VectorXd& eta_dot, const std::vector<int>& modes,
                          Eigen::VectorXd* acc, Eigen::VectorXd* reaction = nullptr) const;
  // The retained modes (mass-normalised columns; all 2n when not reduced).
  const Eigen::MatrixXd& basis() const { return basis_; }
  // Fewer coordinates than 2n: asked for, or DOFs without inertia (a point
  // mass without pitch inertia), which have no mode and are condensed.
  bool reduced() const { return reduced_; }
  const std::vector<int>& massless_dofs() const { return massless_; }
  // The physical state of modal coordinates: q = Phi eta, v = Phi eta_dot,
  // with the static correction of the DOFs without inertia where they carry
  // loads (their rate then lacks the correction's).
  void ModalState(TransientWorkspace& w, double t, const Eigen::VectorXd& eta,
                  const Eigen::VectorXd& eta_dot, const std::vector<int>& modes,
                  Eigen::VectorXd* q, Eigen::VectorXd* v) const;
  // Friction capacity of DOF k at q (0 where none).
  double FrictionCapacity(int k, const Eigen::VectorXd& q) const;
  bool HasFriction(int k) const { return friction_kind_[static_cast<std::size_t>(k)] != 0; }

  // Total mechanical energy 1/2 v^T M(theta) v + 1/2 q^T K q (no rigid-body
  // motion of the frame), for the tests.
  double Energy(const Eigen::VectorXd& q, const Eigen::VectorXd& v) const;

  // The root bending moment; the largest outer-fibre stress over the sample
  // points and the smallest margin there, with their stations and sections.
  double RootMoment(const Eigen::VectorXd& q) const;
  struct StressScan {
    double max_stress = 0.0, max_x = 0.0, min_margin = 0.0, margin_x = 0.0;
    int max_section = 0, margin_section = 0;
  };
  void ScanStress(TransientWorkspace& w, const Eigen::VectorXd& q, StressScan* out) const;

  // alpha_T at lump i and the plunge part of it.
  double AlphaT(int lump, double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                double* plunge) const;

  // Reentrant: any number of runs of one model at once, on any threads.
  // Throws InputError for DOFs without inertia whose motion is undefined
  // (friction on them, for one).
  TransientResult Simulate() const;
  // The same into `out`, reusing its memory (for loops over runs: an
  // optimiser, a study, the benchmarks).
  void Simulate(TransientResult* out) const;

 private:
  // One run of Simulate (transient_run.cc): its state, friction modes,
  // stepper and recorder.
  class Run;
  void Assemble(TransientWorkspace& w, double t, const Eigen::VectorXd& q,
                const Eigen::VectorXd& v, const std::vector<int>& modes, Eigen::VectorXd* f,
                std::vector<Eigen::Matrix2d>* block, Eigen::MatrixXd* coupling) const;
  // The construction's steps: the retained modes and basis, the viscous
  // damping matrix, the friction law of each DOF, the stress samples and
  // their maps from q.
  void RetainModes(const ModalResult& modes);
  void BuildDamping(const ModalResult& modes);
  void BuildFriction();
  void BuildStressMaps(const std::vector<double>& stations);
  void CheckMassless(const DampingSettings& d);
  void CondenseMassless(TransientWorkspace& w, double t, Eigen::VectorXd& q,
                        const Eigen::VectorXd& v, const std::vector<int>& modes) const;
  struct Sample {
    double x = 0.0, c_over_I = 0.0, allowable = 0.0, yield = 0.0;
    int section = 0;
  };
  const Problem& problem_;
  const BeamModel& model_;
  SimulationSettings settings_;
  int n_ = 0;
  std::vector<Lump> lumps_;
  Eigen::MatrixXd C_, K_, M0_, damping_;
  AeroSystem aero_;
  double x_pc_ = 0.0, length_ = 0.0;
  double f_max_ = 0.0, f_min_ = 0.0;
  std::vector<int> friction_kind_;  // 0 none, 1 constant, 2 fraction of |K q|
  std::vector<double> friction_value_;
  std::vector<Sample> samples_;
  Eigen::MatrixXd stress_map_;  // moments at the samples = stress_map_ q
  Eigen::RowVectorXd root_map_;
  bool coupled_ = false;  // accelerations coupled across lumps (aero)
  Eigen::MatrixXd basis_;  // retained modes
  bool reduced_ = false;
  double f_retained_ = 0.0;  // highest retained frequency
  std::vector<int> massless_;      // DOFs with a zero row of M
  bool massless_loaded_ = false;   // and loads on them: the static correction
  Eigen::LLT<Eigen::MatrixXd> massless_K_;  // K_mm
  // What makes the transient of DOFs without inertia undefined (pointer,
  // message), thrown by Simulate.
  std::optional<std::pair<std::string, std::string>> massless_refusal_;
  int model_lump_ = 0;
};

// An orthonormal basis of the null space of A (rank by singular values
// above 1e-12 of the largest).
Eigen::MatrixXd NullSpace(const Eigen::MatrixXd& A);

// Half the peak-to-peak of x(t) less its least-squares line: the
// oscillation amplitude of SeriesSummary (the report's Figs. 15c, d).
double OscillationAmplitude(const std::vector<double>& t, const std::vector<double>& x);

// The frequency of the oscillation in a window of samples: one over the
// median interval between upward zero crossings of the signal less its
// trend, the trend fitted jointly with the oscillation so that whole and
// partial cycles alike leave it unbiased. NaN when the window spans less
// than two of those periods (or has fewer than two upward crossings).
struct WindowFrequency {
  double frequency_hz = std::numeric_limits<double>::quiet_NaN();
  double cycles = std::numeric_limits<double>::quiet_NaN();  // window / period
  int crossings = 0;  // of the detrended signal
};
WindowFrequency EstimateFrequency(const std::vector<double>& t, const std::vector<double>& x);

// The failure probability of recorded samples q (at times t) of the lumped
// system with stiffness K at the lumps' stations; empty when no section has
// a Weibull strength.
std::optional<RunFailureProbability> RunFailure(const BeamModel& model,
                                                const std::vector<Lump>& lumps,
                                                const Eigen::MatrixXd& K,
                                                const std::vector<double>& t,
                                                const StateSeries& q);

// Reads nothing: runs the problem's simulation block (which must exist).
TransientResult Simulate(const Problem& problem, const BeamModel& model,
                         const SimulationSettings& settings);

}  // namespace sting

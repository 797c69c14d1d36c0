// Dormand-Prince against the report's fixed-step Runge-Kutta 4 at equal
// accuracy, on the two n = 15 transients that ship in problems/: the HIRT
// carbide-steel sting under the Ludwieg-tube q(t) rise (smooth) and the
// Tunnel-F-like case with the Eq. 34 stick-slip damping. The error of a run
// is the largest |theta_1 - theta_1,ref| over the 10 kHz outputs, relative
// to the largest |theta_1,ref|; the reference is Dormand-Prince at 1e-11
// (1e-13 on the smooth n = 1 case, whose finest RK4 step reaches 1e-11: a
// reference only as good would hide the fourth order there).
// The table gives, per run, the error, the steps and the right-hand-side
// evaluations (the cost that the benchmarks time). Exit status 0 when each
// solution converges to the reference: Dormand-Prince's error falls as the
// tolerance tightens and RK4's falls at least eightfold when its step halves
// on the smooth case.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "sting/dynamics/transient.h"
#include "sting/io/problem_reader.h"

namespace {

using namespace sting;

struct Run {
  double error = 0.0;
  long steps = 0, rhs = 0;
};

Run Measure(const Problem& p, const BeamModel& model, SimulationSettings s,
            const TransientResult& ref) {
  const TransientResult r = TransientModel(p, model, s).Simulate();
  Run run;
  run.steps = r.steps;
  run.rhs = r.rhs_evaluations;
  double scale = 0.0;
  const std::size_t n = std::min(r.q.size(), ref.q.size());
  for (std::size_t k = 0; k < n; ++k) {
    const double a = ref.q[k](ref.n);
    scale = std::max(scale, std::fabs(a));
    run.error = std::max(run.error, std::fabs(r.q[k](r.n) - a));
  }
  run.error = (r.q.size() == ref.q.size() && !r.diverged) ? run.error / scale : INFINITY;
  return run;
}

bool Study(const char* file, double t_end, const double (&rk4_steps_us)[4], bool check_order,
           double reference_tolerance) {
  const Problem p = ReadProblemFile(std::string(STING_SOURCE_DIR) + "/problems/" + file);
  const BeamModel model(p);
  SimulationSettings base = *p.simulation;
  base.t_end_s = t_end;
  SimulationSettings ref_settings = base;
  ref_settings.integrator = SimulationSettings::Integrator::kDopri5;
  ref_settings.tolerance = reference_tolerance;
  const TransientResult ref = TransientModel(p, model, ref_settings).Simulate();
  std::printf("%s, %.2f s, %zu outputs, reference: %ld steps\n", file, t_end, ref.q.size(),
              ref.steps);
  std::printf("  %-26s %12s %10s %10s\n", "integrator", "error", "steps", "rhs evals");
  bool ok = !ref.diverged;
  double previous = INFINITY;
  for (double tol : {1e-6, 1e-8}) {
    SimulationSettings s = base;
    s.integrator = SimulationSettings::Integrator::kDopri5;
    s.tolerance = tol;
    const Run r = Measure(p, model, s, ref);
    std::printf("  dopri5, tolerance %-8.0e %12.3e %10ld %10ld\n", tol, r.error, r.steps, r.rhs);
    ok = ok && r.error < previous;
    previous = r.error;
  }
  previous = INFINITY;
  for (double h : rk4_steps_us) {
    SimulationSettings s = base;
    s.integrator = SimulationSettings::Integrator::kRk4;
    s.rk4_step_s = h * 1e-6;
    const Run r = Measure(p, model, s, ref);
    std::printf("  rk4, step %-6.3g us        %12.3e %10ld %10ld\n", h, r.error, r.steps, r.rhs);
    if (check_order && std::isfinite(previous)) ok = ok && r.error < previous / 8.0;
    previous = r.error;
  }
  return ok;
}

}  // namespace

// RK4's stability limit on the undamped lumped modes: h omega_max < 2.83
// (the imaginary-axis bound of the classical method), so the full HIRT
// model, whose highest lumped mode is at 8.07 kHz, is stable at 55 us and
// diverges at 56 us. Returns whether both hold.
bool StabilityLimit() {
  const Problem p = ReadProblemFile(std::string(STING_SOURCE_DIR) + "/problems/hirt_composite.json");
  const BeamModel model(p);
  SimulationSettings s = *p.simulation;
  s.integrator = SimulationSettings::Integrator::kRk4;
  const double f_max = TransientModel(p, model, s).highest_frequency_hz();
  const double h_limit = 2.8284 / (2.0 * 3.141592653589793 * f_max);
  bool ok = true;
  for (double h : {55e-6, 56e-6}) {
    s.rk4_step_s = h;
    const TransientResult r = TransientModel(p, model, s).Simulate();
    std::printf("  rk4, step %g us (limit %.4g us at %.5g Hz): %s\n", h * 1e6, h_limit * 1e6, f_max,
                r.diverged ? "diverges" : "stable");
    ok = ok && r.diverged == (h > h_limit);
  }
  return ok;
}

int main() {
  bool ok = Study("hirt_composite_n1.json", 0.3, {400.0, 200.0, 100.0, 50.0}, true, 1e-13);
  ok = Study("hirt_composite.json", 0.4, {55.0, 50.0, 25.0, 12.5}, false, 1e-11) && ok;
  ok = StabilityLimit() && ok;
  ok = Study("tunnel_f.json", 0.2, {100.0, 50.0, 25.0, 12.5}, false, 1e-11) && ok;
  return ok ? 0 : 1;
}

// Google Benchmark programs for static aeroelasticity (issue target:
// divergence of a 15-lump model under 200 microseconds median). Run:
//   build/tests/bench/bench_aero --benchmark_repetitions=10
//     --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "sting/aero/aero_system.h"
#include "sting/aero/static_aeroelastic.h"
#include "sting/beam/influence.h"
#include "sting/beam/lumping.h"
#include "five_section_sting.h"

namespace sting {
namespace {

// The HIRT-like steel sting, 14 segments plus the model (n = 15), with the
// model's aerodynamics, a pitching moment and sting airloads on 12 segments.
Problem HirtWithAero(double axial_coefficient) {
  const Material steel = BenchSteel();
  Problem p;
  p.sections = {InchSection(48.5, 1.9, 2.3, steel), InchSection(19, 2.3, 3.25, steel),
                InchSection(60, 3.25, 3.25, steel)};
  AddModelAndLumps(&p);
  Aerodynamics a;
  a.flow.q = TimeHistory::Constant(137895.0);
  a.q_max_Pa = 137895.0;
  AeroBody b;
  b.mass = "model";
  b.area_m2 = 0.9677;
  b.length_m = 1.2;
  b.normal.slope_per_rad = 5.73;
  b.pitching.slope_per_rad = 0.4;
  b.CA = axial_coefficient;
  a.bodies = {b};
  a.sting.mode = StingAirloads::Mode::kGiven;
  a.sting.given.assign(14, 0.02);
  a.sting.given[0] = a.sting.given[1] = 0.0;
  p.aerodynamics = a;
  return p;
}

struct Prepared {
  explicit Prepared(double axial) : problem(HirtWithAero(axial)), model(problem) {
    lumps = BuildLumps(problem, model);
    std::vector<double> stations;
    for (const auto& l : lumps) stations.push_back(l.x_m);
    influence = ComputeInfluence(model, stations);
    system = BuildAeroSystem(problem, model, lumps, influence.K);
  }
  Problem problem;
  BeamModel model;
  std::vector<Lump> lumps;
  InfluenceResult influence;
  AeroSystem system;
};

// The divergence solve of an assembled 15-lump system (A, the reduced
// eigenproblem on the loaded rotations, the shape and its residual).
void BM_Divergence15Lumps(benchmark::State& state) {
  const Prepared s(0.0);
  for (auto _ : state)
    benchmark::DoNotOptimize(SolveDivergence(s.system, s.influence.C, s.influence.K, 0.0, 1.0));
}
BENCHMARK(BM_Divergence15Lumps)->Unit(benchmark::kMicrosecond);

// The same as the full 30 x 30 non-symmetric eigenproblem.
void BM_Divergence15LumpsFull(benchmark::State& state) {
  const Prepared s(0.0);
  for (auto _ : state)
    benchmark::DoNotOptimize(
        SolveDivergence(s.system, s.influence.C, s.influence.K, 0.0, 1.0, true));
}
BENCHMARK(BM_Divergence15LumpsFull)->Unit(benchmark::kMicrosecond);

// With an axial force: the shortening term fills A, so the full problem.
void BM_Divergence15LumpsAxial(benchmark::State& state) {
  const Prepared s(0.05);
  for (auto _ : state)
    benchmark::DoNotOptimize(SolveDivergence(s.system, s.influence.C, s.influence.K, 0.0, 1.0));
}
BENCHMARK(BM_Divergence15LumpsAxial)->Unit(benchmark::kMicrosecond);

// Everything from the problem: lumps, C and K, the aerodynamic system and
// the divergence (what an optimiser pays per design).
void BM_DivergenceFromProblem(benchmark::State& state) {
  const Problem p = HirtWithAero(0.0);
  for (auto _ : state) {
    const BeamModel model(p);
    const auto lumps = BuildLumps(p, model);
    std::vector<double> stations;
    for (const auto& l : lumps) stations.push_back(l.x_m);
    const InfluenceResult inf = ComputeInfluence(model, stations);
    const AeroSystem sys = BuildAeroSystem(p, model, lumps, inf.K);
    benchmark::DoNotOptimize(SolveDivergence(sys, inf.C, inf.K, 0.0, 1.0));
  }
}
BENCHMARK(BM_DivergenceFromProblem)->Unit(benchmark::kMicrosecond);

// A linear trim to a target alpha_T (two Newton solves and the stresses).
void BM_TrimTarget15Lumps(benchmark::State& state) {
  const Prepared s(0.0);
  TrimRequest r;
  r.q_inf_Pa = 0.5 * SolveDivergence(s.system, s.influence.C, s.influence.K, 0.0, 1.0).q_divergence_Pa;
  r.target_alpha_T_rad = 0.1396;
  for (auto _ : state)
    benchmark::DoNotOptimize(SolveTrim(s.problem, s.model, s.system, s.influence.C, r));
}
BENCHMARK(BM_TrimTarget15Lumps)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace sting

BENCHMARK_MAIN();

// Google Benchmark programs for the Weibull analyses (targets: the failure
// probability of one load case on a 5-section sting under 50 microseconds
// more than `static` alone; the estimate of 30 specimens with bounds under
// 1 s). Run: build/tests/bench/bench_weibull --benchmark_repetitions=10
//   --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <random>

#include "sting/beam/statics.h"
#include "sting/beam/weibull.h"
#include "sting/identify/weibull_estimate.h"

namespace sting {
namespace {

// The 5-section carbide-steel sting of bench_beam (cylinder, two frustums,
// cylinder, frustum), its carbide with or without a Weibull strength.
Problem FiveSectionSting(bool weibull) {
  Material steel{"steel", 206.8e9, 7778.0, 1.72e9, 0.3, false, std::nullopt, "", std::nullopt};
  Material carbide{"carbide", 620.5e9, 14532.0, 0.855e9, 0.22, true, std::nullopt, "", std::nullopt};
  if (weibull) {
    WeibullStrength w;
    w.modulus = 10.27;
    w.characteristic_strength_Pa = 2.025e9;
    w.effective_size = 2.95e-9;
    carbide.weibull = w;
  }
  const double in = 0.0254;
  auto section = [&](double l, double r0, double r1, const Material& m) {
    Section s;
    s.length_m = l * in;
    s.r_start_m = r0 * in;
    s.r_end_m = r1 * in;
    s.r_hole_m = 0.5 * in;
    s.material = m;
    return s;
  };
  Problem p;
  p.sections = {section(10, 1.9, 1.9, carbide), section(38.5, 1.9, 2.3, carbide),
                section(19, 2.3, 3.25, steel), section(40, 3.25, 3.25, steel),
                section(20, 3.25, 3.5, steel)};
  const double L = p.Length();
  for (int i = 0; i <= 14; ++i) p.lump_boundaries_m.push_back(L * i / 14);
  return p;
}

std::vector<double> FifteenStations(double L) {
  std::vector<double> x;
  for (int i = 0; i < 15; ++i) x.push_back(L * i / 15.0);
  return x;
}

Loads Condition7() {
  Loads loads;
  loads.forces.push_back({0.0, 106757.0});  // 24,000 lbf
  loads.self_weight_gravity_m_per_s2 = kStandardGravity;
  return loads;
}

// `static` of one load case: without a Weibull strength (the statics alone)
// and with one on the two carbide sections (the statics and P_f).
void BM_StaticWithoutWeibull(benchmark::State& state) {
  const Problem p = FiveSectionSting(false);
  const BeamModel model(p);
  const Loads loads = Condition7();
  const auto stations = FifteenStations(model.length());
  for (auto _ : state) benchmark::DoNotOptimize(SolveStatic(model, loads, stations));
}

void BM_StaticWithWeibull(benchmark::State& state) {
  const Problem p = FiveSectionSting(true);
  const BeamModel model(p);
  const Loads loads = Condition7();
  const auto stations = FifteenStations(model.length());
  for (auto _ : state) benchmark::DoNotOptimize(SolveStatic(model, loads, stations));
}

// The failure probability alone, as the optimiser's constraint computes it.
void BM_FailureProbabilityOfLoads(benchmark::State& state) {
  const Problem p = FiveSectionSting(true);
  const BeamModel model(p);
  const Loads loads = Condition7();
  for (auto _ : state) benchmark::DoNotOptimize(FailureProbabilityOfLoads(model, loads));
}

// `sting weibull`'s computation for 30 specimens: the fit, 20000 simulated
// samples for the pivots, the bounds.
void BM_Estimate30Specimens(benchmark::State& state) {
  std::mt19937_64 rng(1);
  std::weibull_distribution<double> d(10.0, 290.0);
  std::vector<double> x(30);
  for (auto& v : x) v = d(rng);
  for (auto _ : state) benchmark::DoNotOptimize(EstimateWeibull(x, {}, 0.9, 20000, 1));
}

BENCHMARK(BM_StaticWithoutWeibull)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_StaticWithWeibull)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FailureProbabilityOfLoads)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Estimate30Specimens)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace sting

BENCHMARK_MAIN();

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
#include "five_section_sting.h"

namespace sting {
namespace {

// The carbide's Weibull strength: the illustrative one of
// problems/hirt_sizing_weibull.json.
WeibullStrength IllustrativeCarbide() {
  WeibullStrength w;
  w.modulus = 10.27;
  w.characteristic_strength_Pa = 2.025e9;
  w.effective_size = 2.95e-9;
  return w;
}

// `static` of one load case: without a Weibull strength (the statics alone)
// and with one on the two carbide sections (the statics and P_f).
void BM_StaticWithoutWeibull(benchmark::State& state) {
  const Problem p = FiveSectionSting();
  const BeamModel model(p);
  const Loads loads = Condition7();
  const auto stations = FifteenStations(model.length());
  for (auto _ : state) benchmark::DoNotOptimize(SolveStatic(model, loads, stations));
}

void BM_StaticWithWeibull(benchmark::State& state) {
  const Problem p = FiveSectionSting(IllustrativeCarbide());
  const BeamModel model(p);
  const Loads loads = Condition7();
  const auto stations = FifteenStations(model.length());
  for (auto _ : state) benchmark::DoNotOptimize(SolveStatic(model, loads, stations));
}

// The failure probability alone, as the optimiser's constraint computes it.
void BM_FailureProbabilityOfLoads(benchmark::State& state) {
  const Problem p = FiveSectionSting(IllustrativeCarbide());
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

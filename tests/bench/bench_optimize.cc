// Google Benchmark programs for `sting optimize` (issue targets: the HIRT
// sizing study with static, modal and divergence constraints and material
// enumeration under 5 s; with the transient run-time constraint, n = 1,
// under 30 s). Run:
//   build/tests/bench/bench_optimize --benchmark_repetitions=5
//     --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "sting/io/problem_reader.h"
#include "sting/optimize/optimizer.h"

#ifndef STING_SOURCE_DIR
#define STING_SOURCE_DIR "."
#endif

namespace sting {
namespace {

Problem Load(const char* name) {
  return ReadProblemFile(std::string(STING_SOURCE_DIR) + "/problems/" + name);
}

// The whole study: 8 material assignments, each an SLSQP solve with
// finite-difference gradients; the argument is the number of threads.
void BM_HirtSizing(benchmark::State& state) {
  Problem p = Load("hirt_sizing.json");
  p.optimize->solver.threads = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(Optimize(p).winner);
}
BENCHMARK(BM_HirtSizing)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// The same with Ipopt (one solve at a time: MUMPS is not reentrant).
void BM_HirtSizingIpopt(benchmark::State& state) {
  Problem p = Load("hirt_sizing.json");
  p.optimize->solver.library = OptimizerLibrary::kIpopt;
  for (auto _ : state) benchmark::DoNotOptimize(Optimize(p).winner);
}
BENCHMARK(BM_HirtSizingIpopt)->Unit(benchmark::kMillisecond)->UseRealTime();

// With the run-time constraints: every analysis runs the n = 1 transient
// (0.8 s of tunnel start); COBYLA, 2 threads.
void BM_HirtSizingRunTime(benchmark::State& state) {
  Problem p = Load("hirt_sizing_runtime.json");
  p.optimize->solver.threads = 2;
  for (auto _ : state) benchmark::DoNotOptimize(Optimize(p).winner);
}
BENCHMARK(BM_HirtSizingRunTime)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

}  // namespace
}  // namespace sting

BENCHMARK_MAIN();

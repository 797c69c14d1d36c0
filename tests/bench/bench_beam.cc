// Google Benchmark programs for the beam analyses (issue targets: static of a
// 5-section sting with 15 stations, and influence with 15 lumps, each under
// 50 microseconds median). Run: build/tests/bench/bench_beam
//   --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "sting/beam/fem.h"
#include "sting/beam/influence.h"
#include "sting/beam/modes.h"
#include "sting/beam/lumping.h"
#include "sting/beam/rayleigh.h"
#include "sting/beam/statics.h"
#include "five_section_sting.h"

namespace sting {
namespace {

void BM_Static15Stations(benchmark::State& state) {
  const Problem p = FiveSectionSting();
  const BeamModel model(p);
  const Loads loads = Condition7();
  const auto stations = FifteenStations(model.length());
  for (auto _ : state) benchmark::DoNotOptimize(SolveStatic(model, loads, stations));
}
BENCHMARK(BM_Static15Stations)->Unit(benchmark::kMicrosecond);

void BM_Influence15Lumps(benchmark::State& state) {
  const Problem p = FiveSectionSting();
  const BeamModel model(p);
  std::vector<double> stations;
  for (const auto& l : BuildLumps(p, model)) stations.push_back(l.x_m);
  if (stations.size() != 15) state.SkipWithError("expected 15 lumps");
  for (auto _ : state) benchmark::DoNotOptimize(ComputeInfluence(model, stations));
}
BENCHMARK(BM_Influence15Lumps)->Unit(benchmark::kMicrosecond);

void BM_Flexibility15Lumps(benchmark::State& state) {
  const Problem p = FiveSectionSting();
  const BeamModel model(p);
  std::vector<double> stations;
  for (const auto& l : BuildLumps(p, model)) stations.push_back(l.x_m);
  for (auto _ : state) benchmark::DoNotOptimize(FlexibilityMatrix(model, stations));
}
BENCHMARK(BM_Flexibility15Lumps)->Unit(benchmark::kMicrosecond);

void BM_Rayleigh(benchmark::State& state) {
  const Problem p = FiveSectionSting();
  const BeamModel model(p);
  for (auto _ : state) benchmark::DoNotOptimize(RayleighFrequency(p, model));
}
BENCHMARK(BM_Rayleigh)->Unit(benchmark::kMicrosecond);

void BM_Lumping15(benchmark::State& state) {
  const Problem p = FiveSectionSting();
  const BeamModel model(p);
  for (auto _ : state) benchmark::DoNotOptimize(BuildLumps(p, model));
}
BENCHMARK(BM_Lumping15)->Unit(benchmark::kMicrosecond);

void BM_LumpedModes15Lumps(benchmark::State& state) {
  // The eigen-solution of the 30-DOF pencil (K from the influence step).
  const Problem p = FiveSectionSting();
  const BeamModel model(p);
  const auto lumps = BuildLumps(p, model);
  std::vector<double> stations;
  for (const auto& l : lumps) stations.push_back(l.x_m);
  const InfluenceResult inf = ComputeInfluence(model, stations);
  const Eigen::MatrixXd M = LumpedMassMatrix(lumps);
  for (auto _ : state) benchmark::DoNotOptimize(SolveLumpedModes(inf.C, M, stations, 6));
}
BENCHMARK(BM_LumpedModes15Lumps)->Unit(benchmark::kMicrosecond);

void BM_LumpedModesFromProblem(benchmark::State& state) {
  // Lumping, C, K = C^-1 and the eigen-solution together.
  const Problem p = FiveSectionSting();
  const BeamModel model(p);
  for (auto _ : state) benchmark::DoNotOptimize(LumpedModes(p, model, 6));
}
BENCHMARK(BM_LumpedModesFromProblem)->Unit(benchmark::kMicrosecond);

void BM_ReferenceThreeModes(benchmark::State& state) {
  const Problem p = FiveSectionSting();
  const BeamModel model(p);
  ReferenceOptions o;
  o.count = 3;
  for (auto _ : state) {
    const ReferenceModes r = ConvergedReference(p, model, o);
    if (!r.converged) state.SkipWithError("reference did not converge");
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_ReferenceThreeModes)->Unit(benchmark::kMillisecond);

// The shear remark of `sting modes` (six Timoshenko modes to 1e-6): plain
// refinement (extrapolate 0) against the frequencies extrapolated from two
// meshes (1), with the finer mesh's element count.
void BM_ShearEstimateSixModes(benchmark::State& state) {
  const Problem p = FiveSectionSting();
  const BeamModel model(p);
  ReferenceOptions o;
  o.count = 6;
  o.theory = BeamTheory::kTimoshenko;
  o.extrapolate = state.range(0) != 0;
  int elements = 0;
  for (auto _ : state) {
    const ReferenceModes r = ConvergedReference(p, model, o);
    if (!r.converged) state.SkipWithError("the shear estimate did not converge");
    elements = r.solution.elements;
    benchmark::DoNotOptimize(r);
  }
  state.counters["elements"] = elements;
}
BENCHMARK(BM_ShearEstimateSixModes)->ArgName("extrapolate")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace sting

BENCHMARK_MAIN();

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

namespace sting {
namespace {

// A 5-section carbide-steel sting: cylinder, two frustums, cylinder, frustum.
Problem FiveSectionSting() {
  Material steel{"steel", 206.8e9, 7778.0, 1.72e9, 0.3, false, std::nullopt, "", std::nullopt};
  Material carbide{"carbide", 620.5e9, 14532.0, 0.855e9, 0.22, true, std::nullopt, "", std::nullopt};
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
  Mass model;
  model.name = "model";
  model.mass_kg = 180.0;
  model.cg_dx_m = -0.15;
  model.inertia_cg_kgm2 = 14.0;
  p.masses = {model};
  const double L = p.Length();
  for (int i = 0; i <= 14; ++i) p.lump_boundaries_m.push_back(L * i / 14);
  return p;
}

std::vector<double> FifteenStations(double L) {
  std::vector<double> x;
  for (int i = 0; i < 15; ++i) x.push_back(L * i / 15.0);
  return x;
}

void BM_Static15Stations(benchmark::State& state) {
  const Problem p = FiveSectionSting();
  const BeamModel model(p);
  Loads loads;
  loads.forces.push_back({0.0, 106757.0});
  loads.self_weight_gravity_m_per_s2 = kStandardGravity;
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

}  // namespace
}  // namespace sting

BENCHMARK_MAIN();

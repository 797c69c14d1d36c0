// Google Benchmark program for `sting study` (issue target: 1,000 cases of
// static plus reference modes on a 5-section sting under 2 s with 2 jobs,
// and the speed-up from 1 to 2 jobs); also with the modes command's
// defaults (six modes to 1e-6). Each case is built from the base
// JSON, read and validated as a problem file, analysed by static (two load
// cases and Rayleigh) and modes (lumped, Eq. 11 and the converged
// finite-element reference of the first mode to 1e-4), and appended to
// cases.jsonl, as `sting study` does. Run:
//   build/tests/bench/bench_study --benchmark_repetitions=5
//     --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>
#include <stdlib.h>

#include <filesystem>

#include "sting/app/study.h"
#include "sting/io/study_reader.h"

namespace sting {
namespace {

// A 5-section stepped and tapered sting with a 200 lbf model; 10 model
// weights x 100 forward radii.
nlohmann::json BenchStudy() {
  const nlohmann::json problem = {
      {"units", "US"},
      {"sting",
       {{"sections",
         {{{"length", 20.0}, {"r_start", 1.6}, {"r_end", 1.8}, {"r_hole", 0.4}, {"material", "carbide"}},
          {{"length", 20.0}, {"r_start", 1.8}, {"r_end", 2.0}, {"r_hole", 0.4}, {"material", "carbide"}},
          {{"length", 15.0}, {"r_start", 2.0}, {"r_end", 2.6}, {"r_hole", 0.4}, {"material", "steel"}},
          {{"length", 15.0}, {"r_start", 2.6}, {"r_end", 3.0}, {"r_hole", 0.4}, {"material", "steel"}},
          {{"length", 30.0}, {"r_start", 3.0}, {"r_end", 3.0}, {"r_hole", 0.4}, {"material", "steel"}}}}}},
      {"masses", {{{"name", "model"}, {"x", 0.0}, {"weight", 200.0}, {"Iy_cg", 50.0}}}},
      {"load_cases",
       {{{"name", "normal force"}, {"forces", {{{"x", 0.0}, {"fz", 5000.0}}}}},
        {{"name", "self weight"}, {"self_weight", true}}}}};
  return {{"base", problem},
          {"factors",
           {{{"pointer", "/masses/0/weight"}, {"range", {{"from", 100}, {"to", 1000}, {"count", 10}}}},
            {{"pointer", "/sting/sections/0/r_start"}, {"range", {{"from", 1.2}, {"to", 1.8}, {"count", 100}}}}}},
          {"responses",
           {"static.tip.rotation_deg", "static.tip.deflection", "static.max_stress.margin",
            "modes.reference.frequencies_hz[0]", "modes.lumped.frequencies_hz[0]"}},
          {"modes", {{"count", 1}, {"tolerance", 1e-4}}}};
}

void BM_Study1000(benchmark::State& state) {
  nlohmann::json definition = BenchStudy();
  // 1: the modes command's defaults instead (six modes to 1e-6).
  if (state.range(1) == 1) definition["modes"] = {{"count", 6}, {"tolerance", 1e-6}};
  const Study study = ReadStudy(definition, "bench_study.json");
  char tmpl[] = "/tmp/bench-study-XXXXXX";
  const std::string dir = ::mkdtemp(tmpl);
  StudyRunOptions options;
  options.out_dir = dir + "/out";
  options.jobs = static_cast<int>(state.range(0));
  options.progress = false;
  long failed = 0;
  for (auto _ : state) {
    std::filesystem::remove_all(options.out_dir);
    std::vector<CaseRecord> records;
    failed = RunStudy(study, options, &records).failed;
    benchmark::DoNotOptimize(records.data());
  }
  std::filesystem::remove_all(dir);
  state.counters["cases"] = static_cast<double>(study.cases.size());
  state.counters["failed"] = static_cast<double>(failed);
}
BENCHMARK(BM_Study1000)
    ->Args({1, 0})->Args({2, 0})->Args({1, 1})->Args({2, 1})
    ->ArgNames({"jobs", "six_modes"})->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace sting

BENCHMARK_MAIN();

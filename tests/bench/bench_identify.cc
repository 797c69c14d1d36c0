// Google Benchmark programs for `sting identify` (issue targets: fitting
// FCOF and FCOM to one 0.2 s trace with n = 15 under 30 s, with n = 1 under
// 2 s). The fit alone (compare_laws off), then with the three damping laws
// compared. Run:
//   build/tests/bench/bench_identify --benchmark_repetitions=5
//     --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>
#include <stdlib.h>

#include <filesystem>
#include <fstream>

#include "../identify/synthetic.h"
#include "sting/identify/identify.h"
#include "sting/io/problem_reader.h"

#ifndef STING_SOURCE_DIR
#define STING_SOURCE_DIR "."
#endif

namespace sting {
namespace {

// The shipped Tunnel-F example: n = 15 (modal reduction below 1 kHz),
// theta_1 and z_1 of one 0.2 s run at 5 kHz, measured model loads.
void BM_IdentifyTunnelF(benchmark::State& state) {
  Problem p = ReadProblemFile(std::string(STING_SOURCE_DIR) + "/problems/tunnel_f_identify.json");
  p.identify->threads = static_cast<int>(state.range(0));
  if (state.range(1) == 0) p.identify->compare_laws.clear();
  long evaluations = 0;
  for (auto _ : state) evaluations = Identify(p).evaluations;
  state.counters["evaluations"] = static_cast<double>(evaluations);
}
BENCHMARK(BM_IdentifyTunnelF)
    ->Args({1, 0})->Args({2, 0})->Args({2, 1})
    ->ArgNames({"threads", "laws"})->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

// n = 1: the HIRT-like composite sting as the model on a massless sting,
// released from a deflection; one 0.2 s trace of theta_1 at 5 kHz made with
// FCOF = 0.03, FCOM = 0.05 and 2 % noise.
Problem N1Problem(const std::filesystem::path& dir) {
  std::ifstream in(std::string(STING_SOURCE_DIR) + "/problems/hirt_composite_n1.json");
  nlohmann::json j = nlohmann::json::parse(in);
  j.erase("aerodynamics");
  j["simulation"] = {{"t_end", 0.2}, {"output_rate", "10000 Hz"},
                     {"initial", {{"z", {0.4}}, {"theta", {0.6}}}}};
  const std::string file = (dir / "p.json").string();
  test::WriteSyntheticTrace(j, file, [](Problem* q) {
    q->simulation->damping.fcof.values = {0.03};
    q->simulation->damping.fcom.values = {0.05};
  }, 0.0, 0.2, 2, 0.02, 7, dir / "trace.csv");
  nlohmann::json run = {{"file", "trace.csv"}, {"time_column", "t"},
                        {"signals", nlohmann::json::array({{{"quantity", "theta_1"}, {"column", "theta_1_deg"}}})}};
  j["identify"] = {{"runs", nlohmann::json::array({run})},
                   {"parameters", nlohmann::json::array({{{"parameter", "fcof"}, {"min", 0}, {"max", 0.2}},
                                                         {{"parameter", "fcom"}, {"min", 0}, {"max", 0.2}}})}};
  std::ofstream(file) << j.dump(1);
  return ReadProblemFile(file);
}

void BM_IdentifyN1(benchmark::State& state) {
  std::string tmpl = (std::filesystem::temp_directory_path() / "sting-bench-XXXXXX").string();
  const std::filesystem::path dir = ::mkdtemp(tmpl.data());
  Problem p = N1Problem(dir);
  p.identify->threads = static_cast<int>(state.range(0));
  if (state.range(1) == 0) p.identify->compare_laws.clear();
  long evaluations = 0;
  for (auto _ : state) evaluations = Identify(p).evaluations;
  state.counters["evaluations"] = static_cast<double>(evaluations);
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_IdentifyN1)
    ->Args({1, 0})->Args({2, 0})->Args({2, 1})
    ->ArgNames({"threads", "laws"})->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace sting

BENCHMARK_MAIN();

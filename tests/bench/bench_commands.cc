// A command run in the process as the Python module runs it (cli/run.h with
// a Capture, cli/session.h): the command line parsed, the problem read and
// validated, the analysis, the JSON document made. The Python module adds
// its thread and json.loads (examples/python/bench_calls.py times the whole
// call from Python).
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "run.h"
#include "session.h"

namespace {

void RunCaptured(benchmark::State& state, const std::vector<std::string>& args) {
  for (auto _ : state) {
    sting::cli::Capture capture;
    const sting::cli::CaptureScope scope(&capture);
    const int status = sting::cli::RunCommandLine(args);
    if (status != 0 || capture.standard_output.empty()) state.SkipWithError("the command failed");
    benchmark::DoNotOptimize(capture.standard_output.data());
  }
}

void BM_CommandStaticHirt(benchmark::State& state) {
  RunCaptured(state, {"static", STING_SOURCE_DIR "/problems/hirt_steel.json", "--json", "-"});
}
BENCHMARK(BM_CommandStaticHirt)->Unit(benchmark::kMicrosecond);

void BM_CommandCheckHirt(benchmark::State& state) {
  RunCaptured(state, {"check", STING_SOURCE_DIR "/problems/hirt_steel.json", "--json", "-"});
}
BENCHMARK(BM_CommandCheckHirt)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();

// Commands as a user runs them. A command run in the process as the Python module runs it (cli/run.h with
// a Capture, cli/session.h): the command line parsed, the problem read and
// validated, the analysis, the JSON document made. The Python module adds
// its thread and json.loads (examples/python/bench_calls.py times the whole
// call from Python).
#include <benchmark/benchmark.h>

#include <sys/resource.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "run.h"
#include "session.h"
#include "sting/core/process.h"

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

// A first answer as a user gets it: whole processes of the program,
// `sting static` then `sting modes` on problems/hirt_composite.json, timed
// by the CPU time (user + system) they used, read from getrusage of the
// children, so that other load on the machine counts less than in wall
// time. Arg 0 runs `sting --version` alone: what every command pays to
// start.
// STING_BENCH_BINARY names another build of the program to time (an older
// one, for a comparison).
void BM_ProcessFirstAnswer(benchmark::State& state) {
  const std::string problem = STING_SOURCE_DIR "/problems/hirt_composite.json";
  const char* other = std::getenv("STING_BENCH_BINARY");
  const std::string program = other != nullptr ? other : STING_BINARY;
  std::vector<std::vector<std::string>> commands = {{program, "--version"}};
  if (state.range(0) != 0) commands = {{program, "static", problem}, {program, "modes", problem}};
  for (auto _ : state) {
    rusage before{}, after{};
    getrusage(RUSAGE_CHILDREN, &before);
    for (const auto& command : commands)
      if (sting::RunProgram(command, false).status != 0) state.SkipWithError("the command failed");
    getrusage(RUSAGE_CHILDREN, &after);
    auto seconds = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
    state.SetIterationTime(seconds(after.ru_utime) - seconds(before.ru_utime) + seconds(after.ru_stime) -
                           seconds(before.ru_stime));
  }
}
BENCHMARK(BM_ProcessFirstAnswer)->ArgName("static_and_modes")->Arg(0)->Arg(1)->UseManualTime()->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();

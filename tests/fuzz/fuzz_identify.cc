// libFuzzer target: arbitrary bytes as a measured trace (and, before a line
// "%%", an `identify` block) of a small n = 1 problem. Bad input must end in
// InputError naming the file; a valid block's residuals at the starting
// values must be computed (finite) or refused as a failed simulation, never
// anything else.

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "sting/identify/identify.h"
#include "sting/io/json_reader.h"
#include "sting/io/problem_reader.h"
#include "sting/core/errors.h"
#include "scratch_folder.h"

namespace {

const char* kProblem = R"({
  "name": "fuzz", "units": "SI",
  "sting": {"sections": [{"length": 1.0, "r_start": 0.03, "r_end": 0.04, "r_hole": 0.005, "material": "steel"}]},
  "masses": [{"name": "model", "x": 0, "mass": 20, "Iy_cg": 0.5, "cg": [-0.1, 0]}],
  "lumping": {"segments": 0},
  "simulation": {"t_end": 0.02, "output_rate": "4000 Hz",
                 "initial": {"z": ["1 mm"], "theta": [0.1]}, "damping": {"fcof": 0.02}},
  "identify": )";

const char* kDefaultBlock = R"({"runs": [{"file": "trace.csv",
    "signals": [{"quantity": "theta_1", "column": "2"}]}],
  "parameters": [{"parameter": "fcof", "min": 0, "max": 0.2}]})";


}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace sting;
  std::string text(reinterpret_cast<const char*>(data), size);
  std::string block = kDefaultBlock;
  if (const auto cut = text.find("\n%%\n"); cut != std::string::npos) {
    block = text.substr(0, cut);
    text = text.substr(cut + 4);
  }
  const std::filesystem::path problem_file = fuzz::ScratchFolder() / "fuzz.json";
  std::ofstream(fuzz::ScratchFolder() / "trace.csv", std::ios::binary) << text;
  Problem problem;
  try {
    problem = ReadProblem(ParseJsonText(std::string(kProblem) + block + "}", problem_file.string()),
                          problem_file.string());
  } catch (const InputError& e) {
    if (e.file().empty() && e.pointer().empty()) __builtin_trap();  // an error names where
    return 0;
  }
  if (!problem.identify) return 0;
  for (const IdentifyRun& run : problem.identify->runs) {
    if (run.t_end_s - problem.simulation->t_start_s > 0.1) return 0;  // keep each input fast
    for (const TraceSignal& s : run.signals)
      if (!(s.scale > 0.0) || s.t.size() < 2) __builtin_trap();  // the reader's promise
  }
  std::vector<double> values;
  for (const IdentifyParameter& p : problem.identify->parameters) {
    if (!(p.lower < p.upper)) __builtin_trap();
    values.push_back(p.start.value_or(0.5 * (p.lower + p.upper)));
  }
  try {
    Eigen::VectorXd r;
    if (IdentifyResiduals(problem, values, &r) && !r.allFinite()) __builtin_trap();
  } catch (const NumericalError&) {
  }
  return 0;
}

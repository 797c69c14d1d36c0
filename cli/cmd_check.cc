// sting check PROBLEM: validate a problem and summarise the parsed model.
#include <fmt/format.h>

#include <memory>

#include "common.h"
#include "sting/beam/beam_model.h"
#include "sting/beam/lumping.h"
#include "sting/io/problem_reader.h"
#include "sting/io/results.h"

namespace sting::cli {
namespace {

struct CheckOptions : CommonOptions {};

int RunCheck(const CheckOptions& options) {
  const Problem problem = ReadProblemChecked(options, options.Outputs());
  const BeamModel model(problem);
  const std::vector<Lump> lumps = BuildLumps(problem, model);
  const nlohmann::json json = CheckJson(problem, model, lumps);
  CheckFinite(json, "check", problem);
  Report(options.json, json, problem.source_sha256).Write([&] { return CheckTable(problem, model, lumps) + "\nOK: the problem is valid.\n"; });
  return 0;
}

}  // namespace

void SetupCheck(CLI::App& app, Runner* runner) {
  AddCommand(app, runner, "check", &RunCheck);
}

}  // namespace sting::cli

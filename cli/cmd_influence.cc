// sting influence PROBLEM: the 2n x 2n flexibility matrix C (CTF, CTM, CAF,
// CAM) at the lump stations or chosen stations, and K = C^-1 (Eqs. 6 to 10).
#include <fmt/format.h>

#include <memory>

#include "common.h"
#include "sting/beam/beam_model.h"
#include "sting/beam/influence.h"
#include "sting/beam/lumping.h"
#include "sting/core/errors.h"
#include "sting/io/problem_reader.h"
#include "sting/io/results.h"

namespace sting::cli {
namespace {

struct InfluenceCommandOptions {
  std::string problem;
  std::string json;
  std::string csv;
  std::string stations;
};

int RunInfluence(const InfluenceCommandOptions& options) {
  const Problem problem =
      ReadProblemChecked(options.problem, {{"--json", options.json}, {"--csv", options.csv}});
  const BeamModel model(problem);
  std::vector<Lump> lumps;
  std::vector<double> stations;
  std::string source_file = problem.file, source_pointer = "/lumping";
  if (!options.stations.empty()) {
    stations = ParseStations(options.stations, problem.units, "--stations");
    source_file.clear();
    source_pointer = "--stations";
  } else {
    lumps = BuildLumps(problem, model);
    for (const auto& l : lumps) stations.push_back(l.x_m);
  }
  try {
    CheckInfluenceStations(model, stations);
  } catch (const std::invalid_argument& e) {
    throw InputError(source_file, source_pointer, e.what());
  }
  const InfluenceResult influence = ComputeInfluence(model, stations);
  const nlohmann::json json = InfluenceJson(problem, influence, lumps);
  CheckFinite(json, "influence", problem);
  std::vector<std::pair<std::string, std::string>> outputs;
  if (!options.json.empty()) outputs.emplace_back(options.json, json.dump(2) + "\n");
  if (!options.csv.empty())
    outputs.emplace_back(options.csv, InfluenceCsv(problem, influence, lumps));
  if (options.json != "-" && options.csv != "-")
    outputs.emplace_back("-", InfluenceTable(problem, influence, lumps));
  WriteOutputs(outputs);
  return 0;
}

}  // namespace

void SetupInfluence(CLI::App& app, Runner* runner) {
  auto options = std::make_shared<InfluenceCommandOptions>();
  CLI::App* sub = app.add_subcommand(
      "influence", "Flexibility influence coefficients C (CTF, CTM, CAF, CAM) and "
                   "stiffness K = C^-1 at the lump stations or chosen stations.");
  sub->add_option("problem", options->problem, "Problem JSON file")->required();
  sub->add_option("--json", options->json, "Write C, K and the checks as JSON to FILE ('-': stdout)");
  sub->add_option("--csv", options->csv, "Write the station table as CSV to FILE ('-': stdout)");
  sub->add_option("--stations", options->stations,
                  "Stations x1,x2,... in this order (default: the lump stations)");
  sub->callback([options, runner] { *runner = [options] { return RunInfluence(*options); }; });
}

}  // namespace sting::cli

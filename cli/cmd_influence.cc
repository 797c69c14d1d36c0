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

struct InfluenceCommandOptions : CommonOptions {
  std::string stations;
};

int RunInfluence(const InfluenceCommandOptions& options) {
  const Problem problem =
      ReadProblemChecked(options, options.Outputs());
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
  Report(options.json, json, problem.source_sha256)
      .File(options.csv, [&] { return InfluenceCsv(problem, influence, lumps); })
      .Write([&] { return InfluenceTable(problem, influence, lumps); });
  return 0;
}

}  // namespace

void SetupInfluence(CLI::App& app, Runner* runner) {
  auto [sub, options] = AddCommand(app, runner, "influence", &RunInfluence);
  AddCsv(sub, options, "the station table");
  sub->add_option("--stations", options->stations,
                  "Stations x1,x2,... in this order (default: the lump stations)");
}

}  // namespace sting::cli

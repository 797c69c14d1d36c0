// sting static PROBLEM: deflection, rotation, moment, stress and strain of
// every load case, and Rayleigh's first frequency (report Eqs. 1 to 4).
#include <fmt/format.h>

#include <memory>

#include "common.h"
#include "sting/beam/beam_model.h"
#include "sting/beam/rayleigh.h"
#include "sting/beam/statics.h"
#include "sting/core/errors.h"
#include "sting/io/problem_reader.h"
#include "sting/io/results.h"

namespace sting::cli {
namespace {

struct StaticCommandOptions : CommonOptions {
  std::string stations;
  std::vector<std::string> cases;
};

int RunStatic(const StaticCommandOptions& options) {
  const Problem problem =
      ReadProblemChecked(options, options.Outputs());
  const BeamModel model(problem);
  StaticOptions static_options;
  static_options.governing_stations = true;
  if (!options.stations.empty()) {
    static_options.extra_stations_m =
        ParseStations(options.stations, problem.units, "--stations");
    for (double x : static_options.extra_stations_m)
      if (x > model.length() * (1 + 1e-12))
        throw InputError("", "--stations",
                         fmt::format("station {:.6g} {} lies beyond the root at {:.6g} {}",
                                     x / SystemUnit(problem.units, QuantityKind::kLength).to_si,
                                     SystemUnit(problem.units, QuantityKind::kLength).label,
                                     model.length() / SystemUnit(problem.units, QuantityKind::kLength).to_si,
                                     SystemUnit(problem.units, QuantityKind::kLength).label));
  }
  std::vector<LoadCase> cases = LoadCasesOrSelfWeight(problem);
  if (!options.cases.empty()) {
    std::vector<LoadCase> chosen;
    for (std::size_t i = 0; i < options.cases.size(); ++i)
      for (std::size_t j = 0; j < i; ++j)
        if (options.cases[i] == options.cases[j])
          throw InputError("", "--case", fmt::format("'{}' is given twice", EchoInput(options.cases[i])));
    for (const auto& name : options.cases) {
      bool found = false;
      for (const auto& c : cases)
        if (c.name == name) {
          chosen.push_back(c);
          found = true;
        }
      if (!found) {
        std::string known;
        for (const auto& c : cases) known += (known.empty() ? "'" : ", '") + c.name + "'";
        throw InputError(problem.file, "/load_cases",
                         fmt::format("no load case named '{}' (known: {})", EchoInput(name), EchoInput(known, 400)));
      }
    }
    cases = chosen;
  }
  std::vector<StaticResult> results;
  for (const auto& c : cases) results.push_back(SolveLoadCase(problem, model, c, static_options));
  const RayleighResult rayleigh = RayleighFrequency(problem, model);
  const nlohmann::json json = StaticJson(problem, model, results, rayleigh);
  CheckFinite(json, "static", problem);
  Report(options.json, json, problem.source_sha256)
      .File(options.csv, [&] { return StaticCsv(problem, model, results); })
      .Write([&] { return StaticTable(problem, model, results, rayleigh); });
  if (!options.plot.empty())
    for (const PlotOutcome& p : PlotStatic(options.plot, problem, model, cases))
      if (!p.message.empty()) PrintMessage(fmt::format("note: {}", p.message));
  return 0;
}

}  // namespace

void SetupStatic(CLI::App& app, Runner* runner) {
  auto [sub, options] = AddCommand(app, runner, "static", &RunStatic);
  AddCsv(sub, options, "the station table");
  AddPlot(sub, options, "Write deflection, bending moment and stress against the allowable along the sting (CSV, PNG, SVG) into DIR");
  sub->add_option("--stations", options->stations,
                  "Extra stations x1,x2,... (file length unit, or with units: '10 in,0.5 m')");
  sub->add_option("--case", options->cases, "Analyse only the named load case (repeatable)");
}

}  // namespace sting::cli

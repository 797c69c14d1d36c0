// Results of `sting optimize` (docs/commands/optimize.md): the JSON
// result, the readable table, the optimal design as a runnable problem file
// and the plots of its radius and stress along the sting.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sting/io/plot.h"
#include "sting/model/problem.h"
#include "sting/optimize/optimizer.h"

namespace sting {

// The source problem file's JSON with the design put in: the sections'
// lengths, radii, hole (in the file's units) and materials; the stations
// that changed lengths moved (masses, loads, joints, explicit lumping
// boundaries, pitch centre, nose); a brittle material's raised safety factor
// as an override in materials.define; relative paths (material library,
// traces) re-expressed from the target file's folder. Everything else, the
// optimize block included, as it was. `original` is the problem read from
// `source`.
nlohmann::json DesignJson(const nlohmann::json& source, const Problem& original,
                          const Problem& design, const std::string& source_file,
                          const std::string& target_file);

// The relative paths of a problem's JSON read from `source_file` (material
// library, traces of the aerodynamics and identify blocks) re-expressed from
// the folder of `target_file`.
void RebasePaths(nlohmann::json* problem, const std::string& source_file,
                 const std::string& target_file);

// The files a problem's JSON read from `source_file` refers to (the same
// keys as RebasePaths), resolved from that file's folder.
std::vector<std::string> ReferencedFiles(const nlohmann::json& problem, const std::string& source_file);

// The exact re-check of the written design: read back from its JSON and
// analysed again.
struct Recheck {
  Evaluation evaluation;
  bool feasible = false;
  std::vector<std::string> active;
};

nlohmann::json OptimizeJson(const Problem& problem, const OptimizeResult& result,
                            const nlohmann::json& design, const Recheck& recheck);
std::string OptimizeTable(const Problem& problem, const OptimizeResult& result,
                          const Recheck& recheck);
// The radius profile (outer, hole, envelope) and the stress of each stress
// load case against the allowable along the winning design.
std::vector<PlotOutcome> PlotOptimum(const std::string& directory, const Problem& design);

}  // namespace sting

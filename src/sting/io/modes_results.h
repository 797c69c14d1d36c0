// Results of `sting modes` in the problem's unit system: JSON, CSV mode
// table, readable table and mode-shape plots.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "sting/beam/fem.h"
#include "sting/beam/modes.h"
#include "sting/beam/rayleigh.h"
#include "sting/io/plot.h"
#include "sting/model/problem.h"

namespace sting {

struct ModesReport {
  int count = 0;
  ModalResult lumped;
  ModalResult translational;
  ReferenceModes reference;
  // The Timoshenko reference, when the main one has no shear deformation.
  std::optional<ReferenceModes> shear;
  double tolerance = 1e-6;
  RayleighResult rayleigh;
  int lump_count = 0;
};

// Relative error of each frequency against the reference's of the same
// index (null where the reference has no such mode).
std::vector<double> RelativeErrors(const std::vector<double>& frequencies,
                                   const std::vector<double>& reference);

nlohmann::json ModesJson(const Problem& problem, const ModesReport& report);
std::string ModesTable(const Problem& problem, const ModesReport& report);
std::string ModesCsv(const Problem& problem, const ModesReport& report);
// The first (up to four) mode shapes along the sting: reference lines and
// lumped points, each scaled to a largest |z| of 1.
PlotOutcome PlotModeShapes(const std::string& directory, const Problem& problem,
                           const ModesReport& report);

}  // namespace sting

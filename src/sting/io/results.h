// Results in the problem file's unit system: the JSON documents of
// docs/commands.md and docs/commands/, the CSV station tables and the readable tables.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sting/beam/beam_model.h"
#include "sting/beam/influence.h"
#include "sting/beam/lumping.h"
#include "sting/beam/rayleigh.h"
#include "sting/beam/statics.h"
#include "sting/io/plot.h"
#include "sting/model/problem.h"

namespace sting {

// The one header style of every CSV the program writes: `name_unit`, the
// unit as an identifier (lbf*in -> lbf_in, lbf*s^2/in -> lbf_s2_per_in,
// 1/s -> per_s), so that pandas, MATLAB's readtable and Excel keep the
// names as written; `name` alone for a dimensionless column.
std::string CsvName(const std::string& name, const std::string& unit_label);

// SI values in the units of the results: o(value_si, kind) and
// o.label(kind); from a problem, its display units (output_units, --units),
// from a unit system, that system's own.
struct UnitConverter {
  DisplayUnits display;
  UnitConverter(UnitSystem system) : display(DisplayOf(system)) {}  // NOLINT: implicit by design
  UnitConverter(const Problem& problem) : display(problem.display) {}  // NOLINT
  double operator()(double si, QuantityKind kind) const { return si / display.Of(kind).to_si; }
  std::string label(QuantityKind kind) const { return display.Of(kind).label; }
  // The factor to SI and the label.
  UnitInfo unit(QuantityKind kind) const { return display.Of(kind); }
  // A CSV column of this kind: "name_unit" (CsvName).
  std::string csv(const std::string& name, QuantityKind kind) const { return CsvName(name, label(kind)); }
};

// "US units", or "US units, results in US-ksi" when display units are
// chosen: the tables' first line.
std::string UnitsCaption(const Problem& problem);

// A number, or null when it is not finite (no divergence, no margin).
nlohmann::json NumberOrNull(double v);

// {"system": "US", "length": "in", ...}: the unit of each kind of result.
nlohmann::json UnitsJson(const UnitConverter& units);

// The provenance every JSON result carries as "program": {"name": "sting",
// "version", "commit", "problem_sha256"}, the last the SHA-256 of the input
// file's bytes as read (the problem; the study file of a study; the
// strengths CSV of `sting weibull`), null when there is none.
nlohmann::json ProgramJson(const std::string& input_sha256);

// `sting check`.
nlohmann::json CheckJson(const Problem& problem, const BeamModel& model,
                         const std::vector<Lump>& lumps);
std::string CheckTable(const Problem& problem, const BeamModel& model,
                       const std::vector<Lump>& lumps);

// `sting static`.
nlohmann::json StaticJson(const Problem& problem, const BeamModel& model,
                          const std::vector<StaticResult>& cases,
                          const RayleighResult& rayleigh);
std::string StaticTable(const Problem& problem, const BeamModel& model,
                        const std::vector<StaticResult>& cases,
                        const RayleighResult& rayleigh);
std::string StaticCsv(const Problem& problem, const BeamModel& model,
                      const std::vector<StaticResult>& cases);
// `sting static --plot DIR` (the report's Fig. 3): deflection, bending
// moment, and stress against the allowable along the sting, one line per
// load case (the governing margin of each in its legend).
std::vector<PlotOutcome> PlotStatic(const std::string& directory, const Problem& problem,
                                    const BeamModel& model, const std::vector<LoadCase>& cases);

// `sting influence`. Lumps may be empty (user-chosen stations).
nlohmann::json InfluenceJson(const Problem& problem,
                             const InfluenceResult& influence,
                             const std::vector<Lump>& lumps);
std::string InfluenceTable(const Problem& problem,
                           const InfluenceResult& influence,
                           const std::vector<Lump>& lumps);
std::string InfluenceCsv(const Problem& problem,
                         const InfluenceResult& influence,
                         const std::vector<Lump>& lumps);

// C and K converted from SI to the unit system (rows and columns z..., theta...).
Eigen::MatrixXd FlexibilityInUnits(const Eigen::MatrixXd& C, const UnitConverter& units);
Eigen::MatrixXd StiffnessInUnits(const Eigen::MatrixXd& K, const UnitConverter& units);

// A stress extreme in the file's units: {"value", "x", "material",
// "allowable", "margin"} for the largest stress (with_stress), or
// {"value" (the margin), "x", "material", "stress", "allowable"}.
nlohmann::json StressExtremeJson(const UnitConverter& units, const BeamModel& model,
                                 const StressExtreme& extreme, bool with_stress);

// Throws NumericalError naming the first non-finite number in a result
// document (a JSON null produced from NaN or infinity where a number was due).
// Where the number belongs to a station (an object with an "x") the message
// also names the input that made it: the section holding the station, with
// its material and radii.
void CheckFinite(const nlohmann::json& document, const std::string& what, const Problem& problem);

}  // namespace sting

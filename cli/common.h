// Shared pieces of the subcommands: loading a problem, parsing station lists,
// writing outputs atomically only after every result is computed.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "sting/model/problem.h"

namespace sting::cli {

using Runner = std::function<int()>;

// Registers each subcommand; the chosen one sets `runner`.
void SetupCheck(CLI::App& app, Runner* runner);
void SetupStatic(CLI::App& app, Runner* runner);
void SetupInfluence(CLI::App& app, Runner* runner);
void SetupModes(CLI::App& app, Runner* runner);

// Parses "x1,x2,..." (numbers in the file's length unit, or with units:
// "10 in,0.5 m"). Throws InputError naming the option.
std::vector<double> ParseStations(const std::string& text, UnitSystem units,
                                  const std::string& option);

// Writes each (path, content) atomically, in order; empty paths are skipped.
void WriteOutputs(const std::vector<std::pair<std::string, std::string>>& outputs);

// Rejects two outputs that would go to the same place (both "-" included).
void CheckDistinctOutputs(const std::vector<std::string>& paths);

}  // namespace sting::cli

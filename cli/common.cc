#include "common.h"

#include <fmt/format.h>

#include <sstream>

#include "sting/io/atomic_file.h"
#include "sting/model/errors.h"
#include "sting/model/units.h"

namespace sting::cli {

std::vector<double> ParseStations(const std::string& text, UnitSystem units,
                                  const std::string& option) {
  std::vector<double> out;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) {
    try {
      out.push_back(ParseQuantity(item, QuantityKind::kLength, units));
    } catch (const std::invalid_argument& e) {
      throw InputError("", option, fmt::format("station '{}': {}", item, e.what()));
    }
  }
  if (out.empty()) throw InputError("", option, "no stations given");
  return out;
}

void CheckDistinctOutputs(const std::vector<std::string>& paths) {
  for (std::size_t i = 0; i < paths.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (!paths[i].empty() && paths[i] == paths[j])
        throw InputError("", "", fmt::format("two outputs are written to '{}'", paths[i]));
}

void WriteOutputs(const std::vector<std::pair<std::string, std::string>>& outputs) {
  for (const auto& [path, content] : outputs)
    if (!path.empty()) WriteFileAtomically(path, content);
}

}  // namespace sting::cli

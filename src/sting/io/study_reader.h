// Reading a study file (docs/commands/study.md) into a validated Study
// with its cases. Every rule is checked before any case runs: a pointer that
// does not exist in the base problem, an empty range, an unknown response, a
// list case of the wrong length. Violations throw InputError naming the
// study file and the JSON pointer of the offending value.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "sting/model/study.h"

namespace sting {

Study ReadStudyFile(const std::string& path);
// `file` names the source in messages and anchors a base problem's path.
Study ReadStudy(const nlohmann::json& json, const std::string& file);

// Parses a response name ("modes.reference.frequencies_hz[0]"); throws
// InputError(file, pointer, ...) for a malformed name or unknown key.
StudyResponse ParseResponseName(const std::string& name, const std::string& file,
                                const std::string& pointer);

}  // namespace sting

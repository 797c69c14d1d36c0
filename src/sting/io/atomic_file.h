// Atomic output: the content goes to a temporary file beside the target,
// which is then renamed over it, so a failed run never leaves a truncated
// result. "-" writes to standard output.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace sting {

// Throws OutputError naming the path when the file cannot be written.
void WriteFileAtomically(const std::string& path, const std::string& content);

// Several outputs as one: every file is first written to its temporary, and
// only when all of them succeeded are they renamed into place (then "-"
// contents go to standard output). A failure leaves none of them.
void WriteFilesAtomically(const std::vector<std::pair<std::string, std::string>>& outputs);

}  // namespace sting

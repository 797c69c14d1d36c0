// Atomic output: the content goes to a temporary file beside the target,
// which is then renamed over it, so a failed run never leaves a truncated
// result. "-" writes to standard output.
#pragma once

#include <string>

namespace sting {

// Throws OutputError naming the path when the file cannot be written.
void WriteFileAtomically(const std::string& path, const std::string& content);

}  // namespace sting

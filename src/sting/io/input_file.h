// Reading an input file (problem, study, material library, trace CSV) whole,
// with a bound on its size: a file that never ends (/dev/zero, a FIFO fed
// forever) or a huge one by mistake is refused before it exhausts memory.
#pragma once

#include <cstddef>
#include <string>

namespace sting {

// The largest input file read: 256 MiB (a million-row trace CSV is about
// 40 MB, the largest shipped problem a few kB).
inline constexpr std::size_t kMaxInputFileBytes = std::size_t{256} << 20;

// The bytes of the file at `path`. Throws InputError(path, "", ...) when it
// cannot be opened or read, or is larger than `max_bytes`.
std::string ReadInputFile(const std::string& path, std::size_t max_bytes = kMaxInputFileBytes);

// For its lifetime, reading `path` on this thread gives `text` instead of a
// file's bytes: a problem held in memory (the Python module's dict), whose
// relative paths resolve against the folder of `path` as a file's would.
// One per thread at a time.
class InMemoryInput {
 public:
  InMemoryInput(std::string path, std::string text);
  ~InMemoryInput();
  InMemoryInput(const InMemoryInput&) = delete;
  InMemoryInput& operator=(const InMemoryInput&) = delete;
};

}  // namespace sting

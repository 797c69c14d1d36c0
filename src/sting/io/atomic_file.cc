#include "sting/io/atomic_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>

#include "sting/model/errors.h"

namespace sting {

namespace {

std::string TemporaryName(const std::string& path) {
  return path + ".tmp-" + std::to_string(::getpid());
}

// Writes and syncs the temporary; throws OutputError naming `path`.
void WriteTemporary(const std::string& path, const std::string& content) {
  const std::string tmp = TemporaryName(path);
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (f == nullptr) throw OutputError(path + ": cannot write: " + std::strerror(errno));
  const bool written = std::fwrite(content.data(), 1, content.size(), f) == content.size();
  const bool flushed = std::fflush(f) == 0 && ::fsync(::fileno(f)) == 0;
  const bool closed = std::fclose(f) == 0;
  if (!written || !flushed || !closed) {
    const std::string reason = std::strerror(errno);
    std::remove(tmp.c_str());
    throw OutputError(path + ": cannot write: " + reason);
  }
}

void WriteStdout(const std::string& content) {
  std::cout << content;
  std::cout.flush();
  if (!std::cout) throw OutputError("cannot write to standard output");
}

}  // namespace

void WriteFileAtomically(const std::string& path, const std::string& content) {
  WriteFilesAtomically({{path, content}});
}

void WriteFilesAtomically(const std::vector<std::pair<std::string, std::string>>& outputs) {
  std::vector<std::string> written;
  try {
    for (const auto& [path, content] : outputs) {
      if (path == "-") continue;
      WriteTemporary(path, content);
      written.push_back(path);
    }
  } catch (const OutputError&) {
    for (const auto& path : written) std::remove(TemporaryName(path).c_str());
    throw;
  }
  for (std::size_t i = 0; i < written.size(); ++i) {
    if (std::rename(TemporaryName(written[i]).c_str(), written[i].c_str()) != 0) {
      const std::string reason = std::strerror(errno);
      for (std::size_t j = i; j < written.size(); ++j) std::remove(TemporaryName(written[j]).c_str());
      throw OutputError(written[i] + ": cannot write: " + reason);
    }
  }
  for (const auto& [path, content] : outputs)
    if (path == "-") WriteStdout(content);
}

}  // namespace sting

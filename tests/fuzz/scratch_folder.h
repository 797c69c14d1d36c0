// A scratch folder for the files a fuzz target writes (a trace, a study),
// made on first use and removed at exit.
#pragma once

#include <stdlib.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace sting::fuzz {

inline const std::filesystem::path& ScratchFolder() {
  struct Scratch {
    std::filesystem::path dir;
    Scratch() {
      std::string tmpl = (std::filesystem::temp_directory_path() / "sting-fuzz-XXXXXX").string();
      dir = ::mkdtemp(tmpl.data());
    }
    ~Scratch() {
      std::error_code ec;
      std::filesystem::remove_all(dir, ec);
    }
  };
  static const Scratch scratch;
  return scratch.dir;
}

}  // namespace sting::fuzz

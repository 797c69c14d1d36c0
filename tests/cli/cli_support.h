// Running build/sting from the tests, in a scratch directory.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace sting::test {

struct CliResult {
  int exit_code = -1;
  std::string out, err;
};

inline std::string ReadText(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void WriteText(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

class ScratchDir {
 public:
  ScratchDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "sting-test-XXXXXX").string();
    path_ = ::mkdtemp(tmpl.data());
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// Runs the shell command `line` with the working directory `dir`. It may
// hold several commands (a run in the background, then a signal to it): the
// group in braces keeps all of them, and the two output files, in `dir`
// (without it, "cd dir && sting ... &" would change the folder only for the
// background job, and the files would land in the test's own folder).
inline CliResult RunCommand(const std::string& line, const std::filesystem::path& dir) {
  const std::string command = "cd '" + dir.string() + "' && { " + line + "\n} > stdout.txt 2> stderr.txt";
  const int status = std::system(command.c_str());
  CliResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = ReadText(dir / "stdout.txt");
  r.err = ReadText(dir / "stderr.txt");
  std::filesystem::remove(dir / "stdout.txt");
  std::filesystem::remove(dir / "stderr.txt");
  return r;
}

// Runs `sting <args>` (RunCommand).
inline CliResult RunSting(const std::string& args, const std::filesystem::path& dir) {
  return RunCommand("'" STING_BINARY "' " + args, dir);
}

inline std::string SourcePath(const std::string& relative) {
  return std::string(STING_SOURCE_DIR) + "/" + relative;
}

}  // namespace sting::test

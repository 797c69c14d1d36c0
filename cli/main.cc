// sting: design and analysis of wind-tunnel stings. One file per subcommand
// (cmd_<name>.cc), the command line in run.cc; this file maps outcomes to
// exit codes: 0 success, 1 a requested check failed or the numbers could not
// be computed, 2 bad input (usage, JSON, schema, physics).
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "common.h"
#include "run.h"
#include "sting/core/errors.h"
#include "sting/core/process.h"

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  // The program's own file, for the scripts that run it again (study --slurm).
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    sting::cli::SetProgramPath(self.string());
  } else if (const std::string found = sting::FindProgram(argv[0]); !found.empty()) {
    sting::cli::SetProgramPath(std::filesystem::absolute(found).lexically_normal().string());
  }
  try {
    // --help and --version end with status 0; a usage error with 2.
    return sting::cli::RunCommandLine(
        args, [](CLI::App& app, const CLI::ParseError& e) { return app.exit(e) == 0 ? 0 : 2; }, argv[0]);
  } catch (const sting::InputError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  } catch (const sting::OutputError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  } catch (const sting::NumericalError& e) {
    return sting::cli::Fail(sting::cli::Failure::kNumerical, e.what());
  } catch (const std::exception& e) {
    fmt::print(stderr, "internal error: {}\n", e.what());
    return 1;
  }
}

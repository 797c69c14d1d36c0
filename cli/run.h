// The command line as a function: the program (main.cc) and the Python
// module (src/python/) run commands through it, so that both parse the same
// options and run the same code.
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <string>
#include <vector>

namespace sting::cli {

// The whole command line: every command registered (commands.cc) on `app`;
// the chosen one is stored in `runner` once the line is parsed.
// With `only` a command's name, that command alone.
std::unique_ptr<CLI::App> MakeApp(std::function<int()>* runner, const std::string& only = "");

// Parses `args` (the command and its arguments, without the program's name)
// and runs the command: returns its exit status (0, or 1 after a Fail on
// standard error or into the thread's Capture). Bad input throws InputError
// or OutputError, a numerical failure NumericalError, a malformed line
// CLI::ParseError (--help and --version included), as they come; or, with
// `on_parse_error`, that error is passed to it with the app that raised it
// (whose exit() prints the help of the command asked for) and its value
// returned.
// `program` names the program in the usage lines of --help (main: argv[0]).
using ParseErrorHandler = int (*)(CLI::App& app, const CLI::ParseError& error);
int RunCommandLine(const std::vector<std::string>& args, ParseErrorHandler on_parse_error = nullptr,
                   const std::string& program = "sting");

// An option of a command, as the Python module maps keywords onto it.
struct OptionInfo {
  std::string name;  // "--target-alpha"
  bool flag = false;          // takes no value
  bool repeatable = false;    // may be given more than once (--case NAME ...)
};
// The options of the command `name` (--help excluded); empty if there is no
// such command.
std::vector<OptionInfo> OptionsOf(const std::string& name);

}  // namespace sting::cli

#include "run.h"

#include <fmt/format.h>

#include <algorithm>

#include "commands.h"
#include "sting/core/errors.h"
#include "sting/core/version.h"

namespace sting::cli {
namespace {

// An option given with an empty value (--stations '', --json=, an empty
// problem path) is bad input naming the option, not the option left out
// (the commands tell "not given" by an empty string). Flags take no value.
void RejectEmptyValues(const CLI::App& app) {
  for (const CLI::App* sub : app.get_subcommands()) {
    for (const CLI::Option* option : sub->get_options()) {
      if (option->get_type_size_max() == 0) continue;  // a flag
      if (option->get_expected_min() == 0) continue;   // a value that may be left out
      for (const std::string& value : option->results())
        if (value.empty())  // by its long name: a hidden (deprecated) option has no get_name()
          throw InputError("", option->get_lnames().empty() ? option->get_name() : "--" + option->get_lnames().front(),
                           "an empty value is not accepted");
    }
    RejectEmptyValues(*sub);
  }
}

// The placeholders of the help (one style across commands): what a value
// is, not its C++ type. CLI11's own (INT, FLOAT, with their ranges) stay
// for plain numbers.
void NameValues(CLI::App& app) {
  static const std::pair<const char*, const char*> kNames[] = {
      {"--json", "FILE"},          {"--csv", "FILE"},
      {"--out-problem", "FILE"},   {"--out-material", "FILE"},
      {"--trace", "FILE"},         {"--plot", "DIR"},
      {"--out", "DIR"},            {"--library", "NAME"},
      {"--algorithm", "NAME"},     {"--theory", "NAME"},
      {"--case", "NAME"},          {"--stations", "X1,X2,..."},
      {"--q", "PRESSURE"},         {"--q-max", "PRESSURE"},
      {"--alpha-p", "ANGLE"},      {"--target-alpha", "ANGLE"},
      {"--target-normal-force", "FORCE"},
      {"--unit", "UNIT"},
      {"--column", "NAME|N"},      {"--suspended-column", "NAME|N"},
      {"--specimen", "NAME"},      {"--outer-span", "LENGTH"},
      {"--inner-span", "LENGTH"},  {"--radius", "LENGTH"},
      {"--width", "LENGTH"},       {"--depth", "LENGTH"},
      {"--effective-volume", "VOLUME"}, {"--effective-area", "AREA"},
      {"--flaws", "NAME"},         {"--modulus", "NAME"},
      {"--tolerance", "NUMBER"},
  };
  for (CLI::App* sub : app.get_subcommands({})) {
    for (CLI::Option* option : sub->get_options()) {
      if (!option->nonpositional()) {
        option->type_name("FILE");
        continue;
      }
      const std::string name = option->get_lnames().empty() ? "" : "--" + option->get_lnames().front();
      for (const auto& [key, value] : kNames)
        if (name == key && option->get_type_size_max() > 0) option->type_name(value);
    }
  }
}

}  // namespace

std::unique_ptr<CLI::App> MakeApp(std::function<int()>* runner, const std::string& only) {
  auto app = std::make_unique<CLI::App>(
      "sting: statics, influence coefficients and dynamics of wind-tunnel "
      "stings (after AEDC-TR-76-41).");
  app->set_version_flag("--version", fmt::format("sting {} ({})", ProgramVersion(), ProgramCommit()));
  app->require_subcommand(1);
  for (const Command& command : Commands())
    if (only.empty() || command.help.name == only) command.setup(*app, runner);
  NameValues(*app);
  return app;
}

int RunCommandLine(const std::vector<std::string>& args, ParseErrorHandler on_parse_error,
                   const std::string& program) {
  Runner runner;
  // A line that starts with a command's name needs that command alone
  // (the others' options cost a start-up some 0.5 ms to build); any other
  // (--help, --version, a mistyped name) the whole command line.
  std::string only;
  if (!args.empty())
    for (const Command& command : Commands())
      if (command.help.name == args.front()) only = args.front();
  // (--version alone needs none: a name no command has.)
  if (args.size() == 1 && args.front() == "--version") only = "--version";
  const std::unique_ptr<CLI::App> app = MakeApp(&runner, only);
  app->name(program);
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes them last first
  try {
    app->parse(reversed);
  } catch (const CLI::ParseError& e) {
    if (on_parse_error == nullptr) throw;
    return on_parse_error(*app, e);
  }
  RejectEmptyValues(*app);
  return runner();
}

std::vector<OptionInfo> OptionsOf(const std::string& name) {
  Runner runner;
  const std::unique_ptr<CLI::App> app = MakeApp(&runner);
  std::vector<OptionInfo> options;
  for (const CLI::App* sub : app->get_subcommands({})) {
    if (sub->get_name() != name) continue;
    for (const CLI::Option* option : sub->get_options()) {
      if (!option->nonpositional() || option->get_lnames().empty()) continue;
      const std::string long_name = "--" + option->get_lnames().front();
      if (long_name == "--help") continue;
      const bool flag = option->get_expected_max() == 0;
      options.push_back({long_name, flag,
                         !flag && (option->get_multi_option_policy() == CLI::MultiOptionPolicy::TakeAll ||
                                   option->get_expected_max() > 1)});
    }
  }
  return options;
}

}  // namespace sting::cli

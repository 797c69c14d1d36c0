// sting: design and analysis of wind-tunnel stings. One file per subcommand
// (cmd_<name>.cc); this file parses the command line and maps outcomes to
// exit codes: 0 success, 1 a requested check failed or the numbers could not
// be computed, 2 bad input (usage, JSON, schema, physics).
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cstdio>
#include <exception>

#include "common.h"
#include "sting/core/errors.h"

namespace {

// An option given with an empty value (--stations '', --json=, an empty
// problem path) is bad input naming the option, not the option left out
// (the commands tell "not given" by an empty string). Flags take no value.
void RejectEmptyValues(const CLI::App& app) {
  for (const CLI::App* sub : app.get_subcommands()) {
    for (const CLI::Option* option : sub->get_options()) {
      if (option->get_type_size_max() == 0) continue;  // a flag
      for (const std::string& value : option->results())
        if (value.empty())
          throw sting::InputError("", option->get_name(), "an empty value is not accepted");
    }
    RejectEmptyValues(*sub);
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "sting: statics, influence coefficients and dynamics of wind-tunnel "
      "stings (after AEDC-TR-76-41)."};
  app.set_version_flag("--version", "sting 0.1.0");
  app.require_subcommand(1);
  sting::cli::Runner runner;
  sting::cli::SetupCheck(app, &runner);
  sting::cli::SetupStatic(app, &runner);
  sting::cli::SetupInfluence(app, &runner);
  sting::cli::SetupModes(app, &runner);
  sting::cli::SetupDivergence(app, &runner);
  sting::cli::SetupAeroelastic(app, &runner);
  sting::cli::SetupTrim(app, &runner);
  sting::cli::SetupSimulate(app, &runner);
  sting::cli::SetupOptimize(app, &runner);
  sting::cli::SetupIdentify(app, &runner);
  sting::cli::SetupStudy(app, &runner);
  sting::cli::SetupWeibull(app, &runner);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  try {
    RejectEmptyValues(app);
    return runner();
  } catch (const sting::InputError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  } catch (const sting::OutputError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  } catch (const sting::NumericalError& e) {
    fmt::print(stderr, "numerical failure: {}\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "internal error: {}\n", e.what());
    return 1;
  }
}

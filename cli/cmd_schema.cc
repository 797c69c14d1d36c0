// sting schema [problem|study]: prints the JSON Schema (draft 2020-12) of a
// problem file or a study file, the one shipped as docs/schema/*.schema.json
// and built into the program, for editors and validators. The schema checks
// a file's structure (keys, types, names, required and exclusive keys); the
// readers check the rest (units, ranges, stations, references by name).
#include <fmt/format.h>

#include <memory>
#include <string>

#include "common.h"
#include "sting_embedded_schemas.h"

namespace sting::cli {
namespace {

struct SchemaOptions {
  std::string which = "problem";
};

int RunSchema(const SchemaOptions& options) {
  fmt::print("{}", options.which == "study" ? kEmbeddedStudySchema : kEmbeddedProblemSchema);
  return 0;
}

}  // namespace

void SetupSchema(CLI::App& app, Runner* runner) {
  const CommandHelp& help = HelpOf("schema");
  auto options = std::make_shared<SchemaOptions>();
  CLI::App* sub = app.add_subcommand(std::string(help.name), std::string(help.description));
  sub->add_option(std::string(help.argument), options->which, std::string(help.input))
      ->check(CLI::IsMember({"problem", "study"}))
      ->capture_default_str();
  OnRun(sub, runner, options, &RunSchema);
}

}  // namespace sting::cli

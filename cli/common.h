// Shared pieces of the subcommands: loading a problem, parsing station lists,
// writing outputs atomically only after every result is computed.
#pragma once

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "commands.h"
#include "session.h"
#include "sting/aero/aero_system.h"
#include "sting/app/analyses.h"
#include "sting/beam/beam_model.h"
#include "sting/beam/influence.h"
#include "sting/beam/lumping.h"
#include "sting/core/progress.h"
#include "sting/model/problem.h"

namespace sting::cli {

// A value given on the command line: a number in the file's unit of the kind
// (degrees for angles) or a string with its own unit. Throws InputError
// naming the option.
double ParseOptionQuantity(const std::string& text, QuantityKind kind, UnitSystem units,
                           const std::string& option);

// Parses "x1,x2,..." (numbers in the file's length unit, or with units:
// "10 in,0.5 m"). Throws InputError naming the option.
std::vector<double> ParseStations(const std::string& text, UnitSystem units,
                                  const std::string& option);

// For its lifetime, Ctrl-C and SIGTERM (a batch scheduler's time limit) set
// the interrupt flag that the long runs poll (errors.h), so that they stop
// and keep what they have; a second signal ends the program at once. The
// flag is cleared at the start and the previous handlers return at the end.
// Inside a Capture (session.h) it leaves the signals and the flag alone: the
// calling program owns them.
class InterruptScope {
 public:
  InterruptScope();
  ~InterruptScope();
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;

 private:
  bool owns_signals_;
  void (*previous_int_)(int) = nullptr;
  void (*previous_term_)(int) = nullptr;
};

// The sting program that runs this command, an absolute path, as main()
// sets it; "" inside the Python module (whose program is python).
void SetProgramPath(const std::string& path);
const std::string& ProgramPath();

// Writes each (path, content) atomically, in order; empty paths are skipped.
void WriteOutputs(const std::vector<std::pair<std::string, std::string>>& outputs);

// Rejects two outputs that would go to the same place (both "-" included).
void CheckDistinctOutputs(const std::vector<std::string>& paths);

// A place a command writes to, named by its option.
struct Output {
  enum class Kind {
    kFile,        // --json, --csv, --out-problem ("-": standard output)
    kFolder,      // --plot DIR: made if missing, inside a folder that exists
    kFolderTree,  // a study's --out DIR: made with its missing parents
  };
  std::string option;
  std::string path;  // "" when not asked for
  Kind kind = Kind::kFile;
  // The files written into a folder (compared with the inputs).
  std::vector<std::string> contents = {};
};

// A command's outputs, written in one pass once every result is computed:
// the JSON document to `json_path` with its "program" block (ProgramJson:
// the version, the commit and `input_sha256`, the input's hash), then each
// file added (a CSV, a written problem), then `table` to standard output
// unless one of them went there ("-"). Empty paths are skipped; a file's
// content is made only when it is written.
//   Report(options.json, json, problem.source_sha256)
//       .File(options.csv, [&] { return Csv(...); })
//       .Write([&] { return Table(...); });
class Report {
 public:
  Report(const std::string& json_path, const nlohmann::json& json, const std::string& input_sha256);
  Report& File(const std::string& path, const std::function<std::string()>& content);
  // --quiet: no table.
  Report& Quiet(bool quiet) {
    quiet_ = quiet;
    return *this;
  }
  void Write(const std::function<std::string()>& table);

 private:
  std::vector<std::pair<std::string, std::string>> outputs_;
  bool stdout_taken_ = false;
  bool quiet_ = false;
};

// The options of a subcommand that every analysis shares: its input file
// (required) and --json; --csv and --plot where the command writes them.
struct CommonOptions {
  std::string problem, json, csv, plot;
  std::string units;  // --units SPEC: the units of the results
  // --json, --csv and --plot (and the command's `more`) as CheckOutputs
  // takes them.
  std::vector<Output> Outputs(std::vector<Output> more = {}) const {
    more.insert(more.begin(), {{"--json", json}, {"--csv", csv}, {"--plot", plot, Output::Kind::kFolder}});
    return more;
  }
};

// Registers the subcommand `name` (commands.cc) with its help and its
// required input, read into `input`.
CLI::App* AddSubcommand(CLI::App& app, std::string_view name, std::string* input);
// --json FILE (`what`: "the results", "the summary", ...).
void AddJson(CLI::App* sub, CommonOptions* options, std::string_view what);
// --units SPEC.
void AddUnits(CLI::App* sub, CommonOptions* options);
// --csv FILE (`what`: "the station table", ...) and --plot DIR (`help`).
void AddCsv(CLI::App* sub, CommonOptions* options, const std::string& what);
void AddPlot(CLI::App* sub, CommonOptions* options, const std::string& help);

// --jobs N of a parallel command (0: the CPUs this process may use, its
// affinity mask: parallel.h AvailableCpus), with the old spelling `--threads`
// still read, with a warning, until version 0.3.
void AddJobs(CLI::App* sub, int* jobs, const std::string& what);

// An old spelling `name` of `replacement`, hidden from the help and read
// until version 0.3 with a warning on standard error; `apply` stores the
// value (converted where the meaning changed). Given together with
// `replacement_option` it is a usage error (which of the two would win is
// not the order on the line).
template <class T>
CLI::Option* AddDeprecated(CLI::App* sub, const std::string& name, const std::string& replacement,
                           CLI::Option* replacement_option, std::function<void(const T&)> apply) {
  return sub->add_option_function<T>(
         name,
         [name, replacement, apply](const T& value) {
           PrintMessage(fmt::format("warning: {} is deprecated and goes in version 0.3: use {}", name,
                                    replacement));
           apply(value);
         },
         "")
      ->group("")
      ->excludes(replacement_option);
}

// --quiet and --progress of a long command: progress on standard error when
// it is a terminal or --progress is given, never with --quiet; --quiet also
// leaves out the summary table (the files asked for are still written).
struct ProgressOptions {
  bool quiet = false, progress = false;
  // Whether progress is shown: not --quiet, and --progress or a terminal
  // (inside a Capture, the Python module, only with --progress).
  bool Wanted() const;
  // Opens the progress line `label` (progress.h) when it is Wanted().
  std::unique_ptr<ProgressScope> Open(const std::string& label) const;
};
void AddProgress(CLI::App* sub, ProgressOptions* options, const std::string& progress_help);

// The chosen subcommand runs `run(*options)` once the whole line is parsed.
template <class Options>
void OnRun(CLI::App* sub, Runner* runner, std::shared_ptr<Options> options, int (*run)(const Options&)) {
  sub->callback([options, runner, run] { *runner = [options, run] { return run(*options); }; });
}

// Registers the subcommand `name` (commands.cc) with its input and --json;
// once the whole line is parsed, the chosen one runs run(*options). Returns
// the subcommand and its options, for the command's own flags.
template <class Options>
std::pair<CLI::App*, Options*> AddCommand(CLI::App& app, Runner* runner, std::string_view name,
                                          int (*run)(const Options&)) {
  auto options = std::make_shared<Options>();
  CLI::App* sub = AddSubcommand(app, name, &options->problem);
  AddJson(sub, options.get(), HelpOf(name).json_what);
  AddUnits(sub, options.get());
  OnRun(sub, runner, options, run);
  return {sub, options.get()};
}

// Prints the failure's heading and `reason` on standard error (or records
// them in the thread's Capture, session.h); returns 1.
int Fail(Failure failure, const std::string& reason);

// The check of every command, once its inputs are read and before anything
// is analysed, so that no run is lost to an output it cannot write: outputs
// that are distinct; files that can be written (atomic_file.h: CheckWritable)
// and are none of the `inputs` (by file system identity: another spelling, a
// link or a hard link of an input is caught); folders that exist and are
// writable, or can be made. Throws InputError naming the option (exit 2).
void CheckOutputs(const std::vector<Output>& outputs, const std::vector<std::string>& inputs);

// The problem file's JSON and the files it refers to (material library,
// traces), the inputs CheckOutputs compares with.
std::vector<std::string> ProblemInputs(const nlohmann::json& source, const std::string& path);

// Reads the problem file and checks `outputs` against it (CheckOutputs).
// `source`, when given, receives the file's JSON.
Problem ReadProblemChecked(const std::string& path, const std::vector<Output>& outputs,
                           nlohmann::json* source = nullptr);
// The same for options.problem, with --units applied (ApplyUnits).
Problem ReadProblemChecked(const CommonOptions& options, const std::vector<Output>& outputs,
                           nlohmann::json* source = nullptr);

// --units SPEC (model/units.h ParseDisplayUnits) replaces the problem's
// output_units; "" leaves them. Throws InputError naming --units.
void ApplyUnits(const std::string& spec, Problem* problem);

// Reads the problem and builds its lumped aeroelastic system (analyses.h),
// with the outputs checked once the problem is read; a problem without an
// `aerodynamics` block with a body is bad input for `command`.
AeroContext LoadAeroContext(const CommonOptions& options, const std::string& command,
                            const std::vector<Output>& outputs);

}  // namespace sting::cli

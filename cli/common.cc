#include "common.h"

#include <fmt/format.h>

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <sstream>

#include "sting/core/errors.h"
#include "sting/io/atomic_file.h"
#include "sting/io/json_reader.h"
#include "sting/io/optimize_results.h"
#include "sting/io/problem_reader.h"
#include "sting/io/results.h"
#include "sting/model/units.h"

namespace sting::cli {

namespace {
extern "C" void OnInterruptSignal(int signal) {
  RequestInterrupt();
  std::signal(signal, SIG_DFL);
}
}  // namespace

InterruptScope::InterruptScope() : owns_signals_(CurrentCapture() == nullptr) {
  // Inside another program (a Capture) the signals stay that program's: it
  // sets the flag itself (the Python module, on KeyboardInterrupt).
  if (!owns_signals_) return;
  ClearInterrupt();
  previous_int_ = std::signal(SIGINT, OnInterruptSignal);
  previous_term_ = std::signal(SIGTERM, OnInterruptSignal);
}

InterruptScope::~InterruptScope() {
  if (!owns_signals_) return;
  std::signal(SIGINT, previous_int_);
  std::signal(SIGTERM, previous_term_);
}

std::vector<double> ParseStations(const std::string& text, UnitSystem units,
                                  const std::string& option) {
  std::vector<double> out;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) {
    try {
      out.push_back(ParseQuantity(item, QuantityKind::kLength, units));
    } catch (const std::invalid_argument& e) {
      throw InputError("", option, fmt::format("station '{}': {}", EchoInput(item), e.what()));
    }
  }
  if (out.empty()) throw InputError("", option, "no stations given");
  return out;
}

double ParseOptionQuantity(const std::string& text, QuantityKind kind, UnitSystem units,
                           const std::string& option) {
  try {
    return ParseQuantity(text, kind, units);
  } catch (const std::invalid_argument& e) {
    throw InputError("", option, fmt::format("'{}': {}", EchoInput(text), e.what()));
  }
}

void CheckDistinctOutputs(const std::vector<std::string>& paths) {
  auto canonical = [](const std::string& p) {
    if (p == "-") return p;
    std::error_code ec;
    const auto c = std::filesystem::weakly_canonical(std::filesystem::absolute(p), ec);
    return ec ? p : c.lexically_normal().string();
  };
  // A character device (/dev/null) takes any number of outputs.
  auto device = [](const std::string& p) {
    struct stat st {};
    return p != "-" && ::stat(p.c_str(), &st) == 0 && S_ISCHR(st.st_mode);
  };
  for (std::size_t i = 0; i < paths.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (!paths[i].empty() && !paths[j].empty() && canonical(paths[i]) == canonical(paths[j]) &&
          !device(paths[i]))
        throw InputError("", "", fmt::format("two outputs are written to '{}'", paths[i]));
}

namespace {

namespace fs = std::filesystem;

// A folder that exists and takes files, or that can be made: in a folder
// that exists (`tree` false), or below the nearest folder that exists.
void CheckFolder(const std::string& path, bool tree) {
  fs::path p(path);
  if (!p.has_filename()) p = p.parent_path();  // "plots/"
  struct stat st {};
  if (::stat(p.c_str(), &st) == 0) {
    if (!S_ISDIR(st.st_mode)) throw OutputError(path + ": is not a folder");
    if (::access(p.c_str(), W_OK | X_OK) != 0)
      throw OutputError(fmt::format("{}: cannot write into it: {}", path, std::strerror(errno)));
    return;
  }
  if (errno != ENOENT) throw OutputError(fmt::format("{}: {}", path, std::strerror(errno)));
  fs::path parent = p.parent_path();
  if (parent.empty()) parent = ".";
  while (tree && ::stat(parent.c_str(), &st) != 0 && errno == ENOENT) {
    parent = parent.parent_path();
    if (parent.empty()) parent = ".";
  }
  if (::stat(parent.c_str(), &st) != 0)
    throw OutputError(fmt::format("{}: cannot make the folder: '{}' {}", path, parent.string(),
                                  errno == ENOENT ? "does not exist" : std::strerror(errno)));
  if (!S_ISDIR(st.st_mode))
    throw OutputError(fmt::format("{}: cannot make the folder: '{}' is not a folder", path, parent.string()));
  if (::access(parent.c_str(), W_OK | X_OK) != 0)
    throw OutputError(fmt::format("{}: cannot make the folder in '{}': {}", path, parent.string(),
                                  std::strerror(errno)));
}

}  // namespace

void CheckOutputs(const std::vector<Output>& outputs, const std::vector<std::string>& inputs) {
  std::vector<std::string> paths;
  for (const Output& o : outputs) paths.push_back(o.path);
  CheckDistinctOutputs(paths);
  // The regular files read: an output there would replace what it came from.
  struct Input {
    std::string path;
    dev_t device;
    ino_t inode;
  };
  std::vector<Input> read;
  for (const std::string& in : inputs) {
    struct stat st {};
    if (::stat(in.c_str(), &st) == 0 && S_ISREG(st.st_mode)) read.push_back({in, st.st_dev, st.st_ino});
  }
  auto not_an_input = [&](const Output& o, const std::string& file) {
    struct stat st {};
    if (::stat(file.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return;
    for (const Input& in : read)
      if (in.device == st.st_dev && in.inode == st.st_ino)
        throw InputError("", o.option,
                         in.path == file
                             ? fmt::format("{}: is an input of this run: choose another output", file)
                             : fmt::format("{}: is the input {} (the same file): choose another output",
                                           file, in.path));
  };
  for (const Output& o : outputs) {
    if (o.path.empty() || o.path == "-") continue;
    try {
      if (o.kind == Output::Kind::kFile) {
        CheckWritable(o.path);
        not_an_input(o, o.path);
      } else {
        CheckFolder(o.path, o.kind == Output::Kind::kFolderTree);
        for (const std::string& c : o.contents) not_an_input(o, (fs::path(o.path) / c).string());
      }
    } catch (const OutputError& e) {
      throw InputError("", o.option, e.what());
    }
  }
}

std::vector<std::string> ProblemInputs(const nlohmann::json& source, const std::string& path) {
  std::vector<std::string> inputs = ReferencedFiles(source, path);
  inputs.insert(inputs.begin(), path);
  return inputs;
}

Problem ReadProblemChecked(const std::string& path, const std::vector<Output>& outputs,
                           nlohmann::json* source) {
  std::string sha256;
  nlohmann::json json = ReadJsonFile(path, &sha256);
  Problem problem = ReadProblem(json, path);
  problem.source_sha256 = sha256;
  CheckOutputs(outputs, ProblemInputs(json, path));
  if (source != nullptr) *source = std::move(json);
  return problem;
}

Problem ReadProblemChecked(const CommonOptions& options, const std::vector<Output>& outputs,
                           nlohmann::json* source) {
  Problem problem = ReadProblemChecked(options.problem, outputs, source);
  ApplyUnits(options.units, &problem);
  return problem;
}

void ApplyUnits(const std::string& spec, Problem* problem) {
  if (spec.empty()) return;
  try {
    problem->display = ParseDisplayUnits(spec, problem->units);
  } catch (const std::invalid_argument& e) {
    throw InputError("", "--units", e.what());
  }
}

AeroContext LoadAeroContext(const CommonOptions& options, const std::string& command,
                            const std::vector<Output>& outputs) {
  return BuildAeroContext(ReadProblemChecked(options, outputs), command);
}

Report::Report(const std::string& json_path, const nlohmann::json& json, const std::string& input_sha256) {
  if (!json_path.empty()) {
    nlohmann::json document = json;
    document["program"] = ProgramJson(input_sha256);
    outputs_.emplace_back(json_path, document.dump(2) + "\n");
  }
  stdout_taken_ = json_path == "-";
}

Report& Report::File(const std::string& path, const std::function<std::string()>& content) {
  if (!path.empty()) outputs_.emplace_back(path, content());
  stdout_taken_ = stdout_taken_ || path == "-";
  return *this;
}

void Report::Write(const std::function<std::string()>& table) {
  if (!stdout_taken_ && !quiet_) outputs_.emplace_back("-", table());
  WriteOutputs(outputs_);
}

CLI::App* AddSubcommand(CLI::App& app, std::string_view name, std::string* input) {
  const CommandHelp& help = HelpOf(name);
  CLI::App* sub = app.add_subcommand(std::string(help.name), std::string(help.description));
  sub->add_option(std::string(help.argument), *input, std::string(help.input))->required();
  return sub;
}

void AddJson(CLI::App* sub, CommonOptions* options, std::string_view what) {
  sub->add_option("--json", options->json, fmt::format("Write {} as JSON to FILE ('-': stdout)", what));
}

void AddUnits(CLI::App* sub, CommonOptions* options) {
  sub->add_option("--units", options->units,
                  "Units of the results: US, SI, US-ksi, SI-mm, KIND=UNIT,... or both (KIND: length, force, "
                  "moment, stress, pressure, mass; overrides output_units)")
      ->type_name("SPEC");
}

void AddCsv(CLI::App* sub, CommonOptions* options, const std::string& what) {
  sub->add_option("--csv", options->csv, "Write " + what + " as CSV to FILE ('-': stdout)");
}

void AddPlot(CLI::App* sub, CommonOptions* options, const std::string& help) {
  sub->add_option("--plot", options->plot, help);
}

void AddJobs(CLI::App* sub, int* jobs, const std::string& what) {
  CLI::Option* option = sub->add_option("--jobs", *jobs, what + " in parallel (default 0: every CPU this process may use)")
                            ->type_name("N")
                            ->check(CLI::Range(0, 1024));
  AddDeprecated<int>(sub, "--threads", "--jobs", option, [jobs](const int& n) {
    if (n < 0 || n > 1024) throw InputError("", "--threads", fmt::format("{} is not in [0, 1024]", n));
    *jobs = n;
  });
}

namespace {
std::string& ProgramPathStore() {
  static std::string path;
  return path;
}
}  // namespace

void SetProgramPath(const std::string& path) { ProgramPathStore() = path; }
const std::string& ProgramPath() { return ProgramPathStore(); }

bool ProgressOptions::Wanted() const {
  return !quiet && (progress || (::isatty(2) != 0 && CurrentCapture() == nullptr));
}

std::unique_ptr<ProgressScope> ProgressOptions::Open(const std::string& label) const {
  if (!Wanted()) return nullptr;
  return std::make_unique<ProgressScope>(label, ::isatty(2) != 0);
}

void AddProgress(CLI::App* sub, ProgressOptions* options, const std::string& progress_help) {
  auto* quiet = sub->add_flag("--quiet", options->quiet,
                              "No progress and no summary table (the files asked for are still written)");
  sub->add_flag("--progress", options->progress, progress_help + " on stderr even when it is no terminal")
      ->excludes(quiet);
}

int Fail(Failure failure, const std::string& reason) {
  const char* heading = failure == Failure::kCheck       ? "check failed"
                        : failure == Failure::kNumerical ? "numerical failure"
                                                         : "interrupted";
  if (Capture* capture = CurrentCapture()) {
    capture->failure = failure;
    capture->reason = reason;
  }
  PrintMessage(fmt::format("{}: {}", heading, reason));
  return 1;
}

void WriteOutputs(const std::vector<std::pair<std::string, std::string>>& outputs) {
  std::vector<std::pair<std::string, std::string>> chosen;
  Capture* capture = CurrentCapture();
  for (const auto& o : outputs) {
    if (o.first.empty()) continue;
    if (capture != nullptr && o.first == "-")
      capture->standard_output += o.second;
    else
      chosen.push_back(o);
  }
  WriteFilesAtomically(chosen);
}

}  // namespace sting::cli

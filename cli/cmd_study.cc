// sting study STUDY.json: a trade study over a base problem (docs/commands/study.md).
// Cases run in parallel, each appended to DIR/cases.jsonl as
// it finishes; DIR/results.csv and DIR/results.json are written at the end.
// Exit 1 when interrupted (the finished cases are kept; --resume goes on) or
// when a merge is missing cases.
#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>

#include "common.h"
#include "sting/app/slurm.h"
#include "sting/app/study.h"
#include "sting/core/errors.h"
#include "sting/core/process.h"
#include "sting/io/optimize_results.h"
#include "sting/io/results.h"
#include "sting/io/study_reader.h"
#include "sting/io/study_results.h"

namespace sting::cli {
namespace {

namespace fs = std::filesystem;


struct StudyCommandOptions : ProgressOptions {
  std::string study, out, shard, plot;
  int jobs = 0;
  long case_problem = -1;
  bool resume = false, force = false;
  // `--plot` without a folder (the old flag): OUT/plots.
  bool plot_bare = false;
  // --slurm and its settings.
  bool slurm = false, dry_run = false;
  int shards = 0;
  SlurmSettings sbatch;
  std::vector<std::string> merge;
  // The plots' folder, "" for none.
  std::string PlotDir(const std::string& folder) const {
    return plot_bare ? (fs::path(folder) / "plots").string() : plot;
  }
};

// The files a study reads: the study file, the base problem and the files
// the base refers to, and the paths a factor sets (a trace, a library).
std::vector<std::string> StudyInputs(const Study& study) {
  std::vector<std::string> inputs = ReferencedFiles(study.base, study.base_file);
  inputs.push_back(study.file);
  if (!study.base_inline) inputs.push_back(study.base_file);
  const fs::path folder = fs::path(study.base_file).parent_path();
  for (const StudyFactor& f : study.factors)
    for (const std::string& p : f.Pointers()) {
      const std::string key = p.substr(p.rfind('/') + 1);
      if (key != "file" && key != "library") continue;
      for (const nlohmann::json& level : f.levels)
        if (level.is_string()) {
          const fs::path path(level.get<std::string>());
          inputs.push_back(path.is_absolute() ? path.string() : (folder / path).string());
        }
    }
  return inputs;
}

// Writes results.csv, results.json and the plots (with `merged`, the
// merge's study.json and cases.jsonl before them); returns the summary.
nlohmann::json WriteResults(const Study& study, const std::vector<CaseRecord>& records, long expected,
                            const std::string& out, const std::string& shard, const std::string& plots,
                            bool merged = false, int jobs = 0) {
  nlohmann::json json = StudyJson(study, records, expected);
  json["shard"] = shard;
  // The cases run at once (a merge ran none).
  if (!merged) json["jobs"] = jobs;
  json["program"] = ProgramJson(study.source_sha256);
  std::vector<std::pair<std::string, std::string>> files;
  if (merged) {
    std::string cases;
    for (const CaseRecord& r : records) cases += DumpJson(r.ToJson(), -1) + "\n";
    files.emplace_back((fs::path(out) / "study.json").string(), StudyHeader(study, shard));
    files.emplace_back((fs::path(out) / "cases.jsonl").string(), cases);
  }
  files.emplace_back((fs::path(out) / "results.csv").string(), StudyCsv(study, records));
  files.emplace_back((fs::path(out) / "results.json").string(), DumpJson(json, 2) + "\n");
  WriteOutputs(files);
  std::error_code ec;
  if (!plots.empty()) fs::create_directories(plots, ec);  // WritePlot reports a failure
  if (!plots.empty())
    for (const PlotOutcome& p : PlotStudy(plots, study, records))
      if (!p.message.empty()) {
        PrintMessage(fmt::format("note: {}", p.message));
        break;
      }
  return json;
}

// "K/N" of --shard: shard K of N, 1 <= K <= N (1/1 when not given).
std::pair<int, int> ParseShard(const std::string& s) {
  if (s.empty()) return {1, 1};
  const std::size_t slash = s.find('/');
  auto digits = [](const std::string& t) {
    return !t.empty() && t.size() <= 6 &&
           std::all_of(t.begin(), t.end(), [](char c) { return c >= '0' && c <= '9'; });
  };
  if (slash == std::string::npos || !digits(s.substr(0, slash)) || !digits(s.substr(slash + 1)))
    throw InputError("", "--shard", fmt::format("'{}' is not K/N with 1 <= K <= N", EchoInput(s)));
  const int shard = std::stoi(s.substr(0, slash));
  const int shards = std::stoi(s.substr(slash + 1));
  if (shards < 1 || shard < 1 || shard > shards)
    throw InputError("", "--shard", fmt::format("'{}' is not K/N with 1 <= K <= N", EchoInput(s)));
  return {shard, shards};
}

// --case-problem K: case K's problem file, its relative paths (material
// library, traces) rebased to the folder it is written to (the working
// folder for standard output).
int WriteCaseProblem(const Study& study, const StudyCommandOptions& options) {
  if (options.case_problem >= static_cast<long>(study.cases.size()))
    throw InputError("", "--case-problem", fmt::format("the study has cases 0 to {}", study.cases.size() - 1));
  const std::string target = options.out.empty() ? "-" : options.out;
  CheckOutputs({{"--out", target}}, StudyInputs(study));
  nlohmann::json doc = CaseProblem(study, study.cases[static_cast<std::size_t>(options.case_problem)]);
  RebasePaths(&doc, study.base_file, target == "-" ? "" : target);
  WriteOutputs({{target, DumpJson(doc, 2) + "\n"}});
  return 0;
}

std::string AbsolutePath(const std::string& path) {
  fs::path p = fs::absolute(path).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  return p.string();
}

// --merge: the finished folders' cases joined into `out`; exit 1 when a
// case is in none of them.
int MergeFolders(const Study& study, const StudyCommandOptions& options, const std::string& out) {
  // A folder that holds another study's results is not merged into:
  // empty, new, or this study's own (a shard's, an earlier merge's).
  // The folder that holds the shards' folders (OUT/shards/K into OUT) is
  // merged into too.
  std::vector<std::string> merged;
  for (const std::string& dir : options.merge) merged.push_back(AbsolutePath(dir) + "/");
  auto holds_merged = [&](const fs::path& entry) {
    const std::string prefix = AbsolutePath(entry.string()) + "/";
    return std::any_of(merged.begin(), merged.end(),
                       [&](const std::string& m) { return m.compare(0, prefix.size(), prefix) == 0; });
  };
  if (fs::exists(out) &&
      !CheckSameStudy(study, out, "; merge into a new or empty folder, or one of this study's")) {
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(out, ec))
      if (entry.path().filename() != ".lock" && !holds_merged(entry.path()))
        throw InputError(out, "",
                         fmt::format("holds '{}' but no study.json: it is no folder of this study; merge into a "
                                     "new or empty folder, or one of this study's",
                                     entry.path().filename().string()));
  }
  std::map<long, CaseRecord> all;
  for (const auto& dir : options.merge) {
    for (auto& r : ReadStudyRecords(study, dir, ": it cannot be merged into this one"))
      all.emplace(r.index, std::move(r));
  }
  std::vector<CaseRecord> records;
  for (auto& [i, r] : all) records.push_back(std::move(r));
  const long expected = static_cast<long>(study.cases.size());
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec || !fs::is_directory(out)) throw OutputError(fmt::format("{}: cannot create the output folder", out));
  const FolderLock lock(out);
  if (!lock.warning().empty()) PrintMessage(fmt::format("warning: {}", lock.warning()));
  const nlohmann::json summary = WriteResults(study, records, expected, out, "merged", options.PlotDir(out), true);
  if (!options.quiet) WriteOutputs({{"-", StudyTable(study, summary)}});
  const long missing = expected - static_cast<long>(records.size());
  if (missing > 0) {
    return Fail(Failure::kCheck,
                fmt::format("{} of {} cases are in none of the merged folders", missing, expected));
  }
  return 0;
}

// Before any case: every response resolved in the base problem's results,
// and each level read alone into the base.
void CheckOnBase(const Study& study) {
  try {
    for (const std::string& note : CheckResponsesOnBase(study)) PrintMessage(fmt::format("note: {}", note));
  } catch (const InterruptedError&) {
    throw NumericalError("interrupted before any case ran: nothing written");
  }
  const std::vector<std::string> warnings = CheckLevelsOnBase(study);
  for (std::size_t i = 0; i < std::min<std::size_t>(warnings.size(), 10); ++i)
    PrintMessage(fmt::format("warning: {}", warnings[i]));
  if (warnings.size() > 10) PrintMessage(fmt::format("warning: ... and {} more levels", warnings.size() - 10));
}

// What --slurm submitted (or, in a dry run, wrote), and how to follow it.
std::string SlurmTable(const Study& study, const SlurmSubmission& s, const std::string& study_arg,
                       const std::string& out) {
  // (The command that goes on names the program and the study by absolute
  // path, as the scripts do: it works from any folder.)
  std::string text = fmt::format("Study {} ({} cases) on Slurm, {} shards, into {}\n", study.file,
                                 study.cases.size(), s.shards, out);
  const std::string resume = fmt::format("{} study {} --resume --slurm --out {}", ShellQuote(ProgramPath()),
                                         ShellQuote(study_arg), ShellQuote(out));
  if (s.complete) return text + "every case is merged in " + out + "/results.csv: nothing to submit\n";
  const std::string tasks = ArrayRanges(s.tasks);
  if (s.array_job.empty() && s.merge_job.empty()) {
    text += fmt::format("wrote {} and {}; nothing submitted. To submit:\n", s.array_script, s.merge_script);
    for (const std::string& c : s.commands) text += "  " + c + "\n";
    return text;
  }
  if (!s.missing.empty()) {
    text += "shards missing cases:";
    for (const SlurmSubmission::Progress& p : s.missing)
      text += fmt::format(" {} ({} of {})", p.shard, p.have, p.cases);
    text += "\n";
  }
  if (!s.array_job.empty())
    text += fmt::format("  array job {}, {} {}: {} (logs {}/slurm/shard-K.out)\n", s.array_job,
                        s.tasks.size() == 1 ? "task" : "tasks", tasks, s.array_script, out);
  text += fmt::format("  merge job {}{}: {} (log {}/slurm/merge.out)\n", s.merge_job,
                      s.array_job.empty() ? "" : ", once every task succeeded", s.merge_script, out);
  text += fmt::format("Follow them: squeue -j {}\n",
                      s.array_job.empty() ? s.merge_job : s.array_job + "," + s.merge_job);
  text += fmt::format("The results: {}/results.csv once job {} has ended.\n", out, s.merge_job);
  if (!s.array_job.empty())
    text += fmt::format("If a task fails or reaches its time limit, the merge waits; then\n  {}\n"
                        "submits again the shards missing cases.\n",
                        resume);
  return text;
}

// --slurm: the study as a Slurm job array and a merge (app/slurm.h).
int SubmitToSlurm(const Study& study, const StudyCommandOptions& options, const std::string& out) {
  if (ProgramPath().empty())
    throw InputError("", "--slurm",
                     "the batch scripts run the sting program: submit from the command line (sting study --slurm)");
  SlurmOptions slurm;
  slurm.program = ProgramPath();
  slurm.study = AbsolutePath(options.study);
  slurm.out_dir = AbsolutePath(out);
  const std::string plots = options.PlotDir(slurm.out_dir);
  slurm.shards = options.shards;
  slurm.settings = options.sbatch;
  if (!plots.empty()) slurm.settings.plot_dir = AbsolutePath(plots);
  slurm.resume = options.resume;
  slurm.dry_run = options.dry_run;
  // A study the base refuses is refused here, not in every task.
  if (!options.resume) CheckOnBase(study);
  const SlurmSubmission submission = SubmitStudyToSlurm(study, slurm);
  for (const std::string& note : submission.notes) PrintMessage("note: " + note);
  if (!options.quiet) WriteOutputs({{"-", SlurmTable(study, submission, slurm.study, slurm.out_dir)}});
  return 0;
}

int RunStudyCommand(const StudyCommandOptions& options) {
  const auto [shard, shards] = ParseShard(options.shard);
  if (!options.merge.empty() && (options.resume || !options.shard.empty()))
    throw InputError("", "--merge", "--merge joins finished folders: it takes no --resume or --shard");
  const Study study = ReadStudyFile(options.study);
  if (options.case_problem >= 0) return WriteCaseProblem(study, options);
  std::string out = options.out;
  if (out.empty()) out = StudyStem(options.study) + "_results";

  // What a run or a merge writes into its folder.
  const std::vector<std::string> contents = {"study.json", "cases.jsonl", "results.csv", "results.json"};
  std::vector<Output> outputs = {{"--out", out, Output::Kind::kFolderTree, contents}};
  // The plots' folder may lie inside --out, made with it.
  if (!options.plot.empty()) outputs.push_back({"--plot", options.plot, Output::Kind::kFolderTree});
  CheckOutputs(outputs, StudyInputs(study));
  if (options.force && !options.merge.empty())
    throw InputError("", "--force", "--force runs anew: it takes no --merge");
  if (options.force) CheckForcedFolder(out, options.plot, StudyInputs(study));
  if (!options.merge.empty()) return MergeFolders(study, options, out);
  if (options.slurm) return SubmitToSlurm(study, options, out);

  StudyRunOptions run;
  run.out_dir = out;
  run.jobs = options.jobs;
  run.shard = shard;
  run.shards = shards;
  run.resume = options.resume;
  run.force = options.force;
  run.plot_dir = options.plot;
  run.inputs = StudyInputs(study);
  run.progress = options.Wanted();
  std::vector<CaseRecord> records;
  // Ctrl-C or SIGTERM: no more cases are handed out; the finished ones stay.
  const InterruptScope interrupt;
  // A folder that exists is locked and checked first (another run in it, a
  // different study, --resume missing); a new one is made only once the
  // study has passed the checks on the base, so a refused study writes
  // nothing (a resume that has cases does not check again).
  std::unique_ptr<StudyFolder> folder;
  if (fs::exists(out) && !options.force) folder = std::make_unique<StudyFolder>(study, run);
  if (!folder || folder->records().empty()) CheckOnBase(study);
  if (!folder) folder = std::make_unique<StudyFolder>(study, run);
  if (!folder->warning().empty()) PrintMessage(fmt::format("warning: {}", folder->warning()));
  const StudyRunSummary summary = RunStudy(study, run, *folder, &records);
  // The tables are written while the folder is still locked.
  const nlohmann::json results =
      WriteResults(study, records, summary.in_shard, out, fmt::format("{}/{}", shard, shards),
                   options.PlotDir(out), false, summary.jobs);
  if (!options.quiet) WriteOutputs({{"-", StudyTable(study, results)}});
  if (summary.failed > 0)
    PrintMessage(fmt::format("note: {} case(s) failed; their reasons are in {}/results.csv", summary.failed, out));
  if (summary.interrupted) {
    return Fail(Failure::kInterrupted,
                fmt::format("{} of {} cases are done and kept in {}/cases.jsonl; --resume runs the rest",
                            records.size(), summary.in_shard, out));
  }
  return 0;
}

// --slurm and the options only it takes.
void AddSlurm(CLI::App* sub, StudyCommandOptions* options) {
  const std::string group = "Slurm (with --slurm)";
  auto* slurm = sub->add_flag("--slurm", options->slurm,
                              "Submit the study to Slurm as a job array of --shards N shards and a merge job "
                              "after them (with --resume: the shards missing cases), then return");
  for (const char* other : {"--merge", "--shard", "--jobs", "--threads", "--force", "--case-problem"})
    slurm->excludes(sub->get_option(other));
  auto needs = [&](CLI::Option* option) { option->needs(slurm)->group(group); };
  needs(sub->add_option("--shards", options->shards,
                        fmt::format("Shards, one array task each (default: the cases, at most {})",
                                    kDefaultSlurmShards))
            ->type_name("N")
            ->check(CLI::Range(1, 100000)));
  needs(sub->add_option("--partition", options->sbatch.partition, "The partition to submit to")
            ->type_name("NAME"));
  needs(sub->add_option("--time", options->sbatch.time, "Each job's time limit (minutes, HH:MM:SS, D-HH:MM:SS)")
            ->type_name("TIME"));
  needs(sub->add_option("--cpus-per-task", options->sbatch.cpus_per_task,
                        "CPUs of each array task, its cases run on them")
            ->type_name("N")
            ->check(CLI::Range(1, 4096)));
  needs(sub->add_option("--sbatch-arg", options->sbatch.sbatch_args,
                        "One more sbatch option for both jobs, as --sbatch-arg=--account=NAME (repeatable)")
            ->type_name("OPTION"));
  needs(sub->add_flag("--dry-run", options->dry_run, "Write the batch scripts, print how to submit them, "
                                                     "submit nothing"));
}

}  // namespace

void SetupStudy(CLI::App& app, Runner* runner) {
  auto options = std::make_shared<StudyCommandOptions>();
  CLI::App* sub = AddSubcommand(app, "study", &options->study);
  sub->add_option("--out", options->out, "Output folder (default: <study name>_results)")->type_name("DIR");
  AddJobs(sub, &options->jobs, "Cases");
  sub->add_option("--shard", options->shard, "Run only the K-th of N slices of the cases (K/N)")->type_name("K/N");
  auto* resume = sub->add_flag("--resume", options->resume, "Run only the cases missing from DIR/cases.jsonl");
  sub->add_flag("--force", options->force,
                "Run anew into a folder of earlier results, removing them (refused for a folder that is no "
                "study's)")
      ->excludes(resume);
  sub->add_option("--merge", options->merge,
                  "Join the output folders of shards into --out instead of running")
      ->type_name("DIR")
      ->expected(1, -1);
  auto* plot = sub->add_option("--plot", options->plot,
                               "Plot each response against each factor into DIR (bare --plot: OUT/plots)")
                   ->type_name("DIR")
                   ->expected(0, 1);
  sub->add_option("--case-problem", options->case_problem,
                  "Write the problem of case K (to --out or stdout) and stop")
      ->type_name("K")
      ->check(CLI::Range(0L, 100000000L));
  AddProgress(sub, options.get(), "The progress bar");
  AddSlurm(sub, options.get());
  sub->callback([options, plot, runner] {
    if (plot->count() > 0 && options->plot.empty()) {
      // (CLI11 gives a bare --plot and --plot "" alike: both are the old flag.)
      PrintMessage("warning: a bare --plot is deprecated and goes in version 0.3: use --plot DIR");
      options->plot_bare = true;
    }
    *runner = [options] { return RunStudyCommand(*options); };
  });
}

}  // namespace sting::cli

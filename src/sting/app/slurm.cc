#include "sting/app/slurm.h"

#include <fmt/format.h>
#include <pthread.h>

#include <algorithm>
#include <cctype>
#include <csignal>
#include <ctime>
#include <filesystem>
#include <set>

#include "sting/app/study.h"
#include "sting/core/errors.h"
#include "sting/core/process.h"
#include "sting/io/atomic_file.h"
#include "sting/io/json_reader.h"
#include "sting/study/records.h"

namespace sting {
namespace {

namespace fs = std::filesystem;

// The files of OUT/slurm.
struct SlurmPaths {
  fs::path out, slurm, jobs, array, merge, shards;
  explicit SlurmPaths(const std::string& dir)
      : out(dir), slurm(out / "slurm"), jobs(slurm / "jobs.json"), array(slurm / "array.sbatch"),
        merge(slurm / "merge.sbatch"), shards(out / "shards") {}
  fs::path Shard(int k) const { return shards / std::to_string(k); }
};

// The value of an #SBATCH line: sbatch splits it at blanks, reads ' and "
// as quotes and # as the start of a comment, so a path holding any of them
// is double-quoted (CheckSlurmPath refused what a quote cannot carry).
std::string DirectiveValue(const std::string& s) {
  return s.find_first_of(" \t'#") == std::string::npos ? s : "\"" + s + "\"";
}

// A path that goes into an #SBATCH line or a filename pattern: no double
// quote, backslash, newline or '%' (Slurm's pattern character).
void CheckSlurmPath(const std::string& path, const char* option) {
  if (path.find_first_of("\"\\%\n\r") != std::string::npos)
    throw InputError("", option,
                     fmt::format("'{}' holds a double quote, backslash, '%' or line break, which Slurm's "
                                 "#SBATCH lines cannot carry: choose a folder without them",
                                 EchoInput(path)));
}

// A path written into the scripts' comments and commands (quoted there): no
// line break, which would end a comment.
void CheckOneLine(const std::string& path, const char* what) {
  if (path.find_first_of("\n\r") != std::string::npos)
    throw InputError("", "--slurm", fmt::format("the {} '{}' holds a line break", what, EchoInput(path)));
}

// Options the scripts set themselves, which an --sbatch-arg may not change.
bool SetByTheScripts(const std::string& arg) {
  for (const char* own : {"--array", "--output", "--error", "--open-mode", "--dependency", "--parsable",
                          "--wrap", "--job-name", "--signal"})
    if (arg == own || arg.rfind(std::string(own) + "=", 0) == 0) return true;
  for (const char* own : {"-a", "-o", "-e", "-d", "-J"})
    if (arg.rfind(own, 0) == 0) return true;
  return false;
}

void CheckSettings(const SlurmSettings& s) {
  if (!s.partition.empty() && s.partition.find_first_of(" \t\n\r\"'\\") != std::string::npos)
    throw InputError("", "--partition", fmt::format("'{}' is not a partition name", EchoInput(s.partition)));
  // Slurm's notations: MM, MM:SS, HH:MM:SS, D-HH, D-HH:MM, D-HH:MM:SS.
  if (!s.time.empty() && (s.time.find_first_not_of("0123456789:-") != std::string::npos ||
                          !std::isdigit(static_cast<unsigned char>(s.time.front())) ||
                          !std::isdigit(static_cast<unsigned char>(s.time.back()))))
    throw InputError("", "--time",
                     fmt::format("'{}' is not a time limit: minutes, MM:SS, HH:MM:SS or D-HH:MM:SS",
                                 EchoInput(s.time)));
  for (const std::string& arg : s.sbatch_args) {
    if (arg.size() < 2 || arg[0] != '-' || arg.find_first_of("\n\r") != std::string::npos)
      throw InputError("", "--sbatch-arg",
                       fmt::format("'{}' is not one sbatch option (such as --account=NAME or --mem=4G)",
                                   EchoInput(arg)));
    if (SetByTheScripts(arg))
      throw InputError("", "--sbatch-arg",
                       fmt::format("'{}': the scripts set the array, the logs, the job names, the signal and "
                                   "the merge's dependency themselves",
                                   EchoInput(arg)));
  }
  if (!s.plot_dir.empty()) CheckSlurmPath(s.plot_dir, "--plot");
}

// The jobs' name: the study's stem in letters, digits, '-' and '_'.
std::string StudyName(const Study& study) {
  std::string name;
  for (char c : StudyStem(study.file))
    name += std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' ? c : '_';
  return name;
}

// The #SBATCH lines both scripts share.
std::string SharedDirectives(const SlurmSettings& s) {
  std::string lines;
  if (!s.partition.empty()) lines += fmt::format("#SBATCH --partition={}\n", s.partition);
  if (!s.time.empty()) lines += fmt::format("#SBATCH --time={}\n", s.time);
  for (const std::string& arg : s.sbatch_args) lines += fmt::format("#SBATCH {}\n", arg);
  return lines;
}

std::string Trim(std::string s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
  std::size_t start = 0;
  while (start < s.size() && std::isspace(static_cast<unsigned char>(s[start]))) ++start;
  return s.substr(start);
}

std::string CommandLine(const std::vector<std::string>& argv) {
  std::string line;
  for (const std::string& a : argv) line += (line.empty() ? "" : " ") + ShellQuote(a);
  return line;
}

// Runs sbatch --parsable ...: the job id; InputError with sbatch's message,
// `*refused` set when sbatch refused the job (exit status not 0), so that
// no job of it can be in the queue.
std::string Sbatch(const std::vector<std::string>& argv, const std::string& what, bool* refused) {
  const ProcessResult r = RunProgram(argv);
  *refused = !r.started || r.status != 0;
  if (!r.started) throw InputError("", "--slurm", fmt::format("sbatch could not be run: {}", r.error));
  const std::string message = Trim(r.err.empty() ? r.out : r.err);
  if (r.status != 0)
    throw InputError("", "--slurm",
                     fmt::format("sbatch refused {} (exit status {}): {}", what, r.status,
                                 message.empty() ? std::string("no message") : message));
  // --parsable prints "ID" or "ID;CLUSTER", last (a site's wrapper may
  // print more before it).
  const std::string out = Trim(r.out);
  const std::string last = Trim(out.substr(out.find_last_of('\n') == std::string::npos ? 0 : out.find_last_of('\n') + 1));
  const std::string id = Trim(last.substr(0, last.find(';')));
  if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos)
    throw InputError("", "--slurm",
                     fmt::format("sbatch accepted {} but printed no job id ('{}'): see squeue before submitting "
                                 "again",
                                 what, EchoInput(out)));
  return id;
}

struct QueueEntry {
  std::string array_job, id, state, reason;
};

// A job state after which the job runs no more (squeue --states=all lists
// them for a while after the end).
bool Finished(const std::string& state) {
  for (const char* end : {"COMPLETED", "CANCELLED", "FAILED", "TIMEOUT", "NODE_FAIL", "PREEMPTED", "BOOT_FAIL",
                          "DEADLINE", "OUT_OF_MEMORY", "REVOKED"})
    if (state.rfind(end, 0) == 0) return true;
  return false;
}

// The jobs among `ids` that Slurm's queue still holds (pending, running,
// completing); an array's tasks each as an entry.
std::vector<QueueEntry> Queued(const std::vector<std::string>& ids) {
  std::string list;
  for (const std::string& id : ids)
    if (!id.empty()) list += (list.empty() ? "" : ",") + id;
  if (list.empty()) return {};
  // Every state, the filtering here: a user's SQUEUE_STATES (or _USERS,
  // _PARTITION, ...) would hide tasks that still run.
  const ProcessResult r = RunProgram({"squeue", "--noheader", "--states=all", "--format=%F|%i|%T|%r", "--jobs=" + list},
                                     true, {"SQUEUE_"});
  if (!r.started) throw InputError("", "--resume", fmt::format("squeue could not be run: {}", r.error));
  // Jobs that left the queue long ago are unknown to it.
  if (r.status != 0 && r.err.find("Invalid job id") != std::string::npos) return {};
  if (r.status != 0)
    throw InputError("", "--resume", fmt::format("squeue failed (exit status {}): {}", r.status, Trim(r.err)));
  std::vector<QueueEntry> entries;
  std::size_t start = 0;
  const std::string& text = r.out;
  while (start < text.size()) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    const std::string line = Trim(text.substr(start, end - start));
    start = end + 1;
    std::vector<std::string> fields;
    std::size_t from = 0;
    for (std::size_t bar; (bar = line.find('|', from)) != std::string::npos; from = bar + 1)
      fields.push_back(line.substr(from, bar - from));
    fields.push_back(line.substr(from));
    if (fields.size() == 4 && !Finished(fields[2])) entries.push_back({fields[0], fields[1], fields[2], fields[3]});
  }
  return entries;
}

// The cases of shard k of n, and how many of them its folder holds.
std::pair<long, long> ShardProgress(const Study& study, const SlurmPaths& paths, int k, int n) {
  long expected = 0, have = 0;
  for (const StudyCase& c : study.cases)
    if (InShard(c.index, k, n)) ++expected;
  const std::string dir = paths.Shard(k).string();
  if (fs::exists(fs::path(dir) / "study.json"))
    for (const CaseRecord& r : ReadStudyRecords(study, dir, "; it is not this study's shard"))
      if (InShard(r.index, k, n)) ++have;
  return {expected, have};
}

// The record of OUT/slurm/jobs.json, checked.
struct JobsRecord {
  int shards = 0;
  SlurmSettings settings;
  nlohmann::json submissions = nlohmann::json::array();
};

// A job id of a submission: null (not submitted) or a string of digits.
std::string JobId(const nlohmann::json& submission, const char* key, const std::string& file, std::size_t i) {
  const nlohmann::json& v = submission[key];
  if (v.is_null()) return "";
  if (!v.is_string() || v.get<std::string>().empty() ||
      v.get<std::string>().find_first_not_of("0123456789") != std::string::npos)
    throw InputError(file, fmt::format("/submissions/{}/{}", i, key), "not a job id (a string of digits) or null");
  return v.get<std::string>();
}

JobsRecord ReadJobs(const fs::path& path) {
  const std::string file = path.string();
  const nlohmann::json j = ReadJsonFile(file);
  JobsRecord record;
  if (!j.is_object() || !j.contains("shards") || !j["shards"].is_number_integer() || j["shards"].get<int>() < 1)
    throw InputError(file, "/shards", "missing or not a positive integer: not a record sting study --slurm wrote");
  record.shards = j["shards"].get<int>();
  if (!j.contains("submissions") || !j["submissions"].is_array())
    throw InputError(file, "/submissions", "missing or not an array");
  record.submissions = j["submissions"];
  for (std::size_t i = 0; i < record.submissions.size(); ++i) {
    nlohmann::json& entry = record.submissions[i];
    if (!entry.is_object()) throw InputError(file, fmt::format("/submissions/{}", i), "not an object");
    for (const char* key : {"array", "merge"}) {
      if (!entry.contains(key)) entry[key] = nullptr;
      JobId(entry, key, file, i);
    }
  }
  const nlohmann::json s = j.value("settings", nlohmann::json::object());
  if (!s.is_object()) throw InputError(file, "/settings", "not an object");
  try {
    record.settings.partition = s.value("partition", "");
    record.settings.time = s.value("time", "");
    record.settings.cpus_per_task = s.value("cpus_per_task", 0);
    record.settings.sbatch_args = s.value("sbatch_args", std::vector<std::string>{});
    record.settings.plot_dir = s.value("plot", "");
  } catch (const nlohmann::json::exception&) {
    throw InputError(file, "/settings", "a setting of the wrong type");
  }
  return record;
}

std::string JobsText(const std::string& study_file, const JobsRecord& r) {
  const nlohmann::json j = {
      {"study", study_file},
      {"shards", r.shards},
      {"settings",
       {{"partition", r.settings.partition},
        {"time", r.settings.time},
        {"cpus_per_task", r.settings.cpus_per_task},
        {"sbatch_args", r.settings.sbatch_args},
        {"plot", r.settings.plot_dir}}},
      {"submissions", r.submissions}};
  return j.dump(2) + "\n";
}

std::string Now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

// A first submission's folder: new, empty, or what a dry run wrote (the
// scripts, jobs.json without submissions, study.json of this study, an
// empty shards/).
void CheckNewFolder(const Study& study, const SlurmPaths& paths) {
  if (!fs::exists(paths.out)) return;
  if (!fs::is_directory(paths.out)) throw InputError(paths.out.string(), "", "is not a folder");
  CheckSameStudy(study, paths.out.string(), "; use another --out");
  if (fs::exists(paths.jobs) && !ReadJobs(paths.jobs).submissions.empty())
    throw InputError(paths.jobs.string(), "",
                     "records an earlier submission of this study: --resume --slurm submits again the shards "
                     "missing cases, or choose another --out");
  const std::set<std::string> top = {".lock", "study.json", "slurm"};
  const std::set<std::string> scripts = {"array.sbatch", "merge.sbatch", "jobs.json"};
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(paths.out, ec)) {
    const std::string name = entry.path().filename().string();
    bool allowed = top.count(name) > 0;
    if (name == "shards") allowed = entry.is_directory() && fs::is_empty(entry.path(), ec);
    if (name == "slurm") {
      allowed = entry.is_directory();
      for (const auto& inner : fs::directory_iterator(entry.path(), ec))
        allowed = allowed && scripts.count(inner.path().filename().string()) > 0;
    }
    if (!allowed)
      throw InputError(paths.out.string(), "",
                       fmt::format("holds '{}': --slurm submits into a new or empty folder (or one its --dry-run "
                                   "wrote); --resume --slurm goes on with an earlier submission",
                                   name));
  }
}

// The earlier submission's jobs. Its array may have no task left in the
// queue (they would run twice), and its merge may be in the queue only
// waiting for ever on an array that failed (DependencyNeverSatisfied),
// when it is cancelled: a merge that runs or may still run is waited for.
void SettleEarlierJobs(const JobsRecord& record, const SlurmPaths& paths, bool dry_run,
                       std::vector<std::string>* notes) {
  if (record.submissions.empty()) return;
  const std::string file = paths.jobs.string();
  const std::size_t last_index = record.submissions.size() - 1;
  const std::string array = JobId(record.submissions[last_index], "array", file, last_index);
  const std::string merge = JobId(record.submissions[last_index], "merge", file, last_index);
  if (dry_run && FindProgram("squeue").empty()) {
    notes->push_back("squeue is not on PATH: whether the earlier jobs still run was not checked");
    return;
  }
  long array_tasks = 0;
  const QueueEntry* waiting_merge = nullptr;
  const std::vector<QueueEntry> queued = Queued({array, merge});
  for (const QueueEntry& e : queued) {
    if (!array.empty() && e.array_job == array) ++array_tasks;
    if (!merge.empty() && e.id == merge) waiting_merge = &e;
  }
  if (array_tasks > 0)
    throw InputError(file, "",
                     fmt::format("array job {} of the earlier submission is still in Slurm's queue (squeue -j {}): "
                                 "wait for it to end, or scancel {}, then --resume --slurm",
                                 array, array, array));
  if (waiting_merge == nullptr) return;
  if (waiting_merge->state != "PENDING" || waiting_merge->reason != "DependencyNeverSatisfied")
    throw InputError(file, "",
                     fmt::format("merge job {} of the earlier submission is still in Slurm's queue ({}, {}): it "
                                 "will run; wait for it to end (squeue -j {})",
                                 merge, waiting_merge->state, waiting_merge->reason, merge));
  if (dry_run) {
    notes->push_back(fmt::format("the earlier merge job {} waits for ever; a submission cancels it", merge));
    return;
  }
  const ProcessResult r = RunProgram({"scancel", merge});
  if (r.started && r.status == 0)
    notes->push_back(fmt::format("cancelled the earlier merge job {}, which waited for an array that did not "
                                 "succeed",
                                 merge));
  else
    notes->push_back(fmt::format("could not cancel the earlier merge job {} ({}): scancel {}", merge,
                                 r.started ? Trim(r.err) : r.error, merge));
}

// Signals that would stop the program between a job's submission and its
// record in jobs.json are held back until the record is written.
class HoldSignals {
 public:
  HoldSignals() {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    sigaddset(&set, SIGHUP);
    pthread_sigmask(SIG_BLOCK, &set, &previous_);
  }
  ~HoldSignals() { pthread_sigmask(SIG_SETMASK, &previous_, nullptr); }
  HoldSignals(const HoldSignals&) = delete;
  HoldSignals& operator=(const HoldSignals&) = delete;

 private:
  sigset_t previous_;
};

}  // namespace

std::string ArrayRanges(const std::vector<int>& shards) {
  std::string text;
  for (std::size_t i = 0; i < shards.size();) {
    std::size_t j = i;
    while (j + 1 < shards.size() && shards[j + 1] == shards[j] + 1) ++j;
    text += (text.empty() ? "" : ",") + (j == i ? std::to_string(shards[i])
                                                : fmt::format("{}-{}", shards[i], shards[j]));
    i = j + 1;
  }
  return text;
}

SlurmScripts SlurmScriptsFor(const Study& study, const SlurmOptions& o, int shards) {
  const SlurmPaths paths(o.out_dir);
  const std::string name = StudyName(study);
  const std::string q_program = ShellQuote(o.program), q_study = ShellQuote(o.study);
  const std::string resume = fmt::format("{} study {} --resume --slurm --out {}", q_program, q_study,
                                         ShellQuote(paths.out.string()));
  SlurmScripts s;
  s.array = fmt::format(
      "#!/bin/bash\n"
      "# A trade study in {n} shards, written by `sting study --slurm`: task K of\n"
      "# this job array runs shard K into OUT/shards/K, where\n"
      "#   STUDY = {study}\n"
      "#   OUT   = {out}\n"
      "# Submitted with merge.sbatch after it (--dependency=afterok:<this job>).\n"
      "#SBATCH --job-name=sting-{name}\n"
      "#SBATCH --array=1-{n}\n"
      "#SBATCH --output={log}\n"
      "#SBATCH --open-mode=append\n"
      "#SBATCH --signal=B:TERM@60\n"
      "{cpus}{shared}"
      "# A task that stops (its time limit sends SIGTERM a minute before) keeps\n"
      "# the cases it finished; this submits again the shards missing cases:\n"
      "#   {resume}\n"
      "set -eu\n"
      "exec {program} study {q_study} --shard \"$SLURM_ARRAY_TASK_ID/{n}\" \\\n"
      "  --out {q_shards}/\"$SLURM_ARRAY_TASK_ID\" --jobs \"${{SLURM_CPUS_PER_TASK:-0}}\" --resume\n",
      fmt::arg("study", o.study), fmt::arg("n", shards), fmt::arg("out", paths.out.string()),
      fmt::arg("name", name), fmt::arg("log", DirectiveValue((paths.slurm / "shard-%a.out").string())),
      fmt::arg("cpus", o.settings.cpus_per_task > 0
                           ? fmt::format("#SBATCH --cpus-per-task={}\n", o.settings.cpus_per_task)
                           : std::string()),
      fmt::arg("shared", SharedDirectives(o.settings)), fmt::arg("resume", resume),
      fmt::arg("program", q_program), fmt::arg("q_study", q_study),
      fmt::arg("q_shards", ShellQuote(paths.shards.string())));
  s.merge = fmt::format(
      "#!/bin/bash\n"
      "# The merge of a trade study's shards, written by `sting study --slurm`:\n"
      "# joins OUT/shards/* into OUT (results.csv, results.json), where\n"
      "#   STUDY = {study}\n"
      "#   OUT   = {out}\n"
      "# Submitted after the job array (--dependency=afterok:<array job>).\n"
      "#SBATCH --job-name=sting-{name}-merge\n"
      "#SBATCH --output={log}\n"
      "#SBATCH --open-mode=append\n"
      "{shared}"
      "set -eu\n"
      "exec {program} study {q_study} --merge {q_shards}/* --out {q_out}{plot}\n",
      fmt::arg("study", o.study), fmt::arg("out", paths.out.string()),
      fmt::arg("name", name), fmt::arg("log", DirectiveValue((paths.slurm / "merge.out").string())),
      fmt::arg("shared", SharedDirectives(o.settings)), fmt::arg("program", q_program),
      fmt::arg("q_study", q_study), fmt::arg("q_shards", ShellQuote(paths.shards.string())),
      fmt::arg("q_out", ShellQuote(paths.out.string())),
      fmt::arg("plot", o.settings.plot_dir.empty() ? std::string() : " --plot " + ShellQuote(o.settings.plot_dir)));
  return s;
}

namespace {

// The record a submission starts from: a new one (its shard count), or
// with --resume the earlier one, whose settings fill in those not given
// again (into o->settings).
JobsRecord StartRecord(const Study& study, const SlurmPaths& paths, SlurmOptions* options) {
  SlurmOptions& o = *options;
  const long cases = static_cast<long>(study.cases.size());
  JobsRecord record;
  if (!o.resume) {
    CheckNewFolder(study, paths);
    record.shards = o.shards > 0 ? o.shards : static_cast<int>(std::min<long>(cases, kDefaultSlurmShards));
    if (record.shards > cases)
      throw InputError("", "--shards", fmt::format("{}: the study has {} cases, so at most {} shards",
                                                   record.shards, cases, cases));
    if (fs::exists(paths.jobs)) record.submissions = ReadJobs(paths.jobs).submissions;  // (none: a dry run's)
  } else {
    if (!fs::exists(paths.jobs))
      throw InputError(paths.jobs.string(), "",
                       "no such file: the folder holds no submission to go on with; --slurm without --resume "
                       "submits the study");
    if (!CheckSameStudy(study, paths.out.string(), "; use another --out"))
      throw InputError((paths.out / "study.json").string(), "", "no such file: the folder holds no study");
    record = ReadJobs(paths.jobs);
    if (o.shards > 0 && o.shards != record.shards)
      throw InputError("", "--shards",
                       fmt::format("{}: the study was submitted as {} shards, and goes on as {}", o.shards,
                                   record.shards, record.shards));
    // A setting not given again is the earlier submission's.
    SlurmSettings& s = o.settings;
    if (s.partition.empty()) s.partition = record.settings.partition;
    if (s.time.empty()) s.time = record.settings.time;
    if (s.cpus_per_task == 0) s.cpus_per_task = record.settings.cpus_per_task;
    if (s.sbatch_args.empty()) s.sbatch_args = record.settings.sbatch_args;
    if (s.plot_dir.empty()) s.plot_dir = record.settings.plot_dir;
  }
  return record;
}

}  // namespace

SlurmSubmission SubmitStudyToSlurm(const Study& study, const SlurmOptions& options) {
  const SlurmPaths paths(options.out_dir);
  CheckSlurmPath(options.out_dir, "--out");
  CheckOneLine(options.study, "study file");
  CheckOneLine(options.program, "program");
  const long cases = static_cast<long>(study.cases.size());
  SlurmOptions o = options;
  JobsRecord record = StartRecord(study, paths, &o);
  SlurmSubmission result;
  // (After the merge with jobs.json's settings, which are checked alike.)
  CheckSettings(o.settings);
  result.shards = record.shards;
  if (!o.dry_run && FindProgram("sbatch").empty())
    throw InputError("", "--slurm",
                     "sbatch is not on PATH: Slurm's client commands (Debian package slurm-client) submit the "
                     "jobs; --dry-run writes the scripts without submitting");
  // --resume after the merge: nothing to do, whatever is left of the shards.
  if (options.resume && fs::exists(paths.out / "cases.jsonl") &&
      static_cast<long>(ReadStudyRecords(study, paths.out.string(), "").size()) == cases) {
    result.complete = true;
    return result;
  }

  // A folder made here goes again if sbatch refuses the array.
  const bool created = !fs::exists(paths.out);
  std::error_code ec;
  fs::create_directories(paths.slurm, ec);
  fs::create_directories(paths.shards, ec);
  if (ec || !fs::is_directory(paths.slurm))
    throw OutputError(fmt::format("{}: cannot create the folder", paths.slurm.string()));
  const FolderLock lock(paths.out.string());
  if (!lock.warning().empty()) result.notes.push_back(lock.warning());
  if (options.resume) SettleEarlierJobs(record, paths, o.dry_run, &result.notes);

  // The shards to submit: all of them, or (--resume) those missing cases.
  for (int k = 1; k <= record.shards; ++k) {
    if (!options.resume) {
      result.tasks.push_back(k);
      continue;
    }
    const auto [expected, have] = ShardProgress(study, paths, k, record.shards);
    if (have >= expected) continue;
    result.tasks.push_back(k);
    result.missing.push_back({k, have, expected});
  }

  // The scripts (sbatch reads them), the folder marked as this study's (a
  // merge may go into it); jobs.json takes the new settings only with a job
  // sbatch accepted (or in a dry run).
  const SlurmScripts scripts = SlurmScriptsFor(study, o, record.shards);
  result.array_script = paths.array.string();
  result.merge_script = paths.merge.string();
  std::vector<std::pair<std::string, std::string>> files = {{result.array_script, scripts.array},
                                                            {result.merge_script, scripts.merge}};
  if (!fs::exists(paths.out / "study.json"))
    files.emplace_back((paths.out / "study.json").string(), StudyHeader(study, "slurm"));
  record.settings = o.settings;
  if (o.dry_run || !fs::exists(paths.jobs)) files.emplace_back(paths.jobs.string(), JobsText(options.study, record));
  WriteFilesAtomically(files);

  std::vector<std::string> array_command = {"sbatch", "--parsable"};
  if (static_cast<int>(result.tasks.size()) < record.shards)
    array_command.push_back("--array=" + ArrayRanges(result.tasks));
  array_command.push_back(result.array_script);
  if (o.dry_run) {
    // As a user would type them: the array's id (without ";CLUSTER") into
    // $jid, then the merge.
    if (!result.tasks.empty())
      result.commands.push_back("jid=$(" + CommandLine(array_command) + " | cut -d';' -f1)");
    result.commands.push_back(std::string("sbatch") + (result.tasks.empty() ? "" : " --dependency=afterok:$jid") +
                              " " + ShellQuote(result.merge_script));
    return result;
  }
  // jobs.json records each job as soon as it is submitted: no signal comes
  // in between.
  const HoldSignals hold;
  record.submissions.push_back(
      {{"submitted", Now()}, {"tasks", ArrayRanges(result.tasks)}, {"array", nullptr}, {"merge", nullptr}});
  nlohmann::json& submission = record.submissions.back();
  bool refused = false;
  if (!result.tasks.empty()) {
    try {
      result.array_job = Sbatch(array_command, "the job array", &refused);
    } catch (const InputError&) {
      if (created && refused) fs::remove_all(paths.out, ec);
      throw;
    }
    submission["array"] = result.array_job;
    WriteFileAtomically(paths.jobs.string(), JobsText(options.study, record));
  }
  std::vector<std::string> merge_command = {"sbatch", "--parsable"};
  if (!result.array_job.empty()) merge_command.push_back("--dependency=afterok:" + result.array_job);
  merge_command.push_back(result.merge_script);
  try {
    result.merge_job = Sbatch(merge_command, "the merge job", &refused);
  } catch (const InputError& e) {
    if (result.array_job.empty()) throw;
    throw InputError("", "--slurm",
                     fmt::format("{}; the array job {} runs: once it has ended, --resume --slurm submits the merge",
                                 e.message(), result.array_job));
  }
  submission["merge"] = result.merge_job;
  WriteFileAtomically(paths.jobs.string(), JobsText(options.study, record));
  return result;
}

}  // namespace sting

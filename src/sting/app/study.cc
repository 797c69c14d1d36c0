#include "sting/app/study.h"

#include <fcntl.h>
#include <sys/file.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cerrno>
#include <condition_variable>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "sting/app/analyses.h"
#include "sting/core/errors.h"
#include "sting/core/parallel.h"
#include "sting/io/atomic_file.h"
#include "sting/io/json_reader.h"
#include "sting/io/problem_reader.h"
#include "sting/model/units.h"

namespace sting {

InputError InStudyFile(const Study& study, const InputError& e) {
  if (study.base_inline && e.file() == study.file) return InputError(study.file, "/base" + e.pointer(), e.message());
  return e;
}

namespace {

// The factors an input error of case `c` is laid to, as " (factor P = v)".
// A factor is named when it set the offending value or a value under it (a
// body the analysis finds wrong, whose mass a factor set). An error the
// reader or the analysis raised elsewhere (a list of one value per lump that
// a factor's lumping no longer fits) has no such factor: as the base problem
// passed the same reading and analyses, the factors whose values differ from
// the base's are named.
std::string BlamedFactors(const Study& study, const StudyCase& c, const InputError& e) {
  auto text = [&](std::size_t k) {
    return fmt::format("{} = {}", study.factors[k].pointer, DumpJson(c.values[k], -1));
  };
  for (std::size_t k = 0; k < study.factors.size(); ++k)
    for (const auto& p : study.factors[k].Pointers())
      if (IsPointerPrefix(p, e.pointer()) || (!e.pointer().empty() && IsPointerPrefix(e.pointer(), p)))
        return fmt::format(" (factor {})", text(k));
  if (e.file() != study.base_file) return "";
  std::vector<std::string> changed;
  for (std::size_t k = 0; k < study.factors.size(); ++k) {
    const nlohmann::json::json_pointer at(study.factors[k].pointer);
    if (!study.base.contains(at) || study.base[at] != c.values[k]) changed.push_back(text(k));
  }
  if (changed.empty()) return "";
  std::string out = changed.size() == 1 ? " (factor " : " (factors ";
  for (std::size_t i = 0; i < changed.size(); ++i) out += (i ? ", " : "") + changed[i];
  return out + ")";
}

}  // namespace

CaseRecord RunCase(const Study& study, const StudyCase& c) {
  CaseRecord rec;
  rec.index = c.index;
  rec.factors = c.values;
  rec.responses.assign(study.responses.size(), nullptr);
  rec.status = "ok";
  try {
    const nlohmann::json doc = CaseProblem(study, c);
    const Problem problem = ReadProblem(doc, study.base_file);
    for (Analysis a : study.analyses) {
      const AnalysisOutcome o = RunAnalysis(a, problem, doc, study.settings);
      // An analysis cut short by Ctrl-C is not a result: the case runs again
      // on --resume.
      if (!o.failure.empty() && InterruptRequested()) throw InterruptedError();
      if (!o.failure.empty()) {
        rec.status = fmt::format("failed: {}: {}", ToString(a), o.failure);
        break;
      }
      std::string error;
      for (std::size_t i = 0; i < study.responses.size(); ++i) {
        if (study.responses[i].analysis != a) continue;
        rec.responses[i] = ResolveResponse(study.responses[i], o.json, &error);
        if (!error.empty()) break;
      }
      if (!error.empty()) {
        rec.status = "failed: " + error;
        break;
      }
    }
  } catch (const InterruptedError&) {
    throw;
  } catch (const InputError& e) {
    rec.status = fmt::format("failed: bad input{}: {}", BlamedFactors(study, c, e),
                             InStudyFile(study, e).what());
  } catch (const Error& e) {  // a defect of the program ends the study instead
    rec.status = fmt::format("failed: {}", e.what());
  }
  // A status is one line of the table.
  std::replace(rec.status.begin(), rec.status.end(), '\n', ' ');
  rec.ok = rec.status == "ok";
  EvaluateConstraints(study, &rec);
  return rec;
}

std::vector<std::string> CheckResponsesOnBase(const Study& study) {
  std::vector<std::string> notes;
  const Problem base = ReadProblem(study.base, study.base_file);
  for (Analysis a : study.analyses) {
    std::size_t first = 0;
    while (study.responses[first].analysis != a) ++first;
    const std::string where = fmt::format("/responses/{}", first);
    AnalysisOutcome o;
    try {
      o = RunAnalysis(a, base, study.base, study.settings);
    } catch (const InputError& e) {
      // Refused unless a factor sets a value where the error lies.
      bool factor_related = false;
      for (const auto& f : study.factors) {
        for (const auto& p : f.Pointers())
          factor_related |= IsPointerPrefix(p, e.pointer()) || IsPointerPrefix(e.pointer(), p);
      }
      const std::string text = fmt::format("'{}' needs {} of the base problem: {}", study.responses[first].name,
                                           ToString(a), InStudyFile(study, e).what());
      if (!factor_related) throw InputError(study.file, where, text);
      notes.push_back(text + "; checked case by case");
      continue;
    } catch (const InterruptedError&) {
      throw;
    } catch (const Error& e) {
      notes.push_back(fmt::format("the base problem's {} fails ({}): its responses are checked case by case",
                                  ToString(a), e.what()));
      continue;
    }
    if (!o.failure.empty()) {
      if (InterruptRequested()) throw InterruptedError();
      notes.push_back(fmt::format("the base problem's {} fails ({}): its responses are checked case by case",
                                  ToString(a), o.failure));
      continue;
    }
    for (std::size_t i = 0; i < study.responses.size(); ++i) {
      if (study.responses[i].analysis != a) continue;
      std::string error;
      bool missing_index = false;
      ResolveResponse(study.responses[i], o.json, &error, &missing_index);
      if (!error.empty() && missing_index)
        notes.push_back(error + " in the base problem's results: checked case by case");
      else if (!error.empty())
        throw InputError(study.file, fmt::format("/responses/{}", i), error + " (in the base problem's results)");
    }
  }
  return notes;
}

std::vector<std::string> CheckLevelsOnBase(const Study& study, std::size_t limit) {
  std::vector<std::string> warnings;
  for (std::size_t k = 0; k < study.factors.size(); ++k) {
    const StudyFactor& f = study.factors[k];
    for (std::size_t j = 0; j < std::min(f.levels.size(), limit); ++j) {
      nlohmann::json doc = study.base;
      for (const auto& p : f.Pointers()) doc[nlohmann::json::json_pointer(p)] = f.levels[j];
      try {
        (void)ReadProblem(doc, study.base_file);
      } catch (const InputError& e) {
        const std::string where =
            f.kind == StudyFactor::Kind::kValues
                ? fmt::format("/factors/{}/values/{}", k, j)
                : fmt::format("/factors/{}/{}", k, f.kind == StudyFactor::Kind::kLogRange ? "log_range" : "range");
        warnings.push_back(fmt::format("{}: {}: {} set alone into the base problem: {}; its cases fail "
                                       "unless another factor makes it valid",
                                       study.file, where, DumpJson(f.levels[j], -1), InStudyFile(study, e).what()));
      }
    }
  }
  return warnings;
}

namespace {

namespace fs = std::filesystem;

std::string StudyJsonPath(const std::string& dir) { return (fs::path(dir) / "study.json").string(); }
std::string CasesPath(const std::string& dir) { return (fs::path(dir) / "cases.jsonl").string(); }

}  // namespace

bool CheckSameStudy(const Study& study, const std::string& dir, const char* advice) {
  const std::string path = StudyJsonPath(dir);
  if (!fs::exists(path)) return false;
  const nlohmann::json stored = ReadJsonFile(path);
  if (!stored.is_object() || !stored.contains("definition") || stored["definition"] != study.definition)
    throw InputError(path, "/definition",
                     fmt::format("'{}' holds the results of a different study (or of this one "
                                 "before its file or base problem changed){}",
                                 dir, advice));
  return true;
}

std::string StudyStem(const std::string& file) {
  std::string stem = fs::path(file).stem().string();
  if (fs::path(stem).extension() == ".study") stem = fs::path(stem).stem().string();
  return stem;
}

std::string StudyHeader(const Study& study, const std::string& shard) {
  const nlohmann::json header = {{"definition", study.definition}, {"cases", study.cases.size()}, {"shard", shard}};
  return DumpJson(header, 1) + "\n";
}

namespace {

std::string FormatDuration(double s) {
  if (!std::isfinite(s) || s < 0) return "--:--";
  const long t = std::lround(s);
  if (t >= 3600) return fmt::format("{}:{:02}:{:02}", t / 3600, (t / 60) % 60, t % 60);
  return fmt::format("{}:{:02}", t / 60, t % 60);
}

}  // namespace

FolderLock::FolderLock(const std::string& dir) {
  const std::string path = (fs::path(dir) / ".lock").string();
  fd_ = ::open(path.c_str(), O_RDONLY | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    warning_ = fmt::format("{}: cannot open the lock file ({}): do not run two studies into this folder at once",
                           path, std::strerror(errno));
    return;
  }
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    if (error == EWOULDBLOCK) {
      ::close(fd_);
      fd_ = -1;
      throw InputError(dir, "", "another `sting study` is running into this folder; give each run its own --out");
    }
    // A file system without locks (Lustre without -o flock, some NFS).
    warning_ = fmt::format("{}: the folder cannot be locked ({}): do not run two studies into it at once", dir,
                           std::strerror(error));
  }
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);
}

namespace {

// What a run writes into its folder, besides its plot folders.
constexpr const char* kRunFiles[] = {"study.json", "cases.jsonl", "results.csv", "results.json"};

// The name, inside `dir`, of the folder `plot_dir` when it is one of its
// entries ("" when it lies elsewhere).
std::string PlotEntry(const std::string& dir, const std::string& plot_dir) {
  if (plot_dir.empty()) return "";
  std::error_code ec;
  const fs::path d = fs::weakly_canonical(dir, ec), p = fs::weakly_canonical(plot_dir, ec);
  return p.parent_path() == d ? p.filename().string() : std::string();
}

bool Inside(const fs::path& path, const fs::path& dir) {
  std::error_code ec;
  const fs::path p = fs::weakly_canonical(path, ec), d = fs::weakly_canonical(dir, ec);
  auto [a, b] = std::mismatch(d.begin(), d.end(), p.begin(), p.end());
  return a == d.end();
}

}  // namespace

void CheckForcedFolder(const std::string& dir, const std::string& plot_dir,
                       const std::vector<std::string>& inputs) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) return;
  if (!fs::is_directory(dir, ec)) throw InputError(dir, "", "is not a folder: --force runs only into a study's folder");
  const auto refuse = [&](const fs::path& what, const std::string& why) {
    throw InputError(what.string(), "",
                     fmt::format("{}: --force empties only a study's own folder; choose another --out", why));
  };
  for (const std::string& input : inputs)
    if (Inside(input, dir)) refuse(input, "is an input of this run inside the folder");
  const std::string plots = PlotEntry(dir, plot_dir);
  bool study = false, empty = true;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name == ".lock") continue;
    empty = false;
    if (name == "plots" || (!plots.empty() && name == plots)) {
      if (entry.is_symlink() || !entry.is_directory()) refuse(entry.path(), "is no plot folder a run writes");
      for (const auto& f : fs::directory_iterator(entry.path(), ec)) {
        const std::string ext = f.path().extension().string();
        if (f.is_symlink() || !f.is_regular_file() || (ext != ".csv" && ext != ".png" && ext != ".svg"))
          refuse(f.path(), "is no plot a run writes");
      }
      continue;
    }
    if (std::none_of(std::begin(kRunFiles), std::end(kRunFiles), [&](const char* k) { return name == k; }) ||
        entry.is_symlink() || !entry.is_regular_file())
      refuse(entry.path(), "no study run writes it");
    if (name == "study.json") {
      // A study.json a run wrote: {"definition", "cases", "shard"}.
      nlohmann::json header;
      try {
        header = ReadJsonFile(entry.path().string());
      } catch (const Error&) {
      }
      if (!header.is_object() || !header.contains("definition") || !header.contains("cases"))
        refuse(entry.path(), "is no study.json a study run wrote");
      study = true;
    }
  }
  if (!empty && !study)
    refuse(StudyJsonPath(dir), "no such file: the folder holds no study's results");
}

StudyFolder::StudyFolder(const Study& study, const StudyRunOptions& options) : dir_(options.out_dir) {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec || !fs::is_directory(dir_))
    throw OutputError(fmt::format("{}: cannot create the output folder", dir_));
  lock_ = std::make_unique<FolderLock>(dir_);
  if (options.force) {
    // Checked again under the lock; study.json goes last, so that a failure
    // on the way leaves a folder a study's --force still recognises.
    CheckForcedFolder(dir_, options.plot_dir, options.inputs);
    const std::string plots = PlotEntry(dir_, options.plot_dir);
    std::vector<fs::path> doomed = {fs::path(dir_) / "plots"};
    if (!plots.empty()) doomed.push_back(fs::path(dir_) / plots);
    for (const char* name : kRunFiles)
      if (std::string(name) != "study.json") doomed.push_back(fs::path(dir_) / name);
    doomed.push_back(StudyJsonPath(dir_));
    for (const fs::path& p : doomed) {
      fs::remove_all(p, ec);
      if (ec) throw OutputError(fmt::format("{}: cannot remove the earlier results: {}", p.string(), ec.message()));
    }
  }
  const std::string cases_path = CasesPath(dir_);
  const bool have = CheckSameStudy(study, dir_, "; use another --out");
  const bool cases_exist = fs::exists(cases_path) && fs::file_size(cases_path, ec) > 0;
  if (!options.resume) {
    if (cases_exist)
      throw InputError(cases_path, "",
                       "holds the cases of an earlier run: --resume runs only what is missing, "
                       "or choose another --out");
  } else if (have) {
    records_ = ReadStudyRecords(study, dir_, "; use another --out");
  } else if (cases_exist) {
    throw InputError(StudyJsonPath(dir_), "",
                     "is missing beside cases.jsonl: the cases cannot be shown to be this study's");
  }
}

StudyFolder::~StudyFolder() = default;

std::vector<CaseRecord> ReadStudyRecords(const Study& study, const std::string& dir, const char* advice) {
  if (!CheckSameStudy(study, dir, advice))
    throw InputError(StudyJsonPath(dir), "", "no such file: the folder holds no study results");
  std::vector<CaseRecord> records;
  const std::string path = CasesPath(dir);
  std::ifstream in(path);
  if (!in) return records;
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  std::set<long> seen;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].empty()) continue;
    try {
      CaseRecord r = CaseRecord::FromJson(ParseJsonText(lines[i], ""), study);
      if (seen.insert(r.index).second) records.push_back(std::move(r));
    } catch (const std::exception& e) {
      // The last line of a killed run may be cut short: it is run again.
      if (i + 1 == lines.size()) break;
      throw InputError(fmt::format("{}:{}", path, i + 1), "",
                       fmt::format("not a case record of this study: {}", e.what()));
    }
  }
  std::sort(records.begin(), records.end(),
            [](const CaseRecord& a, const CaseRecord& b) { return a.index < b.index; });
  return records;
}

StudyRunSummary RunStudy(const Study& study, const StudyRunOptions& options,
                         std::vector<CaseRecord>* records) {
  StudyFolder folder(study, options);
  return RunStudy(study, options, folder, records);
}

StudyRunSummary RunStudy(const Study& study, const StudyRunOptions& options, StudyFolder& folder,
                         std::vector<CaseRecord>* records) {
  const auto start = std::chrono::steady_clock::now();
  StudyRunSummary summary;
  const std::string cases_path = CasesPath(options.out_dir);
  *records = folder.records();
  // cases.jsonl starts clean (a cut-short last line dropped), then grows.
  std::string kept;
  for (const auto& r : *records) kept += DumpJson(r.ToJson(), -1) + "\n";
  WriteFilesAtomically({{StudyJsonPath(options.out_dir),
                         StudyHeader(study, fmt::format("{}/{}", options.shard, options.shards))},
                        {cases_path, kept}});

  std::set<long> done;
  for (const auto& r : *records) done.insert(r.index);
  std::vector<const StudyCase*> pending;
  for (const auto& c : study.cases)
    if (InShard(c.index, options.shard, options.shards)) {
      ++summary.in_shard;
      if (!done.count(c.index)) pending.push_back(&c);
    }
  // Records of other shards in this folder are kept in the file but not
  // returned.
  records->erase(std::remove_if(records->begin(), records->end(),
                                [&](const CaseRecord& r) {
                                  return !InShard(r.index, options.shard, options.shards);
                                }),
                 records->end());
  summary.previously = static_cast<long>(records->size());

  const int fd = ::open(cases_path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw OutputError(fmt::format("{}: cannot open for appending", cases_path));
  int jobs = WorkerCount(options.jobs);
  jobs = std::max(1, std::min<int>(jobs, static_cast<int>(std::max<std::size_t>(pending.size(), 1))));

  std::atomic<std::size_t> next{0};
  std::atomic<bool> interrupted{false};
  std::mutex mutex;
  std::condition_variable finished;
  std::string write_error;
  long completed = 0;
  int running = jobs;
  auto worker = [&] {
    for (;;) {
      if (InterruptRequested()) {
        interrupted = true;
        break;
      }
      const std::size_t i = next++;
      if (i >= pending.size()) break;
      CaseRecord rec;
      try {
        rec = RunCase(study, *pending[i]);
      } catch (const InterruptedError&) {
        interrupted = true;
        break;
      }
      const std::string line = DumpJson(rec.ToJson(), -1) + "\n";
      std::lock_guard<std::mutex> lock(mutex);
      // One write of the whole line: a kill leaves at most one cut line.
      if (write_error.empty() && ::write(fd, line.data(), line.size()) != static_cast<ssize_t>(line.size()))
        write_error = fmt::format("{}: write failed", cases_path);
      records->push_back(std::move(rec));
      ++completed;
    }
    std::lock_guard<std::mutex> lock(mutex);
    --running;
    finished.notify_all();
  };
  std::vector<std::thread> threads;
  for (int t = 0; t < jobs; ++t) threads.emplace_back(worker);

  const bool tty = ::isatty(2) != 0;
  // A terminal sees the bar redrawn at once; a log gets a line every 10 s.
  auto last_print = tty ? start - std::chrono::hours(1) : start;
  auto progress = [&](bool final) {
    if (!options.progress) return;
    const auto now = std::chrono::steady_clock::now();
    if (!final && now - last_print < std::chrono::milliseconds(tty ? 200 : 10000)) return;
    last_print = now;
    const double elapsed = std::chrono::duration<double>(now - start).count();
    const long total = static_cast<long>(pending.size());
    const double rate = elapsed > 0 ? static_cast<double>(completed) / elapsed : 0.0;
    const double left = rate > 0 ? static_cast<double>(total - completed) / rate : NAN;
    constexpr int kWidth = 28;
    const int filled = total > 0 ? static_cast<int>(kWidth * completed / total) : kWidth;
    // The last line says how the run ended: a time left of zero would tell
    // an interrupted run as finished.
    const std::string state = !final ? FormatDuration(left) + " left"
                              : interrupted && completed < total ? "interrupted"
                                                                 : "done";
    fmt::print(stderr, "{}study [{}{}] {}/{} cases  {:.1f}/s  {}{}", tty ? "\r" : "",
               std::string(static_cast<std::size_t>(filled), '#'),
               std::string(static_cast<std::size_t>(kWidth - filled), '.'), completed, total, rate,
               state, tty && !final ? "" : "\n");
    std::fflush(stderr);
  };
  {
    std::unique_lock<std::mutex> lock(mutex);
    while (running > 0) {
      finished.wait_for(lock, std::chrono::milliseconds(200));
      progress(false);
    }
    progress(true);
  }
  for (auto& t : threads) t.join();
  ::close(fd);
  if (!write_error.empty()) throw OutputError(write_error);

  summary.run = completed;
  summary.jobs = jobs;
  summary.interrupted = interrupted && static_cast<long>(records->size()) < summary.in_shard;
  std::sort(records->begin(), records->end(),
            [](const CaseRecord& a, const CaseRecord& b) { return a.index < b.index; });
  summary.failed = std::count_if(records->begin(), records->end(), [](const CaseRecord& r) { return !r.ok; });
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace sting

// Running a study: each case is the base problem with the factors' values
// set by JSON pointer, read and validated like a problem file, analysed by
// the analyses its responses name (analyses.h, the same code as the single
// commands), and appended at once as one line of DIR/cases.jsonl. A study
// that is interrupted loses only the cases in flight; --resume runs what is
// missing. A case that fails (bad combination, divergence, no convergence)
// is recorded with its reason and the study goes on.
#pragma once

#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sting/core/errors.h"
#include "sting/model/study.h"
#include "sting/study/records.h"

namespace sting {

// Runs one case; never throws for a failing case (InterruptedError passes).
CaseRecord RunCase(const Study& study, const StudyCase& c);

// An input error in a case's or the base's problem as the study file shows
// it: for an inline base, the pointer under /base of the study file.
InputError InStudyFile(const Study& study, const InputError& e);

// Runs each analysis the responses need on the base problem and resolves
// every response there, before any case: a key its results do not hold (a
// misspelt key), an object or array, or an analysis the base cannot have
// (no aerodynamics block, where no factor sets a value under it) is an
// InputError naming /responses/i. What a factor can change is a note
// instead, checked case by case: an array element past the base's (more
// lumps, more modes), a base whose analysis fails numerically.
std::vector<std::string> CheckResponsesOnBase(const Study& study);

// Each factor level set alone into the base problem and read: the levels
// the problem reader refuses, as warnings naming /factors/k/... (their cases
// will fail unless another factor's value makes them valid, so they are not
// refused). At most `limit` levels per factor are read.
std::vector<std::string> CheckLevelsOnBase(const Study& study, std::size_t limit = 200);

struct StudyRunOptions {
  std::string out_dir;
  int jobs = 0;  // 0: every core
  int shard = 1, shards = 1;
  bool resume = false;
  // --force: a folder of earlier results (of this or another study) is
  // emptied of them and run into anew (CheckForcedFolder first), with the
  // run's plot folder and inputs to check it against.
  bool force = false;
  std::string plot_dir;
  std::vector<std::string> inputs;
  bool progress = true;
};

// Whether `dir` may be run into with --force: missing, empty, or holding a
// study's results (a study.json a run wrote) and nothing but the files a run
// writes: study.json, cases.jsonl, results.csv, results.json, and the plot
// folders (plots/, or `plot_dir` when it lies inside `dir`) holding only
// CSV, PNG and SVG files. None of `inputs` (the study file, the base and the
// files they read) may lie inside it. Throws InputError naming the first
// file in the way otherwise.
void CheckForcedFolder(const std::string& dir, const std::string& plot_dir,
                       const std::vector<std::string>& inputs);

struct StudyRunSummary {
  long in_shard = 0;   // cases of this shard
  long previously = 0; // found in cases.jsonl on --resume
  long run = 0;        // run now
  long failed = 0;     // of all recorded in this shard
  bool interrupted = false;
  double seconds = 0.0;
  int jobs = 0;  // the cases run at once (--jobs, 0: AvailableCpus())
};

// An exclusive lock on DIR/.lock: two runs appending to one cases.jsonl
// would lose records. Another run holding it is an InputError; a file
// system without locks gives a warning instead.
class FolderLock {
 public:
  explicit FolderLock(const std::string& dir);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  const std::string& warning() const { return warning_; }

 private:
  int fd_ = -1;
  std::string warning_;
};

// The output folder of a run, created and locked for as long as the object
// lives: InputError when it holds another study, holds cases without
// --resume, or holds cases.jsonl without study.json. On --resume it holds
// the records found (of every shard). With --force the earlier results are
// removed first.
class StudyFolder {
 public:
  StudyFolder(const Study& study, const StudyRunOptions& options);
  ~StudyFolder();
  const std::vector<CaseRecord>& records() const { return records_; }
  const std::string& warning() const { return lock_->warning(); }

 private:
  std::string dir_;
  std::unique_ptr<FolderLock> lock_;
  std::vector<CaseRecord> records_;
};

// Runs the study into options.out_dir, appending to cases.jsonl, and
// returns every record of the shard, sorted by case.
StudyRunSummary RunStudy(const Study& study, const StudyRunOptions& options, StudyFolder& folder,
                         std::vector<CaseRecord>* records);
// The same with a folder opened for the run.
StudyRunSummary RunStudy(const Study& study, const StudyRunOptions& options,
                         std::vector<CaseRecord>* records);

// The records of a study output folder (its study.json must define the same
// study). A truncated last line (a killed run) is dropped.
// `advice` ends the message for a folder of another study.
std::vector<CaseRecord> ReadStudyRecords(const Study& study, const std::string& dir, const char* advice);

// Whether DIR/study.json exists; InputError when it defines another study
// (or this one before its file or base problem changed), the message ended
// by `advice`.
bool CheckSameStudy(const Study& study, const std::string& dir, const char* advice);

// The text of DIR/study.json: the study's definition, its case count and
// the shard ("K/N", or "merged").
std::string StudyHeader(const Study& study, const std::string& shard);

// A study file's name without its folder and its ".json" or ".study.json":
// "lhs_radii" for examples/guide/lhs_radii.study.json (the default output
// folder's stem, the Slurm jobs' name).
std::string StudyStem(const std::string& file);

}  // namespace sting

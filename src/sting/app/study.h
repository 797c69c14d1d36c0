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

#include "sting/model/study.h"

namespace sting {

struct CaseRecord {
  long index = 0;
  std::vector<nlohmann::json> factors;    // the values set
  std::vector<nlohmann::json> responses;  // number, bool, string or null
  bool ok = false;
  bool feasible = false;
  std::string binding;  // the constraint with the least margin
  std::string status;   // "ok" or "failed: <reason>"

  nlohmann::json ToJson() const;
  // Throws std::runtime_error for a record that does not match the study.
  static CaseRecord FromJson(const nlohmann::json& j, const Study& study);
};

// The problem document of one case.
nlohmann::json CaseProblem(const Study& study, const StudyCase& c);

// Runs one case; never throws for a failing case (InterruptedError passes).
CaseRecord RunCase(const Study& study, const StudyCase& c);

// A response's value in its analysis's JSON, or an error message (and
// `missing_index` set when what is missing is an array element, which a
// factor may make exist).
nlohmann::json ResolveResponse(const StudyResponse& r, const nlohmann::json& analysis,
                               std::string* error, bool* missing_index = nullptr);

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

// The feasibility and binding constraint of a record's responses.
void EvaluateConstraints(const Study& study, CaseRecord* record);

struct StudyRunOptions {
  std::string out_dir;
  int jobs = 0;  // 0: every core
  int shard = 1, shards = 1;
  bool resume = false;
  bool progress = true;
};

struct StudyRunSummary {
  long in_shard = 0;   // cases of this shard
  long previously = 0; // found in cases.jsonl on --resume
  long run = 0;        // run now
  long failed = 0;     // of all recorded in this shard
  bool interrupted = false;
  double seconds = 0.0;
};

// The cases of shard K of N: those with index % N == K - 1.
bool InShard(long index, int shard, int shards);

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
// the records found (of every shard).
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

// JSON text that never throws on bytes that are not UTF-8 (replaced).
std::string DumpJson(const nlohmann::json& j, int indent);

}  // namespace sting

// Running a study: each case is the base problem with the factors' values
// set by JSON pointer, read and validated like a problem file, analysed by
// the analyses its responses name (analyses.h, the same code as the single
// commands), and appended at once as one line of DIR/cases.jsonl. A study
// that is interrupted loses only the cases in flight; --resume runs what is
// missing. A case that fails (bad combination, divergence, no convergence)
// is recorded with its reason and the study goes on.
#pragma once

#include <functional>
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

// A response's value in its analysis's JSON, or an error message.
nlohmann::json ResolveResponse(const StudyResponse& r, const nlohmann::json& analysis,
                               std::string* error);

// Runs each analysis the responses need on the base problem and resolves
// every response there, before any case: a name its results do not hold
// (a misspelt key, an index past the modes computed, an object) or an
// analysis the base cannot have (no aerodynamics block) is an InputError
// naming /responses/i. Where the base's analysis fails numerically its
// responses cannot be checked: the returned notes say so.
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

// Runs the study into options.out_dir (created), appending to cases.jsonl,
// and returns every record of the shard, sorted by case. Throws InputError
// when DIR already holds another study (or any study without --resume).
StudyRunSummary RunStudy(const Study& study, const StudyRunOptions& options,
                         std::vector<CaseRecord>* records);

// The records of a study output folder (its study.json must define the same
// study). A truncated last line (a killed run) is dropped.
std::vector<CaseRecord> ReadStudyRecords(const Study& study, const std::string& dir);
// The same, `advice` ending the message for a folder of another study.
std::vector<CaseRecord> ReadStudyRecords(const Study& study, const std::string& dir, const char* advice);

// JSON text that never throws on bytes that are not UTF-8 (replaced).
std::string DumpJson(const nlohmann::json& j, int indent);

}  // namespace sting

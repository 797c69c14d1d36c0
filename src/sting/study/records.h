// The records of a study's cases and what is computed from them alone, with
// no file and no analysis: a case's problem document, a response's value in
// an analysis's JSON, the constraints of a record, the cases of a shard.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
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

// A response's value in its analysis's JSON, or an error message (and
// `missing_index` set when what is missing is an array element, which a
// factor may make exist).
nlohmann::json ResolveResponse(const StudyResponse& r, const nlohmann::json& analysis,
                               std::string* error, bool* missing_index = nullptr);

// The feasibility and binding constraint of a record's responses.
void EvaluateConstraints(const Study& study, CaseRecord* record);

// The cases of shard K of N: those with index % N == K - 1.
bool InShard(long index, int shard, int shards);

// A response value as a number: a number, or a boolean as 1 or 0.
std::optional<double> ResponseNumber(const nlohmann::json& v);

// JSON text that never throws on bytes that are not UTF-8 (replaced).
std::string DumpJson(const nlohmann::json& j, int indent);

}  // namespace sting

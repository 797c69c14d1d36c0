#include "sting/study/records.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace sting {

std::string DumpJson(const nlohmann::json& j, int indent) {
  // A path or message with bytes that are not UTF-8 is written with U+FFFD
  // rather than stopping the study.
  return j.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

nlohmann::json CaseRecord::ToJson() const {
  return {{"case", index},      {"factors", factors}, {"responses", responses},
          {"feasible", feasible}, {"binding", binding}, {"status", status}};
}

CaseRecord CaseRecord::FromJson(const nlohmann::json& j, const Study& study) {
  CaseRecord r;
  if (!j.is_object() || !j.contains("case") || !j["case"].is_number_integer())
    throw std::runtime_error("no case index");
  r.index = j["case"].get<long>();
  if (r.index < 0 || r.index >= static_cast<long>(study.cases.size()))
    throw std::runtime_error(fmt::format("case {} is not a case of this study", r.index));
  r.factors = j.at("factors").get<std::vector<nlohmann::json>>();
  r.responses = j.at("responses").get<std::vector<nlohmann::json>>();
  r.feasible = j.at("feasible").get<bool>();
  r.binding = j.at("binding").get<std::string>();
  r.status = j.at("status").get<std::string>();
  r.ok = r.status == "ok";
  if (r.factors != study.cases[static_cast<std::size_t>(r.index)].values)
    throw std::runtime_error(fmt::format("case {} has other factor values than this study's", r.index));
  if (r.responses.size() != study.responses.size())
    throw std::runtime_error(fmt::format("case {} has {} responses, the study {}", r.index,
                                         r.responses.size(), study.responses.size()));
  return r;
}

nlohmann::json CaseProblem(const Study& study, const StudyCase& c) {
  nlohmann::json doc = study.base;
  for (std::size_t k = 0; k < study.factors.size(); ++k) {
    for (const auto& p : study.factors[k].Pointers()) doc[nlohmann::json::json_pointer(p)] = c.values[k];
  }
  return doc;
}

nlohmann::json ResolveResponse(const StudyResponse& r, const nlohmann::json& analysis,
                               std::string* error, bool* missing_index) {
  if (missing_index) *missing_index = false;
  // Where a key not at the top is looked up next.
  const nlohmann::json* inner = nullptr;
  auto member = [&](const char* key) -> const nlohmann::json* {
    return analysis.contains(key) ? &analysis[key] : nullptr;
  };
  switch (r.analysis) {
    case Analysis::kStatic:
      if (analysis.contains("load_cases") && !analysis["load_cases"].empty())
        inner = &analysis["load_cases"][0];
      break;
    case Analysis::kDivergence: inner = member("divergence"); break;
    case Analysis::kTrim: inner = member("trim"); break;
    case Analysis::kSimulate: inner = member("summary"); break;
    default: break;
  }
  const nlohmann::json* at = &analysis;
  if (!analysis.contains(r.path[0].key) && inner && inner->is_object()) at = inner;
  std::string walked = ToString(r.analysis);
  for (const auto& token : r.path) {
    if (token.index < 0) {
      if (!at->is_object() || !at->contains(token.key)) {
        *error = fmt::format("response '{}': {} has no '{}'", r.name, walked, token.key);
        return nullptr;
      }
      at = &(*at)[token.key];
      walked += "." + token.key;
    } else {
      if (!at->is_array() || token.index >= static_cast<long>(at->size())) {
        if (missing_index) *missing_index = at->is_array();
        *error = fmt::format("response '{}': {} has no element [{}]{}", r.name, walked, token.index,
                             at->is_array() ? fmt::format(" (it has {})", at->size()) : "");
        return nullptr;
      }
      at = &(*at)[static_cast<std::size_t>(token.index)];
      walked += fmt::format("[{}]", token.index);
    }
  }
  if (at->is_object() || at->is_array()) {
    *error = fmt::format("response '{}' is {}, not a single value", r.name,
                         at->is_object() ? "an object" : "an array");
    return nullptr;
  }
  return *at;
}

void EvaluateConstraints(const Study& study, CaseRecord* record) {
  record->feasible = record->ok;
  record->binding.clear();
  if (!record->ok) return;
  double least = std::numeric_limits<double>::infinity();
  for (const StudyConstraint& k : study.constraints) {
    const nlohmann::json& v = record->responses[k.response];
    const std::string name = study.responses[k.response].name;
    if (!v.is_number() && !v.is_boolean()) {
      // No value (e.g. a transient that never settled): not shown feasible.
      record->feasible = false;
      if (least > -std::numeric_limits<double>::infinity()) {
        least = -std::numeric_limits<double>::infinity();
        record->binding = k.Describe(name) + " (no value)";
      }
      continue;
    }
    const double x = v.is_boolean() ? (v.get<bool>() ? 1.0 : 0.0) : v.get<double>();
    // The margin relative to the limit (absolute for a zero limit).
    auto margin = [&](double limit, double sign) {
      return sign * (x - limit) / (limit != 0.0 ? std::fabs(limit) : 1.0);
    };
    double m = std::numeric_limits<double>::infinity();
    if (k.min) m = std::min(m, margin(*k.min, 1.0));
    if (k.max) m = std::min(m, margin(*k.max, -1.0));
    if (m < 0.0) record->feasible = false;
    if (m < least) {
      least = m;
      record->binding = k.Describe(name);
    }
  }
}

bool InShard(long index, int shard, int shards) { return index % shards == shard - 1; }

std::optional<double> ResponseNumber(const nlohmann::json& v) {
  if (v.is_number()) return v.get<double>();
  if (v.is_boolean()) return v.get<bool>() ? 1.0 : 0.0;
  return std::nullopt;
}

}  // namespace sting

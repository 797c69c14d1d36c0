#include "sting/io/study_reader.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <numeric>
#include <unordered_map>

#include "sting/core/errors.h"
#include "sting/io/json_reader.h"
#include "sting/io/problem_reader.h"
#include "sting/study/design.h"

namespace sting {
namespace {

nlohmann::json::json_pointer ParsePointer(const JsonNode& node) {
  const std::string text = node.String();
  if (text.empty() || text[0] != '/')
    node.Fail(fmt::format("'{}' is not a JSON pointer into the problem (it must start with '/')", EchoInput(text)));
  try {
    return nlohmann::json::json_pointer(text);
  } catch (const nlohmann::json::exception& e) {
    node.Fail(fmt::format("'{}' is not a valid JSON pointer", EchoInput(text)));
  }
}

// Whether the pointer resolves (an array index too large for any array
// does not).
bool Contains(const nlohmann::json& doc, const nlohmann::json::json_pointer& p) {
  try {
    return doc.contains(p);
  } catch (const nlohmann::json::exception&) {
    return false;
  }
}

// The deepest existing prefix of a pointer that does not resolve, for the
// message.
std::string MissingPart(const nlohmann::json& doc, const nlohmann::json::json_pointer& p) {
  nlohmann::json::json_pointer prefix = p;
  while (!prefix.empty() && !Contains(doc, prefix)) prefix = prefix.parent_pointer();
  return prefix.empty() ? std::string("the top level") : "'" + prefix.to_string() + "'";
}

// The kind of quantity a unit measures (the first kind of its dimension).
std::optional<QuantityKind> KindOfDimension(const Dimension& d) {
  for (int k = static_cast<int>(QuantityKind::kDimensionless); k <= static_cast<int>(QuantityKind::kPerAngle); ++k)
    if (DimensionOf(static_cast<QuantityKind>(k)) == d) return static_cast<QuantityKind>(k);
  return std::nullopt;
}

std::vector<std::string> SplitName(const std::string& name) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (;;) {
    const std::size_t dot = name.find('.', start);
    parts.push_back(name.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return parts;
}

}  // namespace

StudyResponse ParseResponseName(const std::string& name, const std::string& file,
                                const std::string& pointer) {
  auto fail = [&](const std::string& why) {
    throw InputError(file, pointer, fmt::format("response '{}': {}", EchoInput(name), why));
  };
  StudyResponse r;
  r.name = name;
  const std::vector<std::string> parts = SplitName(name);
  const auto a = AnalysisFromName(parts[0]);
  if (!a)
    fail(fmt::format("unknown analysis '{}' (known: {})", EchoInput(parts[0]), fmt::join(kAnalysisNames, ", ")));
  r.analysis = *a;
  if (parts.size() < 2) fail("name a result after the analysis, e.g. 'static.tip.rotation_deg'");
  for (std::size_t i = 1; i < parts.size(); ++i) {
    const std::string& part = parts[i];
    const std::size_t bracket = part.find('[');
    const std::string key = part.substr(0, bracket);
    if (key.empty()) fail(fmt::format("empty key in '{}'", EchoInput(part)));
    r.path.push_back({key, -1});
    std::size_t at = bracket;
    while (at != std::string::npos && at < part.size()) {
      const std::size_t close = part.find(']', at);
      if (part[at] != '[' || close == std::string::npos || close == at + 1)
        fail(fmt::format("malformed index in '{}'", EchoInput(part)));
      const std::string digits = part.substr(at + 1, close - at - 1);
      if (!std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }) ||
          digits.size() > 6)
        fail(fmt::format("index '{}' is not a non-negative integer", EchoInput(digits)));
      r.path.push_back({"", std::stol(digits)});
      at = close + 1;
    }
  }
  const auto& keys = ResponseKeys(r.analysis);
  if (std::find(keys.begin(), keys.end(), r.path[0].key) == keys.end())
    fail(fmt::format("'{}' is not a result of {} (known: {})", EchoInput(r.path[0].key), EchoInput(parts[0]),
                     fmt::join(keys, ", ")));
  return r;
}

Study ReadStudyFile(const std::string& path) { return ReadJsonFileWithDigest(path, &ReadStudy); }

namespace {

// The base problem (a path relative to the study file, or inline) with the
// values `set` writes into it, validated as a problem: an error in what `set`
// wrote is the study's.
void ReadBase(const JsonNode& root, Study& study) {
  const std::string& file = study.file;
  const JsonNode base = root.At("base");
  if (base.value().is_string()) {
    const std::filesystem::path p(base.String());
    study.base_file = p.is_absolute() ? p.string()
                                      : (std::filesystem::path(file).parent_path() / p).string();
    try {
      study.base = ReadJsonFile(study.base_file);
    } catch (const InputError& e) {
      if (e.file() == study.base_file && e.pointer().empty())
        base.Fail(fmt::format("{}: {}", study.base_file, e.message()));
      throw;
    }
  } else if (base.value().is_object()) {
    study.base_file = file;
    study.base = base.value();
    study.base_inline = true;
  } else {
    base.Fail("expected the path of a problem file or an inline problem object");
  }
  const nlohmann::json unset = study.base;
  if (auto set = root.Find("set")) {
    if (!set->value().is_object()) set->Fail("expected an object of JSON pointer: value");
    for (const auto& [key, value] : set->value().items()) {
      const JsonNode item(value, file, set->pointer() + "/" + EscapePointerToken(key), UnitSystem::kSI);
      if (key.empty() || key[0] != '/')
        item.Fail(fmt::format("'{}' is not a JSON pointer into the problem", EchoInput(key)));
      nlohmann::json::json_pointer ptr;
      try {
        ptr = nlohmann::json::json_pointer(key);
      } catch (const nlohmann::json::exception&) {
        item.Fail(fmt::format("'{}' is not a valid JSON pointer", EchoInput(key)));
      }
      // A value may be replaced or a key added to an existing object.
      if (!Contains(study.base, ptr) &&
          !(Contains(study.base, ptr.parent_pointer()) && study.base[ptr.parent_pointer()].is_object()))
        item.Fail(fmt::format("'{}' does not exist in the base problem (missing from {})", EchoInput(key),
                              MissingPart(study.base, ptr.parent_pointer())));
      study.base[ptr] = value;
    }
  }
  try {
    (void)ReadProblem(study.base, study.base_file);
  } catch (const InputError& e) {
    if (auto set = root.Find("set")) {
      if (e.file() == study.base_file)
        for (const auto& [key, value] : set->value().items())
          if (IsPointerPrefix(key, e.pointer()))
            throw InputError(file, set->pointer() + "/" + EscapePointerToken(key),
                             fmt::format("the base problem's {}: {}", e.pointer(), e.message()));
      // A base that reads without `set` was made invalid by it.
      bool clean = true;
      try {
        (void)ReadProblem(unset, study.base_file);
      } catch (const InputError&) {
        clean = false;
      }
      if (clean)
        throw InputError(file, set->pointer(),
                         fmt::format("the values set make the base problem invalid: {}{}: {}",
                                     study.base_inline ? "/base" : "", e.pointer(), e.message()));
    }
    if (study.base_inline && e.file() == file) throw InputError(file, "/base" + e.pointer(), e.message());
    throw;
  }
  study.units = UnitSystemFromString(study.base.at("units").get<std::string>());
}

// The design: its type (grid unless given) and, for an object, its node.
struct DesignInput {
  std::string type = "grid";
  std::optional<JsonNode> node;
};

DesignInput ReadDesign(const JsonNode& root) {
  DesignInput design;
  auto d = root.Find("design");
  if (!d) return design;
  design.node = *d;
  const bool is_object = d->value().is_object();
  if (d->value().is_string()) {
    design.type = d->String();
  } else if (is_object) {
    d->ExpectObject({"type", "samples", "seed", "cases"});
    design.type = d->At("type").String();
  } else {
    d->Fail("expected \"grid\", \"one_at_a_time\", {\"type\": \"lhs\", ...} or {\"type\": \"list\", ...}");
  }
  const std::string& type = design.type;
  if (d->value().is_string() && (type == "lhs" || type == "list"))
    d->Fail(type == "lhs" ? "a Latin hypercube is {\"type\": \"lhs\", \"samples\": N, \"seed\": S}"
                          : "a list design is {\"type\": \"list\", \"cases\": [[...], ...]}");
  if (type != "grid" && type != "one_at_a_time" && type != "lhs" && type != "list")
    (d->value().is_string() ? *d : d->At("type"))
        .Fail(fmt::format("unknown design '{}' (grid, one_at_a_time, lhs, list)", EchoInput(type)));
  if (is_object) {
    if (type != "lhs" && (d->Has("samples") || d->Has("seed")))
      d->Fail("'samples' and 'seed' belong to a Latin hypercube (\"type\": \"lhs\")");
    if (type != "list" && d->Has("cases")) d->Fail("'cases' belongs to \"type\": \"list\"");
  }
  return design;
}

// The number of cases, counted factor by factor before any level is made.
class CasePlan {
 public:
  explicit CasePlan(const std::string& design) : design_(design) {}
  void Add(const JsonNode& where, double levels) {
    if (design_ == "grid") planned_ *= levels;
    if (design_ == "one_at_a_time") planned_ += levels;
    if (planned_ > static_cast<double>(kMaxStudyCases))
      where.Fail(fmt::format("the {} has {:.3g} cases or more, over the limit of {}",
                             design_ == "grid" ? "grid" : "sweep", planned_, kMaxStudyCases));
  }

 private:
  const std::string& design_;
  double planned_ = 1.0;  // grid and one_at_a_time; the others do not plan
};

// A factor's pointer and linked pointers: each must exist in the base, none
// may be set by another factor, and linked values must start equal.
void ReadFactorPointers(const JsonNode& f, const nlohmann::json& base, std::vector<std::string>& used_pointers,
                        StudyFactor& factor) {
  std::vector<std::pair<nlohmann::json::json_pointer, JsonNode>> pointers;
  const JsonNode pointer = f.At("pointer");
  pointers.emplace_back(ParsePointer(pointer), pointer);
  factor.pointer = pointer.String();
  if (auto with = f.Find("with"))
    for (const JsonNode& w : with->Elements(true)) {
      pointers.emplace_back(ParsePointer(w), w);
      factor.with.push_back(w.String());
    }
  for (const auto& [ptr, node] : pointers) {
    // The results' units are the study's, not a factor: responses and
    // constraints compare numbers across cases.
    if (!ptr.empty() && ptr.to_string().rfind("/output_units", 0) == 0)
      node.Fail("the units of the results cannot vary between cases: set output_units in the base problem");
    if (!Contains(base, ptr))
      node.Fail(fmt::format("'{}' does not exist in the base problem (missing from {}; "
                            "\"set\" can add it first)",
                            ptr.to_string(), MissingPart(base, ptr)));
    const std::string text = ptr.to_string();
    for (const std::string& other : used_pointers) {
      if (IsPointerPrefix(text, other) || IsPointerPrefix(other, text))
        node.Fail(fmt::format("'{}' is {} '{}', set by another factor", text,
                              text == other ? "the same as" : "nested with", other));
    }
    used_pointers.push_back(text);
  }
  factor.base = base[pointers.front().first];
  for (std::size_t i = 1; i < pointers.size(); ++i)
    if (base[pointers[i].first] != factor.base)
      pointers[i].second.Fail(fmt::format(
          "'{}' holds {} in the base problem but '{}' holds {}: linked values must start equal",
          pointers[i].first.to_string(), base[pointers[i].first].dump(), factor.pointer, factor.base.dump()));
}

// Explicit levels: finite, none twice (numbers compare as numbers).
void ReadFactorValues(const JsonNode& f, const JsonNode& values, CasePlan& plan, StudyFactor& factor) {
  if (f.Has("unit")) f.At("unit").Fail("'unit' applies to a range; write the values with their units");
  factor.kind = StudyFactor::Kind::kValues;
  const auto elements = values.Elements(false);
  if (elements.empty()) values.Fail("empty list of values: a factor needs at least one");
  plan.Add(values, static_cast<double>(elements.size()));
  std::unordered_map<std::string, std::size_t> seen;
  for (std::size_t i = 0; i < elements.size(); ++i) {
    const nlohmann::json& v = elements[i].value();
    if (v.is_number_float() && !std::isfinite(v.get<double>())) elements[i].Fail("not a finite number");
    const std::string key = v.is_number() ? fmt::format("#{}", v.get<double>()) : v.dump();
    if (const auto [at, fresh] = seen.emplace(key, i); !fresh)
      elements[i].Fail(fmt::format("{} is given twice (also at index {})", v.dump(), at->second));
    factor.levels.push_back(v);
  }
}

// A linear or logarithmic range, in a unit of its own if given; a Latin
// hypercube draws from it and takes no count.
void ReadFactorRange(const JsonNode& f, bool lhs, UnitSystem units, CasePlan& plan, StudyFactor& factor) {
  const bool log = f.Has("log_range");
  const JsonNode range = f.At(log ? "log_range" : "range");
  factor.kind = log ? StudyFactor::Kind::kLogRange : StudyFactor::Kind::kRange;
  range.ExpectObject({"from", "to", "count"});
  factor.from = range.At("from").Number();
  factor.to = range.At("to").Number();
  if (auto unit = f.Find("unit")) {
    factor.unit = unit->String();
    if (factor.unit.empty()) unit->Fail("empty unit");
    try {
      const ParsedUnit u = ParseUnit(factor.unit);
      factor.unit_to_si = u.to_si;
      factor.unit_kind = KindOfDimension(u.dimension);
    } catch (const std::invalid_argument& e) {
      unit->Fail(fmt::format("unit '{}': {}", EchoInput(factor.unit), e.what()));
    }
  }
  if (log && !(factor.from > 0.0)) range.At("from").Fail("a log range needs from > 0");
  if (log && !(factor.to > 0.0)) range.At("to").Fail("a log range needs to > 0");
  long count = 0;
  if (auto c = range.Find("count")) {
    if (lhs) c->Fail("a Latin hypercube takes no count: it draws one value per sample from the range");
    count = c->Integer(0, kMaxStudyCases);
    if (count == 0) c->Fail("empty range: count must be at least 1");
  } else if (!lhs) {
    range.Fail("missing 'count' (the number of levels from 'from' to 'to')");
  }
  if (count > 1 && factor.from == factor.to)
    range.Fail(fmt::format("empty range: from = to = {} with count {}", factor.from, count));
  if (count == 1 && factor.from != factor.to)
    range.Fail(fmt::format("count 1 from {} to {}: give one value in 'values', or count 2 or more",
                           factor.from, factor.to));
  if (lhs && factor.from == factor.to) range.Fail(fmt::format("empty range: from = to = {}", factor.from));
  if (!lhs) plan.Add(range, static_cast<double>(count));
  auto levels = RangeLevels(factor, count, units);
  if (!levels)
    range.Fail(fmt::format("the range from {} to {} is too narrow for {} distinct levels", factor.from,
                           factor.to, count));
  factor.levels = std::move(*levels);
}

void ReadFactors(const JsonNode& factors, const std::string& design, Study& study) {
  std::vector<std::string> used_pointers;
  CasePlan plan(design);
  for (const JsonNode& f : factors.Elements(true)) {
    f.ExpectObject({"pointer", "with", "values", "range", "log_range", "unit"});
    StudyFactor factor;
    ReadFactorPointers(f, study.base, used_pointers, factor);
    const int given = f.Has("values") + f.Has("range") + f.Has("log_range");
    if (design == "list") {
      if (given) f.Fail("a list design gives the values in design.cases; a factor has only 'pointer' and 'with'");
      if (f.Has("unit")) f.At("unit").Fail("a list design gives the values in design.cases");
      factor.kind = StudyFactor::Kind::kList;
    } else {
      if (given != 1) f.Fail("give exactly one of 'values', 'range' and 'log_range'");
      if (auto values = f.Find("values"))
        ReadFactorValues(f, *values, plan, factor);
      else
        ReadFactorRange(f, design == "lhs", study.units, plan, factor);
    }
    study.factors.push_back(std::move(factor));
  }
}

// Responses, then the constraints and Pareto terms that refer to them.
void ReadResponses(const JsonNode& root, Study& study) {
  const JsonNode responses = root.At("responses");
  for (const JsonNode& r : responses.Elements(true)) {
    StudyResponse response = ParseResponseName(r.String(), study.file, r.pointer());
    for (const auto& other : study.responses)
      if (other.name == response.name) r.Fail(fmt::format("'{}' is given twice", EchoInput(response.name)));
    study.responses.push_back(std::move(response));
  }
  auto response_index = [&](const JsonNode& n) {
    const std::string name = n.String();
    for (std::size_t i = 0; i < study.responses.size(); ++i)
      if (study.responses[i].name == name) return i;
    n.Fail(fmt::format("'{}' is not one of the study's responses", EchoInput(name)));
  };
  if (auto constraints = root.Find("constraints"))
    for (const JsonNode& c : constraints->Elements(false)) {
      c.ExpectObject({"response", "min", "max"});
      StudyConstraint k;
      k.response = response_index(c.At("response"));
      if (auto v = c.Find("min")) k.min = v->Number();
      if (auto v = c.Find("max")) k.max = v->Number();
      if (!k.min && !k.max) c.Fail("give 'min', 'max' or both");
      if (k.min && k.max && !(*k.min <= *k.max)) c.At("max").Fail("max is below min");
      study.constraints.push_back(k);
    }
  if (auto pareto = root.Find("pareto")) {
    const auto terms = pareto->Elements(false);
    if (terms.size() < 2 || terms.size() > 3)
      pareto->Fail(fmt::format("a Pareto front needs two or three responses, found {}", terms.size()));
    for (const JsonNode& t : terms) {
      t.ExpectObject({"response", "goal"});
      StudyParetoTerm term;
      term.response = response_index(t.At("response"));
      const std::string goal = t.At("goal").String();
      if (goal != "min" && goal != "max") t.At("goal").Fail(fmt::format("goal '{}' is not min or max", EchoInput(goal)));
      term.maximize = goal == "max";
      for (const auto& other : study.pareto)
        if (other.response == term.response) t.At("response").Fail("given twice in the front");
      study.pareto.push_back(term);
    }
  }
}

// The modes settings, and the analyses the responses need (in order).
void ReadAnalyses(const JsonNode& root, Study& study) {
  if (auto modes = root.Find("modes")) {
    modes->ExpectObject({"count", "tolerance", "theory"});
    if (auto c = modes->Find("count")) study.settings.modes.count = static_cast<int>(c->Integer(1, 12));
    if (auto t = modes->Find("tolerance")) {
      study.settings.modes.tolerance = t->Number();
      if (!(study.settings.modes.tolerance >= 1e-7 && study.settings.modes.tolerance <= 1e-2))
        t->Fail(fmt::format("{} is out of range [1e-7, 1e-2]", study.settings.modes.tolerance));
    }
    if (auto t = modes->Find("theory")) {
      try {
        study.settings.modes.theory = BeamTheoryFromString(t->String());
      } catch (const std::invalid_argument& e) {
        t->Fail(e.what());
      }
    }
  }
  study.settings.modes.shear = false;
  for (const auto& r : study.responses) {
    if (std::find(study.analyses.begin(), study.analyses.end(), r.analysis) == study.analyses.end())
      study.analyses.push_back(r.analysis);
    if (r.analysis == Analysis::kModes && r.path.size() >= 2 && r.path[0].key == "reference" &&
        r.path[1].key == "shear")
      study.settings.modes.shear = true;
  }
  std::sort(study.analyses.begin(), study.analyses.end());
}

// The list design's cases, one row of values per case.
std::vector<std::vector<nlohmann::json>> ListCases(const JsonNode& design, std::size_t factor_count) {
  if (!design.value().is_object()) design.Fail("a list design is {\"type\": \"list\", \"cases\": [...]}");
  const JsonNode cases = design.At("cases");
  const auto rows = cases.Elements(false);
  if (rows.empty()) cases.Fail("empty list of cases");
  if (rows.size() > static_cast<std::size_t>(kMaxStudyCases))
    cases.Fail(fmt::format("more than the limit of {} cases", kMaxStudyCases));
  std::vector<std::vector<nlohmann::json>> all;
  for (const JsonNode& row : rows) {
    const auto items = row.Elements(false);
    if (items.size() != factor_count) row.Fail(fmt::format("{} values for {} factors", items.size(), factor_count));
    std::vector<nlohmann::json> values;
    for (const auto& item : items) values.push_back(item.value());
    all.push_back(std::move(values));
  }
  return all;
}

void MakeCases(const DesignInput& design, const JsonNode& factors, Study& study) {
  std::vector<std::vector<nlohmann::json>> values;
  if (design.type == "grid") {
    values = GridCases(study.factors);
  } else if (design.type == "one_at_a_time") {
    values = OneAtATimeCases(study.factors, study.units);
    if (values.size() > static_cast<std::size_t>(kMaxStudyCases))
      factors.Fail(fmt::format("more than the limit of {} cases", kMaxStudyCases));
  } else if (design.type == "lhs") {
    const long samples = design.node->At("samples").Integer(1, kMaxStudyCases);
    const std::uint64_t seed = design.node->Has("seed")
                                   ? static_cast<std::uint64_t>(design.node->At("seed").Integer(0, 4294967295L))
                                   : 1u;
    values = LatinHypercubeCases(study.factors, static_cast<std::size_t>(samples), seed);
  } else {
    values = ListCases(*design.node, study.factors.size());
  }
  for (auto& v : values) {
    StudyCase c;
    c.index = static_cast<long>(study.cases.size());
    c.values = std::move(v);
    study.cases.push_back(std::move(c));
  }
}

}  // namespace

Study ReadStudy(const nlohmann::json& json, const std::string& file) {
  Study study;
  study.file = file;
  const JsonNode root(json, file, "", UnitSystem::kSI);
  root.ExpectObject({"$schema", "description", "base", "set", "factors", "design", "responses",
                     "constraints", "pareto", "modes"});
  if (auto d = root.Find("$schema")) d->String();  // an editor's pointer to the JSON Schema
  ReadBase(root, study);
  const DesignInput design = ReadDesign(root);
  study.design = design.type;
  const JsonNode factors = root.At("factors");
  ReadFactors(factors, design.type, study);
  ReadResponses(root, study);
  ReadAnalyses(root, study);
  MakeCases(design, factors, study);

  // The definition: the study with its base resolved (a resumed study on a
  // moved or edited base problem is a different study).
  study.definition = json;
  study.definition.erase("description");
  study.definition.erase("$schema");
  study.definition.erase("set");
  study.definition["base"] = study.base;
  return study;
}

}  // namespace sting

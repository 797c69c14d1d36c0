#include "sting/io/json_reader.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "sting/model/errors.h"

namespace sting {
namespace {

const char* TypeName(const nlohmann::json& v) {
  switch (v.type()) {
    case nlohmann::json::value_t::null: return "null";
    case nlohmann::json::value_t::object: return "an object";
    case nlohmann::json::value_t::array: return "an array";
    case nlohmann::json::value_t::string: return "a string";
    case nlohmann::json::value_t::boolean: return "a boolean";
    case nlohmann::json::value_t::number_integer:
    case nlohmann::json::value_t::number_unsigned:
    case nlohmann::json::value_t::number_float: return "a number";
    default: return "an unsupported value";
  }
}

std::size_t EditDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t prev = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t cur = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1,
                         prev + (a[i - 1] == b[j - 1] ? 0 : 1)});
      prev = cur;
    }
  }
  return row[b.size()];
}

}  // namespace

namespace {

// Tracks the JSON pointer of the parser's position and rejects a key given
// twice in one object (nlohmann::json would keep the last silently).
class DuplicateKeyGuard {
 public:
  explicit DuplicateKeyGuard(std::string file) : file_(std::move(file)) {}

  bool operator()(int /*depth*/, nlohmann::json::parse_event_t event,
                  nlohmann::json& parsed) {
    using Event = nlohmann::json::parse_event_t;
    switch (event) {
      case Event::object_start:
      case Event::array_start:
        CountElement();
        frames_.push_back({event == Event::array_start, -1, "", {}});
        break;
      case Event::object_end:
      case Event::array_end:
        if (!frames_.empty()) frames_.pop_back();
        break;
      case Event::key: {
        Frame& f = frames_.back();
        f.key = parsed.get<std::string>();
        if (!f.keys.insert(f.key).second)
          throw InputError(file_, Pointer(),
                           fmt::format("the key '{}' is given twice in this object", f.key));
        break;
      }
      case Event::value:
        CountElement();
        break;
    }
    return true;
  }

 private:
  struct Frame {
    bool array;
    long index;
    std::string key;
    std::set<std::string> keys;
  };
  void CountElement() {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
  }
  std::string Pointer() const {
    std::string p;
    for (const auto& f : frames_)
      p += "/" + (f.array ? std::to_string(f.index) : EscapePointerToken(f.key));
    return p;
  }
  std::string file_;
  std::vector<Frame> frames_;
};

}  // namespace

nlohmann::json ParseJsonText(const std::string& text, const std::string& file) {
  try {
    return nlohmann::json::parse(text, DuplicateKeyGuard(file));
  } catch (const nlohmann::json::parse_error& e) {
    std::size_t line = 1, column = 1;
    const std::size_t end = std::min<std::size_t>(e.byte, text.size() + 1);
    for (std::size_t i = 0; i + 1 < end && i < text.size(); ++i) {
      if (text[i] == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
    }
    std::string what = e.what();
    const auto pos = what.find("syntax error");
    if (pos != std::string::npos) what = what.substr(pos);
    throw InputError(file, "",
                     fmt::format("line {}, column {}: invalid JSON: {}", line,
                                 column, what));
  } catch (const nlohmann::json::exception& e) {
    // e.g. a number too large for a double ("1e999").
    std::string what = e.what();
    const auto pos = what.find("] ");
    if (pos != std::string::npos) what = what.substr(pos + 2);
    throw InputError(file, "", "invalid JSON: " + what);
  }
}

nlohmann::json ReadJsonFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open the file for reading");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw InputError(path, "", "cannot read the file");
  return ParseJsonText(buffer.str(), path);
}

bool IsPointerPrefix(std::string_view prefix, std::string_view pointer) {
  return pointer.substr(0, prefix.size()) == prefix &&
         (pointer.size() == prefix.size() || pointer[prefix.size()] == '/');
}

std::string EscapePointerToken(std::string_view key) {
  std::string out;
  for (char c : key) {
    if (c == '~')
      out += "~0";
    else if (c == '/')
      out += "~1";
    else
      out += c;
  }
  return out;
}

std::string DescribeValue(double value_si, QuantityKind kind, UnitSystem units) {
  const UnitInfo u = SystemUnit(units, kind);
  if (kind == QuantityKind::kDimensionless) return fmt::format("{:.6g}", value_si);
  return fmt::format("{:.6g} {}", value_si / u.to_si, u.label);
}

void JsonNode::Fail(const std::string& message) const {
  throw InputError(file_, pointer_.empty() ? "/" : pointer_, message);
}

void JsonNode::ExpectObject(std::initializer_list<std::string_view> allowed) const {
  if (!value_->is_object())
    Fail(fmt::format("expected an object, found {}", TypeName(*value_)));
  for (const auto& [key, v] : value_->items()) {
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    std::string_view best;
    std::size_t best_d = 1000;
    for (auto a : allowed) {
      const std::size_t dist = EditDistance(key, a);
      if (dist < best_d) {
        best_d = dist;
        best = a;
      }
    }
    std::string valid;
    for (auto a : allowed) valid += (valid.empty() ? "" : ", ") + std::string(a);
    const std::string hint =
        best_d <= std::max<std::size_t>(2, key.size() / 3)
            ? fmt::format(" (did you mean '{}'?)", best)
            : "";
    throw InputError(file_, pointer_ + "/" + EscapePointerToken(key),
                     fmt::format("unknown key '{}'{}; valid keys here: {}", key,
                                 hint, valid));
  }
}

bool JsonNode::Has(std::string_view key) const {
  return value_->is_object() && value_->contains(key);
}

JsonNode JsonNode::At(std::string_view key) const {
  if (!value_->is_object())
    Fail(fmt::format("expected an object, found {}", TypeName(*value_)));
  const auto it = value_->find(key);
  if (it == value_->end())
    throw InputError(file_, pointer_ + "/" + EscapePointerToken(key),
                     "required value is missing");
  return JsonNode(*it, file_, pointer_ + "/" + EscapePointerToken(key), units_);
}

std::optional<JsonNode> JsonNode::Find(std::string_view key) const {
  if (!Has(key)) return std::nullopt;
  return At(key);
}

std::vector<JsonNode> JsonNode::Elements(bool non_empty) const {
  if (!value_->is_array())
    Fail(fmt::format("expected an array, found {}", TypeName(*value_)));
  if (non_empty && value_->empty()) Fail("the array must not be empty");
  std::vector<JsonNode> out;
  for (std::size_t i = 0; i < value_->size(); ++i)
    out.emplace_back((*value_)[i], file_, pointer_ + "/" + std::to_string(i),
                     units_);
  return out;
}

double JsonNode::Quantity(QuantityKind kind) const {
  double si;
  if (value_->is_number()) {
    si = value_->get<double>() * SystemUnit(units_, kind).to_si;
  } else if (value_->is_string()) {
    try {
      si = ParseQuantity(value_->get<std::string>(), kind, units_);
    } catch (const std::invalid_argument& e) {
      Fail(e.what());
    }
  } else {
    Fail(fmt::format("expected a {} (a number, or a string with a unit such "
                     "as \"{}\"), found {}",
                     KindName(kind),
                     "1 " + SystemUnit(units_, kind).label, TypeName(*value_)));
  }
  if (!std::isfinite(si)) Fail("the value is not a finite number");
  if (std::fabs(si) > 1e30)
    Fail(fmt::format("{} is out of the range this program accepts", Describe(si, kind)));
  return si;
}

double JsonNode::PositiveQuantity(QuantityKind kind) const {
  const double v = Quantity(kind);
  if (!(v > 0.0))
    Fail(fmt::format("{} must be positive, found {}", KindName(kind),
                     Describe(v, kind)));
  return v;
}

double JsonNode::NonNegativeQuantity(QuantityKind kind) const {
  const double v = Quantity(kind);
  if (v < 0.0)
    Fail(fmt::format("{} must not be negative, found {}", KindName(kind),
                     Describe(v, kind)));
  return v;
}

double JsonNode::Number() const {
  if (!value_->is_number())
    Fail(fmt::format("expected a number, found {}", TypeName(*value_)));
  const double v = value_->get<double>();
  if (!std::isfinite(v)) Fail("the value is not a finite number");
  return v;
}

long JsonNode::Integer(long min, long max) const {
  if (!value_->is_number_integer())
    Fail(fmt::format("expected an integer, found {}",
                     value_->is_number() ? "a non-integer number"
                                         : TypeName(*value_)));
  if (value_->is_number_unsigned() &&
      value_->get<unsigned long long>() > static_cast<unsigned long long>(max))
    Fail(fmt::format("{} is out of range [{}, {}]", value_->get<unsigned long long>(), min, max));
  const long v = value_->get<long>();
  if (v < min || v > max)
    Fail(fmt::format("{} is out of range [{}, {}]", v, min, max));
  return v;
}

bool JsonNode::Bool() const {
  if (!value_->is_boolean())
    Fail(fmt::format("expected true or false, found {}", TypeName(*value_)));
  return value_->get<bool>();
}

std::string JsonNode::String() const {
  if (!value_->is_string())
    Fail(fmt::format("expected a string, found {}", TypeName(*value_)));
  return value_->get<std::string>();
}

std::string JsonNode::Describe(double value_si, QuantityKind kind) const {
  return DescribeValue(value_si, kind, units_);
}

}  // namespace sting

// The spellings of an enum, written once: a table of {value, "name"} pairs
// that NameOf and FromName read, and that the JSON reader's
// JsonNode::Choice reads for a value given in a file, with the valid names
// in its message.
//   inline constexpr EnumName<DampingLaw> kDampingLawNames[] = {
//       {DampingLaw::kCoulombLike, "coulomb_like"}, ...};
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

namespace sting {

template <class E>
using EnumName = std::pair<E, const char*>;

// The name of `value`, or `fallback` when the table has none.
template <class E, std::size_t N>
constexpr const char* NameOf(const EnumName<E> (&names)[N], E value, const char* fallback = "?") {
  for (const auto& [v, name] : names)
    if (v == value) return name;
  return fallback;
}

// The value named `text`, if any.
template <class E, std::size_t N>
std::optional<E> FromName(const EnumName<E> (&names)[N], std::string_view text) {
  for (const auto& [v, name] : names)
    if (text == name) return v;
  return std::nullopt;
}

// "\"a\", \"b\", \"c\"": the valid names, for a message.
template <class E, std::size_t N>
std::string ValidNames(const EnumName<E> (&names)[N]) {
  std::string list;
  for (const auto& [v, name] : names) list += (list.empty() ? "\"" : ", \"") + std::string(name) + "\"";
  return list;
}

}  // namespace sting

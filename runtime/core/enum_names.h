// An enum's spellings in the experiment language, written once beside the enum as a
// constexpr function `Spellings(Enum)` (found by argument-dependent lookup), in documentation
// order. The schema's allowed values, the reader and every ToString/Parse come from it.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace srl::runtime {

template <typename Enum>
struct Spelling {
  Enum value;
  std::string_view name;
};

template <typename Enum>
concept SpelledEnum = requires(Enum e) {
  { Spellings(e).size() } -> std::convertible_to<std::size_t>;
};

/// The language spelling of `value` ("unknown" for a value without one).
template <SpelledEnum Enum>
constexpr std::string_view EnumName(Enum value) {
  for (const auto& s : Spellings(value))
    if (s.value == value) return s.name;
  return "unknown";
}

/// The value spelled `text`, or nullopt.
template <SpelledEnum Enum>
constexpr std::optional<Enum> EnumFromName(std::string_view text) {
  for (const auto& s : Spellings(Enum{}))
    if (s.name == text) return s.value;
  return std::nullopt;
}

/// Every spelling, in documentation order.
template <SpelledEnum Enum>
std::vector<std::string> EnumNames() {
  std::vector<std::string> names;
  for (const auto& s : Spellings(Enum{})) names.emplace_back(s.name);
  return names;
}

}  // namespace srl::runtime

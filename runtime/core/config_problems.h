// Validation of configuration structs: one message per invalid field, naming the language key,
// value and constraint ("mass = -1: must be > 0"), collected rather than thrown one at a time.
// The ranges of the language keys come from the struct's own declarations (its Visit), so
// each is written once; CheckFields applies them, Check and friends add the rest.
#pragma once

#include <cmath>
#include <string>
#include <type_traits>
#include <vector>

#include "lang/key_decl.h"

namespace srl::runtime {

class ConfigProblems {
 public:
  /// Records "field = value: constraint" unless `ok`.
  void Check(bool ok, const char* field, double value, const char* constraint);
  /// Finite and > 0.
  void Positive(const char* field, double value);
  /// Finite and >= 0.
  void NonNegative(const char* field, double value);
  /// A message of another shape.
  void Add(std::string message) { messages_.push_back(std::move(message)); }

  /// Visitor for a config's Visit: checks each numeric member (each element of a list)
  /// against its declared range; a number must also be finite.
  template <typename T>
  void operator()(const lang::KeyDecl& key, const T& member) {
    if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
      InRange(key, static_cast<double>(member));
    } else if constexpr (requires {
                           member.begin();
                           member.end();
                         }) {
      for (const auto& element : member) InRange(key, static_cast<double>(element));
    }
  }
  void operator()(const lang::KeyDecl& key, const int& rows, const int& cols) {
    InRange(key, rows);
    InRange(key, cols);
  }

  const std::vector<std::string>& messages() const { return messages_; }

 private:
  void InRange(const lang::KeyDecl& key, double value);

  std::vector<std::string> messages_;
};

/// The problems of `config`'s language keys against their declared ranges.
template <typename Config>
std::vector<std::string> CheckFields(const Config& config) {
  Config copy = config;  // Visit hands out mutable members
  ConfigProblems problems;
  copy.Visit(problems);
  return problems.messages();
}

}  // namespace srl::runtime

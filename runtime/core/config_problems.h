// Validation of configuration structs: one message per invalid field, naming field, value
// and constraint ("mass_kg = -1: must be > 0"), collected rather than thrown one at a time.
#pragma once

#include <string>
#include <vector>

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

  const std::vector<std::string>& messages() const { return messages_; }

 private:
  std::vector<std::string> messages_;
};

}  // namespace srl::runtime

// Typed run-time faults: a failing solver, a NaN, bad numerics. They name the stage
// (e.g. "world.pendulum", "learn.dual") so that the run's manifest can say what went wrong.
#pragma once

#include <stdexcept>
#include <string>

namespace srl::runtime {

/// A numerical outcome that makes a result unusable. Recorded, never silently ignored.
class NumericalError : public std::runtime_error {
 public:
  NumericalError(std::string stage, const std::string& message)
      : std::runtime_error(stage + ": " + message), stage_(std::move(stage)) {}
  const std::string& stage() const { return stage_; }

 private:
  std::string stage_;
};

}  // namespace srl::runtime

// The pendulum's true state as an observation: (cos theta, sin theta, thetadot).
// The joint-value baseline; continuous across the angle wrap.
#pragma once

#include <string_view>

#include "runtime/core/component.h"

namespace srl::runtime {

/// Observes (cos theta, sin theta, thetadot) from a pendulum state (theta, thetadot).
/// Noise-free: draws nothing from the noise stream.
class StateSensor : public Sensor {
 public:
  std::string_view kind() const override { return "state"; }
  int observation_size() const override { return 3; }
  /// @throws std::invalid_argument if `now` does not hold two values.
  Eigen::VectorXd Observe(const Eigen::Ref<const Eigen::VectorXd>& now,
                          const Eigen::Ref<const Eigen::VectorXd>& before,
                          Rng& noise) const override;
};

}  // namespace srl::runtime

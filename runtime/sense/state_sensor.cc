#include "runtime/sense/state_sensor.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace srl::runtime {

Eigen::VectorXd StateSensor::Observe(const Eigen::Ref<const Eigen::VectorXd>& now,
                                     const Eigen::Ref<const Eigen::VectorXd>& /*before*/,
                                     Rng& /*noise*/) const {
  if (now.size() != 2) {
    throw std::invalid_argument("state sensor: expected a pendulum state of 2 values, got " +
                                std::to_string(now.size()));
  }
  Eigen::VectorXd observation(3);
  observation << std::cos(now[0]), std::sin(now[0]), now[1];
  return observation;
}

}  // namespace srl::runtime

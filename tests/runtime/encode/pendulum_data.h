// Pendulum camera transitions for the encoder tests: a damped pendulum stepped with random
// torques (explicit Euler, 0.05 s; theta = 0 up), observed by the 20 x 20 camera as
// [image; difference], 800 values per row.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <numbers>

#include "runtime/core/random.h"
#include "runtime/encode/encoder.h"
#include "runtime/sense/camera.h"

namespace srl::runtime::encode::testing {

inline TransitionData PendulumTransitions(int rollouts, int steps, uint64_t seed) {
  const Camera camera(CameraConfig{});
  Rng rng = MakeStream(seed, "pendulum");
  const int n = rollouts * steps;
  TransitionData data;
  data.obs.resize(n, camera.observation_size());
  data.next_obs.resize(n, camera.observation_size());
  data.actions.resize(n, 1);
  const double dt_s = 0.05, gravity = 9.81, length_m = 0.5, mass_kg = 10.0, friction = 0.25;
  int row = 0;
  for (int r = 0; r < rollouts; ++r) {
    Eigen::Vector2d state(UniformReal(rng, 0.0, 2.0 * std::numbers::pi),
                          UniformReal(rng, -8.0, 8.0));
    Eigen::Vector2d before = state;
    for (int t = 0; t < steps; ++t, ++row) {
      const double torque = UniformReal(rng, -30.0, 30.0);
      data.obs.row(row) = camera.Observe(state, before, rng).transpose();
      const double inertia = mass_kg * length_m * length_m;
      const double acceleration =
          gravity / length_m * std::sin(state[0]) + (torque - friction * state[1]) / inertia;
      Eigen::Vector2d next(state[0] + dt_s * state[1], state[1] + dt_s * acceleration);
      data.next_obs.row(row) = camera.Observe(next, state, rng).transpose();
      data.actions(row, 0) = torque / 30.0;
      before = state;
      state = next;
    }
  }
  return data;
}

/// Mean squared error per entry of `prediction` against `truth`.
inline double MeanSquaredError(const Eigen::MatrixXd& prediction, const Eigen::MatrixXd& truth) {
  return (prediction - truth).squaredNorm() / static_cast<double>(truth.size());
}

/// The error of predicting every row by the mean row of `reference`.
inline double MeanImageError(const Eigen::MatrixXd& reference, const Eigen::MatrixXd& truth) {
  const Eigen::RowVectorXd mean = reference.colwise().mean();
  return (truth.rowwise() - mean).squaredNorm() / static_cast<double>(truth.size());
}

}  // namespace srl::runtime::encode::testing

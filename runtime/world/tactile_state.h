// Layout of the tactile world's state vector: the contract between the world, which writes it,
// and the fingertip sensor, which reads the contact samples at its end. Header only (Eigen).
#pragma once

#include <Eigen/Core>
#include <stdexcept>
#include <string>

namespace srl::runtime::tactile {

// World frame: x forward-backward, y left-right, z up; the platform pivot at the origin.
// Pole orientation R = R_x(alpha) R_y(beta): alpha is roll (about x), beta pitch (about y).
inline constexpr int kAlpha = 0;           // rad
inline constexpr int kBeta = 1;            // rad
inline constexpr int kAlphaRate = 2;       // rad/s
inline constexpr int kBetaRate = 3;        // rad/s
inline constexpr int kFingerPosition = 4;  // 3 values, m: centre of the fingertip's tip sphere
inline constexpr int kFingerVelocity = 7;  // 3 values, m/s
inline constexpr int kTarget = 10;         // 2 values, m: desired x and y of the end-effector
inline constexpr int kTime = 12;           // s since the roll-out started
inline constexpr int kHeaderSize = 13;
// Then one block per contact sample of the last control window, oldest first:
inline constexpr int kSampleForce = 0;  // 3 values, N: contact force on the fingertip
inline constexpr int kSamplePoint = 3;  // 3 values, m: contact point minus tip-sphere centre
inline constexpr int kSampleSize = 6;

constexpr int StateSize(int samples) { return kHeaderSize + kSampleSize * samples; }

/// Number of contact samples held by a tactile state of `state_size` values.
/// @throws std::invalid_argument when the size is not that of a tactile state.
inline int SampleCount(Eigen::Index state_size) {
  const Eigen::Index rest = state_size - kHeaderSize;
  if (rest < kSampleSize || rest % kSampleSize != 0) {
    throw std::invalid_argument("tactile state has " + std::to_string(state_size) +
                                " values; expected 13 + 6 per contact sample");
  }
  return static_cast<int>(rest / kSampleSize);
}

/// Contact sample `k` of a state (force on the fingertip, contact point relative to the centre
/// of its tip sphere); both zero when there was no contact during the sample.
struct ContactSample {
  Eigen::Vector3d force_n = Eigen::Vector3d::Zero();
  Eigen::Vector3d point_m = Eigen::Vector3d::Zero();
};

inline ContactSample ReadSample(const Eigen::Ref<const Eigen::VectorXd>& state, int k) {
  const Eigen::Index at = kHeaderSize + static_cast<Eigen::Index>(kSampleSize) * k;
  ContactSample sample;
  sample.force_n = state.segment<3>(at + kSampleForce);
  sample.point_m = state.segment<3>(at + kSamplePoint);
  return sample;
}

}  // namespace srl::runtime::tactile

// The pendulum's true state as an observation: (cos theta, sin theta, thetadot).
// The joint-value baseline; continuous across the angle wrap.
#pragma once

#include <array>
#include <string_view>

#include "lang/key_decl.h"
#include "runtime/core/component.h"
#include "runtime/core/enum_names.h"

namespace srl::runtime {

/// How the learner's kernels treat the angle: one bandwidth each for cos theta and sin theta,
/// or one shared, which makes every Gaussian kernel on them exp(-2 sin^2((theta - theta') / 2)
/// / l^2), the papers' periodic kernel on theta (docs/learner.md).
enum class AngleKernel { kSeparate, kPeriodic };
constexpr std::array<Spelling<AngleKernel>, 2> Spellings(AngleKernel) {
  return {{{AngleKernel::kSeparate, "separate"}, {AngleKernel::kPeriodic, "periodic"}}};
}

/// The keys of `sensor state` (after `sees`).
struct StateSensorConfig {
  AngleKernel angle_kernel = AngleKernel::kSeparate;

  template <typename Visitor>
  void Visit(Visitor&& v) {
    v(lang::KeyDecl("angle_kernel",
                    "learner kernels on the angle: separate (one bandwidth each for cos theta and "
                    "sin theta) or periodic (one shared, a periodic kernel on theta as in the "
                    "papers)"),
      angle_kernel);
  }
};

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

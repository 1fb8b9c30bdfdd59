// A BioTac-like fingertip electrode array, simulated: 19 electrodes on the fingertip's tip
// respond to the contact samples that the tactile world records in its state.
#pragma once

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

#include "lang/key_decl.h"
#include "runtime/core/component.h"

namespace srl::runtime {

/// Readings are in units of the electrode range [0, 1]. Visit declares the language keys; the
/// other fields keep their defaults when built from an experiment file.
struct TactileArrayConfig {
  int electrodes = 19;  // fixed by the layout
  /// Per observation; must divide the world's samples per window (12). A reading then uses
  /// the mean force of consecutive recorded samples and their mean contact point.
  int samples = 12;
  double noise_fraction = 0.01;         // std of i.i.d. noise per reading
  double drift_fraction_per_s = 0.001;  // drift rate scale per second
  // Not language keys: the skin model (docs/tactile.md).
  double kernel_width_rad = 0.45;      // angular std of the spatial kernel on the skin
  double normal_gain_per_n = 0.3;      // response to normal force under the kernel
  double shear_gain_per_n = 0.3;       // response to shear times the kernel's offset
  double bulk_shear_gain_per_n = 0.1;  // whole-skin response to shear (fluid shift)
  double saturation = 0.5;             // readings saturate as saturation * tanh(x / saturation)

  /// One message per problem; empty when valid.
  std::vector<std::string> Validate() const;

  /// Values per observation: samples x electrodes.
  int observation_size() const { return samples * electrodes; }

  /// The language keys of `sensor tactile_array`: v(declaration, member) for each, in order.
  template <typename Visitor>
  void Visit(Visitor&& v) {
    using lang::KeyDecl;
    v(KeyDecl("electrodes", "electrodes of the fingertip (fixed by the sensor)").Min(19).Max(19),
      electrodes);
    v(KeyDecl("samples", "samples per control window in one observation").Min(1), samples);
    v(KeyDecl("noise", "std of electrode noise, as a fraction of the range")
          .Fraction()
          .Shown("1 %")
          .Unit(),
      noise_fraction);
    v(KeyDecl("drift", "electrode drift per second, as a fraction of the range")
          .Fraction()
          .Shown("0.1 %")
          .Unit(),
      drift_fraction_per_s);
  }
};

/// The 19 electrode directions on the tip sphere, in the fingertip frame (= world frame: the
/// arm holds the fingertip's orientation), as unit vectors from the sphere's centre (rows).
/// Electrode 0 at the bottom (-z); 1-6 on a ring 30 deg from it at azimuths 0, 60, ..., 300 deg;
/// 7-18 on a ring at 60 deg at azimuths 15, 45, ..., 345 deg (azimuth 0 = +x). The layout is
/// mirror-symmetric in the x-z plane (y -> -y) and in the y-z plane (x -> -x).
Eigen::Matrix<double, Eigen::Dynamic, 3> TactileElectrodeDirections();
/// Index of the electrode that mirrors `electrode` under y -> -y (axis 1) or x -> -x (axis 0).
int TactileMirrorElectrode(int electrode, int axis);

/// Observation: `samples` x 19 readings, sample-major (reading of electrode e in sample k at
/// k * 19 + e). Each reading = baseline_e + saturation tanh(x_e / saturation) + drift + noise,
/// where x_e is the skin response to the contact sample (docs/tactile.md):
///   x_e = w_e (g_n F_n + g_s (s . t_e) / sigma) + g_b (s . u_e),
/// with u_c the contact direction on the tip sphere, F_n the normal force, s the shear (force
/// on the fingertip minus its normal part), w_e = exp(-d_e^2 / 2 sigma^2) for the angle d_e
/// between electrode u_e and u_c, and t_e = u_e - (u_e . u_c) u_c. Drift: drift * z_e * time,
/// z_e ~ N(0, 1) fixed per electrode (a constant stream), time read from the state. Noise:
/// N(0, noise^2) per reading, drawn in output order (nothing drawn when noise = 0).
class TactileArray : public Sensor {
 public:
  /// @throws std::invalid_argument if config.Validate() reports problems.
  explicit TactileArray(const TactileArrayConfig& config);

  std::string_view kind() const override { return "tactile_array"; }
  int observation_size() const override { return config_.observation_size(); }
  /// Reads only `now` (its contact samples are the window that led to it).
  /// @throws std::invalid_argument when `now` is not a tactile state or its number of contact
  ///         samples is not a multiple of config.samples.
  Eigen::VectorXd Observe(const Eigen::Ref<const Eigen::VectorXd>& now,
                          const Eigen::Ref<const Eigen::VectorXd>& before,
                          Rng& noise) const override;

  /// Noise- and drift-free skin response x (19 values, before saturation) to one contact:
  /// `force_n` on the fingertip, `point_m` relative to the tip-sphere centre (zero: no contact).
  Eigen::VectorXd SkinResponse(const Eigen::Vector3d& force_n,
                               const Eigen::Vector3d& point_m) const;
  /// Baseline reading of each electrode without contact.
  const Eigen::VectorXd& baseline() const { return baseline_; }
  const TactileArrayConfig& config() const { return config_; }

 private:
  TactileArrayConfig config_;
  Eigen::Matrix<double, Eigen::Dynamic, 3> directions_;
  Eigen::VectorXd baseline_;
  Eigen::VectorXd drift_pattern_;
};

}  // namespace srl::runtime

#include "runtime/sense/tactile_array.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "runtime/core/config_problems.h"
#include "runtime/world/tactile_state.h"

namespace srl::runtime {
namespace {

constexpr int kElectrodes = 19;
constexpr double kDegree = std::numbers::pi / 180.0;

struct ElectrodeSite {
  int ring;            // 0 bottom, 1 at 30 deg, 2 at 60 deg from the bottom
  double polar_rad;    // from -z
  double azimuth_rad;  // from +x toward +y
};

std::vector<ElectrodeSite> Sites() {
  std::vector<ElectrodeSite> sites = {{0, 0.0, 0.0}};
  for (int i = 0; i < 6; ++i) sites.push_back({1, 30.0 * kDegree, 60.0 * i * kDegree});
  for (int i = 0; i < 12; ++i) sites.push_back({2, 60.0 * kDegree, (15.0 + 30.0 * i) * kDegree});
  return sites;
}

// Fixed per-electrode drift directions, the same in every run (a constant stream).
Eigen::VectorXd DriftPattern() {
  Rng rng = MakeStream(0, "tactile_array.drift");
  return StandardNormalVector(rng, kElectrodes);
}

}  // namespace

std::vector<std::string> TactileArrayConfig::Validate() const {
  ConfigProblems found;
  for (std::string& message : CheckFields(*this)) found.Add(std::move(message));
  found.Check(std::isfinite(kernel_width_rad) && kernel_width_rad > 0.0, "kernel_width_rad",
              kernel_width_rad, "must be > 0");
  found.NonNegative("normal_gain_per_n", normal_gain_per_n);
  found.NonNegative("shear_gain_per_n", shear_gain_per_n);
  found.NonNegative("bulk_shear_gain_per_n", bulk_shear_gain_per_n);
  found.Check(std::isfinite(saturation) && saturation > 0.0, "saturation", saturation,
              "must be > 0");
  return found.messages();
}

Eigen::Matrix<double, Eigen::Dynamic, 3> TactileElectrodeDirections() {
  const std::vector<ElectrodeSite> sites = Sites();
  Eigen::Matrix<double, Eigen::Dynamic, 3> directions(kElectrodes, 3);
  for (int e = 0; e < kElectrodes; ++e) {
    const ElectrodeSite& s = sites[static_cast<size_t>(e)];
    directions.row(e) << std::sin(s.polar_rad) * std::cos(s.azimuth_rad),
        std::sin(s.polar_rad) * std::sin(s.azimuth_rad), -std::cos(s.polar_rad);
  }
  return directions;
}

int TactileMirrorElectrode(int electrode, int axis) {
  const Eigen::Matrix<double, Eigen::Dynamic, 3> d = TactileElectrodeDirections();
  Eigen::RowVector3d mirrored = d.row(electrode);
  mirrored(axis == 0 ? 0 : 1) *= -1.0;
  for (int e = 0; e < kElectrodes; ++e) {
    if ((d.row(e) - mirrored).norm() < 1e-9) return e;
  }
  throw std::logic_error("tactile layout is not mirror-symmetric");
}

TactileArray::TactileArray(const TactileArrayConfig& config)
    : config_(config), directions_(TactileElectrodeDirections()), baseline_(kElectrodes) {
  const std::vector<std::string> problems = config_.Validate();
  if (!problems.empty()) {
    std::string message = "tactile_array configuration:";
    for (const std::string& problem : problems) message += " " + problem + ";";
    throw std::invalid_argument(message);
  }
  // Baselines differ by ring and vary as cos(2 azimuth): unequal, but with both mirrors.
  const std::vector<ElectrodeSite> sites = Sites();
  for (int e = 0; e < kElectrodes; ++e) {
    const ElectrodeSite& s = sites[static_cast<size_t>(e)];
    baseline_[e] =
        0.40 + 0.02 * s.ring + (s.ring == 0 ? 0.0 : 0.02 * std::cos(2.0 * s.azimuth_rad));
  }
  drift_pattern_ = DriftPattern();
}

Eigen::VectorXd TactileArray::SkinResponse(const Eigen::Vector3d& force_n,
                                           const Eigen::Vector3d& point_m) const {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(kElectrodes);
  const double distance = point_m.norm();
  if (distance <= 1e-12 || force_n.squaredNorm() == 0.0) return x;
  const Eigen::Vector3d contact = point_m / distance;
  // The fingertip is pushed inward at the contact: normal force along -contact.
  const double normal_n = std::max(0.0, -force_n.dot(contact));
  const Eigen::Vector3d shear_n = force_n - force_n.dot(contact) * contact;
  const double sigma = config_.kernel_width_rad;
  for (int e = 0; e < kElectrodes; ++e) {
    const Eigen::Vector3d u = directions_.row(e).transpose();
    const double cos_angle = std::clamp(u.dot(contact), -1.0, 1.0);
    const double angle = std::acos(cos_angle);
    const double kernel = std::exp(-angle * angle / (2.0 * sigma * sigma));
    const Eigen::Vector3d offset = u - cos_angle * contact;  // tangent at the contact
    x[e] = kernel * (config_.normal_gain_per_n * normal_n +
                     config_.shear_gain_per_n * shear_n.dot(offset) / sigma) +
           config_.bulk_shear_gain_per_n * shear_n.dot(u);
  }
  return x;
}

Eigen::VectorXd TactileArray::Observe(const Eigen::Ref<const Eigen::VectorXd>& now,
                                      const Eigen::Ref<const Eigen::VectorXd>& /*before*/,
                                      Rng& noise) const {
  const int recorded = tactile::SampleCount(now.size());
  if (recorded % config_.samples != 0) {
    throw std::invalid_argument(
        "tactile_array: the state holds " + std::to_string(recorded) +
        " contact samples, not a multiple of samples = " + std::to_string(config_.samples));
  }
  const int group = recorded / config_.samples;
  const Eigen::VectorXd drift = config_.drift_fraction_per_s * now[tactile::kTime] * drift_pattern_;
  const double a = config_.saturation;
  Eigen::VectorXd out(observation_size());
  for (int k = 0; k < config_.samples; ++k) {
    // Several recorded samples per reading: their mean force, and the mean contact point of
    // those with contact.
    tactile::ContactSample mean;
    int touching = 0;
    for (int j = 0; j < group; ++j) {
      const tactile::ContactSample s = tactile::ReadSample(now, k * group + j);
      mean.force_n += s.force_n / group;
      if (s.point_m.squaredNorm() == 0.0) continue;
      mean.point_m += s.point_m;
      ++touching;
    }
    if (touching > 0) mean.point_m /= touching;
    const Eigen::VectorXd x = SkinResponse(mean.force_n, mean.point_m);
    for (int e = 0; e < kElectrodes; ++e) {
      out[k * kElectrodes + e] = baseline_[e] + a * std::tanh(x[e] / a) + drift[e];
    }
  }
  if (config_.noise_fraction > 0.0) {
    for (Eigen::Index i = 0; i < out.size(); ++i)
      out[i] += Normal(noise, 0.0, config_.noise_fraction);
  }
  return out;
}

}  // namespace srl::runtime

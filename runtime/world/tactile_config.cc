#include "runtime/world/tactile_config.h"

#include <cmath>
#include <numeric>

#include "runtime/core/config_problems.h"
#include "runtime/world/tactile_state.h"

namespace srl::runtime {

int TactileConfig::substeps_per_window() const {
  const double count = std::round(control_window_s * substep_rate_hz);
  const int substeps = std::isfinite(count) && count < 1e7 ? static_cast<int>(count) : 0;
  return substeps < samples_per_window ? samples_per_window : substeps;
}

TactileConfig TactileConfig::ForSensorSamples(int sensor_samples) const {
  TactileConfig config = *this;
  if (sensor_samples >= 1 && sensor_samples <= 1000 && samples_per_window >= 1) {
    config.samples_per_window = std::lcm(samples_per_window, sensor_samples);
  }
  return config;
}

int TactileConfig::state_size() const { return tactile::StateSize(samples_per_window); }

std::vector<std::string> TactileConfig::Validate() const {
  ConfigProblems found;
  for (std::string& message : CheckFields(*this)) found.Add(std::move(message));
  found.Check(std::isfinite(control_window_s * substep_rate_hz) &&
                  control_window_s * substep_rate_hz <= 1e6,
              "substep_rate", substep_rate_hz, "must give at most 1e6 substeps per window");
  found.Check(initial_tilt_rad < max_tilt_rad, "initial_tilt", initial_tilt_rad,
              "must be below max_tilt_rad");
  found.Check(samples_per_window >= 1, "samples_per_window", samples_per_window, "must be >= 1");
  found.Positive("pole_mass_kg", pole_mass_kg);
  found.Positive("pole_radius_m", pole_radius_m);
  found.Check(top_plate_radius_m >= pole_radius_m, "top_plate_radius_m", top_plate_radius_m,
              "must be >= pole_radius_m");
  found.Check(std::isfinite(top_plate_thickness_m) && top_plate_thickness_m > 0.0 &&
                  top_plate_thickness_m < pole_height_m,
              "top_plate_thickness_m", top_plate_thickness_m, "must be in (0, pole_height_m)");
  found.Check(fingertip_length_m >= fingertip_diameter_m, "fingertip_length_m", fingertip_length_m,
              "must be >= fingertip_diameter_m");
  found.Positive("fingertip_mass_kg", fingertip_mass_kg);
  found.Positive("drive_stiffness_lateral_npm", drive_stiffness_lateral_npm);
  found.Positive("drive_stiffness_normal_npm", drive_stiffness_normal_npm);
  found.NonNegative("drive_damping_ratio", drive_damping_ratio);
  found.NonNegative("contact_friction", contact_friction);
  found.NonNegative("gravity_mps2", gravity_mps2);
  found.Check(std::isfinite(max_tilt_rad) && max_tilt_rad > 0.0 && max_tilt_rad < 1.2,
              "max_tilt_rad", max_tilt_rad, "must be in (0, 1.2)");
  found.Positive("workspace_radius_m", workspace_radius_m);
  found.Check(solver_iterations >= 1, "solver_iterations", solver_iterations, "must be >= 1");
  return found.messages();
}

}  // namespace srl::runtime

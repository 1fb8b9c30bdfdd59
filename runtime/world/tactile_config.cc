#include "runtime/world/tactile_config.h"

#include <cmath>
#include <numeric>
#include <sstream>

#include "runtime/core/config_problems.h"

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

std::vector<std::string> TactileConfig::Validate() const {
  ConfigProblems found;
  found.Check(reset_probability >= 0.0 && reset_probability <= 1.0, "reset_probability",
              reset_probability, "must be in [0, 1]");
  found.Positive("control_window_s", control_window_s);
  found.Positive("substep_rate_hz", substep_rate_hz);
  found.Check(std::isfinite(control_window_s * substep_rate_hz) &&
                  control_window_s * substep_rate_hz <= 1e6,
              "substep_rate_hz", substep_rate_hz, "must give at most 1e6 substeps per window");
  found.Positive("max_increment_m", max_increment_m);
  found.NonNegative("initial_tilt_rad", initial_tilt_rad);
  found.Check(initial_tilt_rad < max_tilt_rad, "initial_tilt_rad", initial_tilt_rad,
              "must be below max_tilt_rad");
  found.Positive("fingertip_diameter_m", fingertip_diameter_m);
  found.NonNegative("preload_n", preload_n);
  found.Positive("pole_height_m", pole_height_m);
  found.NonNegative("spring_nm_per_rad", spring_nm_per_rad);
  found.NonNegative("damping_nms", damping_nms);
  found.NonNegative("joint_friction_nm", joint_friction_nm);
  found.Check(max_steps >= 1, "max_steps", max_steps, "must be >= 1");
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

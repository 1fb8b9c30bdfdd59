#include "runtime/world/tactile_config.h"

#include <cmath>
#include <sstream>

namespace srl::runtime {

int TactileConfig::substeps_per_window() const {
  const double count = std::round(control_window_s * substep_rate_hz);
  const int substeps = std::isfinite(count) && count < 1e7 ? static_cast<int>(count) : 0;
  return substeps < samples_per_window ? samples_per_window : substeps;
}

std::vector<std::string> TactileConfig::Validate() const {
  std::vector<std::string> problems;
  auto check = [&problems](bool ok, const char* field, double value, const char* constraint) {
    if (ok) return;
    std::ostringstream text;
    text << field << " = " << value << ": " << constraint;
    problems.push_back(text.str());
  };
  auto positive = [&check](const char* field, double value) {
    check(std::isfinite(value) && value > 0.0, field, value, "must be > 0");
  };
  auto non_negative = [&check](const char* field, double value) {
    check(std::isfinite(value) && value >= 0.0, field, value, "must be >= 0");
  };
  check(reset_probability >= 0.0 && reset_probability <= 1.0, "reset_probability",
        reset_probability, "must be in [0, 1]");
  positive("control_window_s", control_window_s);
  positive("substep_rate_hz", substep_rate_hz);
  check(std::isfinite(control_window_s * substep_rate_hz) &&
            control_window_s * substep_rate_hz <= 1e6,
        "substep_rate_hz", substep_rate_hz, "must give at most 1e6 substeps per window");
  positive("max_increment_m", max_increment_m);
  non_negative("initial_tilt_rad", initial_tilt_rad);
  check(initial_tilt_rad < max_tilt_rad, "initial_tilt_rad", initial_tilt_rad,
        "must be below max_tilt_rad");
  positive("fingertip_diameter_m", fingertip_diameter_m);
  non_negative("preload_n", preload_n);
  positive("pole_height_m", pole_height_m);
  non_negative("spring_nm_per_rad", spring_nm_per_rad);
  non_negative("damping_nms", damping_nms);
  non_negative("joint_friction_nm", joint_friction_nm);
  check(max_steps >= 1, "max_steps", max_steps, "must be >= 1");
  check(samples_per_window >= 1, "samples_per_window", samples_per_window, "must be >= 1");
  positive("pole_mass_kg", pole_mass_kg);
  positive("pole_radius_m", pole_radius_m);
  check(top_plate_radius_m >= pole_radius_m, "top_plate_radius_m", top_plate_radius_m,
        "must be >= pole_radius_m");
  check(std::isfinite(top_plate_thickness_m) && top_plate_thickness_m > 0.0 &&
            top_plate_thickness_m < pole_height_m,
        "top_plate_thickness_m", top_plate_thickness_m, "must be in (0, pole_height_m)");
  check(fingertip_length_m >= fingertip_diameter_m, "fingertip_length_m", fingertip_length_m,
        "must be >= fingertip_diameter_m");
  positive("fingertip_mass_kg", fingertip_mass_kg);
  positive("drive_stiffness_lateral_npm", drive_stiffness_lateral_npm);
  positive("drive_stiffness_normal_npm", drive_stiffness_normal_npm);
  non_negative("drive_damping_ratio", drive_damping_ratio);
  non_negative("contact_friction", contact_friction);
  non_negative("gravity_mps2", gravity_mps2);
  check(std::isfinite(max_tilt_rad) && max_tilt_rad > 0.0 && max_tilt_rad < 1.2, "max_tilt_rad",
        max_tilt_rad, "must be in (0, 1.2)");
  positive("workspace_radius_m", workspace_radius_m);
  check(solver_iterations >= 1, "solver_iterations", solver_iterations, "must be >= 1");
  return problems;
}

}  // namespace srl::runtime

// Configuration of the simulated tactile task: a fingertip on a position-controlled
// end-effector resting on a pole that tilts in roll and pitch on a sprung platform.
#pragma once

#include <string>
#include <vector>

namespace srl::runtime {

/// SI units throughout; defaults follow the paper, III-A where it gives a value, otherwise they
/// are the simulation's own choices (docs/tactile.md). Comments name the language key; fields
/// marked "not a language key" keep their defaults when built from an experiment file.
struct TactileConfig {
  double reset_probability = 0.05;  // reset_probability
  double control_window_s = 0.033;  // control_window: the desired position is held this long
  double substep_rate_hz = 2800.0;  // substep_rate: Bullet steps per second inside the window
  double max_increment_m = 0.001;   // max_increment: |action| per axis is clipped to this
  double initial_tilt_rad = 0.0872664625997164788;  // initial_tilt: 5 deg
  double fingertip_diameter_m = 0.015;              // fingertip_diameter
  double preload_n = 1.0;                           // preload: normal force on the upright pole
  double pole_height_m = 0.1;                       // pole_height: pivot to top surface
  double spring_nm_per_rad = 0.5;                   // spring: torsional, per joint axis
  double damping_nms = 0.01;                        // damping: viscous, per joint axis
  double joint_friction_nm = 0.002;                 // joint_friction: Coulomb, per joint axis
  int max_steps = 1000;                             // max_steps

  // Not language keys: the rest of the scene.
  int samples_per_window = 12;        // contact samples recorded per control window
  double pole_mass_kg = 0.05;         // uniform rod plus top plate, one mass
  double pole_radius_m = 0.005;       // radius of the rod
  double top_plate_radius_m = 0.015;  // flat plate on top of the rod that the finger touches
  double top_plate_thickness_m = 0.003;
  double fingertip_length_m = 0.025;           // capsule length, tip to tip
  double fingertip_mass_kg = 0.05;             // moving mass of the end-effector as seen by the tip
  double drive_stiffness_lateral_npm = 300.0;  // end-effector position servo, x and y
  double drive_stiffness_normal_npm = 100.0;   // end-effector position servo, z
  double drive_damping_ratio = 1.0;            // of each servo axis with the fingertip mass
  double contact_friction = 1.0;               // Coulomb coefficient, skin on plate
  double gravity_mps2 = 9.81;
  double max_tilt_rad = 0.5;         // joint stop of the platform, each axis
  double workspace_radius_m = 0.02;  // the desired (x, y) is kept within this disc
  int solver_iterations = 10;        // Bullet's sequential-impulse iterations per substep

  /// One message per problem ("preload_n = -1: must be >= 0"); empty when valid.
  std::vector<std::string> Validate() const;

  /// Substeps per control window: round(control_window * substep_rate), at least one per
  /// contact sample. The substep length is control_window / substeps, so windows are exact.
  int substeps_per_window() const;

  /// This configuration recording lcm(samples_per_window, sensor_samples) contact samples
  /// per window, so that a sensor reading `sensor_samples` per window averages a whole group
  /// of them in each reading (12 stays 12 for 1, 2, 3, 4, 6 or 12 readings).
  /// Non-positive or over 1000 `sensor_samples` leave it unchanged (the sensor rejects them).
  TactileConfig ForSensorSamples(int sensor_samples) const;

  /// Calls v(key, field) for every field that the experiment language sets, in order.
  template <typename Visitor>
  void Visit(Visitor&& v) {
    v("reset_probability", reset_probability);
    v("control_window", control_window_s);
    v("substep_rate", substep_rate_hz);
    v("max_increment", max_increment_m);
    v("initial_tilt", initial_tilt_rad);
    v("fingertip_diameter", fingertip_diameter_m);
    v("preload", preload_n);
    v("pole_height", pole_height_m);
    v("spring", spring_nm_per_rad);
    v("damping", damping_nms);
    v("joint_friction", joint_friction_nm);
    v("max_steps", max_steps);
  }
};

}  // namespace srl::runtime

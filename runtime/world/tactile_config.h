// Configuration of the simulated tactile task: a fingertip on a position-controlled
// end-effector resting on a pole that tilts in roll and pitch on a sprung platform.
#pragma once

#include <numbers>
#include <string>
#include <vector>

#include "lang/key_decl.h"

namespace srl::runtime {

/// SI units throughout; defaults follow the paper, III-A where it gives a value, otherwise they
/// are the simulation's own choices (docs/tactile.md). Visit declares the language keys; the
/// other fields keep their defaults when built from an experiment file.
struct TactileConfig {
  double reset_probability = 0.05;
  double control_window_s = 0.033;  // the desired position is held this long
  double substep_rate_hz = 2800.0;  // Bullet steps per second inside the window
  double max_increment_m = 0.001;   // |action| per axis is clipped to this
  double initial_tilt_rad = 5.0 * std::numbers::pi / 180.0;
  double fingertip_diameter_m = 0.015;
  double preload_n = 1.0;            // normal force on the upright pole
  double pole_height_m = 0.1;        // pivot to top surface
  double spring_nm_per_rad = 0.5;    // torsional, per joint axis
  double damping_nms = 0.01;         // viscous, per joint axis
  double joint_friction_nm = 0.002;  // Coulomb, per joint axis
  int max_steps = 1000;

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

  /// Values in a state: 13 for the pose, fingertip and time, 6 per contact sample.
  int state_size() const;

  /// The language keys of `world tactile`: v(declaration, member) for each, in order.
  template <typename Visitor>
  void Visit(Visitor&& v) {
    using lang::Dimension;
    using lang::KeyDecl;
    v(KeyDecl("reset_probability", "probability of ending the roll-out after each step")
          .Fraction()
          .Unit(),
      reset_probability);
    v(KeyDecl("control_window", "time the commanded position is held")
          .In(Dimension::Time())
          .Shown("33 ms")
          .Positive(),
      control_window_s);
    v(KeyDecl("substep_rate", "physics rate inside the control window")
          .In(Dimension::Frequency())
          .Shown("2.8 kHz")
          .Positive(),
      substep_rate_hz);
    v(KeyDecl("max_increment", "largest position increment per step and axis")
          .In(Dimension::Length())
          .Shown("1 mm")
          .Positive(),
      max_increment_m);
    v(KeyDecl("initial_tilt", "initial pole tilt, in a uniformly random direction")
          .In(Dimension::Angle())
          .Shown("5 deg")
          .NonNegative(),
      initial_tilt_rad);
    v(KeyDecl("fingertip_diameter", "diameter of the fingertip")
          .In(Dimension::Length())
          .Shown("15 mm")
          .Positive(),
      fingertip_diameter_m);
    v(KeyDecl("preload", "contact force pressing the fingertip on the pole")
          .In(Dimension::Force())
          .Shown("1 N")
          .NonNegative(),
      preload_n);
    v(KeyDecl("pole_height", "height of the pole above its joint")
          .In(Dimension::Length())
          .Shown("10 cm")
          .Positive(),
      pole_height_m);
    v(KeyDecl("spring", "restoring stiffness of the platform joint (per radian)")
          .In(Dimension::Torque())
          .NonNegative(),
      spring_nm_per_rad);
    v(KeyDecl("damping", "viscous damping of the platform joint")
          .In(Dimension::TorqueTime())
          .NonNegative(),
      damping_nms);
    v(KeyDecl("joint_friction", "Coulomb friction torque of the platform joint")
          .In(Dimension::Torque())
          .NonNegative(),
      joint_friction_nm);
    v(KeyDecl("max_steps", "step limit of a roll-out (truncates)").In(Dimension::Steps()).Min(1),
      max_steps);
  }
};

}  // namespace srl::runtime

#pragma once
/// @file
/// The driver's hands on the pedals while the system is engaged. An accelerator press overrides
/// the ACC's propulsion as production ACCs allow (ISO 15622 leaves the driver in charge: pressing
/// the accelerator overrides the system, which resumes when it is released): while the pedal asks
/// for more than the system, the car gets the pedal's demand, beyond the ACC's authority (the
/// motor and the battery still bound it), and the ACC's own braking waits. A throttle inhibit
/// (openpilot's longitudinal maneuvers disable gas this way) allows no positive command: the car
/// coasts or brakes. The take-over request, the driver model and AEB act as before.

#include <array>
#include <cstddef>
#include <vector>

namespace pgaccs {

struct DriverOverrideParams {
  /// [t_s, a_mps2] points: the acceleration the accelerator pedal asks for, held from each time to
  /// the next (0: released). Empty: never pressed.
  std::vector<std::array<double, 2>> accelerator_mps2;
  /// [from_s, to_s] intervals in which no propulsion is allowed: the command is at most coasting.
  std::vector<std::array<double, 2>> throttle_inhibit_s;
  [[nodiscard]] bool any() const noexcept { return !accelerator_mps2.empty() || !throttle_inhibit_s.empty(); }
};

/// Cursors into the schedules (time only moves forward in a run).
struct DriverOverrideState {
  std::size_t pedal = 0, inhibit = 0;
};

struct DriverOverrideOutput {
  double accel_cmd_mps2 = 0.0;
  bool pedal_overrides = false;  ///< the pedal's demand won
};

/// The command after the driver's pedals at time t, from the system's command; `coast_accel_mps2`
/// is the car's deceleration with no torque (eq. 19), the most a throttle inhibit allows.
[[nodiscard]] DriverOverrideOutput apply_driver_override(const DriverOverrideParams& p, double t_s,
                                                         double system_accel_mps2, double coast_accel_mps2,
                                                         DriverOverrideState& s) noexcept;

}  // namespace pgaccs

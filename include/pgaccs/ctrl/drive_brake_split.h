#pragma once
/// @file
/// Drive / brake / slide decision (paper eq. 19-20) and the force demands that follow from it
/// (eq. 5 for driving, eq. 9 for braking).

#include <cstdint>

#include "pgaccs/plant/vehicle.h"

namespace pgaccs {

enum class LongitudinalAction : std::uint8_t { Drive, Brake, Slide };

struct DriveBrakeParams {
  double buffer_mps2 = 0.05;  ///< a_0
  /// Eq. 19 divides the resistance by M while the dynamics use M_e; false keeps the paper's form.
  bool slide_uses_equivalent_mass = false;
};

/// a_s = -(F_roll + F_aero + F_grade) / M (or / M_e), eq. 19.
/// Eq. 19: the deceleration of a car left to slide. T: double, or a batch of lanes.
template <class T>
[[nodiscard]] inline T slide_accel_mps2(const DriveBrakeParams& p, const VehicleBodyParams& body,
                                        const RoadLoadOf<T>& load) noexcept {
  const double mass = p.slide_uses_equivalent_mass ? body.equivalent_mass_kg() : body.mass_kg;
  return -load.total_N() / mass;
}

/// Eq. 20's two thresholds: drive above the slide's deceleration plus a_0, brake below it less a_0.
template <class T>
[[nodiscard]] inline MaskOf<T> drives(const DriveBrakeParams& p, T accel_cmd_mps2, T slide_accel_mps2) noexcept {
  return accel_cmd_mps2 > slide_accel_mps2 + p.buffer_mps2;
}
template <class T>
[[nodiscard]] inline MaskOf<T> brakes(const DriveBrakeParams& p, T accel_cmd_mps2, T slide_accel_mps2) noexcept {
  return accel_cmd_mps2 < slide_accel_mps2 - p.buffer_mps2;
}

[[nodiscard]] LongitudinalAction decide_action(const DriveBrakeParams& p, double accel_cmd_mps2,
                                               double slide_accel_mps2) noexcept;

template <class T>
[[nodiscard]] inline T drive_force_N(const VehicleBodyParams& body, const RoadLoadOf<T>& load,
                                     T accel_cmd_mps2) noexcept {
  return load.total_N() + body.equivalent_mass_kg() * accel_cmd_mps2;
}

template <class T>
[[nodiscard]] inline T brake_force_N(const VehicleBodyParams& body, const RoadLoadOf<T>& load,
                                     T accel_cmd_mps2) noexcept {
  return lane_max(T(0.0), T(-body.equivalent_mass_kg() * accel_cmd_mps2 - load.total_N()));
}

}  // namespace pgaccs

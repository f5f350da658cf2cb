#pragma once
/// @file
/// Fixed-ratio gearbox and final drive (paper Table I) with the model spec §3.2 errata applied:
/// omega_m = v i_g i_f / r_w, and the gear efficiency divides or multiplies the torque by the
/// direction of power flow.

#include <vector>

#include "pgaccs/lanes.h"

namespace pgaccs {

struct GearboxParams {
  std::vector<double> ratios{3.62, 1.93, 1.29, 0.93, 0.69};        ///< i_g, gear 1 first
  std::vector<double> efficiencies{0.92, 0.92, 0.95, 0.95, 0.98};  ///< eta_g, in (0, 1]
  double final_drive_ratio = 3.87;                                  ///< i_f

  [[nodiscard]] int gear_count() const noexcept { return static_cast<int>(ratios.size()); }
};

/// i_g i_f for gear (1-based).
[[nodiscard]] double overall_ratio(const GearboxParams& p, int gear) noexcept;

/// Motor shaft speed omega_m = v i_g i_f / r_w (the paper's eq. 8 has r_w in the numerator).
[[nodiscard]] double motor_speed_radps(const GearboxParams& p, int gear, double v_mps,
                                       double wheel_radius_m) noexcept;

/// Torque at the wheels: T_m i_g i_f eta_g when the motor drives, T_m i_g i_f / eta_g when it
/// brakes (the gear losses are then carried by the wheels).
[[nodiscard]] double wheel_torque_Nm(const GearboxParams& p, int gear,
                                     double motor_torque_Nm) noexcept;

/// Inverse of wheel_torque_Nm: the motor torque that gives this wheel torque.
[[nodiscard]] double motor_torque_for_wheel_Nm(const GearboxParams& p, int gear,
                                               double wheel_torque_Nm) noexcept;

/// The same three relations for a gear given by its overall ratio i = i_g i_f and efficiency eta
/// (what a batch of cars, each in its own gear, holds per lane). T: double, or lanes.
template <class T>
[[nodiscard]] inline T motor_speed_radps(T v_mps, T overall_ratio, double wheel_radius_m) noexcept {
  return v_mps * overall_ratio / wheel_radius_m;
}
template <class T>
[[nodiscard]] inline T wheel_torque_Nm(T motor_torque_Nm, T overall_ratio, T efficiency) noexcept {
  return lane_if(
      motor_torque_Nm >= 0.0, [&] { return T(motor_torque_Nm * overall_ratio * efficiency); },
      [&] { return T(motor_torque_Nm * overall_ratio / efficiency); });
}
template <class T>
[[nodiscard]] inline T motor_torque_for_wheel_Nm(T wheel_torque_Nm, T overall_ratio, T efficiency) noexcept {
  return lane_if(
      wheel_torque_Nm >= 0.0, [&] { return T(wheel_torque_Nm / (overall_ratio * efficiency)); },
      [&] { return T(wheel_torque_Nm * efficiency / overall_ratio); });
}

}  // namespace pgaccs

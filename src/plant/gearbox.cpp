#include "pgaccs/plant/gearbox.h"

namespace pgaccs {

double overall_ratio(const GearboxParams& p, int gear) noexcept {
  return p.ratios[gear - 1] * p.final_drive_ratio;
}

double motor_speed_radps(const GearboxParams& p, int gear, double v_mps,
                         double wheel_radius_m) noexcept {
  return motor_speed_radps<double>(v_mps, overall_ratio(p, gear), wheel_radius_m);
}

double wheel_torque_Nm(const GearboxParams& p, int gear, double motor_torque_Nm) noexcept {
  return wheel_torque_Nm<double>(motor_torque_Nm, overall_ratio(p, gear), p.efficiencies[gear - 1]);
}

double motor_torque_for_wheel_Nm(const GearboxParams& p, int gear,
                                 double wheel_torque_Nm) noexcept {
  return motor_torque_for_wheel_Nm<double>(wheel_torque_Nm, overall_ratio(p, gear), p.efficiencies[gear - 1]);
}

}  // namespace pgaccs

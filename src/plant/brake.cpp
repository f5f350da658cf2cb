#include "pgaccs/plant/brake.h"

#include <algorithm>

namespace pgaccs {

double brake_pressure_MPa(const BrakeParams& p, double force_N, double wheel_radius_m) noexcept {
  return brake_pressure_of(p, force_N, wheel_radius_m);
}

BrakeSplit split_brake(const BrakeParams& p, const MotorParams& motor,
                       const GearboxParams& gearbox, const BatteryParams& battery,
                       const BrakeInput& in) noexcept {
  auto cut = [&motor](double torque_Nm, double w, double power_W) { return torque_for_power_Nm(motor, torque_Nm, w, power_W); };
  return split_brake_of(p, motor, overall_ratio(gearbox, in.gear), gearbox.efficiencies[in.gear - 1], battery,
                        in.brake_force_N, in.v_mps, in.wheel_radius_m, in.soc, in.accessory_W, cut);
}

}  // namespace pgaccs

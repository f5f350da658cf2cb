#pragma once
/// @file
/// Two drive units, one on each axle, seen by the rest of the car as one equivalent drive unit on
/// the first (primary) unit's shaft: a wheel-torque demand becomes T_eq = T_p + k T_s with
/// k = i_s / i_p (the second unit's ratio over the first's), and the equivalent loss at each
/// (T_eq, omega) is the two units' losses at the split the torque-split strategy picks. The step
/// therefore runs unchanged (one motor, one tabulated map); the split is decided once, when the
/// equivalent map is built.
///
/// An idle unit (no torque) is not energised: it drags its own spin losses, which its machine type
/// decides (plant/motor.h, build_spin_losses: a magnet unit its iron loss, a unit without magnets at
/// most its windage), when the car's `drag_with_inverter_off = "spin_losses"`; behind a decoupler
/// it drags nothing. Both units must be single-speed.

#include <cstdint>

#include "pgaccs/plant/motor.h"

namespace pgaccs {

enum class TorqueSplit : std::uint8_t {
  PrimaryFirst,  ///< the primary unit alone until its envelope, then the second unit adds the rest
  LeastLoss,     ///< at each torque and speed, the split with the least loss of the two units
};

struct SecondDriveUnitParams {
  MotorParams motor;   ///< its machine, rating and losses (spin losses built)
  double ratio = 9.0;  ///< its own single-speed ratio, motor to wheel
  TorqueSplit split = TorqueSplit::LeastLoss;
  /// True when the second unit can be disconnected from its wheels when idle (a decoupler): it
  /// then drags nothing, whatever its machine.
  bool decoupler = false;
};

struct TorqueShare {
  double primary_Nm = 0.0;
  double secondary_Nm = 0.0;
  double loss_W = 0.0;  ///< both units', the idle one's drag included
};

/// How the strategy shares the equivalent torque at the primary's shaft speed.
/// @param primary_ratio the primary's overall ratio (the car's single-speed gearbox)
[[nodiscard]] TorqueShare split_torque(const MotorParams& primary, double primary_ratio,
                                       const SecondDriveUnitParams& second, double torque_eq_Nm,
                                       double speed_radps) noexcept;

/// The equivalent drive unit: envelope T_p + k T_s and P_p + P_s, top speed the lower of the two,
/// loss map tabulated from split_torque, spin losses the sum of what each idle unit drags. Its
/// envelope is exact when the two base speeds (at the wheels) agree and a little generous between
/// them otherwise (docs/drive-unit-losses.md, "Two drive units").
[[nodiscard]] MotorParams pair_drive_units(const MotorParams& primary, double primary_ratio,
                                           const SecondDriveUnitParams& second);

}  // namespace pgaccs

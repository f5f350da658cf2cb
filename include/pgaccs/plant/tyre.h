#pragma once
/// @file
/// Tyre-road friction: the longitudinal force the four tyres can transmit is at most
/// mu M g cos(theta) (no load transfer, all wheels braked). It bounds the tyres' braking force,
/// however it is commanded (ACC, driver, AEB), and their drive force (vehicle.h: the wheels may
/// apply more, by what spins the rotating parts up or down).

namespace pgaccs {

struct TyreRoadParams {
  /// Peak friction coefficient. 0.8 is the lower end of the peak values for dry asphalt and
  /// concrete (0.8-0.9) in Wong, "Theory of Ground Vehicles", Table 1.3.
  double friction_coefficient = 0.8;
};

/// Largest longitudinal tyre force, N.
[[nodiscard]] double tyre_force_limit_N(const TyreRoadParams& p, double mass_kg, double gravity_mps2,
                                        double grade) noexcept;
/// The deceleration the tyres alone can give on a grade (rise over run): g (mu cos theta + sin theta),
/// mu g on the flat. Rolling and air resistance add to it; a downhill takes from it.
[[nodiscard]] double grip_decel_mps2(const TyreRoadParams& p, double gravity_mps2, double grade) noexcept;

}  // namespace pgaccs

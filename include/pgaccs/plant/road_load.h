#pragma once
/// @file
/// Road load: what resists forward motion. Either the physical coefficients of the paper
/// (F = C_r M g cos(theta) + 0.5 rho C_d A v^2) or the coast-down target coefficients of a
/// dynamometer test (F = A + B v + C v^2, as the EPA's test car lists give them), plus grade.

#include <cmath>
#include <cstdint>

#include "pgaccs/lanes.h"

namespace pgaccs {

enum class RoadLoadModel : std::uint8_t {
  Physical,   ///< C_d A and C_r (the paper's eq. 5)
  Coastdown,  ///< A + B v + C v^2 from a coast-down test
};

struct RoadLoadParams {
  RoadLoadModel model = RoadLoadModel::Physical;
  double drag_coefficient = 0.33;
  double frontal_area_m2 = 2.3;
  double air_density_kgpm3 = 1.206;
  double rolling_resistance_coefficient = 0.012;
  double coastdown_A_N = 0.0;
  double coastdown_B_N_per_mps = 0.0;
  double coastdown_C_N_per_mps2 = 0.0;
  /// An EV coasts down with its drive unit turning (there is no neutral that disconnects the
  /// motor), so A, B, C already hold the drive unit's drag at zero torque. When true the
  /// simulator does not add the motor's spin drag again and takes it out of the motor's losses
  /// while the motor is energised (docs/modelling-choices.md, "Road load").
  bool includes_drive_unit_drag = true;
  double headwind_mps = 0.0;  ///< wind against the car; 0 = still air (the paper's case)
};

/// Resistance forces at one speed, each >= 0 when it opposes forward motion (grade may be < 0).
/// T: double for one car, a batch of lanes for many (pgaccs/lanes.h).
template <class T>
struct RoadLoadOf {
  T roll_N = T(0.0);   ///< rolling (Physical) or A + B v (Coastdown)
  T aero_N = T(0.0);   ///< 0.5 rho C_d A v_air |v_air| or C v_air |v_air|
  T grade_N = T(0.0);  ///< M g sin(theta)
  [[nodiscard]] T total_N() const noexcept { return roll_N + aero_N + grade_N; }
};
using RoadLoad = RoadLoadOf<double>;

/// Road load at speed v >= 0 on a grade (rise over run). The rolling part scales with
/// cos(theta), the normal load. At standstill the body step treats it as static friction.
template <class T>
[[nodiscard]] RoadLoadOf<T> road_load_of(const RoadLoadParams& p, double mass_kg, double gravity_mps2, T v_mps,
                                         double grade) noexcept {
  const T v_air = v_mps + p.headwind_mps;
  RoadLoadOf<T> r;
  T rolling(0.0);
  if (p.model == RoadLoadModel::Physical) {
    r.aero_N = 0.5 * p.air_density_kgpm3 * p.drag_coefficient * p.frontal_area_m2 * v_air * lane_abs(v_air);
    rolling = T(p.rolling_resistance_coefficient * mass_kg * gravity_mps2);
  } else {
    r.aero_N = p.coastdown_C_N_per_mps2 * v_air * lane_abs(v_air);
    rolling = p.coastdown_A_N + p.coastdown_B_N_per_mps * v_mps;
  }
  if (grade == 0.0) {  // the paper's flat road: no trigonometry in the step loop
    r.roll_N = rolling;
    return r;
  }
  const double theta = std::atan(grade);
  r.roll_N = rolling * std::cos(theta);
  r.grade_N = T(mass_kg * gravity_mps2 * std::sin(theta));
  return r;
}

[[nodiscard]] RoadLoad road_load(const RoadLoadParams& p, double mass_kg, double gravity_mps2,
                                 double v_mps, double grade) noexcept;

}  // namespace pgaccs

#pragma once
/// @file
/// Longitudinal point-mass dynamics of the car body (model spec §3.1, paper eq. 5 and 9):
/// M_e dv/dt = F_wheel - F_roll - F_aero - F_grade - F_hyd, with v >= 0 (the car never rolls back).

#include "pgaccs/plant/road_load.h"

namespace pgaccs {

/// Body parameters (paper Table I). SI units.
struct VehicleBodyParams {
  double mass_kg = 1458.0;
  double rotating_mass_factor = 1.1;  ///< M_e = factor * M (paper: 1.1)
  double gravity_mps2 = 9.81;
  double wheel_radius_m = 0.33;
  double length_m = 4.8;  ///< bumper to bumper (a D-class sedan); gaps are measured between bumpers
  RoadLoadParams road_load;

  [[nodiscard]] double equivalent_mass_kg() const noexcept { return rotating_mass_factor * mass_kg; }
};

/// The body's road load at speed v on a grade.
[[nodiscard]] inline RoadLoad road_load(const VehicleBodyParams& p, double v_mps, double grade) noexcept {
  return road_load(p.road_load, p.mass_kg, p.gravity_mps2, v_mps, grade);
}

struct VehicleBodyState {
  double x_m = 0.0;  ///< position of the front bumper
  double v_mps = 0.0;
};

/// Forces acting during one step as they were applied (after the standstill clamp), so that
/// each force's work over the step is force * (x1 - x0) exactly.
struct VehicleBodyStep {
  double accel_mps2 = 0.0;
  double distance_m = 0.0;
  double roll_N = 0.0;
  double aero_N = 0.0;
  double grade_N = 0.0;
  double hydraulic_N = 0.0;
  /// The motor's force at the wheels that acted: as asked, except when the car comes to rest in
  /// the step, where braking beyond what stops it exactly is not applied (friction first, then
  /// regen), so that every force's work stays force x distance.
  double wheel_N = 0.0;
  bool stopped = false;  ///< the step ended at standstill because the brakes/resistance stopped it
};

/// Speed at the end of a step of dt under these forces, before the standstill clamp (for
/// limiting a torque at the speed the step will reach).
template <class T>
[[nodiscard]] inline T speed_after_step_mps(const VehicleBodyParams& p, T v_mps, const RoadLoadOf<T>& load,
                                            T wheel_force_N, T hydraulic_force_N, double dt_s) noexcept {
  return v_mps + (wheel_force_N - load.total_N() - hydraulic_force_N) / p.equivalent_mass_kg() * dt_s;
}
[[nodiscard]] inline double speed_after_step_mps(const VehicleBodyParams& p, double v_mps, const RoadLoad& load,
                                                 double wheel_force_N, double hydraulic_force_N, double dt_s) noexcept {
  return speed_after_step_mps<double>(p, v_mps, load, wheel_force_N, hydraulic_force_N, dt_s);
}

/// The tyres carry at most `grip_N` (tyre.h) between road and car; the wheels' force (the motor's
/// and the brakes') also spins the rotating parts (M_e - M) up or down, which the tyres do not
/// carry. Driving, M a = F_tyre - R and M_e a = F_wheel - R, so
/// F_tyre = (M F_wheel + (M_e - M) R) / M_e: the largest drive force at the wheels whose tyre force
/// stays within the grip is (M_e grip - (M_e - M) R) / M (R: the road load, grade included).
template <class T>
[[nodiscard]] inline T drive_force_limit_N(const VehicleBodyParams& p, const RoadLoadOf<T>& load, double grip_N) noexcept {
  const double m = p.mass_kg, me = p.equivalent_mass_kg();
  return lane_max(T(0.0), T((me * grip_N - (me - m) * load.total_N()) / m));
}
/// Braking, M a = -F_tyre - R and M_e a = -F_brake - R: the largest brake force at the wheels
/// (regen and friction) whose tyre force stays within the grip is (M_e grip + (M_e - M) R) / M.
/// At it the car decelerates at (grip + R) / M: mu g and the road load, as the tyres allow.
template <class T>
[[nodiscard]] inline T brake_force_limit_N(const VehicleBodyParams& p, const RoadLoadOf<T>& load, double grip_N) noexcept {
  const double m = p.mass_kg, me = p.equivalent_mass_kg();
  return lane_max(T(0.0), T((me * grip_N + (me - m) * load.total_N()) / m));
}

/// The step from v0 to v1 (explicit Euler on v, trapezoid on x): its acceleration and distance,
/// and x moved on by that distance.
template <class T>
struct BodyMotionOf {
  T accel_mps2;
  T distance_m;
};
template <class T>
[[nodiscard]] inline BodyMotionOf<T> body_motion(T v0_mps, T v1_mps, double dt_s) noexcept {
  return {(v1_mps - v0_mps) / dt_s, 0.5 * (v0_mps + v1_mps) * dt_s};
}

/// Advances x and v by dt with forces evaluated at the start of the step (explicit Euler on v,
/// trapezoid on x, which is exact for constant acceleration). When the opposing forces would
/// reverse the car, it stops exactly at v = 0: the hydraulic brake, then rolling resistance
/// (static friction), then the others, give up just the force not needed to stop.
/// @param wheel_force_N motor force at the wheels (negative when regenerating or dragging)
/// @param hydraulic_force_N friction brake force, >= 0
[[nodiscard]] VehicleBodyStep step_body(const VehicleBodyParams& p, double wheel_force_N,
                                        double hydraulic_force_N, double grade, double dt_s,
                                        VehicleBodyState& x) noexcept;
/// The same with the road load at the step's start speed already computed (the simulator's).
[[nodiscard]] VehicleBodyStep step_body(const VehicleBodyParams& p, const RoadLoad& load, double wheel_force_N,
                                        double hydraulic_force_N, double dt_s, VehicleBodyState& x) noexcept;

}  // namespace pgaccs

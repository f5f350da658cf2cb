#pragma once
/// @file
/// Blending of regenerative and hydraulic braking (model spec §3.5, paper eq. 9-11). The brake force
/// demand F_brk comes from the controller; this block decides how much the motor takes.

#include <cmath>
#include <cstdint>
#include <type_traits>

#include "pgaccs/energy/battery.h"
#include "pgaccs/plant/gearbox.h"
#include "pgaccs/plant/motor.h"
#include "pgaccs/plant/vehicle.h"

namespace pgaccs {

enum class BrakeStrategy : std::uint8_t {
  RegenFirst,     ///< the paper's: the motor takes all it can, the hydraulic brake the rest
  HydraulicOnly,  ///< the paper's NEDC contrast run: no regen at all
};

struct BrakeParams {
  BrakeStrategy strategy = BrakeStrategy::RegenFirst;
  double torque_per_pressure_NmpMPa = 1500.0;  ///< C_brk, all four wheels (eq. 11)
  double pressure_max_MPa = 12.0;              ///< master-cylinder limit
  /// Regen fades out linearly from full at fade_start to none at fade_end (ABS-free low-speed
  /// stop on the friction brake, as production EVs do).
  double regen_fade_start_mps = 15.0 / 3.6;
  double regen_fade_end_mps = 5.0 / 3.6;
  /// Regen only where it returns net charge (model spec §3.7): below the speed where the motor's losses
  /// exceed the mechanical power braked, the hydraulic brake takes it all.
  bool regen_only_when_net_charge = true;
};

struct BrakeInput {
  double brake_force_N = 0.0;  ///< F_brk >= 0 demanded at the wheels
  double v_mps = 0.0;
  int gear = 1;
  double wheel_radius_m = 0.33;
  double soc = 0.5;
  double accessory_W = 0.0;  ///< drawn meanwhile: regen may feed it beyond the pack's charge limit
};

template <class T>
struct BrakeSplitOf {
  T motor_torque_Nm = T(0.0);     ///< <= 0
  T regen_force_N = T(0.0);       ///< wheel force the motor brakes, >= 0
  T hydraulic_force_N = T(0.0);   ///< >= 0
  T pressure_MPa = T(0.0);        ///< p = T_hb / C_brk
  MaskOf<T> hydraulic_saturated = MaskOf<T>(false);  ///< demand above the pressure limit: not all of it applied
  MaskOf<T> regen_power_limited = MaskOf<T>(false);  ///< the battery's charge limit cut regen
};
using BrakeSplit = BrakeSplitOf<double>;

/// The friction brakes' largest force at the wheels: the master cylinder's pressure limit (eq. 11).
[[nodiscard]] inline double hydraulic_force_max_N(const BrakeParams& p, double wheel_radius_m) noexcept {
  return p.pressure_max_MPa * p.torque_per_pressure_NmpMPa / wheel_radius_m;
}

/// The deceleration the friction brakes alone give the car on a grade (rise over run, < 0
/// downhill): (F_max + M g sin theta) / M_e. Regen and the rolling and air resistance add to it.
[[nodiscard]] inline double friction_brake_decel_mps2(const BrakeParams& p, const VehicleBodyParams& body,
                                                      double grade = 0.0) noexcept {
  const double gravity_N = grade == 0.0 ? 0.0 : body.mass_kg * body.gravity_mps2 * std::sin(std::atan(grade));
  return (hydraulic_force_max_N(p, body.wheel_radius_m) + gravity_N) / body.equivalent_mass_kg();
}

template <class T>
[[nodiscard]] inline T brake_pressure_of(const BrakeParams& p, T force_N, double wheel_radius_m) noexcept {
  return force_N * wheel_radius_m / p.torque_per_pressure_NmpMPa;
}

/// The split over T (double for one car, lanes for many), for a gear given by its overall ratio and
/// efficiency. Where the pack's charge limit cuts regen, `cut(torque, omega, limit_W)` gives the
/// torque that meets it (torque_for_power_Nm's bisection for one car; lanes hand such a step to
/// the car's own Simulator).
template <class T, class Cut>
[[nodiscard]] BrakeSplitOf<T> split_brake_of(const BrakeParams& p, const MotorParams& motor, T overall_ratio,
                                             T efficiency, const BatteryParams& battery, T brake_force_N, T v_mps,
                                             double wheel_radius_m, T soc, double accessory_W, Cut cut) noexcept {
  BrakeSplitOf<T> s;
  const T demand_N = lane_max(T(0.0), brake_force_N);
  if (p.strategy == BrakeStrategy::RegenFirst) {
    const MaskOf<T> regen = demand_N > 0.0;
    const T w = motor_speed_radps(v_mps, overall_ratio, wheel_radius_m);
    // 0 up to the fade's end, 1 from its start, linear between. One car: selects, no branch (2-4 %
    // of the step behind a lead). Lanes: the division only where a lane is inside the fade (a
    // select divides in every lane, on the critical path of every braking step). The same bits.
    auto inside = [&] { return T((v_mps - p.regen_fade_end_mps) / (p.regen_fade_start_mps - p.regen_fade_end_mps)); };
    T fade;
    if constexpr (std::is_same_v<T, double>) {
      fade = lane_select(v_mps <= p.regen_fade_end_mps, 0.0, lane_select(v_mps < p.regen_fade_start_mps, inside(), 1.0));
    } else {
      const MaskOf<T> fading = !(v_mps <= p.regen_fade_end_mps) && v_mps < p.regen_fade_start_mps;
      fade = lane_if(fading, inside, [&] { return lane_select(v_mps <= p.regen_fade_end_mps, T(0.0), T(1.0)); });
    }
    const T torque_cap = fade * torque_limit_of(motor, w);
    const T wanted_Nm = motor_torque_for_wheel_Nm(T(-demand_N * wheel_radius_m), overall_ratio, efficiency);
    T torque = lane_max(wanted_Nm, T(-torque_cap));
    const T charge_limit_W = lane_select(soc >= 1.0, T(0.0), T(battery.charge_power_max_W)) + accessory_W;
    // The regen torque's electrical power, looked up once for both checks below (a torque < 0
    // means a demand, so regen; elsewhere neither check asks for it).
    T regen_W = lane_if(torque < 0.0, [&] { return electrical_power_of(motor, torque, w); }, [] { return T(0.0); });
    const MaskOf<T> cut_here = regen && torque < 0.0 && regen_W < -charge_limit_W;
    if constexpr (std::is_same_v<T, double>) {
      if (cut_here) {
        torque = cut(torque, w, -charge_limit_W);
        regen_W = torque < 0.0 ? electrical_power_of(motor, torque, w) : 0.0;
      }
    }
    s.regen_power_limited = cut_here;
    if (p.regen_only_when_net_charge) torque = lane_select(torque < 0.0 && regen_W >= 0.0, T(0.0), torque);
    s.motor_torque_Nm = lane_select(regen, torque, T(0.0));
    s.regen_force_N = lane_select(regen, T(-wheel_torque_Nm(torque, overall_ratio, efficiency) / wheel_radius_m), T(0.0));
  }
  const T friction_N = lane_max(T(0.0), demand_N - s.regen_force_N);
  const double friction_max_N = hydraulic_force_max_N(p, wheel_radius_m);
  s.hydraulic_saturated = friction_N > friction_max_N;
  s.hydraulic_force_N = lane_min(friction_N, T(friction_max_N));
  s.pressure_MPa = brake_pressure_of(p, s.hydraulic_force_N, wheel_radius_m);
  return s;
}

[[nodiscard]] BrakeSplit split_brake(const BrakeParams& p, const MotorParams& motor,
                                     const GearboxParams& gearbox, const BatteryParams& battery,
                                     const BrakeInput& in) noexcept;

/// Hydraulic pressure that gives this friction force at the wheels.
[[nodiscard]] double brake_pressure_MPa(const BrakeParams& p, double force_N,
                                        double wheel_radius_m) noexcept;

}  // namespace pgaccs

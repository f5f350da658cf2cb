#pragma once
/// @file
/// Gear choice for the 5-speed gearbox the paper kept from CarSim without saying how it shifts
/// (model spec §3.2). Two strategies, both with a minimum dwell so that gears do not hunt.

#include <cstdint>
#include <limits>
#include <type_traits>
#include <vector>

#include "pgaccs/plant/gearbox.h"
#include "pgaccs/plant/motor.h"

namespace pgaccs {

enum class ShiftStrategy : std::uint8_t {
  EfficiencyOptimal,  ///< the gear that needs the least battery power for the demanded force
  SpeedSchedule,      ///< fixed up-shift speeds with a down-shift hysteresis
  Fixed,              ///< one gear throughout (for tests and single-speed studies)
};

struct ShiftParams {
  ShiftStrategy strategy = ShiftStrategy::EfficiencyOptimal;
  /// Up-shift speed out of gear k (k = 1..n-1), ascending.
  std::vector<double> upshift_speeds_mps{20.0 / 3.6, 40.0 / 3.6, 60.0 / 3.6, 80.0 / 3.6};
  double downshift_hysteresis_mps = 5.0 / 3.6;  ///< down-shift this far below the up-shift speed
  double min_dwell_s = 2.0;                     ///< least time in a gear before the next shift
  double decision_period_s = 0.1;               ///< the shift logic decides at 10 Hz, as a TCU does
  int fixed_gear = 5;
  /// No decision on a demand younger than this (a glide's short drive or brake blips must not pick
  /// a gear for the next pulse; a sustained demand, even a light one, is decided on).
  double min_demand_time_s = 0.5;
  /// A gear that cannot deliver the demand while another can is left at once, dwell or not
  /// (a pulse starts in the gear it needs).
  bool shift_when_starved = true;
  /// Efficiency-optimal: leave a gear that can deliver only for one that needs at least this share
  /// less battery power (hysteresis against hunting on small differences).
  double efficiency_hysteresis = 0.05;
};

struct ShiftState {
  int gear = 1;
  double time_in_gear_s = 0.0;
  double time_since_decision_s = 0.0;
  double demand_time_s = 0.0;  ///< how long the demand has had its present sign
  int demand_sign = 0;
};

/// The shift logic's clocks, over T (double for one car, lanes for many): time in gear, since the
/// last decision, and how long the demand has had its present sign (-1, 0, +1).
template <class T>
struct ShiftClocksOf {
  T time_in_gear_s;
  T time_since_decision_s;
  T demand_time_s;
  T demand_sign;
};
/// Moves the clocks on by one step of demand `wheel_force_N`; true where a decision is due (the
/// decision period has passed; an overspeed forces one at any time, which the caller checks).
template <class T>
[[nodiscard]] inline MaskOf<T> advance_shift_clocks(const ShiftParams& p, T wheel_force_N, double dt_s,
                                                    ShiftClocksOf<T>& c) noexcept {
  c.time_in_gear_s += dt_s;
  c.time_since_decision_s += dt_s;
  const T sign = lane_select(wheel_force_N > 0.0, T(1.0), lane_select(wheel_force_N < 0.0, T(-1.0), T(0.0)));
  c.demand_time_s = lane_select(sign != 0.0 && sign == c.demand_sign, c.demand_time_s + dt_s, T(0.0));
  c.demand_sign = sign;
  return !(c.time_since_decision_s < p.decision_period_s - 1e-12);
}

struct ShiftInput {
  double v_mps = 0.0;
  double wheel_force_N = 0.0;  ///< demanded motor force at the wheels (< 0 regen), 0 if none
  double wheel_radius_m = 0.33;
};

// ---- The decision over T: double for one car, lanes for many (pgaccs/lanes.h). Gears are whole
// numbers held in T. ----

/// The lowest gear that does not overspeed the motor (the top gear if all do).
template <class T>
[[nodiscard]] T lowest_safe_gear_of(const GearboxParams& g, const MotorParams& m, T v_mps, double wheel_radius_m) noexcept {
  T gear(1.0);
  MaskOf<T> searching(true);
  for (int k = 1; k < g.gear_count(); ++k) {
    searching = searching && motor_speed_radps(v_mps, T(overall_ratio(g, k)), wheel_radius_m) > m.speed_max_radps;
    gear = lane_select(searching, T(static_cast<double>(k + 1)), gear);
  }
  return gear;
}

/// Least battery power among the gears that deliver the demanded wheel force; when none can,
/// the gear that delivers the most of it.
template <class T>
[[nodiscard]] T efficient_gear_of(const GearboxParams& g, const MotorParams& m, T v_mps, T wheel_force_N,
                                  double wheel_radius_m, T current, double hysteresis) noexcept {
  const T wheel_torque = wheel_force_N * wheel_radius_m;
  T best(0.0), strongest = current;
  T best_power(std::numeric_limits<double>::infinity()), current_power(std::numeric_limits<double>::infinity());
  T strongest_force(-1.0);
  MaskOf<T> strongest_at_limit(true);
  for (int k = 1; k <= g.gear_count(); ++k) {
    const T gear(static_cast<double>(k));
    const T ratio(overall_ratio(g, k)), eta(g.efficiencies[static_cast<std::size_t>(k - 1)]);
    const T w = motor_speed_radps(v_mps, ratio, wheel_radius_m);
    const MaskOf<T> fits = !(w > m.speed_max_radps);  // a gear that overspeeds is not looked at
    if (!LaneOps<T>::any(fits)) continue;
    const T limit = torque_limit_of(m, w);
    const T torque = motor_torque_for_wheel_Nm(wheel_torque, ratio, eta);
    const MaskOf<T> delivers = fits && lane_abs(torque) <= limit;
    const T power = electrical_power_of(m, torque, w);
    current_power = lane_select(delivers && gear == current, power, current_power);
    // Ties (equal power to round-off) keep the current gear.
    const MaskOf<T> better =
        delivers && (power < best_power - 1e-9 || (lane_abs(T(power - best_power)) <= 1e-9 && gear == current));
    best_power = lane_select(better, power, best_power);
    best = lane_select(better, gear, best);
    const T deliverable = lane_abs(wheel_torque_Nm(LaneOps<T>::copysign(limit, torque), ratio, eta)) / wheel_radius_m;
    // At full demand the car is accelerating: a gear at the rev limit would lose its torque within
    // the dwell (torque on, off, on as the motor crosses its maximum speed), so it is not the strongest.
    constexpr double kRevHeadroom = 0.98;
    const MaskOf<T> at_limit = w > kRevHeadroom * m.speed_max_radps;
    const MaskOf<T> stronger = fits && ((strongest_at_limit && !at_limit) ||
                                        (at_limit == strongest_at_limit && deliverable > strongest_force));
    strongest_at_limit = (stronger && at_limit) || (!stronger && strongest_at_limit);
    strongest_force = lane_select(stronger, deliverable, strongest_force);
    strongest = lane_select(stronger, gear, strongest);
  }
  // Keep a gear that delivers unless another saves a worthwhile share of the power (no hunting on
  // small differences, which would make the choice depend on the exact moment of a decision).
  const MaskOf<T> keep = LaneOps<T>::isfinite(current_power) && best != current &&
                         current_power - best_power <= hysteresis * lane_max(lane_abs(current_power), T(1.0));
  // No demand: no reason to shift.
  return lane_select(wheel_force_N == 0.0, current,
                     lane_select(best == 0.0, strongest, lane_select(keep, current, best)));
}

/// Up-shift speeds with a down-shift hysteresis (one car: the lanes do not take this strategy).
[[nodiscard]] int scheduled_gear(const ShiftParams& p, int gear_count, double v_mps, int current) noexcept;

/// Gear this strategy wants now, ignoring dwell.
template <class T>
[[nodiscard]] T preferred_gear_of(const ShiftParams& p, const GearboxParams& gearbox, const MotorParams& motor, T v_mps,
                                  T wheel_force_N, double wheel_radius_m, T current) noexcept {
  T gear = current;
  switch (p.strategy) {
    case ShiftStrategy::Fixed: gear = T(static_cast<double>(p.fixed_gear)); break;
    case ShiftStrategy::SpeedSchedule:
      if constexpr (std::is_same_v<T, double>) {
        gear = scheduled_gear(p, gearbox.gear_count(), v_mps, static_cast<int>(current));
      }
      break;
    case ShiftStrategy::EfficiencyOptimal:
      gear = efficient_gear_of(gearbox, motor, v_mps, wheel_force_N, wheel_radius_m, current, p.efficiency_hysteresis);
      break;
  }
  return lane_max(gear, lowest_safe_gear_of(gearbox, motor, v_mps, wheel_radius_m));
}

/// step_shift's decision once its clocks have moved on: at a due decision, or at once where the
/// present gear overspeeds, shift to the preferred gear when the dwell has passed and the demand
/// is not a blip, or at once where the present gear cannot deliver what another can. `ratio` and
/// `efficiency` are the present gear's. Returns where the gear changed (gear and clocks updated).
template <class T>
[[nodiscard]] MaskOf<T> decide_shift_of(const ShiftParams& p, const GearboxParams& gearbox, const MotorParams& motor,
                                        T v_mps, T wheel_force_N, double wheel_radius_m, MaskOf<T> due, T ratio,
                                        T efficiency, T& gear, ShiftClocksOf<T>& c) noexcept {
  const T w = motor_speed_radps(v_mps, ratio, wheel_radius_m);
  const MaskOf<T> forced = w > motor.speed_max_radps;
  const MaskOf<T> deciding = forced || due;
  if (!LaneOps<T>::any(deciding)) return MaskOf<T>(false);  // between decisions
  c.time_since_decision_s = lane_select(deciding, T(0.0), c.time_since_decision_s);
  const T deliverable_N = lane_abs(wheel_torque_Nm(torque_limit_of(motor, w), ratio, efficiency)) / wheel_radius_m;
  const MaskOf<T> starved = MaskOf<T>(p.shift_when_starved) && lane_abs(wheel_force_N) > deliverable_N;
  const MaskOf<T> settled =
      !(c.demand_time_s < p.min_demand_time_s - 1e-12) && !(c.time_in_gear_s < p.min_dwell_s);  // no blip, dwelt
  const MaskOf<T> decides = forced || (due && (starved || settled));
  if (!LaneOps<T>::any(decides)) return MaskOf<T>(false);
  const T want = preferred_gear_of(p, gearbox, motor, v_mps, wheel_force_N, wheel_radius_m, gear);
  const MaskOf<T> change = decides && want != gear;
  gear = lane_select(change, want, gear);
  c.time_in_gear_s = lane_select(change, T(0.0), c.time_in_gear_s);
  return change;
}

/// Gear this strategy wants now, ignoring dwell.
[[nodiscard]] int preferred_gear(const ShiftParams& p, const GearboxParams& gearbox,
                                 const MotorParams& motor, const ShiftInput& in,
                                 int current_gear) noexcept;

/// Advances the shift state by dt. At each decision (10 Hz) it shifts to the preferred gear when
/// the dwell has passed and the demand is not negligible; at once, dwell or not, when the current
/// gear would overspeed the motor or cannot deliver a demand that another gear can. A single-speed
/// reduction never shifts. Shifts are instantaneous (no torque gap).
void step_shift(const ShiftParams& p, const GearboxParams& gearbox, const MotorParams& motor,
                const ShiftInput& in, double dt_s, ShiftState& x) noexcept;

}  // namespace pgaccs

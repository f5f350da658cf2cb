#include "pgaccs/plant/shift_strategy.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pgaccs {
namespace {

bool overspeeds(const GearboxParams& g, const MotorParams& m, int gear, const ShiftInput& in) {
  return motor_speed_radps(g, gear, in.v_mps, in.wheel_radius_m) > m.speed_max_radps;
}

int lowest_safe_gear(const GearboxParams& g, const MotorParams& m, const ShiftInput& in) {
  int gear = 1;
  while (gear < g.gear_count() && overspeeds(g, m, gear, in)) ++gear;
  return gear;
}

int scheduled_gear(const ShiftParams& p, int gear_count, double v_mps, int current) {
  int gear = current;
  while (gear < gear_count && v_mps > p.upshift_speeds_mps[gear - 1]) ++gear;
  while (gear > 1 && v_mps < p.upshift_speeds_mps[gear - 2] - p.downshift_hysteresis_mps) --gear;
  return gear;
}

// Least battery power among the gears that deliver the demanded wheel force; when none can,
// the gear that delivers the most of it.
int efficient_gear(const GearboxParams& g, const MotorParams& m, const ShiftInput& in,
                   int current, double hysteresis) {
  if (in.wheel_force_N == 0.0) return current;  // no demand: no reason to shift
  const double wheel_torque = in.wheel_force_N * in.wheel_radius_m;
  int best = 0, strongest = current;
  double best_power = std::numeric_limits<double>::infinity();
  double strongest_force = -1.0;
  bool strongest_at_limit = true;
  double current_power = std::numeric_limits<double>::infinity();
  for (int gear = 1; gear <= g.gear_count(); ++gear) {
    if (overspeeds(g, m, gear, in)) continue;
    const double w = motor_speed_radps(g, gear, in.v_mps, in.wheel_radius_m);
    const double limit = torque_limit_Nm(m, w);
    const double torque = motor_torque_for_wheel_Nm(g, gear, wheel_torque);
    if (std::abs(torque) <= limit) {
      const double power = electrical_power_W(m, torque, w);
      if (gear == current) current_power = power;
      // Ties (equal power to round-off) keep the current gear.
      if (power < best_power - 1e-9 || (std::abs(power - best_power) <= 1e-9 && gear == current)) {
        best_power = power;
        best = gear;
      }
    }
    const double deliverable =
        std::abs(wheel_torque_Nm(g, gear, std::copysign(limit, torque))) / in.wheel_radius_m;
    // At full demand the car is accelerating: a gear at the rev limit would lose its torque within
    // the dwell (torque on, off, on as the motor crosses its maximum speed), so it is not the strongest.
    constexpr double kRevHeadroom = 0.98;
    const bool at_limit = w > kRevHeadroom * m.speed_max_radps;
    if ((strongest_at_limit && !at_limit) || (at_limit == strongest_at_limit && deliverable > strongest_force)) {
      strongest_at_limit = at_limit;
      strongest_force = deliverable;
      strongest = gear;
    }
  }
  if (best == 0) return strongest;
  // Keep a gear that delivers unless another saves a worthwhile share of the power (no hunting on
  // small differences, which would make the choice depend on the exact moment of a decision).
  if (std::isfinite(current_power) && best != current &&
      current_power - best_power <= hysteresis * std::max(std::abs(current_power), 1.0)) {
    return current;
  }
  return best;
}

}  // namespace

int preferred_gear(const ShiftParams& p, const GearboxParams& gearbox, const MotorParams& motor,
                   const ShiftInput& in, int current_gear) noexcept {
  int gear = current_gear;
  switch (p.strategy) {
    case ShiftStrategy::Fixed: gear = p.fixed_gear; break;
    case ShiftStrategy::SpeedSchedule:
      gear = scheduled_gear(p, gearbox.gear_count(), in.v_mps, current_gear);
      break;
    case ShiftStrategy::EfficiencyOptimal:
      gear = efficient_gear(gearbox, motor, in, current_gear, p.efficiency_hysteresis);
      break;
  }
  return std::max(gear, lowest_safe_gear(gearbox, motor, in));
}

void step_shift(const ShiftParams& p, const GearboxParams& gearbox, const MotorParams& motor,
                const ShiftInput& in, double dt_s, ShiftState& x) noexcept {
  if (gearbox.gear_count() == 1) return;  // a single-speed reduction: nothing to decide
  x.time_in_gear_s += dt_s;
  x.time_since_decision_s += dt_s;
  const int sign = (in.wheel_force_N > 0.0) - (in.wheel_force_N < 0.0);
  x.demand_time_s = sign != 0 && sign == x.demand_sign ? x.demand_time_s + dt_s : 0.0;
  x.demand_sign = sign;
  const bool forced = overspeeds(gearbox, motor, x.gear, in);
  if (!forced && x.time_since_decision_s < p.decision_period_s - 1e-12) return;  // between decisions
  x.time_since_decision_s = 0.0;
  if (!forced) {
    const double w = motor_speed_radps(gearbox, x.gear, in.v_mps, in.wheel_radius_m);
    const double limit_Nm = torque_limit_Nm(motor, w);
    const double deliverable_N = std::abs(wheel_torque_Nm(gearbox, x.gear, limit_Nm)) / in.wheel_radius_m;
    const double demand_N = std::abs(in.wheel_force_N);
    const bool starved = p.shift_when_starved && demand_N > deliverable_N;
    if (!starved && x.demand_time_s < p.min_demand_time_s - 1e-12) return;  // a blip, or no demand
    if (!starved && x.time_in_gear_s < p.min_dwell_s) return;                // dwelling
  }
  const int want = preferred_gear(p, gearbox, motor, in, x.gear);
  if (want != x.gear) {
    x.gear = want;
    x.time_in_gear_s = 0.0;
  }
}

}  // namespace pgaccs

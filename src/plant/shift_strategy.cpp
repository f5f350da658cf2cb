#include "pgaccs/plant/shift_strategy.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pgaccs {
int scheduled_gear(const ShiftParams& p, int gear_count, double v_mps, int current) noexcept {
  int gear = current;
  while (gear < gear_count && v_mps > p.upshift_speeds_mps[gear - 1]) ++gear;
  while (gear > 1 && v_mps < p.upshift_speeds_mps[gear - 2] - p.downshift_hysteresis_mps) --gear;
  return gear;
}

int preferred_gear(const ShiftParams& p, const GearboxParams& gearbox, const MotorParams& motor,
                   const ShiftInput& in, int current_gear) noexcept {
  return static_cast<int>(preferred_gear_of<double>(p, gearbox, motor, in.v_mps, in.wheel_force_N, in.wheel_radius_m,
                                                    static_cast<double>(current_gear)));
}

void step_shift(const ShiftParams& p, const GearboxParams& gearbox, const MotorParams& motor,
                const ShiftInput& in, double dt_s, ShiftState& x) noexcept {
  if (gearbox.gear_count() == 1) return;  // a single-speed reduction: nothing to decide
  ShiftClocksOf<double> c{x.time_in_gear_s, x.time_since_decision_s, x.demand_time_s,
                          static_cast<double>(x.demand_sign)};
  const bool due = advance_shift_clocks(p, in.wheel_force_N, dt_s, c);
  x.time_in_gear_s = c.time_in_gear_s;
  x.time_since_decision_s = c.time_since_decision_s;
  x.demand_time_s = c.demand_time_s;
  x.demand_sign = static_cast<int>(c.demand_sign);
  double gear = x.gear;
  (void)decide_shift_of<double>(p, gearbox, motor, in.v_mps, in.wheel_force_N, in.wheel_radius_m, due,
                                overall_ratio(gearbox, x.gear), gearbox.efficiencies[x.gear - 1], gear, c);
  x.gear = static_cast<int>(gear);
  x.time_in_gear_s = c.time_in_gear_s;
  x.time_since_decision_s = c.time_since_decision_s;
}

}  // namespace pgaccs

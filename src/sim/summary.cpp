#include "pgaccs/sim/summary.h"

#include <algorithm>
#include <cmath>

namespace pgaccs {

const char* to_string(StopReason r) noexcept {
  switch (r) {
    case StopReason::Time: return "time";
    case StopReason::Distance: return "distance";
    case StopReason::CycleEnd: return "cycle_end";
    case StopReason::Collision: return "collision";
    case StopReason::StepLimit: return "step_limit";
  }
  return "?";
}

double Summary::energy_balance_residual() const noexcept {
  // Relative to the largest energy the books hold: the pack's where it drives the car, the kinetic
  // energy or the brakes' heat where it does not (coasting down on an empty pack, a descent). By
  // the pack's alone, such a run's round-off on hundreds of MJ was read against 1 J.
  const EnergyLedger& e = energy;
  const double scale = std::max({std::abs(e.battery_chemical_J), e.battery_out_J, e.battery_in_J, e.battery_loss_J,
                                 std::abs(e.motor_loss_J), std::abs(e.shaft_work_J), std::abs(e.gear_loss_J),
                                 std::abs(e.wheel_work_J), std::abs(e.roll_J), std::abs(e.aero_J), std::abs(e.grade_J),
                                 e.hydraulic_J, e.accessory_J, e.impact_J, e.kinetic_start_J, e.kinetic_end_J, 1.0});
  return (e.battery_chemical_J - e.sinks_J()) / scale;
}

}  // namespace pgaccs

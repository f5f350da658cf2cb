#include "pgaccs/ctrl/driver_override.h"

#include <algorithm>

namespace pgaccs {

DriverOverrideOutput apply_driver_override(const DriverOverrideParams& p, double t_s, double system_accel_mps2,
                                           double coast_accel_mps2, DriverOverrideState& s) noexcept {
  DriverOverrideOutput out{system_accel_mps2, false};
  const auto& pedal = p.accelerator_mps2;
  while (s.pedal + 1 < pedal.size() && pedal[s.pedal + 1][0] <= t_s) ++s.pedal;
  if (!pedal.empty() && pedal[s.pedal][0] <= t_s) {
    const double demand = pedal[s.pedal][1];
    if (demand > 0.0 && demand > system_accel_mps2) out = {demand, true};
  }
  const auto& inhibit = p.throttle_inhibit_s;
  while (s.inhibit < inhibit.size() && inhibit[s.inhibit][1] <= t_s) ++s.inhibit;
  if (s.inhibit < inhibit.size() && inhibit[s.inhibit][0] <= t_s) {
    out.accel_cmd_mps2 = std::min(out.accel_cmd_mps2, coast_accel_mps2);  // no torque: coast, or brake
    out.pedal_overrides = false;
  }
  return out;
}

}  // namespace pgaccs

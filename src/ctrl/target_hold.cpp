#include "pgaccs/ctrl/target_hold.h"

#include <algorithm>

namespace pgaccs {

RadarTarget held_target(const TargetHoldParams& p, const RadarTarget& measured, bool lead_left_lane,
                        double ego_speed_mps, double dt_s, TargetHoldState& s) noexcept {
  if (measured.detected) {
    s.last = measured;
    s.lost_for_s = 0.0;
    s.holding = true;
    return measured;
  }
  if (!s.holding || lead_left_lane || p.hold_time_s <= 0.0) {
    s.holding = false;
    return measured;
  }
  s.lost_for_s += dt_s;
  if (s.lost_for_s > p.hold_time_s + 1e-12) {
    s.holding = false;
    return measured;
  }
  // Predicted forward over the step: its last deceleration until it stops, never an acceleration.
  RadarTarget& t = s.last;
  const double a = std::min(0.0, t.lead_accel_mps2);
  const double v1 = std::max(0.0, t.lead_speed_mps + a * dt_s);
  const double lead_moved_m = 0.5 * (t.lead_speed_mps + v1) * dt_s;
  t.lead_x_m += lead_moved_m;
  t.gap_m += lead_moved_m - ego_speed_mps * dt_s;
  t.lead_speed_mps = v1;
  t.lead_accel_mps2 = v1 > 0.0 ? a : 0.0;
  t.range_rate_mps = v1 - ego_speed_mps;
  return t;
}

}  // namespace pgaccs

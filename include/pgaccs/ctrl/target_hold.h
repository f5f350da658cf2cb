#pragma once
/// @file
/// Target hold: what the ACC does when its lead disappears from the sensor without having left the
/// lane (a dropout, an occlusion, the edge of the range). Production ACCs keep a lost target
/// "coasting" in their tracker for a while rather than accelerate towards a car they can no longer
/// see (radar trackers predict each track forward between measurements and drop it only after
/// several missed ones; ISO 15622 asks the system not to accelerate towards a target it lost
/// unless the driver resumes). Here the last target is predicted forward: the lead keeps its last
/// deceleration until it stops (an accelerating lead is taken as holding its speed, the cautious
/// side), the gap changes by the predicted lead speed minus the ego's own, for at most
/// `hold_time_s`; then, or as soon as the sensor sees a target again, the measurement rules. A lead
/// that left the lane (a cut-out) is not held: the car ahead of it, or a free road, is the truth.

#include "pgaccs/sense/radar.h"

namespace pgaccs {

struct TargetHoldParams {
  double hold_time_s = 2.0;  ///< how long a lost lead is predicted forward (0: off)
};

struct TargetHoldState {
  RadarTarget last;          ///< the last target seen, predicted forward while held
  double lost_for_s = 0.0;   ///< time since it was last seen
  bool holding = false;
};

/// The target the controller uses this step. `lead_left_lane`: the last target's vehicle is no
/// longer in the ego lane (a cut-out), so it is not held.
[[nodiscard]] RadarTarget held_target(const TargetHoldParams& p, const RadarTarget& measured, bool lead_left_lane,
                                      double ego_speed_mps, double dt_s, TargetHoldState& s) noexcept;

}  // namespace pgaccs

#include "pgaccs/experiments/braking_search.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pgaccs {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kBisections = 40;

}  // namespace

LeadPath::LeadPath(const OtherVehicle& o, double t0_s, double rear_x_m, std::vector<Point>& room)
    : speed_(o.speed),
      odometer_(o.speed, t0_s), t0_s_(t0_s), rear_x_m_(rear_x_m), exit_time_s_(o.exit_time_s), points_(room) {
  points_.clear();
}

void LeadPath::extend() {
  const double t = (points_.empty() ? t0_s_ : points_.back().t_s) + kBrakingSearchDt_s;
  points_.push_back({t, rear_x_m_ + odometer_.distance_m(t)});
}

TrialForesight foresee_trial(std::size_t k, double t_s, double x_m, double v_mps, double dv_mps, double horizon_s,
                             LeadPath& lead) {
  constexpr double dt = kBrakingSearchDt_s;
  // Round-off of the trial's own sums after i more steps, bounded with room to spare (each
  // rounding is at most 2^-53 of its result): its speeds lose at most i of v's, each of its
  // position's sums one of x's (and the lost speed over the steps is in it too).
  const auto speed_error = [&](double i) { return 1e-12 + 1e-15 * i * v_mps; };
  const auto position_error = [&](double i) {
    return 1e-9 + 1e-15 * i * (std::abs(x_m) + i * dt * v_mps) + 1e-15 * v_mps * dt * i * i;
  };
  const auto ego_x = [&](double i) { return x_m + dt * (i * v_mps - 0.5 * dv_mps * i * i); };
  const double end_s = std::min(horizon_s, lead.exit_time_s());
  // At most this much can the gap close in a step: the ego's advance (it never speeds up) and the
  // round-off of the two positions' sums; the lead never backs up.
  const double rear0 = lead.at(k).rear_x_m;
  const double closing_max = v_mps * dt * (1.0 + 1e-9) + 1e-15 * (1e4 + 4.0 * (std::abs(x_m) + std::abs(rear0)));
  // Leaps stay where the trial's speed is surely above zero (so that its steps are the closed
  // form's) or go past where it is surely zero (at rest: the trial has ended). Between the two the
  // steps are taken one at a time.
  const double max_speed_error = speed_error(kBrakingSearchHorizon_s / dt + 2.0);
  const double moving_until = dv_mps > 0.0 ? (v_mps - max_speed_error) / dv_mps - 1.0 : kInf;
  const double at_rest_from = dv_mps > 0.0 ? (v_mps + max_speed_error) / dv_mps + 1.0 : kInf;
  // Where the leaps land, the lead's rear is bounded from below without the path's own points
  // (made one step after another): from its speed profile at the grid's ideal time t0 + K dt, less
  // how far the summed times can have drifted from it (one rounding of t a step), and less the
  // round-off of the profile's sums. The lead never backs up.
  const double t0 = lead.t0_s();
  SpeedProfile::Odometer far(lead.speed(), t0);
  const auto time_drift = [&](double steps) { return 2.3e-16 * steps * (std::abs(t0) + steps * dt + 1.0); };
  double gap_low = rear0 - x_m;  // the least the gap can be at step k + i (exact at i = 0)
  bool on_path = true;           // t_before is the path's own (exact) time
  double t_before = t_s;         // the time at the start of step k + i + 1
  for (std::size_t i = 0;;) {
    const auto n = static_cast<double>(i);
    // Far from the lead the next steps cannot reach it: leap over them.
    double leap = std::floor(std::min(gap_low / closing_max, 1e6));
    if (n + leap >= at_rest_from) return {1, 0};  // at rest before it could reach the lead
    leap = std::min(leap, std::floor(moving_until) - n);
    if (leap >= 2.0) {
      i += static_cast<std::size_t>(leap);
      const auto m = static_cast<double>(i);
      const auto steps = static_cast<double>(k + i);
      const double t_low = t0 + steps * dt - time_drift(steps);
      if (t_low >= end_s) return {1, 0};  // the horizon or the lead's exit comes first
      const double moved = far.distance_m(t_low);
      const double rear_low = lead.start_rear_x_m() + moved - (1e-9 + 1e-12 * (std::abs(lead.start_rear_x_m()) + moved));
      gap_low = rear_low - ego_x(m) - position_error(m);
      on_path = false;
      continue;
    }
    // Close to the lead: step k + i + 1, as the trial makes it (from the path's own points).
    if (!on_path) {
      t_before = lead.at(k + i).t_s;
      on_path = true;
    }
    const double n1 = n + 1.0;
    if (!(t_before < horizon_s)) return {1, 0};  // the trial's horizon, with no contact
    const double v_before = v_mps - n * dv_mps;
    if (std::abs(v_before) <= speed_error(n1)) return {0, k + i};  // at rest, or not quite?
    const double v_after = v_before - dv_mps;
    if (std::abs(v_after) <= speed_error(n1)) return {0, k + i + 1};
    // At rest inside the step: its trapezoid ends at zero speed.
    const double x = v_after > 0.0 ? ego_x(n1) : ego_x(n) + 0.5 * v_before * dt;
    const LeadPath::Point& p = lead.at(k + i + 1);
    if (p.t_s >= lead.exit_time_s()) return {1, 0};
    const double gap = p.rear_x_m - x, error = position_error(n1);
    if (gap <= -error) return {-1, 0};
    if (gap < error) return {0, k + i + 1};
    if (v_after < 0.0) return {1, 0};  // at rest short of the lead
    gap_low = gap - error;
    t_before = p.t_s;
    ++i;
  }
}

double least_avoiding_decel_mps2(double jerk, double ego_x, double ego_v, double ego_a, LeadPath& lead, double delay_s) {
  const NoSpeedLimit unlimited;
  if (avoids_contact(0.0, jerk, ego_x, ego_v, ego_a, lead, unlimited, delay_s)) return 0.0;
  if (!avoids_contact(kBrakingSearchMax_mps2, jerk, ego_x, ego_v, ego_a, lead, unlimited, delay_s)) return kInf;
  double lo = 0.0, hi = kBrakingSearchMax_mps2;
  for (int k = 0; k < kBisections; ++k) {
    const double mid = 0.5 * (lo + hi);
    (avoids_contact(mid, jerk, ego_x, ego_v, ego_a, lead, unlimited, delay_s) ? hi : lo) = mid;
  }
  return hi;
}

}  // namespace pgaccs

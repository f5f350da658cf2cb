#pragma once
/// @file
/// The kinematics behind the maneuver suite's threat classification (docs/safety.md): from one
/// moment, does the ego, braking at a constant deceleration reached at a jerk limit, stop short
/// of a vehicle ahead that moves as scripted? And what is the least such deceleration? Stepped at
/// 2 ms (a trapezoid a step on the ego's speed), so that a run of the suite and its random
/// population classify every scenario the same way, bit for bit, on any machine.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <type_traits>
#include <vector>

#include "pgaccs/scenario/traffic.h"

namespace pgaccs {

inline constexpr double kBrakingSearchDt_s = 0.002;       ///< the search's time step
inline constexpr double kBrakingSearchHorizon_s = 120.0;  ///< a trial ends here (no contact)
inline constexpr double kBrakingSearchMax_mps2 = 30.0;    ///< the bisection's upper end

/// Vehicle `o` from t0 (its rear at `rear_x_m` then) on the search's time grid: step k's time
/// (t0 plus k steps, summed as a trial sums them) and where its rear is then. Neither depends on
/// the braking tried, so every trial from one moment reads them here, made once, instead of
/// integrating the vehicle's path from t0 again at each of its steps.
class LeadPath {
 public:
  struct Point {
    double t_s, rear_x_m;
  };
  /// `room`: a buffer kept from one path to the next (no fresh pages to fault in each time).
  LeadPath(const OtherVehicle& o, double t0_s, double rear_x_m, std::vector<Point>& room);
  [[nodiscard]] double t0_s() const noexcept { return t0_s_; }
  [[nodiscard]] double exit_time_s() const noexcept { return exit_time_s_; }
  [[nodiscard]] double start_rear_x_m() const noexcept { return rear_x_m_; }  ///< at t0
  [[nodiscard]] const SpeedProfile& speed() const noexcept { return speed_; }  ///< the vehicle's script
  /// Step k >= 1.
  const Point& at(std::size_t k) {
    while (points_.size() < k) extend();
    return points_[k - 1];
  }

 private:
  void extend();
  const SpeedProfile& speed_;
  SpeedProfile::Odometer odometer_;
  double t0_s_, rear_x_m_, exit_time_s_;
  std::vector<Point>& points_;
};

/// What the rest of a trial shows from step k (time t_s; the ego at x_m, v_mps) when the ego
/// brakes by `dv_mps` a step for good (its ramp done; dv = fl(decel dt)): there its speeds and
/// positions are closed forms (v_k - i dv; x_k + dt (i v_k - dv i^2 / 2), the trapezoids' sum).
/// Where the gap is wider than the ego can close before the next look, it leaps ahead (the lead's
/// rear bounded from below by its profile); near the lead it takes the steps one at a time, from
/// the path's own points. The trial's own sums differ from the closed forms by round-off only,
/// bounded here. `avoids`: +1 (no contact: the ego stops, the lead leaves or the horizon comes
/// first), -1 (contact), or 0 when a step is within the bound of contact or of rest; then
/// `until_step` is that step, to which the trial steps on as before (and looks ahead from there).
struct TrialForesight {
  int avoids = 0;
  std::size_t until_step = 0;
};
[[nodiscard]] TrialForesight foresee_trial(std::size_t k, double t_s, double x_m, double v_mps, double dv_mps,
                                           double horizon_s, LeadPath& lead);

/// The speed limit of a trial that has none: its deceleration holds once reached.
struct NoSpeedLimit {
  [[nodiscard]] constexpr double operator()(double /*v_mps*/) const noexcept { return std::numeric_limits<double>::infinity(); }
};

/// Does braking at `decel_mps2` (reached at `jerk_mps3`, never beyond `limit(v)`) from
/// (ego_x_m, ego_v_mps) at the path's start keep the ego behind the lead (in lane until its exit)?
/// For the first `delay_s` (the sensor's latency) the ego holds its acceleration `ego_accel_mps2`:
/// it cannot answer what it has not yet been told; then its braking grows at the jerk limit from
/// there (an ego still speeding up must first stop doing so). An ego already braking is given no
/// credit for it (it may have been easing off): it holds its speed.
template <typename Limit>
[[nodiscard]] bool avoids_contact(double decel_mps2, double jerk_mps3, double ego_x_m, double ego_v_mps, double ego_accel_mps2,
                                  LeadPath& lead, Limit limit, double delay_s) {
  constexpr double dt = kBrakingSearchDt_s;
  const double t0 = lead.t0_s();
  const double held = ego_accel_mps2 > 0.0 ? -ego_accel_mps2 : 0.0;  // the deceleration through the delay
  double x = ego_x_m, v = ego_v_mps, t = t0, a = held;
  std::size_t look_again = 0;  // the step from which to look ahead again
  for (std::size_t k = 1; v > 0.0 && t < t0 + kBrakingSearchHorizon_s; ++k) {
    a = t < t0 + delay_s ? held : std::min({decel_mps2, limit(v), a + jerk_mps3 * dt});
    const double v1 = std::max(0.0, v - a * dt);
    x += 0.5 * (v + v1) * dt;
    v = v1;
    const LeadPath::Point& p = lead.at(k);
    t = p.t_s;
    if (t >= lead.exit_time_s()) return true;  // it has left the lane
    if (x >= p.rear_x_m) return false;
    if constexpr (std::is_same_v<Limit, NoSpeedLimit>) {
      if (a == decel_mps2 && k >= look_again) {  // the ramp is done: decel holds from here
        const TrialForesight f = foresee_trial(k, t, x, v, a * dt, t0 + kBrakingSearchHorizon_s, lead);
        if (f.avoids != 0) return f.avoids > 0;
        look_again = f.until_step;
      }
    }
  }
  return true;
}

/// The least constant deceleration (m/s^2, reached at `jerk_mps3` from `ego_accel_mps2` held
/// through `delay_s`, as avoids_contact) that keeps the ego behind the lead: bisected to
/// 30 / 2^40 m/s^2 between 0 and kBrakingSearchMax_mps2; 0 when none is needed, +infinity when
/// kBrakingSearchMax_mps2 does not do.
[[nodiscard]] double least_avoiding_decel_mps2(double jerk_mps3, double ego_x_m, double ego_v_mps, double ego_accel_mps2,
                                               LeadPath& lead, double delay_s);

}  // namespace pgaccs

#include "pgaccs/plant/vehicle.h"

#include <algorithm>
#include <cmath>

namespace pgaccs {

VehicleBodyStep step_body(const VehicleBodyParams& p, double wheel_force_N,
                          double hydraulic_force_N, double grade, double dt_s,
                          VehicleBodyState& x) noexcept {
  return step_body(p, road_load(p, x.v_mps, grade), wheel_force_N, hydraulic_force_N, dt_s, x);
}

VehicleBodyStep step_body(const VehicleBodyParams& p, const RoadLoad& load, double wheel_force_N,
                          double hydraulic_force_N, double dt_s, VehicleBodyState& x) noexcept {
  const double me = p.equivalent_mass_kg();
  VehicleBodyStep s;
  s.roll_N = load.roll_N;
  s.aero_N = load.aero_N;
  s.grade_N = load.grade_N;
  s.hydraulic_N = hydraulic_force_N;
  s.wheel_N = wheel_force_N;

  const double net_N = wheel_force_N - load.total_N() - hydraulic_force_N;
  const double v0 = x.v_mps;
  double v1 = speed_after_step_mps(p, v0, load, wheel_force_N, hydraulic_force_N, dt_s);
  // Below this the step ends at rest: round-off must not leave 1e-16 m/s that keeps the car
  // "moving" (model spec §3.7).
  constexpr double kRestSpeed_mps = 1e-9;
  if (v1 <= kRestSpeed_mps) {
    // Net force that brings the car exactly to rest at the end of the step.
    const double needed_N = -me * v0 / dt_s;
    double surplus_N = needed_N - net_N;  // opposing force that is not needed, >= 0
    auto give_up = [&surplus_N](double& force_N) {
      if (force_N <= 0.0) return;
      const double cut = std::min(force_N, surplus_N);
      force_N -= cut;
      surplus_N -= cut;
    };
    give_up(s.hydraulic_N);
    // Regen braking (a negative wheel force) backs off next.
    double regen_N = std::max(0.0, -s.wheel_N);
    give_up(regen_N);
    if (s.wheel_N < 0.0) s.wheel_N = -regen_N;
    give_up(s.roll_N);
    give_up(s.aero_N);
    give_up(s.grade_N);
    // Any surplus left is a backward pull (a grade or regen) that the parking brake holds at
    // rest: it acts over no travel and so does no work.
    v1 = 0.0;
    s.stopped = true;
  }
  const BodyMotionOf<double> m = body_motion(v0, v1, dt_s);
  s.accel_mps2 = m.accel_mps2;
  s.distance_m = m.distance_m;
  x.x_m += s.distance_m;
  x.v_mps = v1;
  return s;
}

}  // namespace pgaccs

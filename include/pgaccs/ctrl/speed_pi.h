#pragma once
/// @file
/// Speed controller (paper eq. 13-15, with eq. 15 read as K_p (1 + 1/(T_i s))): a_des =
/// a_ff + K_p (e + (1/T_i) integral e dt), e = v_ref - v, clamped to [decel_max, accel_max] with
/// conditional-integration anti-windup. a_ff is the reference slope (model spec §3.7).

#include "pgaccs/lanes.h"

namespace pgaccs {

struct SpeedPiParams {
  double kp_per_s = 1.0;         ///< K_p
  double ti_s = 20.0;            ///< T_i
  double accel_max_mps2 = 2.0;   ///< paper: +2 m/s^2
  double decel_max_mps2 = -2.0;  ///< paper: -2 m/s^2
};

struct SpeedPiState {
  double integral_m = 0.0;  ///< integral of the speed error
};

struct SpeedPiInput {
  double v_ref_mps = 0.0;
  double v_mps = 0.0;
  double accel_ff_mps2 = 0.0;
};

struct SpeedPiOutput {
  double accel_cmd_mps2 = 0.0;
  bool saturated = false;
};

/// One step of the PI law on the speed error, with anti-windup. T: double, or a batch of lanes;
/// integral_m is the state.
template <class T>
struct SpeedPiOutputOf {
  T accel_cmd_mps2;
  MaskOf<T> saturated;
};
template <class T>
[[nodiscard]] inline SpeedPiOutputOf<T> speed_pi_of(const SpeedPiParams& p, T v_ref_mps, T v_mps, T accel_ff_mps2,
                                                    double dt_s, T& integral_m) noexcept {
  const T e = v_ref_mps - v_mps;
  const T raw = accel_ff_mps2 + p.kp_per_s * (e + integral_m / p.ti_s);
  const T cmd = lane_clamp(raw, T(p.decel_max_mps2), T(p.accel_max_mps2));
  // Anti-windup: integrate only when that does not push further into saturation.
  const MaskOf<T> winding_up = (raw > p.accel_max_mps2 && e > 0.0) || (raw < p.decel_max_mps2 && e < 0.0);
  integral_m = lane_select(winding_up, integral_m, integral_m + e * dt_s);
  return {cmd, cmd != raw};
}

[[nodiscard]] SpeedPiOutput step_speed_pi(const SpeedPiParams& p, const SpeedPiInput& u,
                                          double dt_s, SpeedPiState& x) noexcept;

}  // namespace pgaccs

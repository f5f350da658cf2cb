#pragma once
/// @file
/// Pulse-and-glide reference (paper Sec. V.C, Fig. 10b "PnG preset speed"): a sawtooth that rises
/// at a_x1 from V_c - band to V_c + band (pulse), then falls at a_x2 back (glide), and so on. The
/// speed PI tracks it with the ramp slope as feed-forward.

#include <cstdint>

#include "pgaccs/lanes.h"
#include "pgaccs/scenario/speed_profile.h"

namespace pgaccs {

enum class PulseGlidePhase : std::uint8_t { Pulse = 0, Glide = 1 };  ///< paper: 1 glide, 0 pulse

/// The accelerations a pulse and a glide may be given (m/s^2): a scenario's, an optimisation's
/// search box and imposed glide, and a fitness's point are all held to these.
inline constexpr double kPulseAccelMax_mps2 = 10.0;   ///< a_x1 in [0, this]
inline constexpr double kGlideAccelMin_mps2 = -10.0;  ///< a_x2 in [this, 0]

struct PulseGlideParams {
  double band_mps = 5.0 / 3.6;      ///< half-width around V_c (paper: 5 km/h)
  double pulse_accel_mps2 = 0.6122;  ///< a_x1 >= 0 (paper's optimum as default)
  double glide_accel_mps2 = -0.0552;  ///< a_x2 <= 0
};

struct PulseGlideState {
  bool engaged = false;
  PulseGlidePhase phase = PulseGlidePhase::Pulse;
  double v_ref_mps = 0.0;
  int pulses_started = 0;  ///< pulse phases begun (kept across re-engagements)
};

/// Starts the sawtooth from the current speed: the reference starts at v clamped to the band,
/// pulsing unless v is already at the top.
void engage_pulse_glide(const PulseGlideParams& p, double base_speed_mps, double v_mps,
                        PulseGlideState& x) noexcept;

/// Inside a phase the reference moves at the phase's slope: v1 = v0 + a dt, with a = a_x1 while
/// pulsing and a_x2 while gliding. `phase_ends`: v1 reaches the band's far edge inside the step
/// (step_pulse_glide then hands the rest of the step to the next phase). T: double, or lanes.
template <class T>
struct PulseGlideAdvanceOf {
  T v1_mps;
  MaskOf<T> phase_ends;
};
template <class T>
[[nodiscard]] inline PulseGlideAdvanceOf<T> pulse_glide_advance(MaskOf<T> pulsing, T pulse_accel_mps2,
                                                                T glide_accel_mps2, T top_mps, T bottom_mps,
                                                                T v0_mps, double dt_s) noexcept {
  const T v_pulse = v0_mps + pulse_accel_mps2 * dt_s;
  const T v_glide = v0_mps + glide_accel_mps2 * dt_s;
  return {lane_select(pulsing, v_pulse, v_glide), (pulsing && v_pulse >= top_mps) || (!pulsing && v_glide <= bottom_mps)};
}

/// Reference for this step (speed now, slope over the step) and advance by dt.
[[nodiscard]] SpeedSample step_pulse_glide(const PulseGlideParams& p, double base_speed_mps,
                                           double dt_s, PulseGlideState& x) noexcept;

}  // namespace pgaccs

#include "pgaccs/ctrl/pulse_glide.h"

#include <algorithm>

namespace pgaccs {

void engage_pulse_glide(const PulseGlideParams& p, double base_speed_mps, double v_mps,
                        PulseGlideState& x) noexcept {
  const double top = base_speed_mps + p.band_mps;
  x.engaged = true;
  x.v_ref_mps = std::clamp(v_mps, base_speed_mps - p.band_mps, top);
  x.phase = x.v_ref_mps < top ? PulseGlidePhase::Pulse : PulseGlidePhase::Glide;
  if (x.phase == PulseGlidePhase::Pulse) ++x.pulses_started;
}

SpeedSample step_pulse_glide(const PulseGlideParams& p, double base_speed_mps, double dt_s,
                             PulseGlideState& x) noexcept {
  const double top = base_speed_mps + p.band_mps;
  const double bottom = base_speed_mps - p.band_mps;
  const double v0 = x.v_ref_mps;
  const bool pulsing = x.phase == PulseGlidePhase::Pulse;
  const PulseGlideAdvanceOf<double> in_phase =
      pulse_glide_advance<double>(pulsing, p.pulse_accel_mps2, p.glide_accel_mps2, top, bottom, v0, dt_s);
  double v1 = in_phase.v1_mps;
  // The sawtooth in continuous time: a phase that ends inside the step hands the rest of the step
  // to the next phase, so that its period does not round up to whole steps (which would make the
  // trip's phase at its end, and so its SOC cost, depend on dt).
  if (in_phase.phase_ends && pulsing) {
    const double rest_s = p.pulse_accel_mps2 > 0.0 ? (v1 - top) / p.pulse_accel_mps2 : 0.0;
    v1 = std::max(bottom, top + p.glide_accel_mps2 * rest_s);
    x.phase = PulseGlidePhase::Glide;
  } else if (in_phase.phase_ends) {
    const double rest_s = p.glide_accel_mps2 < 0.0 ? (bottom - v1) / -p.glide_accel_mps2 : 0.0;
    v1 = std::min(top, bottom + p.pulse_accel_mps2 * rest_s);
    x.phase = PulseGlidePhase::Pulse;
    ++x.pulses_started;
  }
  x.v_ref_mps = v1;
  return {v0, (v1 - v0) / dt_s};
}

}  // namespace pgaccs

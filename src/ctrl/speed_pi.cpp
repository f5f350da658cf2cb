#include "pgaccs/ctrl/speed_pi.h"

namespace pgaccs {

SpeedPiOutput step_speed_pi(const SpeedPiParams& p, const SpeedPiInput& u, double dt_s,
                            SpeedPiState& x) noexcept {
  const SpeedPiOutputOf<double> o = speed_pi_of(p, u.v_ref_mps, u.v_mps, u.accel_ff_mps2, dt_s, x.integral_m);
  return {o.accel_cmd_mps2, o.saturated};
}

}  // namespace pgaccs

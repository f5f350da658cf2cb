#include "pgaccs/ctrl/drive_brake_split.h"

namespace pgaccs {

LongitudinalAction decide_action(const DriveBrakeParams& p, double accel_cmd_mps2,
                                 double slide_accel_mps2) noexcept {
  if (drives(p, accel_cmd_mps2, slide_accel_mps2)) return LongitudinalAction::Drive;
  if (brakes(p, accel_cmd_mps2, slide_accel_mps2)) return LongitudinalAction::Brake;
  return LongitudinalAction::Slide;
}

}  // namespace pgaccs

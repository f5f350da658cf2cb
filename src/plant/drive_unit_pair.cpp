#include "pgaccs/plant/drive_unit_pair.h"

#include <algorithm>
#include <cmath>

namespace pgaccs {
namespace {

constexpr int kSplitCandidates = 64;  // shares of the torque tried by the least-loss strategy

// A unit's loss at this torque: energised when it gives torque; idle, what its machine drags with
// the inverter off (its own spin-loss curve, by machine type), if the car lets it drag at all.
double unit_loss_W(const MotorParams& m, bool drags_idle, double torque_Nm, double speed_radps) noexcept {
  if (torque_Nm == 0.0) return drags_idle ? m.spin_losses.loss_W(speed_radps) : 0.0;
  return m.losses.loss_W(torque_Nm, speed_radps);
}

}  // namespace

TorqueShare split_torque(const MotorParams& primary, double primary_ratio, const SecondDriveUnitParams& second,
                         double torque_eq_Nm, double speed_radps) noexcept {
  const double k = second.ratio / primary_ratio;
  const double w_s = speed_radps * k;
  const double sign = torque_eq_Nm < 0.0 ? -1.0 : 1.0;
  const double need = std::abs(torque_eq_Nm);
  const double lim_p = torque_limit_Nm(primary, speed_radps);
  const double lim_s = torque_limit_Nm(second.motor, w_s);
  const bool drags = primary.drag_with_inverter_off == ZeroTorqueDrag::SpinLosses;  // the car's setting
  const bool drag_p = drags, drag_s = drags && !second.decoupler;
  auto share = [&](double t_p) {
    t_p = std::min(t_p, lim_p);
    const double t_s = std::min((need - t_p) / k, lim_s);
    TorqueShare s{sign * t_p, sign * t_s, 0.0};
    s.loss_W = unit_loss_W(primary, drag_p, s.primary_Nm, speed_radps) + unit_loss_W(second.motor, drag_s, s.secondary_Nm, w_s);
    return s;
  };
  if (second.split == TorqueSplit::PrimaryFirst) return share(need);
  // Least loss: the primary's share from all of the torque down to none, each feasible split tried.
  TorqueShare best = share(need);
  for (int j = 0; j <= kSplitCandidates; ++j) {
    const double t_p = need * (1.0 - static_cast<double>(j) / kSplitCandidates);
    if (t_p > lim_p || (need - t_p) / k > lim_s) continue;
    const TorqueShare s = share(t_p);
    if (s.loss_W < best.loss_W) best = s;
  }
  return best;
}

MotorParams pair_drive_units(const MotorParams& primary, double primary_ratio, const SecondDriveUnitParams& second) {
  const double k = second.ratio / primary_ratio;
  MotorParams eq = primary;
  eq.loss_kind = LossModelKind::DriveUnitPair;
  eq.torque_max_Nm = primary.torque_max_Nm + k * second.motor.torque_max_Nm;
  eq.power_max_W = primary.power_max_W + second.motor.power_max_W;
  eq.speed_max_radps = std::min(primary.speed_max_radps, second.motor.speed_max_radps / k);
  eq.losses = LossMap::tabulated(eq.torque_max_Nm, eq.speed_max_radps, [&](double t, double w) {
    return split_torque(primary, primary_ratio, second, t, w).loss_W;
  });
  // With the inverters off both units turn: the car's drag is what each of them drags idle.
  eq.spin_losses = SpinLossCurve::tabulated(eq.speed_max_radps, [&](double w) {
    return primary.spin_losses.loss_W(w) + (second.decoupler ? 0.0 : second.motor.spin_losses.loss_W(w * k));
  });
  return eq;
}

}  // namespace pgaccs

#include "pgaccs/plant/drive_unit_pair.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace pgaccs {
namespace {

constexpr int kSplitCandidates = 64;  // shares of the torque tried by the least-loss strategy

// A unit's loss at this torque: energised when it gives torque, else what it drags idle.
double unit_loss_W(const MotorParams& m, bool drags_idle, double torque_Nm, double speed_radps) noexcept {
  if (torque_Nm == 0.0) return drags_idle ? m.spin_losses.loss_W(speed_radps) : 0.0;
  return m.losses.loss_W(torque_Nm, speed_radps);
}

bool idle_drag(const MotorParams& m, ZeroTorqueDrag car_setting, bool decoupler) noexcept {
  return car_setting == ZeroTorqueDrag::SpinLosses && !decoupler && m.machine == MachineType::PermanentMagnet;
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
  const bool drag_p = idle_drag(primary, primary.drag_with_inverter_off, false);
  const bool drag_s = idle_drag(second.motor, primary.drag_with_inverter_off, second.decoupler);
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
  constexpr int kTorquePoints = 121, kSpeedPoints = 101;
  std::vector<double> torque(kTorquePoints), speed(kSpeedPoints), loss(kTorquePoints * kSpeedPoints);
  for (int i = 0; i < kTorquePoints; ++i) torque[i] = eq.torque_max_Nm * (2.0 * i / (kTorquePoints - 1) - 1.0);
  for (int j = 0; j < kSpeedPoints; ++j) speed[j] = eq.speed_max_radps * j / (kSpeedPoints - 1);
  for (int i = 0; i < kTorquePoints; ++i) {
    for (int j = 0; j < kSpeedPoints; ++j) {
      loss[static_cast<std::size_t>(i * kSpeedPoints + j)] = split_torque(primary, primary_ratio, second, torque[i], speed[j]).loss_W;
    }
  }
  eq.losses = LossMap(std::move(torque), std::move(speed), std::move(loss));
  // With the inverters off both units turn: the car's drag is what each of them drags idle.
  const bool drag_s = second.motor.machine == MachineType::PermanentMagnet && !second.decoupler;
  std::vector<double> spin(kSpeedPoints);
  for (int j = 0; j < kSpeedPoints; ++j) {
    const double w = eq.speed_max_radps * j / (kSpeedPoints - 1);
    spin[static_cast<std::size_t>(j)] = primary.spin_losses.loss_W(w) + (drag_s ? second.motor.spin_losses.loss_W(w * k) : 0.0);
  }
  eq.spin_losses = SpinLossCurve(eq.speed_max_radps, std::move(spin));
  return eq;
}

}  // namespace pgaccs

#include "pgaccs/plant/motor.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <utility>

namespace pgaccs {
namespace {

bool evenly_spaced(const std::vector<double>& g) {
  const double step = (g.back() - g.front()) / static_cast<double>(g.size() - 1);
  for (std::size_t i = 1; i < g.size(); ++i) {
    if (std::abs(g[i] - g[i - 1] - step) > 1e-9 * std::max(1.0, std::abs(step))) return false;
  }
  return true;
}

}  // namespace

void LossMap::locate_uneven(const std::vector<double>& g, const Axis& a, double x, std::size_t& i, double& f) noexcept {
  double k = 0.0;
  if (at_edge(a, x, k, f)) {
    i = static_cast<std::size_t>(static_cast<std::ptrdiff_t>(k));
    return;
  }
  i = static_cast<std::size_t>(std::upper_bound(g.begin(), g.end(), x) - g.begin()) - 1;
  i = std::min(i, a.last_cell);
  f = (x - g[i]) / (g[i + 1] - g[i]);
}

LossMap::LossMap(std::vector<double> torque_Nm, std::vector<double> speed_radps,
                 std::vector<double> loss_W)
    : torque_(std::move(torque_Nm)), speed_(std::move(speed_radps)), loss_(std::move(loss_W)) {
  uniform_ = evenly_spaced(torque_) && evenly_spaced(speed_);
  auto axis = [](const std::vector<double>& g) {
    return Axis{g.front(), g.back(), static_cast<double>(g.size() - 1) / (g.back() - g.front()), g.size() - 2,
                static_cast<double>(g.size() - 2)};
  };
  row_length_ = static_cast<double>(speed_.size());
  torque_axis_ = axis(torque_);
  speed_axis_ = axis(speed_);
}

namespace {

// A regular grid over [-T_max, T_max] x [0, omega_max] with loss(T, omega) at every point.
template <typename Loss>
LossMap tabulate(double torque_max_Nm, double speed_max_radps, int torque_points, int speed_points, Loss loss_at) {
  std::vector<double> torque(static_cast<std::size_t>(torque_points));
  std::vector<double> speed(static_cast<std::size_t>(speed_points));
  for (int i = 0; i < torque_points; ++i) {
    torque[i] = -torque_max_Nm + 2.0 * torque_max_Nm * i / (torque_points - 1);
  }
  for (int j = 0; j < speed_points; ++j) speed[j] = speed_max_radps * j / (speed_points - 1);
  std::vector<double> loss(torque.size() * speed.size());
  for (std::size_t i = 0; i < torque.size(); ++i) {
    for (std::size_t j = 0; j < speed.size(); ++j) loss[i * speed.size() + j] = loss_at(torque[i], speed[j]);
  }
  return LossMap(std::move(torque), std::move(speed), std::move(loss));
}

constexpr int kSpinPoints = 101;

}  // namespace

// Loaders and sweeps build the same map over and over (every vehicle starts from the default
// motor): the last map built on this thread, by its inputs, is reused as a copy.
template <typename Key, typename Build>
LossMap remembered(const Key& key, Build build) {
  thread_local std::optional<std::pair<Key, LossMap>> last;
  if (!last || !(last->first == key)) last.emplace(key, build());
  return last->second;
}

LossMap LossMap::from_model(const LossModelCoefficients& c, double torque_max_Nm,
                            double speed_max_radps, int torque_points, int speed_points) {
  const std::array<double, 8> key{c.copper_k_c, c.iron_k_i, c.windage_k_w, c.constant_C_W, torque_max_Nm,
                                  speed_max_radps, static_cast<double>(torque_points), static_cast<double>(speed_points)};
  return remembered(key, [&] {
    return tabulate(torque_max_Nm, speed_max_radps, torque_points, speed_points, [&c](double t, double w) {
      return c.copper_k_c * t * t + c.iron_k_i * w + c.windage_k_w * w * w * w + c.constant_C_W;
    });
  });
}

LossMap LossMap::from_normalized(const NormalizedLossCoefficients& c, double torque_max_Nm, double speed_max_radps,
                                 double power_max_W, int torque_points, int speed_points) {
  const std::array<double, 10> key{c.constant, c.inverter, c.copper, c.iron, c.windage, torque_max_Nm, speed_max_radps,
                                   power_max_W, static_cast<double>(torque_points), static_cast<double>(speed_points)};
  return remembered(key, [&] { return tabulate(torque_max_Nm, speed_max_radps, torque_points, speed_points, [&](double t, double w) {
    const double tau = t / torque_max_Nm, sigma = w * torque_max_Nm / power_max_W;
    return power_max_W * (c.constant + c.inverter * std::abs(tau) + c.copper * tau * tau + c.iron * sigma +
                          c.windage * sigma * sigma * sigma);
  }); });
}

LossMap LossMap::from_physical(const PhysicalLossCoefficients& c, double torque_max_Nm, double speed_max_radps,
                               double power_max_W, int torque_points, int speed_points) {
  const std::array<double, 11> key{c.standing, c.conduction, c.copper, c.field_weakening, c.hysteresis, c.eddy,
                                   torque_max_Nm, speed_max_radps, power_max_W, static_cast<double>(torque_points),
                                   static_cast<double>(speed_points)};
  return remembered(key, [&] { return tabulate(torque_max_Nm, speed_max_radps, torque_points, speed_points, [&](double t, double w) {
    return power_max_W * c.loss_share(t / torque_max_Nm, w * torque_max_Nm / power_max_W);
  }); });
}

LossMap LossMap::tabulated(double torque_max_Nm, double speed_max_radps, const std::function<double(double, double)>& loss_W,
                           int torque_points, int speed_points) {
  return tabulate(torque_max_Nm, speed_max_radps, torque_points, speed_points, loss_W);
}

SpinLossCurve::SpinLossCurve(double speed_max_radps, std::vector<double> loss_W)
    : loss_(std::move(loss_W)), step_inv_(static_cast<double>(loss_.size() - 1) / speed_max_radps) {}

SpinLossCurve SpinLossCurve::tabulated(double speed_max_radps, const std::function<double(double)>& loss_W) {
  std::vector<double> loss(kSpinPoints);
  for (int j = 0; j < kSpinPoints; ++j) loss[j] = loss_W(speed_max_radps * j / (kSpinPoints - 1));
  return SpinLossCurve(speed_max_radps, std::move(loss));
}

double SpinLossCurve::loss_W(double speed_radps) const noexcept { return loss<double>(speed_radps); }

void rebuild_loss_map(MotorParams& p) {
  if (p.loss_kind == LossModelKind::LarminieLowry) {
    p.losses = LossMap::from_model(p.loss_model, p.torque_max_Nm, p.speed_max_radps);
  } else if (p.loss_kind == LossModelKind::Normalized) {
    p.losses = LossMap::from_normalized(p.normalized, p.torque_max_Nm, p.speed_max_radps, p.power_max_W);
  } else if (p.loss_kind == LossModelKind::Physical) {
    p.losses = LossMap::from_physical(p.physical, p.torque_max_Nm, p.speed_max_radps, p.power_max_W);
  }
}

void build_spin_losses(MotorParams& p) {
  if (p.loss_kind == LossModelKind::DriveUnitPair) return;  // the pair's own sum of what each unit drags
  const bool magnets = p.machine == MachineType::PermanentMagnet;
  p.spin_losses = SpinLossCurve::tabulated(p.speed_max_radps, [&](double w) {
    const double sigma = w * p.torque_max_Nm / p.power_max_W;  // of the base speed
    switch (p.loss_kind) {
      case LossModelKind::LarminieLowry:
        return p.loss_model.windage_k_w * w * w * w + (magnets ? p.spin_loss_share * p.loss_model.iron_k_i * w : 0.0);
      case LossModelKind::Normalized:
        return p.power_max_W *
               (p.normalized.windage * sigma * sigma * sigma + (magnets ? p.spin_loss_share * p.normalized.iron * sigma : 0.0));
      case LossModelKind::Physical:
        // At zero torque a magnet machine's flux is the magnets' own: its iron terms are the
        // open-circuit loss. Nothing separable drags a machine without magnets.
        return magnets ? p.power_max_W * p.spin_loss_share * p.physical.open_circuit_share(sigma) : 0.0;
      case LossModelKind::MapFile:
        return magnets ? p.spin_loss_share * std::max(0.0, p.losses.loss_W(0.0, w) - p.losses.loss_W(0.0, 0.0)) : 0.0;
      case LossModelKind::DriveUnitPair:
        break;  // returned above: the pair sums its units' curves
    }
    return 0.0;
  });
}

double LossMap::loss_W(double torque_Nm, double speed_radps) const noexcept {
  if (uniform_) return loss_even<double>(torque_Nm, speed_radps);
  std::size_t i = 0, j = 0;
  double ft = 0.0, fw = 0.0;
  locate_uneven(torque_, torque_axis_, torque_Nm, i, ft);
  locate_uneven(speed_, speed_axis_, speed_radps, j, fw);
  return blend_at(i, j, ft, fw);
}

double torque_limit_Nm(const MotorParams& p, double speed_radps) noexcept { return torque_limit_of(p, speed_radps); }

double electrical_power_W(const MotorParams& p, double torque_Nm, double speed_radps) noexcept {
  return electrical_power_of(p, torque_Nm, speed_radps);
}

double spin_drag_torque_Nm(const MotorParams& p, double speed_radps) noexcept {
  return spin_drag_torque_of(p, speed_radps);
}

double efficiency(const MotorParams& p, double torque_Nm, double speed_radps) noexcept {
  const double mech = torque_Nm * speed_radps;
  const double elec = mech + p.losses.loss_W(torque_Nm, speed_radps);
  if (mech > 0.0) return mech / elec;
  if (mech < 0.0) return std::max(0.0, elec / mech);
  return 0.0;
}

double torque_for_power_Nm(const MotorParams& p, double torque_Nm, double speed_radps,
                           double power_W) noexcept {
  // Bracket [0, torque]: the caller guarantees P(torque) is beyond power_W and P(0) is not.
  double inside = 0.0, outside = torque_Nm;
  const double sign = torque_Nm >= 0.0 ? 1.0 : -1.0;
  for (int k = 0; k < 48; ++k) {
    const double mid = 0.5 * (inside + outside);
    const double excess = sign * (electrical_power_W(p, mid, speed_radps) - power_W);
    (excess > 0.0 ? outside : inside) = mid;
  }
  return inside;
}

}  // namespace pgaccs

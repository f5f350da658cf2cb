#pragma once
/// @file
/// Traction motor and inverter (model spec §3.3): torque envelope |T| <= min(T_max, P_max / omega),
/// omega <= omega_max, and electrical power from a loss map, P_b = T omega + P_loss(T, omega),
/// which is the paper's eq. 3-4 with eta = P / (P + P_loss). Losses rather than efficiency are
/// stored because an efficiency map is ill-conditioned near zero torque and speed (model spec §3.7).
///
/// At zero torque the inverter is off by default and draws nothing; what the machine then does to
/// the car depends on its type: a permanent-magnet rotor keeps inducing iron losses in the stator
/// and drags the car ("spin losses"), an induction or externally excited machine has no field and
/// drags only its bearings and windage.

#include <cstdint>
#include <functional>
#include <type_traits>
#include <vector>

#include "pgaccs/lanes.h"
#include "pgaccs/units.h"

namespace pgaccs {

enum class MachineType : std::uint8_t {
  Induction,          ///< no field without the inverter (the GM EV1's, the paper's car)
  PermanentMagnet,    ///< magnets: iron losses with the inverter off
  ExternallyExcited,  ///< wound rotor: no field without excitation
};

enum class LossModelKind : std::uint8_t {
  LarminieLowry,  ///< absolute coefficients (W per N m^2, per rad/s, ...): the EV1's, not scalable
  Normalized,     ///< fractions of rated power at T / T_max and omega / omega_base: scales with the machine
  MapFile,        ///< a measured torque x speed map from a file
  Physical,       ///< loss terms of distinct physical causes, fitted to measured maps (docs/drive-unit-losses.md)
  DriveUnitPair,  ///< two drive units seen as one (plant/drive_unit_pair.h): map and spin losses built there
};

/// Larminie & Lowry's loss model, P_loss = k_c T^2 + k_i omega + k_w omega^3 + C
/// ("Electric Vehicle Technology Explained", worked for the GM EV1's motor).
struct LossModelCoefficients {
  double copper_k_c = 0.3;    ///< W / (N m)^2
  double iron_k_i = 0.01;     ///< W / (rad/s)
  double windage_k_w = 5e-6;  ///< W / (rad/s)^3
  double constant_C_W = 600;  ///< W, inverter and other constant losses
};

/// Loss terms normalised to the machine's rating, so that they scale with it:
/// P_loss / P_max = c_0 + c_inv |tau| + c_cu tau^2 + c_fe sigma + c_w sigma^3, tau = T / T_max,
/// sigma = omega / omega_base, omega_base = P_max / T_max (so each coefficient is that term's share
/// of rated power at the rated point). c_inv holds the losses linear in current (semiconductor
/// conduction and switching). Defaults: a modern drive unit (motor and inverter) fitted to NREL
/// FASTSim's large-motor efficiency curve by tools/derive_motor_losses.py (docs/modelling-choices.md).
struct NormalizedLossCoefficients {
  double constant = 0.0;
  double inverter = 0.0485;
  double copper = 0.0117;
  double iron = 0.0029;
  double windage = 0.0;
};

/// A drive unit's (motor and inverter) losses by physical cause, as fractions of rated power P_max at
/// tau = T / T_max and sigma = omega / omega_base (omega_base = P_max / T_max):
///   P_loss / P_max = standing + conduction |tau| + copper tau^2 (1 + field_weakening max(0, sigma - 1))
///                    + hysteresis sigma + eddy sigma^2
/// - standing: the energised inverter at zero torque and speed (gate drives, control);
/// - conduction: losses linear in current, the semiconductors' threshold voltage and switching;
/// - copper: losses in current squared, windings and the semiconductors' on-resistance;
/// - field_weakening: above base speed the field-weakening current adds to the copper loss, growing
///   with the speed beyond base;
/// - hysteresis: iron hysteresis and bearing friction, linear in speed;
/// - eddy: iron eddy currents and windage, in speed squared.
/// Coefficients for a class of machine come from measured maps (tools/fit_drive_unit_losses.py).
/// Defaults: each coefficient's median over the four measured permanent-magnet drive units of NREL's
/// ADVISOR data (data/motor_maps/advisor/fits.csv), drives of 1993-1999.
struct PhysicalLossCoefficients {
  double standing = 0.000834;
  double conduction = 0.02806;
  double copper = 0.1150;
  double field_weakening = 1.205;
  double hysteresis = 0.009301;
  double eddy = 0.002466;
  [[nodiscard]] double loss_share(double tau, double sigma) const noexcept {
    const double above_base = sigma > 1.0 ? sigma - 1.0 : 0.0;
    const double a = tau < 0.0 ? -tau : tau;
    return standing + conduction * a + copper * tau * tau * (1.0 + field_weakening * above_base) + hysteresis * sigma +
           eddy * sigma * sigma;
  }
  /// The iron terms alone: what a permanent-magnet rotor turning with the inverter off still loses.
  [[nodiscard]] double open_circuit_share(double sigma) const noexcept { return hysteresis * sigma + eddy * sigma * sigma; }
};

/// Power loss over a torque x speed grid, bilinear between grid points and clamped at the edges.
/// Grids must be strictly ascending with at least two points each.
class LossMap {
 public:
  LossMap() = default;
  /// @param loss_W row-major, loss_W[i * speed.size() + j] at (torque[i], speed[j]); >= 0
  LossMap(std::vector<double> torque_Nm, std::vector<double> speed_radps,
          std::vector<double> loss_W);

  /// Tabulates the Larminie-Lowry model on a regular grid over [-T_max, T_max] x [0, omega_max].
  [[nodiscard]] static LossMap from_model(const LossModelCoefficients& c, double torque_max_Nm,
                                          double speed_max_radps, int torque_points = 121,
                                          int speed_points = 101);
  /// The normalised model for a machine of this rating, on the same grid.
  /// Any loss function loss_W(T, omega), on the same grid (what the models above are tabulated on).
  [[nodiscard]] static LossMap tabulated(double torque_max_Nm, double speed_max_radps,
                                         const std::function<double(double, double)>& loss_W,
                                         int torque_points = 121, int speed_points = 101);
  /// The physical model for a machine of this rating, on the same grid.
  [[nodiscard]] static LossMap from_physical(const PhysicalLossCoefficients& c, double torque_max_Nm,
                                             double speed_max_radps, double power_max_W, int torque_points = 121,
                                             int speed_points = 101);
  [[nodiscard]] static LossMap from_normalized(const NormalizedLossCoefficients& c, double torque_max_Nm,
                                               double speed_max_radps, double power_max_W,
                                               int torque_points = 121, int speed_points = 101);

  [[nodiscard]] double loss_W(double torque_Nm, double speed_radps) const noexcept;
  /// loss_W for T = double (any grid) or for lanes (evenly spaced grids only: uniform()).
  template <class T>
  [[nodiscard]] T loss(T torque_Nm, T speed_radps) const noexcept;
  /// Both grids evenly spaced: a cell is found by one multiplication, in any number of lanes.
  [[nodiscard]] bool uniform() const noexcept { return uniform_; }

  [[nodiscard]] const std::vector<double>& torque_grid_Nm() const noexcept { return torque_; }
  [[nodiscard]] const std::vector<double>& speed_grid_radps() const noexcept { return speed_; }
  [[nodiscard]] const std::vector<double>& loss_table_W() const noexcept { return loss_; }
  [[nodiscard]] bool empty() const noexcept { return loss_.empty(); }

 private:
  // An axis's ends, inverse spacing and last cell, held apart from its vector so that a look-up
  // in the step reads them directly.
  struct Axis {
    double front = 0.0, back = 0.0, step_inv = 0.0;
    std::size_t last_cell = 0;
    double last_cell_index = 0.0;  // last_cell as a double: no unsigned conversion in the step
  };
  // The cell and the fraction on an uneven axis g (a search), clamped to it.
  static void locate_uneven(const std::vector<double>& g, const Axis& a, double x, std::size_t& i, double& f) noexcept;
  // At or beyond an end of the axis: its end cell and fraction (0 or 1), and true.
  static bool at_edge(const Axis& a, double x, double& i, double& f) noexcept {
    if (x <= a.front) {
      i = 0.0;
      f = 0.0;
      return true;
    }
    if (x >= a.back) {
      i = a.last_cell_index;
      f = 1.0;
      return true;
    }
    return false;
  }
  // The cell (as a whole number) and the fraction on an evenly spaced axis, clamped to it.
  template <class T>
  static void locate_even(const Axis& a, T x, T& i, T& f) noexcept;
  template <class T>
  [[nodiscard]] T loss_even(T torque_Nm, T speed_radps) const noexcept;
  // One car: bilinear in the cell whose low corner is (torque i, speed j).
  [[nodiscard]] double blend_at(std::size_t i, std::size_t j, double f_torque, double f_speed) const noexcept {
    const std::size_t row = speed_.size();
    const double* c = &loss_[i * row + j];
    return blend(c[0], c[1], c[row], c[row + 1], f_torque, f_speed);
  }
  // Bilinear between the cell's four corners.
  template <class T>
  [[nodiscard]] static T blend(T l00, T l01, T l10, T l11, T f_torque, T f_speed) noexcept {
    const T lo = l00 + f_speed * (l01 - l00);
    const T hi = l10 + f_speed * (l11 - l10);
    return lo + f_torque * (hi - lo);
  }
  std::vector<double> torque_, speed_, loss_;
  double row_length_ = 0.0;  // speed_.size() as a double (the table's row stride)
  bool uniform_ = false;  // both grids evenly spaced: O(1) cell lookup
  Axis torque_axis_, speed_axis_;
};

/// Spin losses with the inverter off, W, over an even speed grid [0, omega_max] (O(1) lookup).
class SpinLossCurve {
 public:
  SpinLossCurve() = default;
  SpinLossCurve(double speed_max_radps, std::vector<double> loss_W);
  /// loss_W(omega) on the even grid every spin-loss curve uses (101 points over [0, omega_max]).
  [[nodiscard]] static SpinLossCurve tabulated(double speed_max_radps, const std::function<double(double)>& loss_W);
  [[nodiscard]] double loss_W(double speed_radps) const noexcept;
  /// loss_W for T = double or for lanes.
  template <class T>
  [[nodiscard]] T loss(T speed_radps) const noexcept;
  [[nodiscard]] bool empty() const noexcept { return loss_.empty(); }
  [[nodiscard]] const std::vector<double>& table_W() const noexcept { return loss_; }

 private:
  std::vector<double> loss_;
  double step_inv_ = 0.0;
};

/// What a zero-torque command does with the inverter off.
enum class ZeroTorqueDrag : std::uint8_t {
  None,        ///< nothing: the paper's assumption (model spec §3.3)
  SpinLosses,  ///< the machine's spin losses brake the shaft (what a real machine of its type does)
};

struct MotorParams {
  MachineType machine = MachineType::Induction;    ///< the GM EV1's AC induction motor
  double torque_max_Nm = 150.0;                    ///< peak, drive and regen (paper)
  double power_max_W = 102e3;                      ///< GM EV1 peak power
  double speed_max_radps = rpm_to_radps(13000.0);  ///< GM EV1 top speed as quoted
  /// Whether the inverter stays energised at zero torque (glide, slide). Off: a glide draws
  /// nothing. On: it draws P_loss(0, omega), which erodes what pulse-and-glide can save.
  bool inverter_on_at_zero_torque = false;
  ZeroTorqueDrag drag_with_inverter_off = ZeroTorqueDrag::None;
  LossModelKind loss_kind = LossModelKind::LarminieLowry;
  LossModelCoefficients loss_model{};      ///< LarminieLowry
  NormalizedLossCoefficients normalized{};  ///< Normalized
  PhysicalLossCoefficients physical{};      ///< Physical
  /// Share of the iron losses (of a loss model), or of a map's zero-torque loss above its
  /// zero-speed value, that a permanent-magnet machine still drags with the inverter off. At zero
  /// torque the flux is the magnets' alone, so a model's iron loss there is the open-circuit loss:
  /// 1 (docs/modelling-choices.md, "Spin losses"). A measured map's zero-torque loss also holds
  /// the inverter's switching losses: set a smaller share. Other machines drag only their windage.
  double spin_loss_share = 1.0;
  LossMap losses = LossMap::from_model(loss_model, torque_max_Nm, speed_max_radps);
  SpinLossCurve spin_losses;  ///< built by build_spin_losses()
  /// True when the road load already holds the spin drag (a coast-down road load measured with the
  /// drive unit turning): the energised motor's loss is then reduced by it so that it is not
  /// counted twice. Set by the simulator from the vehicle's road load.
  bool spin_drag_in_road_load = false;
};

/// Rebuilds `losses` from the chosen model (not for MapFile, whose map is loaded).
void rebuild_loss_map(MotorParams& p);
/// Builds `spin_losses` from the loss model and the machine type: spin_loss_share of the iron
/// losses plus windage for a permanent-magnet machine, windage only otherwise (for a map file,
/// spin_loss_share of the zero-torque loss above its zero-speed value, for a permanent-magnet
/// machine only).
void build_spin_losses(MotorParams& p);

/// Largest torque magnitude available at this shaft speed; 0 above omega_max.
[[nodiscard]] double torque_limit_Nm(const MotorParams& p, double speed_radps) noexcept;

/// Battery-side electrical power for shaft torque T at speed omega (> 0 drawn, < 0 returned).
/// Zero torque draws nothing unless the inverter stays on.
[[nodiscard]] double electrical_power_W(const MotorParams& p, double torque_Nm,
                                        double speed_radps) noexcept;

/// Shaft torque of the machine's drag at zero torque with the inverter off, N m: <= 0 when it
/// drags (and the road load does not hold that drag already); >= 0, a credit, when a coast-down
/// road load holds a drag this drive unit does not have (drag_with_inverter_off = none: an ideal
/// decoupler). The credit shows in the ledger as a negative motor loss.
[[nodiscard]] double spin_drag_torque_Nm(const MotorParams& p, double speed_radps) noexcept;

/// Efficiency for display only: P_mech / P_elec when driving, P_elec / P_mech when generating.
[[nodiscard]] double efficiency(const MotorParams& p, double torque_Nm, double speed_radps) noexcept;

/// A torque between 0 and `torque_Nm` (same sign) whose electrical power is `power_W` (bisection;
/// the loss map is continuous). Used to respect the battery's power limits.
[[nodiscard]] double torque_for_power_Nm(const MotorParams& p, double torque_Nm,
                                         double speed_radps, double power_W) noexcept;

// ---- The blocks above over T: double for one car, lanes for many (pgaccs/lanes.h). ----

template <class T>
void LossMap::locate_even(const Axis& a, T x, T& i, T& f) noexcept {
  const T last(a.last_cell_index);
  if constexpr (std::is_same_v<T, double>) {  // one car: the edges are branches
    if (at_edge(a, x, i, f)) return;
  }
  const MaskOf<T> below = x <= a.front, above = x >= a.back;
  if (!LaneOps<T>::any(below || above)) {  // inside the grid (as a step almost always is)
    const T u = (x - a.front) * a.step_inv;  // no division on the regular grid
    i = LaneOps<T>::trunc(lane_min(u, last));
    f = u - i;
    return;
  }
  const T u = (x - a.front) * a.step_inv;
  const T k = LaneOps<T>::trunc(lane_clamp(u, T(0.0), last));
  i = lane_select(below, T(0.0), lane_select(above, last, k));
  f = lane_select(below, T(0.0), lane_select(above, T(1.0), u - k));
}

template <class T>
T LossMap::loss_even(T torque_Nm, T speed_radps) const noexcept {
  T i, ft, j, fw;
  locate_even(torque_axis_, torque_Nm, i, ft);
  locate_even(speed_axis_, speed_radps, j, fw);
  if constexpr (std::is_same_v<T, double>) {
    // One car: the cell's corners by integer arithmetic (shorter than through doubles). i and j
    // are whole numbers in [0, last cell]: signed conversions are one instruction.
    return blend_at(static_cast<std::size_t>(static_cast<std::ptrdiff_t>(i)),
                    static_cast<std::size_t>(static_cast<std::ptrdiff_t>(j)), ft, fw);
  } else {
    // Lanes: the four corners gathered with one index (table[at], [at + 1], [at + row], [at + row + 1]).
    const T at = i * row_length_ + j;
    T l00, l01, l10, l11;
    LaneOps<T>::gather_cell(loss_.data(), at, speed_.size(), l00, l01, l10, l11);
    return blend(l00, l01, l10, l11, ft, fw);
  }
}

template <class T>
T LossMap::loss(T torque_Nm, T speed_radps) const noexcept {
  if constexpr (std::is_same_v<T, double>) {
    return loss_W(torque_Nm, speed_radps);
  } else {
    return loss_even(torque_Nm, speed_radps);
  }
}

template <class T>
T SpinLossCurve::loss(T speed_radps) const noexcept {
  if (loss_.empty()) return T(0.0);
  const double last = static_cast<double>(loss_.size() - 1);
  const T u = lane_max(T(0.0), speed_radps) * step_inv_;
  // Below the last point: the cell u falls in (whose far end is at most the last point).
  const T k = LaneOps<T>::trunc(lane_min(u, T(last - 1.0)));
  const T f = u - k;
  const double* l = loss_.data();
  const T lo = LaneOps<T>::gather(l, k);
  const T inside = lo + f * (LaneOps<T>::gather(l, k + 1.0) - lo);
  return lane_select(u >= last, T(loss_.back()), inside);
}

template <class T>
[[nodiscard]] T torque_limit_of(const MotorParams& p, T speed_radps) noexcept {
  const T w = lane_abs(speed_radps);
  const T envelope = lane_if(
      w * p.torque_max_Nm <= p.power_max_W, [&] { return T(p.torque_max_Nm); }, [&] { return T(p.power_max_W / w); });
  return lane_select(w > p.speed_max_radps, T(0.0), envelope);
}

template <class T>
[[nodiscard]] T electrical_power_of(const MotorParams& p, T torque_Nm, T speed_radps) noexcept {
  auto power = [&] {
    T loss = p.losses.loss(torque_Nm, speed_radps);
    // The road load already charged the car with the drag these losses contain.
    if (p.spin_drag_in_road_load) loss = lane_max(T(0.0), loss - p.spin_losses.loss(speed_radps));
    return T(torque_Nm * speed_radps + loss);
  };
  if (p.inverter_on_at_zero_torque) return power();
  return lane_if(torque_Nm == 0.0, [] { return T(0.0); }, power);
}

template <class T>
[[nodiscard]] T spin_drag_torque_of(const MotorParams& p, T speed_radps) noexcept {
  const bool drags = p.drag_with_inverter_off == ZeroTorqueDrag::SpinLosses;
  if (drags == p.spin_drag_in_road_load) return T(0.0);  // the road load holds exactly what the machine does
  const T w = lane_abs(speed_radps);
  return lane_if(
      w < 1e-6, [] { return T(0.0); },
      [&] {
        const T drag_Nm = lane_min(T(p.torque_max_Nm), p.spin_losses.loss(w) / w);
        // A drive unit that does not drag, on a coast-down road load that holds its drag: the credit.
        return drags ? T(-drag_Nm) : drag_Nm;
      });
}

}  // namespace pgaccs

#pragma once
/// @file
/// OCV-R battery pack (model spec §3.4, paper eq. 1-2): I_b = (V_oc - sqrt(V_oc^2 - 4 P_b R_b)) / (2 R_b),
/// SOC = (C_left - integral of I_b dt) / C_b. Charging current is negative and raises SOC.

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "pgaccs/lanes.h"
#include "pgaccs/units.h"

namespace pgaccs {

struct CellData;

/// Pack curves over SOC (linear between points, clamped at the ends). The default is 96 cells in
/// series of the Saft Li-ion cell of NREL ADVISOR's ESS_LI7_temp data at 25 degC, with the
/// 7.035 A h cell's resistances scaled by 7.035 / 25 to a 25 A h cell.
struct BatteryParams {
  double capacity_Ah = 25.0;                 ///< C_b
  std::vector<double> soc;                   ///< ascending, within [0, 1]
  std::vector<double> ocv_V;                 ///< pack open-circuit voltage
  std::vector<double> discharge_resistance_ohm;
  std::vector<double> charge_resistance_ohm;
  double charge_power_max_W = 50e3;          ///< regen acceptance; the rest goes to the friction brake
  double discharge_power_max_W = std::numeric_limits<double>::infinity();  ///< below V_oc^2/(4R)

  double cells_in_series = 96;    ///< for reports: the pack's configuration
  double cells_in_parallel = 1;   ///< equivalent parallel strings of the data cell (may be fractional)
  std::string cell_name = "saft_li7";

  /// The documented default pack (model spec §3.4).
  [[nodiscard]] static BatteryParams default_pack();
  /// cells_in_series x cells_in_parallel of one cell data set: V_oc scales with the series
  /// count, capacity with the parallel count, resistance with series / parallel.
  [[nodiscard]] static BatteryParams from_cell(const CellData& cell, int cells_in_series,
                                               double cells_in_parallel);
  /// Pack from per-cell curves: n cells in series, resistances scaled by
  /// cell_data_capacity_Ah / capacity_Ah (same chemistry, larger cells).
  [[nodiscard]] static BatteryParams from_cells(int cells_in_series, double capacity_Ah,
                                                double cell_data_capacity_Ah,
                                                std::vector<double> soc,
                                                const std::vector<double>& cell_ocv_V,
                                                const std::vector<double>& cell_r_discharge_ohm,
                                                const std::vector<double>& cell_r_charge_ohm);
};

struct BatteryState {
  double soc = 0.9;
  std::size_t cursor = 0;  ///< where SOC is on the curves' grid (a lookup hint)
};

/// The curves at one SOC, read once per step.
template <class T>
struct BatteryPointOf {
  T soc = T(0.0);
  T ocv_V = T(0.0);
  T discharge_resistance_ohm = T(0.0);
  T charge_resistance_ohm = T(0.0);
};
using BatteryPoint = BatteryPointOf<double>;

/// The point at the state's SOC (found from the state's cursor: O(1) while SOC creeps).
[[nodiscard]] BatteryPoint battery_point(const BatteryParams& p, BatteryState& x) noexcept;

[[nodiscard]] double open_circuit_voltage_V(const BatteryParams& p, double soc) noexcept;
[[nodiscard]] double internal_resistance_ohm(const BatteryParams& p, double soc,
                                             bool charging) noexcept;

/// Terminal power the pack can deliver now: min(V_oc^2 / (4 R), discharge limit), 0 when empty.
[[nodiscard]] double max_discharge_power_W(const BatteryParams& p, double soc) noexcept;
[[nodiscard]] double max_discharge_power_W(const BatteryParams& p, const BatteryPoint& at) noexcept;
/// Terminal power the pack can accept now (> 0), 0 when full.
[[nodiscard]] double max_charge_power_W(const BatteryParams& p, double soc) noexcept;

template <class T>
struct BatteryStepOf {
  T current_A = T(0.0);         ///< > 0 discharging
  T ocv_V = T(0.0);
  T resistance_ohm = T(0.0);
  T terminal_V = T(0.0);
  T power_W = T(0.0);           ///< terminal power actually exchanged (> 0 out of the pack)
  T loss_W = T(0.0);            ///< I^2 R
  MaskOf<T> power_limited = MaskOf<T>(false);  ///< the request exceeded what the pack can give or take
};
using BatteryStep = BatteryStepOf<double>;

// ---- Over T: double for one car, lanes for many (pgaccs/lanes.h). ----

template <class T>
[[nodiscard]] T max_discharge_power_of(const BatteryParams& p, const BatteryPointOf<T>& at) noexcept {
  return lane_select(at.soc <= 0.0, T(0.0),
                     lane_min(at.ocv_V * at.ocv_V / (4.0 * at.discharge_resistance_ohm), T(p.discharge_power_max_W)));
}

/// One step of the OCV-R pack from the point at its SOC; soc is the state, moved on.
template <class T>
[[nodiscard]] BatteryStepOf<T> battery_step_of(const BatteryParams& p, const BatteryPointOf<T>& at, T power_request_W,
                                               double dt_s, T& soc) noexcept {
  BatteryStepOf<T> s;
  const MaskOf<T> charging = power_request_W < 0.0;
  // Within what the pack can take (charging) or give (discharging) now.
  const T power = lane_if(
      charging,
      [&] {
        const T limit = lane_select(soc >= 1.0, T(0.0), T(p.charge_power_max_W));
        return lane_select(-power_request_W > limit, T(-limit), power_request_W);
      },
      [&] {
        const T limit = max_discharge_power_of(p, at);
        return lane_select(power_request_W > limit, limit, power_request_W);
      });
  s.power_limited = power != power_request_W;
  s.ocv_V = at.ocv_V;
  s.resistance_ohm = lane_select(charging, at.charge_resistance_ohm, at.discharge_resistance_ohm);
  const T voc = s.ocv_V, r = s.resistance_ohm;
  // Eq. 2 in the form that stays accurate when 4 P R << V_oc^2 (no cancellation):
  // I = 2 P / (V_oc + sqrt(V_oc^2 - 4 P R)). The limit above keeps the root real.
  const T disc = lane_max(T(0.0), voc * voc - 4.0 * power * r);
  s.current_A = 2.0 * power / (voc + lane_sqrt(disc));
  s.power_W = power;
  s.loss_W = s.current_A * s.current_A * r;
  s.terminal_V = voc - s.current_A * r;
  const double capacity_C = p.capacity_Ah * kSecondsPerHour;
  soc = lane_clamp(soc - s.current_A * dt_s / capacity_C, T(0.0), T(1.0));
  return s;
}

/// Exchanges `power_request_W` at the terminals for dt (limited to what the pack can do; never
/// NaN) and integrates SOC by coulomb counting, clamped to [0, 1].
[[nodiscard]] BatteryStep step_battery(const BatteryParams& p, double power_request_W,
                                       double dt_s, BatteryState& x) noexcept;
/// The same from the point at the state's SOC (battery_point of this step).
[[nodiscard]] BatteryStep step_battery(const BatteryParams& p, const BatteryPoint& at, double power_request_W,
                                       double dt_s, BatteryState& x) noexcept;

}  // namespace pgaccs

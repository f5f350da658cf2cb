#include "pgaccs/energy/battery.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "pgaccs/units.h"

#include "pgaccs/energy/cell_library.h"
#include "pgaccs/interpolate.h"

namespace pgaccs {

BatteryParams BatteryParams::from_cells(int cells_in_series, double capacity_Ah,
                                        double cell_data_capacity_Ah, std::vector<double> soc,
                                        const std::vector<double>& cell_ocv_V,
                                        const std::vector<double>& cell_r_discharge_ohm,
                                        const std::vector<double>& cell_r_charge_ohm) {
  BatteryParams p;
  p.capacity_Ah = capacity_Ah;
  p.cells_in_series = cells_in_series;
  p.cells_in_parallel = capacity_Ah / cell_data_capacity_Ah;
  p.cell_name.clear();
  p.soc = std::move(soc);
  const double n = cells_in_series;
  const double r_scale = n * cell_data_capacity_Ah / capacity_Ah;
  for (double v : cell_ocv_V) p.ocv_V.push_back(n * v);
  for (double r : cell_r_discharge_ohm) p.discharge_resistance_ohm.push_back(r * r_scale);
  for (double r : cell_r_charge_ohm) p.charge_resistance_ohm.push_back(r * r_scale);
  return p;
}

BatteryParams BatteryParams::default_pack() {
  // 96 cells of the 7.035 A h Saft cell scaled to 25 A h (model spec §3.4).
  const CellData& saft = builtin_cell("saft_li7");
  return from_cell(saft, 96, 25.0 / saft.capacity_Ah);
}

BatteryParams BatteryParams::from_cell(const CellData& cell, int cells_in_series, double cells_in_parallel) {
  BatteryParams p = from_cells(cells_in_series, cell.capacity_Ah * cells_in_parallel, cell.capacity_Ah, cell.soc,
                               cell.ocv_V, cell.discharge_resistance_ohm, cell.charge_resistance_ohm);
  p.cells_in_parallel = cells_in_parallel;
  p.cell_name = cell.name;
  return p;
}

double open_circuit_voltage_V(const BatteryParams& p, double soc) noexcept {
  return interpolate_clamped(p.soc, p.ocv_V, soc);
}

double internal_resistance_ohm(const BatteryParams& p, double soc, bool charging) noexcept {
  return interpolate_clamped(p.soc, charging ? p.charge_resistance_ohm : p.discharge_resistance_ohm, soc);
}

BatteryPoint battery_point(const BatteryParams& p, BatteryState& x) noexcept {
  // The three curves share the SOC axis: one search, one fraction (the same numbers as three).
  const TablePosition where = locate_from(p.soc, x.soc, x.cursor);
  BatteryPoint at;
  at.soc = x.soc;
  at.ocv_V = where.of(p.ocv_V);
  at.discharge_resistance_ohm = where.of(p.discharge_resistance_ohm);
  at.charge_resistance_ohm = where.of(p.charge_resistance_ohm);
  return at;
}

namespace {

BatteryPoint point_at(const BatteryParams& p, double soc) {
  BatteryState x{soc};
  return battery_point(p, x);
}

}  // namespace

double max_discharge_power_W(const BatteryParams& p, const BatteryPoint& at) noexcept {
  return max_discharge_power_of(p, at);
}

double max_discharge_power_W(const BatteryParams& p, double soc) noexcept {
  return max_discharge_power_W(p, point_at(p, soc));
}

double max_charge_power_W(const BatteryParams& p, double soc) noexcept {
  return soc >= 1.0 ? 0.0 : p.charge_power_max_W;
}

BatteryStep step_battery(const BatteryParams& p, double power_request_W, double dt_s,
                         BatteryState& x) noexcept {
  return step_battery(p, battery_point(p, x), power_request_W, dt_s, x);
}

BatteryStep step_battery(const BatteryParams& p, const BatteryPoint& at, double power_request_W, double dt_s,
                         BatteryState& x) noexcept {
  return battery_step_of(p, at, power_request_W, dt_s, x.soc);
}

}  // namespace pgaccs

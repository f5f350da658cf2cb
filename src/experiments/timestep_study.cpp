#include "pgaccs/experiments/timestep_study.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "pgaccs/io/errors.h"
#include "pgaccs/io/output.h"
#include "pgaccs/sim/simulator.h"

namespace pgaccs {
namespace {

double percent_off(double value, double reference) {
  return reference != 0.0 ? 100.0 * (value - reference) / std::abs(reference) : 0.0;
}

}  // namespace

void check_timestep_study(const std::vector<Scenario>& scenarios, const TimestepStudyOptions& o) {
  if (o.dts_s.empty()) throw InputError("timestep: --dt needs at least one step");
  for (double dt : o.dts_s) {
    if (!(dt > 0.0 && dt <= 1.0)) throw InputError(fmt::format("timestep: --dt {} must be in (0, 1] s", dt));
  }
  if (o.repeats < 1) throw InputError(fmt::format("timestep: --repeats {} must be >= 1", o.repeats));
  for (const Scenario& base : scenarios) {
    for (double dt : o.dts_s) {
      Scenario s = base;
      s.dt_s = dt;
      validate_scenario(s);
    }
  }
}

std::vector<TimestepRow> run_timestep_study(const std::vector<Scenario>& scenarios, const TimestepStudyOptions& o) {
  check_timestep_study(scenarios, o);
  std::vector<double> dts = o.dts_s;
  std::sort(dts.begin(), dts.end());
  dts.erase(std::unique(dts.begin(), dts.end()), dts.end());

  std::vector<TimestepRow> rows;
  const std::size_t all = scenarios.size() * dts.size();
  for (const Scenario& base : scenarios) {
    const std::size_t reference = rows.size();  // the finest step comes first
    for (double dt : dts) {
      Scenario s = base;
      s.dt_s = dt;
      std::vector<double> seconds;
      RunResult r;
      for (int k = 0; k < o.repeats; ++k) {
        const auto t0 = std::chrono::steady_clock::now();
        r = simulate(s, RunOptions::summary_only());
        seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      }
      std::sort(seconds.begin(), seconds.end());
      const Summary& m = r.summary;
      TimestepRow row;
      row.scenario = base.name;
      row.dt_s = dt;
      row.steps = m.steps;
      row.distance_m = m.distance_m;
      row.end_speed_kmh = 3.6 * m.end_speed_mps;
      row.gear_shifts = m.gear_shifts;
      row.battery_net_Wh = m.energy.battery_net_J() / 3600.0;
      row.wh_per_km = m.wh_per_km();
      row.soc_cost = m.soc_cost();
      row.cycle_tolerance_violation_s = m.cycle_tolerance_violation_s;
      row.seconds_per_run = seconds[seconds.size() / 2];
      row.steps_per_second = row.seconds_per_run > 0.0 ? static_cast<double>(m.steps) / row.seconds_per_run : 0.0;
      if (rows.size() > reference) {
        const TimestepRow& ref = rows[reference];
        row.energy_error_percent = percent_off(row.battery_net_Wh, ref.battery_net_Wh);
        row.soc_cost_error_percent = percent_off(row.soc_cost, ref.soc_cost);
        row.distance_error_percent = percent_off(m.distance_m, ref.distance_m);
      }
      rows.push_back(row);
      if (o.progress) o.progress(rows.size(), all);
    }
  }
  return rows;
}

std::string timestep_csv(const std::vector<TimestepRow>& rows) {
  std::string out =
      "scenario,dt_s,steps,distance_m,end_speed_kmh,gear_shifts,battery_net_Wh,wh_per_km,soc_cost,energy_error_percent,soc_cost_error_percent,"
      "distance_error_percent,cycle_tolerance_violation_s,seconds_per_run,steps_per_second\n";
  for (const TimestepRow& r : rows) {
    out += fmt::format("{},{},{},{:.3f},{:.3f},{},{:.6f},{:.6f},{:.8f},{:.4f},{:.4f},{:.4f},{:.2f},{:.5f},{:.0f}\n", csv_cell(r.scenario), r.dt_s,
                       r.steps, r.distance_m, r.end_speed_kmh, r.gear_shifts, r.battery_net_Wh, r.wh_per_km, r.soc_cost, r.energy_error_percent,
                       r.soc_cost_error_percent, r.distance_error_percent, r.cycle_tolerance_violation_s,
                       r.seconds_per_run, r.steps_per_second);
  }
  return out;
}

}  // namespace pgaccs

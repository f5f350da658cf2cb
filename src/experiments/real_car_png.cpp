#include "pgaccs/experiments/real_car_png.h"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>

#include "pgaccs/io/errors.h"
#include "pgaccs/io/output.h"
#include "pgaccs/io/scenario_file.h"
#include "pgaccs/opt/baselines.h"
#include "pgaccs/opt/igpso.h"
#include "pgaccs/opt/pulse_glide_problem.h"
#include "pgaccs/units.h"

namespace pgaccs {
namespace {

namespace fs = std::filesystem;

struct Job {
  std::size_t vehicle = 0, speed = 0, state = 0;
};

}  // namespace

const char* glide_motor_state_name(GlideMotorState s) noexcept {
  switch (s) {
    case GlideMotorState::InverterOff: return "inverter_off";
    case GlideMotorState::SpinLosses: return "spin_losses";
    case GlideMotorState::InverterOn: return "inverter_on";
  }
  return "?";
}

void set_glide_motor_state(VehicleParams& v, GlideMotorState s) {
  MotorParams& m = v.motor;
  m.inverter_on_at_zero_torque = s == GlideMotorState::InverterOn;
  m.drag_with_inverter_off = s == GlideMotorState::InverterOff ? ZeroTorqueDrag::None : ZeroTorqueDrag::SpinLosses;
}

std::vector<RealCarPngRow> run_real_car_png(const RealCarPngOptions& o) {
  std::vector<VehicleParams> cars;
  for (const std::string& name : o.vehicles) {
    const fs::path file = fs::path(o.vehicles_dir) / (name + ".toml");
    if (!fs::exists(file)) throw InputError(fmt::format("{}: no vehicle file for '{}'", file.string(), name));
    cars.push_back(load_vehicle_file(file.string(), nullptr));
  }
  std::vector<Job> jobs;
  for (std::size_t v = 0; v < cars.size(); ++v) {
    for (std::size_t s = 0; s < o.speeds_kmh.size(); ++s) {
      for (std::size_t g = 0; g < o.states.size(); ++g) jobs.push_back({v, s, g});
    }
  }
  // One trip per job: the template's band, distance and SOC, this car, speed and glide state.
  auto trip_for = [&](const Job& j) {
    Scenario t = o.trip_template;
    t.vehicle = cars[j.vehicle];
    set_glide_motor_state(t.vehicle, o.states[j.state]);
    t.controller.set_speed_mps = kmh_to_mps(o.speeds_kmh[j.speed]);
    t.initial_speed_mps = t.controller.set_speed_mps;
    t.name = fmt::format("{} {:.0f} km/h {}", o.vehicles[j.vehicle], o.speeds_kmh[j.speed],
                         glide_motor_state_name(o.states[j.state]));
    return t;
  };
  {
    PulseGlideProblem check;
    check.trip = trip_for(jobs.front());
    validate(check);
  }
  // A car the band cannot be put on (one a user added, without an EPA line) keeps its rows and
  // says why it has no band.
  std::vector<std::string> band_gap(cars.size());
  if (o.measured_zero_torque_losses) {
    for (std::size_t v = 0; v < cars.size(); ++v) {
      band_gap[v] = zero_torque_loss_band_gap(*o.measured_zero_torque_losses, o.vehicles[v], cars[v]);
    }
  }
  auto problem_for = [&](const Scenario& trip) {
    PulseGlideProblem p;
    p.trip = trip;
    p.trip.dt_s = o.search_dt_s;
    p.objective = PulseGlideObjective::CycleAverageSocCost;
    return p;
  };
  // The better of the optimisers on this trip's cycle-averaged SOC cost.
  auto search = [&](const Scenario& trip) {
    const PulseGlideProblem p = problem_for(trip);
    const Fitness f = pulse_glide_fitness(p);
    IgpsoParams ip;
    ip.swarm_size = o.swarm_size;
    ip.iterations = o.iterations;
    ip.seed = o.seed;
    ip.threads = 1;
    const IgpsoResult ig = igpso_minimize(f, p.box, ip);
    OptimizerRun best{"igpso", o.seed, ig.best_point, ig.best_fitness, ig.evaluations, {}};
    if (o.cmaes_too) {
      const OptimizerRun cm = run_pagmo("cmaes", f, p.box, o.swarm_size, o.iterations - 1, o.seed);
      if (cm.best_fitness < best.best_fitness) best = cm;
    }
    return best;
  };
  // PnG's cycle-averaged SOC cost against CC's over the trip, as a saving.
  auto saving_percent = [](double png_cost, double cc_cost) { return 100.0 * (cc_cost - png_cost) / cc_cost; };
  std::vector<RealCarPngRow> rows(jobs.size());
  // Jobs in parallel, each optimiser on one thread: the rows do not depend on the thread count.
  parallel_for(jobs.size(), o.threads, [&](std::size_t k) {
    const Job& j = jobs[k];
    const Scenario trip = trip_for(j);
    const OptimizerRun best = search(trip);
    const PulseGlideComparison cmp = compare_with_cc(trip, best.best_point[0], best.best_point[1]);
    RealCarPngRow& r = rows[k];
    r.vehicle = o.vehicles[j.vehicle];
    r.speed_kmh = o.speeds_kmh[j.speed];
    r.state = o.states[j.state];
    r.optimizer = best.algorithm;
    r.pulse_accel_mps2 = best.best_point[0];
    r.glide_accel_mps2 = best.best_point[1];
    r.png_Wh_per_km = cmp.png.summary.battery_Wh_per_km();
    r.cc_Wh_per_km = cmp.cc.summary.battery_Wh_per_km();
    r.cycle_average_saving_percent = saving_percent(best.best_fitness, cmp.cc.summary.soc_cost());
    r.corrected_energy_saving_percent = cmp.corrected_energy_saving_percent;
    r.glide_execution = cmp.png.glide_execution;
    if (!o.measured_zero_torque_losses) return;
    r.band_gap = band_gap[j.vehicle];
    if (!r.band_gap.empty()) return;
    // The zero-torque losses at each end of the measured band. Where the glide can shed more at
    // the high end (inverter off: the drag and the standing loss; spin losses: the standing loss)
    // the optimum is searched again; elsewhere the row's optimum is re-run, since a search could
    // only do better for PnG there.
    const double v_set = trip.controller.set_speed_mps;
    const ZeroTorqueLossBand b = zero_torque_loss_band(*o.measured_zero_torque_losses, r.vehicle, trip.vehicle, v_set);
    r.band_drag_low_W = b.drag_low_W;
    r.band_drag_high_W = b.drag_high_W;
    r.band_standing_high_W = b.standing_high_W;
    auto at_end = [&](double drag_W, double standing_W, bool search_again) {
      Scenario end = trip;
      end.vehicle = with_zero_torque_losses(trip.vehicle, v_set, drag_W, standing_W);
      const double cost = search_again ? search(end).best_fitness : pulse_glide_fitness(problem_for(end))(best.best_point);
      // Only CC's cost is wanted here: its trip, not the PnG trace beside it.
      return saving_percent(cost, run_trip(constant_speed_twin(end), 0.0, 0.0).summary.soc_cost());
    };
    r.band_low_saving_percent = at_end(b.drag_low_W, 0.0, false);
    r.band_high_saving_percent = at_end(b.drag_high_W, b.standing_high_W, r.state != GlideMotorState::InverterOn);
  }, o.progress);
  return rows;
}

std::string real_car_png_csv(const std::vector<RealCarPngRow>& rows) {
  std::string out =
      "vehicle,speed_kmh,glide_motor_state,optimizer,pulse_accel_mps2,glide_accel_mps2,png_Wh_per_km,cc_Wh_per_km,"
      "cycle_average_saving_percent,corrected_energy_saving_percent,glide_execution,band_drag_low_W,band_drag_high_W,"
      "band_standing_high_W,band_low_saving_percent,band_high_saving_percent\n";
  // A band not computed is an empty cell, not a number.
  auto cell = [](double x, const char* format) { return std::isnan(x) ? std::string() : fmt::format(fmt::runtime(format), x); };
  for (const RealCarPngRow& r : rows) {
    // (A mixed glide's execution, "mixed: 89 % slide, 11 % drive, 0 % brake", holds commas.)
    out += fmt::format("{},{:.0f},{},{},{:.4f},{:.4f},{:.2f},{:.2f},{:.2f},{:.2f},{},{},{},{},{},{}\n", csv_cell(r.vehicle),
                       r.speed_kmh, glide_motor_state_name(r.state), csv_cell(r.optimizer), r.pulse_accel_mps2,
                       r.glide_accel_mps2, r.png_Wh_per_km, r.cc_Wh_per_km, r.cycle_average_saving_percent,
                       r.corrected_energy_saving_percent, csv_cell(r.glide_execution), cell(r.band_drag_low_W, "{:.0f}"),
                       cell(r.band_drag_high_W, "{:.0f}"), cell(r.band_standing_high_W, "{:.0f}"),
                       cell(r.band_low_saving_percent, "{:.2f}"), cell(r.band_high_saving_percent, "{:.2f}"));
  }
  return out;
}

nlohmann::json real_car_png_json(const std::vector<RealCarPngRow>& rows) {
  nlohmann::json j = nlohmann::json::array();
  for (const RealCarPngRow& r : rows) {
    j.push_back({{"vehicle", r.vehicle},
                 {"speed_kmh", r.speed_kmh},
                 {"glide_motor_state", glide_motor_state_name(r.state)},
                 {"optimizer", r.optimizer},
                 {"pulse_accel_mps2", r.pulse_accel_mps2},
                 {"glide_accel_mps2", r.glide_accel_mps2},
                 {"png_Wh_per_km", r.png_Wh_per_km},
                 {"cc_Wh_per_km", r.cc_Wh_per_km},
                 {"cycle_average_saving_percent", r.cycle_average_saving_percent},
                 {"corrected_energy_saving_percent", r.corrected_energy_saving_percent},
                 {"glide_execution", r.glide_execution}});
    if (!r.band_gap.empty()) j.back()["band_gap"] = r.band_gap;
    if (!std::isnan(r.band_low_saving_percent)) {
      j.back()["band"] = {{"drag_low_W", r.band_drag_low_W},
                          {"drag_high_W", r.band_drag_high_W},
                          {"standing_high_W", r.band_standing_high_W},
                          {"low_saving_percent", r.band_low_saving_percent},
                          {"high_saving_percent", r.band_high_saving_percent}};
    }
  }
  return j;
}

}  // namespace pgaccs

#include "pgaccs/experiments/real_car_png.h"

#include <fmt/format.h>

#include <filesystem>

#include "pgaccs/io/errors.h"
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
  std::vector<RealCarPngRow> rows(jobs.size());
  // Jobs in parallel, each optimiser on one thread: the rows do not depend on the thread count.
  parallel_for(jobs.size(), o.threads, [&](std::size_t k) {
    const Job& j = jobs[k];
    const Scenario trip = trip_for(j);
    PulseGlideProblem p;
    p.trip = trip;
    p.trip.dt_s = o.search_dt_s;
    p.objective = PulseGlideObjective::CycleAverageSocCost;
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
    r.cycle_average_saving_percent =
        100.0 * (cmp.cc.summary.soc_cost() - best.best_fitness) / cmp.cc.summary.soc_cost();
    r.corrected_energy_saving_percent = cmp.corrected_energy_saving_percent;
    r.glide_execution = cmp.png.glide_execution;
  }, o.progress);
  return rows;
}

std::string real_car_png_csv(const std::vector<RealCarPngRow>& rows) {
  std::string out =
      "vehicle,speed_kmh,glide_motor_state,optimizer,pulse_accel_mps2,glide_accel_mps2,png_Wh_per_km,cc_Wh_per_km,"
      "cycle_average_saving_percent,corrected_energy_saving_percent,glide_execution\n";
  for (const RealCarPngRow& r : rows) {
    out += fmt::format("{},{:.0f},{},{},{:.4f},{:.4f},{:.2f},{:.2f},{:.2f},{:.2f},{}\n", r.vehicle, r.speed_kmh,
                       glide_motor_state_name(r.state), r.optimizer, r.pulse_accel_mps2, r.glide_accel_mps2,
                       r.png_Wh_per_km, r.cc_Wh_per_km, r.cycle_average_saving_percent,
                       r.corrected_energy_saving_percent, r.glide_execution);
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
  }
  return j;
}

}  // namespace pgaccs

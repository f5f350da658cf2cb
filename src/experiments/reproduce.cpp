#include "pgaccs/experiments/reproduce.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>

#include "pgaccs/experiments/follow_png.h"
#include "pgaccs/experiments/maneuvers.h"
#include "pgaccs/experiments/png_experiment.h"
#include "pgaccs/experiments/real_car_png.h"
#include "pgaccs/experiments/string_study.h"
#include "pgaccs/experiments/validation.h"
#include "pgaccs/io/optimize_file.h"
#include "pgaccs/io/output.h"
#include "pgaccs/io/scenario_file.h"
#include "pgaccs/sim/simulator.h"
#include "pgaccs/units.h"
#include "pgaccs/version.h"

namespace pgaccs {
namespace {

namespace fs = std::filesystem;

struct Context {
  const ReproduceOptions& o;
  void say(const std::string& s) const {
    if (o.progress) o.progress(s);
  }
  void count(std::size_t done, std::size_t all, const char* unit) const {
    if (o.count) o.count(done, all, unit);
  }
  std::string data(const std::string& rel) const { return (fs::path(o.data_root) / rel).string(); }
  std::string out(const std::string& rel) const { return (fs::path(o.out_dir) / rel).string(); }
};

nlohmann::json run_scenario(const Context& c, const std::string& file, const std::string& dir, RunResult& r,
                            int trace_every = 1) {
  const Scenario s = load_scenario_file(c.data("scenarios/" + file)).scenario;
  RunOptions ro;
  ro.trace_every = trace_every;
  r = simulate(s, ro);
  write_file_atomically(c.out(dir + "/trace.csv"), trace_csv(r.trace));
  nlohmann::json j = summary_json(r.summary);
  j["scenario"] = scenario_json(s);
  write_file_atomically(c.out(dir + "/summary.json"), j.dump(2) + "\n");
  return j;
}

nlohmann::json acc_shape(const RunResult& r, double event_time_s) {
  double a_max_before = 0.0, a_max_after = 0.0, a_min_after = 0.0, v_min_after = 1e9;
  for (const TraceRow& row : r.trace) {
    if (row.t_s < event_time_s) {
      a_max_before = std::max(a_max_before, row.accel_mps2);
    } else {
      a_max_after = std::max(a_max_after, row.accel_mps2);
      a_min_after = std::min(a_min_after, row.accel_mps2);
      v_min_after = std::min(v_min_after, row.v_mps);
    }
  }
  const TraceRow& end = r.trace.back();
  return {{"max_accel_before_event_mps2", a_max_before},
          {"max_accel_after_event_mps2", a_max_after},
          {"min_speed_after_event_kmh", mps_to_kmh(v_min_after)},
          {"min_accel_after_event_mps2", a_min_after},
          {"end_gap_m", end.gap_m},
          {"end_desired_gap_m", end.desired_gap_m},
          {"end_gap_error_m", end.gap_m - end.desired_gap_m},
          {"end_speed_kmh", mps_to_kmh(end.v_mps)},
          {"end_lead_speed_kmh", mps_to_kmh(end.lead_v_mps)}};
}

nlohmann::json run_png(const Context& c, const std::string& file, const std::string& dir, PngExperimentResult& r,
                       OptimizeConfig& config) {
  config = load_optimize_file(c.data("experiments/" + file));
  if (c.o.quick) {
    config.problem.trip.dt_s = 0.05;
    for (double& step : config.grid_coarse_step) step *= 2.0;
    for (double& step : config.grid_fine_step) step *= 2.0;
  }
  r = run_png_experiment(config);
  write_file_atomically(c.out(dir + "/history.csv"), igpso_history_csv(r.igpso));
  write_file_atomically(c.out(dir + "/population.csv"), igpso_population_csv(r.igpso));
  write_file_atomically(c.out(dir + "/png_trace.csv"), trace_csv(r.png_trace.trace));
  write_file_atomically(c.out(dir + "/cc_trace.csv"), trace_csv(r.cc_trace.trace));
  if (r.imposed) write_file_atomically(c.out(dir + "/imposed_trace.csv"), trace_csv(r.imposed_trace.trace));
  nlohmann::json j = png_experiment_json(config, r);
  write_file_atomically(c.out(dir + "/result.json"), j.dump(2) + "\n");
  return j;
}

// C and D read from the best optimum that any run on the paper's fitness found: IGPSO's seed 1
// alone (what `pgaccs optimize` gives) often stops short on a jagged fitness, so the report takes
// the best of it, IGPSO's other seeds and the grid, says which, and keeps seed 1 beside it.
void settle_on_best_optimum(const Context& c, nlohmann::json& block, nlohmann::json* d_block, const std::string& dir,
                            const OptimizeConfig& config, const PngExperimentResult& seed_1, const BaselineStudy& study) {
  Point best = seed_1.igpso.best_point;
  double best_fitness = seed_1.igpso.best_fitness;
  std::string found_by = "IGPSO seed 1";
  for (const OptimizerRun& run : study.runs) {
    if (run.algorithm == "igpso" && run.best_fitness < best_fitness) {
      best = run.best_point;
      best_fitness = run.best_fitness;
      found_by = fmt::format("IGPSO seed {}", run.seed);
    }
  }
  if (study.grid.best_fitness < best_fitness) {
    best = study.grid.best_point;
    best_fitness = study.grid.best_fitness;
    found_by = "the grid";
  }
  int seeds_at_best = 0;
  for (const OptimizerRun& run : study.runs) {
    seeds_at_best += run.algorithm == "igpso" && run.best_fitness <= best_fitness * (1.0 + 0.005) ? 1 : 0;
  }
  block["igpso_seed_1"] = {{"optimum", block["optimum"]}, {"C_optimum_vs_cc", block["C_optimum_vs_cc"]}};
  RunResult png_trace, cc_trace;
  // A serial section: every step traced, the PnG and the CC trip at once on all cores.
  constexpr int kEveryStep = 1, kAllCores = 0;
  const PulseGlideComparison best_vs_cc =
      compare_with_cc(config.report_trip, best[0], best[1], &png_trace, &cc_trace, kEveryStep, kAllCores);
  block["optimum"] = {{"pulse_accel_mps2", best[0]},
                      {"glide_accel_mps2", best[1]},
                      {"fitness_soc_cost", best_fitness},
                      {"found_by", found_by},
                      {"igpso_seeds_within_half_percent", seeds_at_best},
                      {"igpso_seeds", study.seeds}};
  block["C_optimum_vs_cc"] = comparison_json(best_vs_cc);
  write_file_atomically(c.out(dir + "/png_trace.csv"), trace_csv(png_trace.trace));
  write_file_atomically(c.out(dir + "/cc_trace.csv"), trace_csv(cc_trace.trace));
  if (d_block && config.imposed_glide_accel_mps2) {
    RunResult imposed_trace;
    const PulseGlideComparison imposed =
        compare_with_cc(config.report_trip, best[0], *config.imposed_glide_accel_mps2, &imposed_trace, nullptr, kEveryStep,
                        kAllCores);
    nlohmann::json d = comparison_json(imposed);
    d["soc_cost_vs_optimum_percent"] =
        100.0 * (imposed.png.summary.soc_cost() - best_vs_cc.png.summary.soc_cost()) / best_vs_cc.png.summary.soc_cost();
    d["optimum_soc_cost"] = best_vs_cc.png.summary.soc_cost();
    d["pulse_from"] = found_by;
    *d_block = d;
    write_file_atomically(c.out(dir + "/imposed_trace.csv"), trace_csv(imposed_trace.trace));
  }
}

// The vehicle library against the EPA's results (docs/validation.md).
nlohmann::json run_validation_section(const Context& c) {
  ValidationOptions vo;
  vo.vehicles_dir = c.data("vehicles");
  vo.progress = [&c](std::size_t done, std::size_t all) { c.count(done, all, "runs"); };
  const ValidationResult r =
      run_validation(load_validation_reference(c.data("data/validation/epa_2022_unadjusted.csv")), vo);
  write_file_atomically(c.out("validation/validation.csv"), validation_csv(r));
  return validation_json(r);
}

// The paper's question on each library car: PnG against CC at 30-90 km/h, three glide states, and each at
// the two ends of the measured zero-torque loss band (docs/drive-unit-losses.md).
nlohmann::json run_real_car_section(const Context& c) {
  RealCarPngOptions ro;
  ro.vehicles_dir = c.data("vehicles");
  for (const auto& e : fs::directory_iterator(c.data("vehicles"))) {
    const std::string stem = e.path().stem().string();
    if (e.path().extension() == ".toml" && stem != "base_ev" && stem != "dclass_sedan") ro.vehicles.push_back(stem);
  }
  std::sort(ro.vehicles.begin(), ro.vehicles.end());
  if (c.o.quick) {
    ro.vehicles.resize(std::min<std::size_t>(2, ro.vehicles.size()));
    ro.speeds_kmh = {30.0, 90.0};
    ro.search_dt_s = 0.05;
    ro.cmaes_too = false;
  }
  ro.trip_template = load_scenario_file(c.data("scenarios/c_png_trip.toml")).scenario;
  ro.measured_zero_torque_losses =
      load_zero_torque_loss_data(c.data("data/motor_maps/advisor/fits.csv"), c.data("data/validation/epa_2022_road_load.csv"));
  ro.progress = [&c](std::size_t done, std::size_t all) { c.count(done, all, "points"); };
  const std::vector<RealCarPngRow> rows = run_real_car_png(ro);
  write_file_atomically(c.out("real_cars/png_vs_cc.csv"), real_car_png_csv(rows));
  return real_car_png_json(rows);
}

// The maneuver suite, and the trace of the closest call the bare ACC survives.
nlohmann::json run_safety_section(const Context& c) {
  const std::vector<std::string> files = maneuver_files(c.data("scenarios/maneuvers"));
  const std::vector<ManeuverResult> results = run_maneuvers(files);
  write_file_atomically(c.out("safety/maneuvers.csv"), maneuvers_csv(results));
  nlohmann::json j;
  j["maneuvers"] = maneuvers_json(results);
  const ManeuverResult* closest = nullptr;
  for (const ManeuverResult& r : results) {
    if (!r.threat.inside() || r.acc.contact) continue;
    if (!closest || r.acc.min_ttc_s < closest->acc.min_ttc_s) closest = &r;
  }
  if (closest) {
    const RunResult run = simulate(with_safety_layers(closest->file.scenario, false, false, false));
    write_file_atomically(c.out("safety/closest_call_trace.csv"), trace_csv(run.trace));
    j["closest_call"] = {{"maneuver", closest->name},
                         {"description", closest->file.description},
                         {"min_time_to_collision_s", closest->acc.min_ttc_s},
                         {"min_gap_m", closest->acc.min_gap_m}};
  }
  std::vector<std::string> follow;
  for (const std::string& f : files) {
    if (fs::path(f).filename().string().rfind("png_follow_", 0) == 0) follow.push_back(f);
  }
  j["follow_png"] = follow_png_json(run_follow_png(follow));
  return j;
}

}  // namespace

nlohmann::json reproduce_paper(const ReproduceOptions& o) {
  const Context c{o};
  nlohmann::json j;
  j["pgaccs"] = kVersion;
  j["quick"] = o.quick;

  c.say("A1: lead accelerates");
  RunResult a1, a2, b_regen, b_hyd;
  j["A1"] = run_scenario(c, "a1_lead_accelerates.toml", "A1", a1);
  j["A1"]["shape"] = acc_shape(a1, 30.0);
  c.say("A2: cut-in");
  j["A2"] = run_scenario(c, "a2_cut_in.toml", "A2", a2);
  j["A2"]["shape"] = acc_shape(a2, 15.0);

  c.say("B: NEDC with regen and hydraulic only");
  // Traces every 0.1 s: plenty for Figs. 8-9; the runs themselves step at 0.01 s.
  j["B"]["regen_first"] = run_scenario(c, "b_nedc_regen.toml", "B_regen", b_regen, 10);
  j["B"]["hydraulic_only"] = run_scenario(c, "b_nedc_hydraulic.toml", "B_hydraulic", b_hyd, 10);
  const double soc_r = b_regen.summary.soc_cost(), soc_h = b_hyd.summary.soc_cost();
  j["B"]["soc_saving_percent"] = 100.0 * (soc_h - soc_r) / soc_h;
  j["B"]["energy_saving_percent"] =
      100.0 * (b_hyd.summary.energy.battery_net_J() - b_regen.summary.energy.battery_net_J()) / b_hyd.summary.energy.battery_net_J();

  c.say("C and D: IGPSO on the paper's trip fitness");
  PngExperimentResult rc, rca;
  OptimizeConfig cc, cca;
  const nlohmann::json cd = run_png(c, "d_png_regen_glide.toml", "C_D", rc, cc);
  j["C"] = cd;
  j["C"].erase("D_imposed_glide_vs_cc");
  // The run itself is d_png_regen_glide.toml (C's search with D's imposed glide added).
  j["C"]["name"] = "C_png_igpso";
  j["C"]["description"] = "PnG optimised against CC at 30 km/h over 5 km (paper Figs. 10-11); D: the optimum's pulse with a regenerative glide";
  j["D"] = cd["D_imposed_glide_vs_cc"];
  j["D"]["optimum_soc_cost"] = rc.optimum.png.summary.soc_cost();
  {
    // The paper's optimum (a_x1 = 0.6122, a_x2 = -0.0552), the default of the trip file, on our model.
    const Scenario paper_trip = load_scenario_file(c.data("scenarios/c_png_trip.toml")).scenario;
    const PulseGlideParams& pg = paper_trip.controller.pulse_glide;
    const PulseGlideComparison p = compare_with_cc(paper_trip, pg.pulse_accel_mps2, pg.glide_accel_mps2);
    j["C"]["paper_parameters_on_our_model"] = {{"pulse_accel_mps2", pg.pulse_accel_mps2},
                                               {"glide_accel_mps2", pg.glide_accel_mps2},
                                               {"soc_cost", p.png.summary.soc_cost()},
                                               {"soc_saving_percent", p.soc_saving_percent},
                                               {"glide_execution", p.png.glide_execution}};
  }
  c.say("C on the cycle-averaged fitness");
  j["C_cycle_average"] = run_png(c, "c_png_igpso_cycle_average.toml", "C_cycle_average", rca, cca);

  // Baselines: IGPSO over many seeds against the grid on both objectives; pagmo, on fewer seeds,
  // on the smooth objective only (the jagged one is `pgaccs baselines`' job: it takes minutes).
  for (const auto& [key, config] : {std::pair<std::string, const OptimizeConfig*>{"trip_soc_cost", &cc},
                                    {"cycle_average_soc_cost", &cca}}) {
    const int pagmo_seeds = key == "cycle_average_soc_cost" ? o.pagmo_seeds : 0;
    c.say(fmt::format("baselines ({}): grid, IGPSO x {} seeds, pagmo PSO/SGA/DE/CMA-ES x {} seeds", key, o.seeds,
                      pagmo_seeds));
    const BaselineStudy study =
        run_baseline_study(*config, o.seeds, [&c](std::size_t done, std::size_t all) { c.count(done, all, "trips"); }, pagmo_seeds);
    write_file_atomically(c.out("baselines/" + key + "_convergence.csv"), baseline_convergence_csv(study));
    j["baselines"][key] = baseline_study_json(study);
    if (key == "trip_soc_cost") {
      settle_on_best_optimum(c, j["C"], &j["D"], "C_D", cc, rc, study);
    } else {
      settle_on_best_optimum(c, j["C_cycle_average"], nullptr, "C_cycle_average", cca, rca, study);
    }
  }

  // Sensitivity: the optimum's saving as the motor's constant loss and the base speed vary. The
  // glide valley is narrow, so each point takes the better of IGPSO and CMA-ES (one seed each, run
  // in parallel over the points): a miss by one optimiser must not read as physics.
  c.say("sensitivity: constant loss x base speed");
  const std::vector<double> losses = o.quick ? std::vector<double>{0.0, 600.0} : std::vector<double>{0.0, 300.0, 600.0, 1200.0};
  const std::vector<double> speeds = o.quick ? std::vector<double>{30.0, 50.0} : std::vector<double>{30.0, 50.0, 70.0};
  std::vector<OptimizeConfig> points;
  for (double loss_W : losses) {
    for (double vc_kmh : speeds) {
      OptimizeConfig s = cca;
      for (Scenario* trip : {&s.problem.trip, &s.report_trip}) {
        MotorParams& m = trip->vehicle.motor;
        m.loss_model.constant_C_W = loss_W;
        m.losses = LossMap::from_model(m.loss_model, m.torque_max_Nm, m.speed_max_radps);
        trip->controller.set_speed_mps = kmh_to_mps(vc_kmh);
        trip->initial_speed_mps = kmh_to_mps(vc_kmh);
      }
      points.push_back(std::move(s));
    }
  }
  std::vector<OptimizerRun> found(2 * points.size());
  parallel_for(found.size(), 0, [&](std::size_t k) {
    const OptimizeConfig& s = points[k / 2];
    const Fitness f = pulse_glide_fitness(s.problem);
    if (k % 2 == 0) {
      IgpsoParams p = s.igpso;
      p.threads = 1;
      const IgpsoResult r = igpso_minimize(f, s.problem.box, p);
      found[k] = {"igpso", p.seed, r.best_point, r.best_fitness, r.evaluations, {}};
    } else {
      found[k] = run_pagmo("cmaes", f, s.problem.box, s.igpso.swarm_size, s.igpso.iterations - 1, s.igpso.seed);
    }
  }, [&c](std::size_t done, std::size_t all) { c.count(done, all, "optimisations"); });
  nlohmann::json sens = nlohmann::json::array();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const OptimizerRun& best = found[2 * i].best_fitness <= found[2 * i + 1].best_fitness ? found[2 * i] : found[2 * i + 1];
    const Scenario& trip = points[i].report_trip;
    const PulseGlideComparison cmp = compare_with_cc(trip, best.best_point[0], best.best_point[1]);
    sens.push_back({{"constant_loss_W", trip.vehicle.motor.loss_model.constant_C_W},
                    {"base_speed_kmh", mps_to_kmh(trip.controller.set_speed_mps)},
                    {"optimizer", best.algorithm},
                    {"igpso_fitness", found[2 * i].best_fitness},
                    {"cmaes_fitness", found[2 * i + 1].best_fitness},
                    {"pulse_accel_mps2", best.best_point[0]},
                    {"glide_accel_mps2", best.best_point[1]},
                    {"png_soc_cost", cmp.png.summary.soc_cost()},
                    {"cc_soc_cost", cmp.cc.summary.soc_cost()},
                    {"soc_saving_percent", cmp.soc_saving_percent},
                    // The optimum's own measure (whole cycles, no end effects) against CC's SOC cost.
                    {"cycle_average_saving_percent",
                     100.0 * (cmp.cc.summary.soc_cost() - best.best_fitness) / cmp.cc.summary.soc_cost()},
                    {"corrected_energy_saving_percent", cmp.corrected_energy_saving_percent},
                    {"glide_execution", cmp.png.glide_execution}});
  }
  j["sensitivity"] = sens;

  // What the paper's CC figure implies about its pack: road load alone over 5 km at 30 km/h.
  const Scenario trip = load_scenario_file(c.data("scenarios/c_cc_trip.toml")).scenario;
  const RoadLoad load = road_load(trip.vehicle.body, trip.initial_speed_mps, 0.0);
  const double road_J = load.total_N() * trip.stop.distance_m;
  j["paper_checks"] = {{"cc_road_load_energy_Wh", joule_to_wh(road_J)},
                       {"pack_voltage_needed_for_paper_cc_soc_cost_V", road_J / (0.0279 * 25.0 * 3600.0)},
                       {"our_pack_ocv_at_soc_0_9_V", open_circuit_voltage_V(trip.vehicle.battery, 0.9)}};

  c.say("validation: the vehicle library on UDDS and HWFET against the EPA's results");
  j["validation"] = run_validation_section(c);
  c.say("safety: the maneuver suite, the closest call, PnG behind a lead");
  j["safety"] = run_safety_section(c);
  c.say("real cars: IGPSO-optimised PnG against CC, 30-90 km/h, three glide states, the measured zero-torque loss band");
  j["real_cars"] = run_real_car_section(c);
  c.say("strings of cars: a recorded platoon of production ACCs, pulse-and-glide at the head of a string");
  j["strings"] = {{"recorded_platoon", recorded_platoon_study(o.data_root)}, {"png_at_the_head", png_string_study(o.data_root, o.quick)}};

  write_file_atomically(c.out("summary.json"), j.dump(2) + "\n");
  return j;
}

}  // namespace pgaccs

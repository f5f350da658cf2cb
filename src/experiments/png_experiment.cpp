#include "pgaccs/experiments/png_experiment.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "pgaccs/io/output.h"
#include "pgaccs/opt/fitness_pool.h"
#include "pgaccs/units.h"

namespace pgaccs {
namespace {

// A trip's summary (the same keys as summary.json) plus what only a PnG trip has.
nlohmann::json trip_json(const TripFigures& t) {
  nlohmann::json j = summary_json(t.summary);
  j["pulse_accel_mps2"] = t.pulse_accel_mps2;
  j["glide_accel_mps2"] = t.glide_accel_mps2;
  j["end_kinetic_J"] = t.end_kinetic_J;
  j["glide_execution"] = t.glide_execution;
  return j;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

nlohmann::json comparison_json(const PulseGlideComparison& c) {
  return {{"png", trip_json(c.png)},
          {"cc", trip_json(c.cc)},
          {"soc_saving_percent", c.soc_saving_percent},
          {"energy_saving_percent", c.energy_saving_percent},
          {"end_kinetic_difference_J", c.end_kinetic_difference_J},
          {"corrected_energy_saving_percent", c.corrected_energy_saving_percent}};
}

PngExperimentResult run_png_experiment(const OptimizeConfig& c,
                                       const std::function<void(const IgpsoIteration&)>& on_iteration, int trace_every) {
  PngExperimentResult r;
  r.igpso = igpso_minimize(pulse_glide_fitness(c.problem), c.problem.box, c.igpso, on_iteration);
  const double a1 = r.igpso.best_point[0], a2 = r.igpso.best_point[1];
  r.optimum = compare_with_cc(c.report_trip, a1, a2, &r.png_trace, &r.cc_trace, trace_every, c.igpso.threads);
  if (c.imposed_glide_accel_mps2) {
    r.imposed =
        compare_with_cc(c.report_trip, a1, *c.imposed_glide_accel_mps2, &r.imposed_trace, nullptr, trace_every, c.igpso.threads);
  }
  return r;
}

nlohmann::json png_experiment_json(const OptimizeConfig& c, const PngExperimentResult& r) {
  const IgpsoParams& p = c.igpso;
  nlohmann::json j;
  j["name"] = c.name;
  j["description"] = c.description;
  j["trip"] = scenario_json(c.report_trip);
  j["trip"]["distance_m"] = c.report_trip.stop.distance_m;
  j["trip"]["band_kmh"] = mps_to_kmh(c.report_trip.controller.pulse_glide.band_mps);
  j["search"] = {{"pulse_accel_mps2", {c.problem.box.lower[0], c.problem.box.upper[0]}},
                 {"glide_accel_mps2", {c.problem.box.lower[1], c.problem.box.upper[1]}},
                 {"dt_s", c.problem.trip.dt_s}};
  j["igpso"] = {{"swarm_size", p.swarm_size},
                {"iterations", p.iterations},
                {"keep_probability", p.keep_probability},
                {"cross_probability", p.cross_probability},
                {"mutation_probability", p.mutation_probability},
                {"inertia_w", p.inertia_w},
                {"cognitive_c1", p.cognitive_c1},
                {"social_c2", p.social_c2},
                {"velocity_max_fraction", p.velocity_max_fraction},
                {"ga_mutation_sigma_fraction", p.ga_mutation_sigma_fraction},
                {"aggregation_threshold", p.aggregation_threshold},
                {"eq26_scale", p.eq26_scale},
                {"seed", p.seed}};
  j["optimum"] = {{"pulse_accel_mps2", r.igpso.best_point[0]},
                  {"glide_accel_mps2", r.igpso.best_point[1]},
                  {"fitness_soc_cost", r.igpso.best_fitness},
                  {"evaluations", r.igpso.evaluations}};
  j["C_optimum_vs_cc"] = comparison_json(r.optimum);
  if (r.imposed) {
    nlohmann::json d = comparison_json(*r.imposed);
    d["soc_cost_vs_optimum_percent"] =
        100.0 * (r.imposed->png.summary.soc_cost() - r.optimum.png.summary.soc_cost()) / r.optimum.png.summary.soc_cost();
    j["D_imposed_glide_vs_cc"] = d;
  }
  return j;
}

std::string igpso_history_csv(const IgpsoResult& r) {
  std::string out = "iteration,step,evaluations,best_fitness,best_pulse_accel_mps2,best_glide_accel_mps2,"
                    "mean_fitness,aggregation_sigma2,eq26_mutations\n";
  for (const IgpsoIteration& it : r.history) {
    out += fmt::format("{},{},{},{:.9g},{:.9g},{:.9g},{:.9g},{:.6g},{}\n", it.iteration, it.step, it.evaluations,
                       it.best_fitness, it.best_point[0], it.best_point.size() > 1 ? it.best_point[1] : 0.0,
                       it.mean_fitness, it.aggregation_sigma2, it.eq26_mutations);
  }
  return out;
}

std::string igpso_population_csv(const IgpsoResult& r) {
  std::string out = "iteration,particle,x0,x1,fitness\n";
  for (const IgpsoIteration& it : r.history) {
    for (std::size_t i = 0; i < it.positions.size(); ++i) {
      const Point& x = it.positions[i];
      out += fmt::format("{},{},{:.9g},{:.9g},{:.9g}\n", it.iteration, i, x[0], x.size() > 1 ? x[1] : 0.0, it.fitness[i]);
    }
  }
  return out;
}

BaselineStudy run_baseline_study(const OptimizeConfig& c, int seeds,
                                 const std::function<void(std::size_t done, std::size_t all)>& progress, int pagmo_seeds) {
  BaselineStudy s;
  s.seeds = seeds;
  s.pagmo_seeds = pagmo_seeds < 0 ? seeds : pagmo_seeds;
  s.budget = static_cast<long long>(c.igpso.swarm_size) * c.igpso.iterations;
  const Fitness f = pulse_glide_fitness(c.problem);
  // One job per (algorithm, seed), each on one thread, the jobs spread over the cores. Every run
  // is deterministic on its own, so the study does not depend on the thread count.
  std::vector<std::pair<std::string, std::uint64_t>> jobs;
  for (int seed = 1; seed <= std::max(seeds, s.pagmo_seeds); ++seed) {
    if (seed <= seeds) jobs.emplace_back("igpso", static_cast<std::uint64_t>(seed));
    if (seed > s.pagmo_seeds) continue;
    for (const auto& a : pagmo_algorithms()) jobs.emplace_back(a, static_cast<std::uint64_t>(seed));
  }
  // Progress in trips, the unit of work: a run costs its budget and the grid its points, which
  // outnumber a run's trips several times (counted in runs, the grid's time made the first
  // estimate of the time to go ten times too long).
  const auto budget = static_cast<std::size_t>(s.budget);
  if (progress) progress(0, planned_grid_evaluations(c.problem.box, c.grid_coarse_step, c.grid_fine_step) + jobs.size() * budget);
  s.grid = grid_search(f, c.problem.box, c.grid_coarse_step, c.grid_fine_step, c.igpso.threads);
  const auto grid_trips = static_cast<std::size_t>(s.grid.evaluations);
  if (progress) progress(grid_trips, grid_trips + jobs.size() * budget);
  s.runs.resize(jobs.size());
  std::vector<std::size_t> igpso_jobs, pagmo_jobs;
  for (std::size_t k = 0; k < jobs.size(); ++k) (jobs[k].first == "igpso" ? igpso_jobs : pagmo_jobs).push_back(k);
  // Runs done so far, the IGPSO runs first (each phase tells its own count, one call at a time).
  auto runs_done = [&](std::size_t done) {
    if (progress) progress(grid_trips + done * budget, grid_trips + jobs.size() * budget);
  };
  // IGPSO evaluates a swarm at a time, in the lanes: one run a thread.
  parallel_for(igpso_jobs.size(), c.igpso.threads, [&](std::size_t i) {
    const std::size_t index = igpso_jobs[i];
    IgpsoParams p = c.igpso;
    p.seed = jobs[index].second;
    p.threads = 1;
    const IgpsoResult ig = igpso_minimize(f, c.problem.box, p);
    OptimizerRun run{"igpso", p.seed, ig.best_point, ig.best_fitness, ig.evaluations, {}};
    // Best so far per evaluation; IGPSO's steps once per iteration.
    long long done = 0;
    for (const IgpsoIteration& it : ig.history) {
      for (long long k = done; k < it.evaluations; ++k) run.best_so_far.push_back(it.best_fitness);
      done = it.evaluations;
    }
    s.runs[index] = std::move(run);
  }, [&](std::size_t done, std::size_t) { runs_done(done); });
  // pagmo2's algorithms ask for one point at a time: all their runs at once, each on its own
  // thread, their points evaluated together in the lanes (opt/fitness_pool.h). Each run's outcome
  // is what it is alone.
  FitnessPool pool(f, worker_count(c.igpso.threads));
  const Fitness pooled = pool.caller();
  run_pooled(pool, pagmo_jobs.size(), [&](std::size_t i) {
    const std::size_t index = pagmo_jobs[i];
    const auto& [algo, seed] = jobs[index];
    s.runs[index] = run_pagmo(algo, pooled, c.problem.box, c.igpso.swarm_size, c.igpso.iterations - 1, seed);
  }, [&](std::size_t done, std::size_t) { runs_done(igpso_jobs.size() + done); });
  return s;
}

nlohmann::json baseline_study_json(const BaselineStudy& s, double tolerance) {
  nlohmann::json j;
  j["budget_evaluations"] = s.budget;
  j["seeds"] = s.seeds;
  j["pagmo_seeds"] = s.pagmo_seeds;
  j["tolerance"] = tolerance;
  j["grid"] = {{"best_point", s.grid.best_point},
               {"best_fitness", s.grid.best_fitness},
               {"evaluations", s.grid.evaluations},
               {"coarse_step", s.grid.coarse_step},
               {"fine_step", s.grid.fine_step}};
  std::vector<std::string> names{"igpso"};
  for (const auto& n : pagmo_algorithms()) names.push_back(n);
  for (const std::string& n : names) {
    std::vector<double> best;
    int hits = 0;
    long long evals = 0;
    nlohmann::json per_seed = nlohmann::json::array();
    for (const OptimizerRun& r : s.runs) {
      if (r.algorithm != n) continue;
      best.push_back(r.best_fitness);
      evals += r.evaluations;
      const bool hit = r.best_fitness <= s.grid.best_fitness * (1.0 + tolerance);
      hits += hit;
      per_seed.push_back({{"seed", r.seed}, {"best_fitness", r.best_fitness}, {"best_point", r.best_point},
                          {"evaluations", r.evaluations}, {"within_tolerance", hit}});
    }
    if (best.empty()) continue;
    const double mean = std::accumulate(best.begin(), best.end(), 0.0) / static_cast<double>(best.size());
    j["algorithms"][n] = {{"runs", per_seed},
                          {"best", *std::min_element(best.begin(), best.end())},
                          {"worst", *std::max_element(best.begin(), best.end())},
                          {"mean", mean},
                          {"median", median(best)},
                          {"mean_evaluations", static_cast<double>(evals) / static_cast<double>(best.size())},
                          {"within_tolerance_of_grid", hits}};
  }
  return j;
}

std::string baseline_convergence_csv(const BaselineStudy& s) {
  std::string out = "algorithm,seed,evaluation,best_fitness\n";
  for (const OptimizerRun& r : s.runs) {
    for (std::size_t k = 0; k < r.best_so_far.size(); ++k) {
      out += fmt::format("{},{},{},{:.9g}\n", r.algorithm, r.seed, k + 1, r.best_so_far[k]);
    }
  }
  return out;
}

}  // namespace pgaccs

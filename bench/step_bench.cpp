// Full-model step cost over a whole NEDC at dt = 0.01 s (118,000 steps), tracing off and on.
// Run: build/bench/pgaccs_bench --benchmark_filter=Nedc

#include <benchmark/benchmark.h>

#include <array>
#include <filesystem>
#include <fstream>

#include "pgaccs/experiments/random_maneuvers.h"
#include "pgaccs/experiments/sweep.h"
#include "pgaccs/io/optimize_file.h"
#include "pgaccs/io/output.h"
#include "pgaccs/io/paths.h"
#include "pgaccs/io/scenario_file.h"
#include "pgaccs/io/sweep_file.h"
#include "pgaccs/opt/igpso.h"
#include "pgaccs/opt/pulse_glide_problem.h"
#include "pgaccs/scenario/drive_cycle.h"
#include "pgaccs/sim/batch_simulator.h"
#include "pgaccs/sim/platoon.h"
#include "pgaccs/sim/simulator.h"

using namespace pgaccs;

namespace {

Scenario nedc_scenario() {
  Scenario s;
  s.cycle = nedc();
  s.controller.set_speed_mps = 200.0 / 3.6;
  s.dt_s = 0.01;
  return s;
}

// Steps a fresh run to its end as a run that keeps no trace does (no trace row) and returns how
// many steps it took.
long long step_to_end(Simulator& sim) {
  sim.reset();
  long long steps = 0;
  while (!sim.done()) {
    sim.advance();
    ++steps;
  }
  benchmark::DoNotOptimize(sim.summary());
  return steps;
}

// Whole runs of `s` to their end, timed, with the cost per step as a counter.
void time_whole_runs(benchmark::State& state, const Scenario& s) {
  Simulator sim(s);
  long long steps = 0;
  for (auto _ : state) steps += step_to_end(sim);
  state.SetItemsProcessed(steps);
  state.counters["ns_per_step"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_NedcTraceOff(benchmark::State& state) { time_whole_runs(state, nedc_scenario()); }
BENCHMARK(BM_NedcTraceOff)->Unit(benchmark::kMillisecond);

void BM_NedcTraceOn(benchmark::State& state) {
  Simulator sim(nedc_scenario());
  long long steps = 0;
  for (auto _ : state) {
    sim.reset();
    RunResult r = sim.run();
    steps += static_cast<long long>(r.trace.size());
    benchmark::DoNotOptimize(r);
  }
  state.SetItemsProcessed(steps);
}
BENCHMARK(BM_NedcTraceOn)->Unit(benchmark::kMillisecond);

// Writing that trace as trace.csv (118,000 rows of 36 columns), what `pgaccs cycle nedc` spends
// most of its time on.
void BM_NedcTraceCsv(benchmark::State& state) {
  Simulator sim(nedc_scenario());
  const RunResult r = sim.run();
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string csv = trace_csv(r.trace);
    bytes += csv.size();
    benchmark::DoNotOptimize(csv.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(r.trace.size()));
  state.SetBytesProcessed(static_cast<std::int64_t>(bytes));
}
BENCHMARK(BM_NedcTraceCsv)->Unit(benchmark::kMillisecond);

Scenario cruise_with_lead(bool paper_controller) {
  Scenario s;
  if (paper_controller) {  // the first version's controller: CTH law, Table II, the PI's limits, no supervisor
    s.controller.acc.law = AccLaw::PaperCth;
    s.controller.mode_switch.strategy = ModeSwitchStrategy::PaperTableII;
    s.controller.acc_authority.iso15622 = false;
    s.controller.supervisor.warning_enabled = false;
    s.controller.supervisor.driver.enabled = false;
    s.controller.supervisor.aeb.enabled = false;
  }
  s.initial_speed_mps = 80.0 / 3.6;
  s.controller.set_speed_mps = 100.0 / 3.6;
  s.stop.time_s = 600.0;
  OtherVehicle lead;
  lead.entry_gap_m = 35.0;
  lead.speed = SpeedProfile({0.0, 300.0, 600.0}, {22.0, 15.0, 25.0});
  s.traffic.push_back(lead);
  return s;
}

void BM_CruiseWithLead(benchmark::State& state) {
  time_whole_runs(state, cruise_with_lead(false));
}
BENCHMARK(BM_CruiseWithLead)->Unit(benchmark::kMillisecond);

// The same with the first version's controller: what the rest of the step costs now.
void BM_CruiseWithLeadPaperController(benchmark::State& state) {
  time_whole_runs(state, cruise_with_lead(true));
}
BENCHMARK(BM_CruiseWithLeadPaperController)->Unit(benchmark::kMillisecond);

// One PnG trip of experiment C's search (scenarios/c_png_trip.toml at the search's dt = 0.02 s,
// the paper's a_x1, a_x2), one core: the single-car step of the trips that most commands run.
void BM_PngTripStep(benchmark::State& state) {
  Scenario trip = load_scenario_file(std::string(PGACCS_SOURCE_DIR) + "/scenarios/c_png_trip.toml").scenario;
  trip.dt_s = 0.02;
  time_whole_runs(state, trip);
}
BENCHMARK(BM_PngTripStep)->Unit(benchmark::kMillisecond);

// N PnG trips of experiment C's search (dt = 0.02 s), a_x1 and a_x2 spread over the search box as a
// swarm spreads them (seeded), on one core: each car alone (Simulator), and all in the batch
// engine's lanes (BatchSimulator, the widest instruction set here, or PGACCS_SIMD). Items are
// car-steps; the two give the same summaries bit for bit (tests/sim/batch_simulator_test.cpp).
std::vector<Scenario> swarm_of_trips(std::size_t n) {
  Scenario trip = load_scenario_file(std::string(PGACCS_SOURCE_DIR) + "/scenarios/c_png_trip.toml").scenario;
  trip.dt_s = 0.02;
  Random rng(17);
  std::vector<Scenario> cars;
  for (std::size_t k = 0; k < n; ++k) cars.push_back(with_pulse_glide(trip, rng.uniform(0.0, 2.0), rng.uniform(-2.0, 0.0)));
  return cars;
}

// Each car alone, then all in the lanes: items are car-steps.
void time_cars_alone(benchmark::State& state, const std::vector<Scenario>& cars) {
  long long steps = 0;
  for (auto _ : state) {
    for (const Scenario& s : cars) steps += simulate(s, RunOptions::summary_only()).summary.steps;
  }
  state.counters["car_steps_per_s"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}

void time_cars_in_lanes(benchmark::State& state, const std::vector<Scenario>& cars) {
  long long steps = 0, by_own_simulator = 0;
  for (auto _ : state) {
    BatchSimulator batch(cars);
    batch.run();
    for (std::size_t k = 0; k < batch.size(); ++k) steps += batch.car(k).summary().steps;
    by_own_simulator += batch.scalar_steps();
  }
  state.SetLabel(BatchSimulator::instruction_set());
  state.counters["car_steps_per_s"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
  // The share of car-steps handed to the cars' own Simulators (first and last steps, phase changes, ...).
  state.counters["handed_over"] = static_cast<double>(by_own_simulator) / static_cast<double>(std::max(1LL, steps));
}

void BM_PngTripsAlone(benchmark::State& state) { time_cars_alone(state, swarm_of_trips(static_cast<std::size_t>(state.range(0)))); }
// 1-4: a lone car and small batches; 10: one thread's share of the paper's swarm of 20 on two cores;
// 64: the most a share holds.
BENCHMARK(BM_PngTripsAlone)->Arg(1)->Arg(2)->Arg(3)->Arg(4)->Arg(10)->Arg(20)->Arg(64)->Unit(benchmark::kMillisecond);

void BM_PngTripsBatch(benchmark::State& state) { time_cars_in_lanes(state, swarm_of_trips(static_cast<std::size_t>(state.range(0)))); }
BENCHMARK(BM_PngTripsBatch)->Arg(1)->Arg(2)->Arg(3)->Arg(4)->Arg(10)->Arg(20)->Arg(64)->Unit(benchmark::kMillisecond);

// N drive-cycle trips of one car (the default D-class sedan) at dt = 0.01 s, as validation runs
// them: UDDS, HWFET, WLTC class 3b and US06 in turn, each from its own SOC. Alone and in the lanes.
std::vector<Scenario> cycle_trips(std::size_t n) {
  const std::array<DriveCycle, 4> cycles{builtin_cycle("UDDS"), builtin_cycle("HWFET"), builtin_cycle("WLTC3B"), builtin_cycle("US06")};
  std::vector<Scenario> cars;
  for (std::size_t k = 0; k < n; ++k) {
    Scenario s;
    s.cycle = cycles[k % cycles.size()];
    s.controller.set_speed_mps = 200.0 / 3.6;
    s.dt_s = 0.01;
    s.initial_soc = 0.9 - 0.5 * static_cast<double>(k) / static_cast<double>(n);
    cars.push_back(std::move(s));
  }
  return cars;
}

void BM_CycleTripsAlone(benchmark::State& state) { time_cars_alone(state, cycle_trips(static_cast<std::size_t>(state.range(0)))); }
BENCHMARK(BM_CycleTripsAlone)->Arg(1)->Arg(2)->Arg(3)->Arg(4)->Arg(16)->Arg(64)->Unit(benchmark::kMillisecond);

void BM_CycleTripsBatch(benchmark::State& state) { time_cars_in_lanes(state, cycle_trips(static_cast<std::size_t>(state.range(0)))); }
BENCHMARK(BM_CycleTripsBatch)->Arg(1)->Arg(2)->Arg(3)->Arg(4)->Arg(16)->Arg(64)->Unit(benchmark::kMillisecond);

// Experiment C's search: IGPSO with the paper's 20 x 20 on the 5 km PnG trip, all cores.
void BM_IgpsoPaperBudget(benchmark::State& state) {
  const OptimizeConfig c = load_optimize_file(std::string(PGACCS_SOURCE_DIR) + "/experiments/c_png_igpso.toml");
  const Fitness f = pulse_glide_fitness(c.problem);
  long long trips = 0;
  for (auto _ : state) {
    const IgpsoResult r = igpso_minimize(f, c.problem.box, c.igpso);
    trips += r.evaluations;
    benchmark::DoNotOptimize(r.best_fitness);
  }
  state.counters["trips_per_s"] = benchmark::Counter(static_cast<double>(trips), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_IgpsoPaperBudget)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

// A sweep against the same trips run back to back through the library: 1,000 five-kilometre PnG
// trips (a_x1 x a_x2 grid at dt = 0.01 s), both cores. The sweep adds the point bookkeeping, the
// kept point files and the table.
constexpr int kSweepPulses = 40, kSweepGlides = 25;

std::string sweep_file() {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "pgaccs_bench_sweep";
  fs::create_directories(dir);
  const fs::path f = dir / "sweep.toml";
  std::ofstream(f) << "scenario = \"" << PGACCS_SOURCE_DIR << "/scenarios/c_png_trip.toml\"\n"
                   << "[[axis]]\nkey = \"controller.pulse_glide.pulse_accel_mps2\"\nrange = [0.4, 2.0]\nsteps = "
                   << kSweepPulses << "\n[[axis]]\nkey = \"controller.pulse_glide.glide_accel_mps2\"\n"
                   << "range = [-0.3, -0.05]\nsteps = " << kSweepGlides << "\n";
  return f.string();
}

void BM_SweepOfPngTrips(benchmark::State& state) {
  const SweepSpec spec = load_sweep_file(sweep_file());
  const std::string out = (std::filesystem::temp_directory_path() / "pgaccs_bench_sweep" / "out").string();
  for (auto _ : state) {
    std::filesystem::remove_all(out);
    SweepOptions o;
    o.out_dir = out;
    benchmark::DoNotOptimize(run_sweep(spec, o).points);
  }
  state.counters["trips_per_s"] =
      benchmark::Counter(static_cast<double>(kSweepPulses * kSweepGlides), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_SweepOfPngTrips)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2)->Repetitions(3);

void BM_SameTripsBackToBack(benchmark::State& state) {
  const Scenario trip = load_scenario_file(std::string(PGACCS_SOURCE_DIR) + "/scenarios/c_png_trip.toml").scenario;
  std::vector<Scenario> trips;
  for (int i = 0; i < kSweepPulses; ++i) {
    for (int j = 0; j < kSweepGlides; ++j) {
      trips.push_back(with_pulse_glide(trip, 0.4 + 1.6 * i / (kSweepPulses - 1), -0.3 + 0.25 * j / (kSweepGlides - 1)));
    }
  }
  for (auto _ : state) {
    std::vector<double> soc(trips.size());
    parallel_for(trips.size(), 0, [&](std::size_t k) { soc[k] = simulate(trips[k], RunOptions::summary_only()).summary.soc_cost(); });
    benchmark::DoNotOptimize(soc.data());
  }
  state.counters["trips_per_s"] =
      benchmark::Counter(static_cast<double>(trips.size()), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_SameTripsBackToBack)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2)->Repetitions(3);

}  // namespace

// A string of cars for an hour of traffic at dt = 0.05 s (the traffic issue's scale):
// scenarios/platoon_hour.toml, a Model 3 with the safe ACC behind a lead that cruises at 90 km/h
// and dips to 70 km/h every two minutes; no traces kept. Items are vehicle-steps; the second
// argument is the threads (on 2, the cars run as a pipeline, each behind the car ahead).
Scenario hour_of_traffic() { return load_scenario_file(data_root() + "/scenarios/platoon_hour.toml").scenario; }

void BM_PlatoonHour(benchmark::State& state) {
  const Scenario s = hour_of_traffic();
  const std::vector<Scenario> followers(static_cast<std::size_t>(state.range(0)) - 1, s);
  PlatoonOptions o;
  o.keep_traces = false;
  o.threads = static_cast<int>(state.range(1));
  long long steps = 0;
  for (auto _ : state) {
    const PlatoonResult r = run_platoon(s, followers, o);
    for (const PlatoonCar& c : r.cars) steps += c.run.summary.steps;
    benchmark::DoNotOptimize(r.cars.back().speed_deviation_l2);
  }
  state.SetItemsProcessed(steps);
  state.counters["cars"] = static_cast<double>(state.range(0));
  state.counters["threads"] = static_cast<double>(state.range(1));
}
BENCHMARK(BM_PlatoonHour)->Args({10, 1})->Args({100, 1})->Args({10, 2})->Args({100, 2})->Unit(benchmark::kMillisecond)->UseRealTime();

// The random safety population on one thread (`pgaccs maneuvers --random 90 --seed 7 --threads 1`):
// 90 scenarios, ten of each class, each generated, classified on the bare ACC's run (the braking
// search of docs/safety.md), judged, and run with every layer where beyond the authority. Items
// are scenarios.
void BM_RandomManeuvers(benchmark::State& state) {
  RandomManeuverOptions o;
  o.count = 90;
  o.seed = 7;
  o.threads = 1;
  for (auto _ : state) {
    const std::vector<RandomManeuverResult> r = run_random_maneuvers(o);
    benchmark::DoNotOptimize(r.back().threat.needed_decel_mps2);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * 90);
}
BENCHMARK(BM_RandomManeuvers)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();

// The batch engine (sim/batch_simulator.h) gives each car the summary its own Simulator gives, bit
// for bit, on every instruction set: on every shipped scenario, and on a seeded random population
// of free-road trips over the documented class (pulse-and-glide and constant speed, set and
// initial speeds, SOC, PnG slopes and band, time step, stop by distance or time) and of drive-cycle
// trips (built-in cycles and random ones, with stands, on every library car).

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "pgaccs/io/errors.h"
#include "pgaccs/opt/pulse_glide_problem.h"
#include "pgaccs/opt/search_space.h"
#include "pgaccs/sim/batch_simulator.h"
#include "test_util.h"

namespace pgaccs {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> instruction_sets() {
  std::vector<std::string> out;
  for (const char* isa : {"avx512", "avx2", "sse2"}) {
    if (BatchSimulator::use_instruction_set(isa)) out.emplace_back(isa);
  }
  return out;
}

// The random free-road trips: the paper's PnG trip (experiment C) with its settings drawn.
std::vector<Scenario> random_trips(std::uint64_t seed, std::size_t n) {
  const Scenario base = test::shipped("c_png_trip");
  Random rng(seed);
  std::vector<Scenario> cars;
  for (std::size_t k = 0; k < n; ++k) {
    Scenario s = base;
    s.controller.cruise = rng.uniform() < 0.8 ? CruiseMode::PulseAndGlide : CruiseMode::ConstantSpeed;
    s.controller.set_speed_mps = rng.uniform(40.0, 110.0) / 3.6;
    s.controller.pulse_glide.band_mps = rng.uniform(2.0, 10.0) / 3.6;
    s.controller.pulse_glide.pulse_accel_mps2 = rng.uniform(0.05, 1.5);
    s.controller.pulse_glide.glide_accel_mps2 = -rng.uniform(0.0, 0.4);
    s.initial_speed_mps = s.controller.set_speed_mps + rng.uniform(-15.0, 5.0) / 3.6;
    s.initial_soc = rng.uniform(0.3, 0.95);
    if (rng.uniform() < 0.3) {
      s.stop.distance_m = std::numeric_limits<double>::infinity();
      s.stop.time_s = rng.uniform(20.0, 200.0);
    } else {
      s.stop.distance_m = rng.uniform(500.0, 3000.0);
    }
    cars.push_back(s);
  }
  return cars;
}

std::vector<std::string> summaries_alone(const std::vector<Scenario>& cars) {
  std::vector<std::string> out;
  for (const Scenario& s : cars) out.push_back(test::summary_text(simulate(s, RunOptions::summary_only()).summary));
  return out;
}

// Each car of a batch against its summary alone (the cars' names say which differs).
void expect_summaries(const BatchSimulator& batch, const std::vector<std::string>& alone, const std::string& what) {
  ASSERT_EQ(batch.size(), alone.size());
  for (std::size_t k = 0; k < alone.size(); ++k) {
    EXPECT_EQ(test::summary_text(batch.car(k).summary()), alone[k]) << what << ": car " << k << " " << batch.car(k).scenario().name;
  }
}

// On each instruction set the machine has: the cars as one batch, each car's summary its own
// Simulator's; then what the test adds, check(batch, isa).
template <class Check>
void on_every_instruction_set(const std::vector<Scenario>& cars, const std::string& what, Check check) {
  const std::vector<std::string> alone = summaries_alone(cars);
  for (const std::string& isa : instruction_sets()) {
    ASSERT_TRUE(BatchSimulator::use_instruction_set(isa));
    BatchSimulator batch(cars);
    batch.run();
    expect_summaries(batch, alone, what + " " + isa);
    check(batch, isa);
  }
}

// 37 cars with their own stops: the lanes run two registers at a time and a lone last one, and
// fewer of both as the cars finish, one after another.
TEST(BatchSimulator, EachCarsSummaryIsItsOwnSimulatorsBitForBitOnEveryInstructionSet) {
  for (const double dt : {0.01, 0.02}) {
    std::vector<Scenario> cars = random_trips(20261222 + static_cast<std::uint64_t>(dt * 1000), 37);
    for (Scenario& s : cars) s.dt_s = dt;
    on_every_instruction_set(cars, "dt " + std::to_string(dt), [&](const BatchSimulator& batch, const std::string& isa) {
      EXPECT_EQ(batch.lane_cars(), cars.size()) << isa;
      // The lanes did the work: only the first and last steps, phase changes and the like are the
      // cars' own.
      EXPECT_GT(batch.lane_steps(), 20 * batch.scalar_steps()) << isa << " dt " << dt;
    });
  }
}

// Every car of the library, each with its own batch of random trips (PGACCS_BATCH_CARS a car,
// default 9; the note gives the longer run), at a time step drawn per car, on every instruction
// set the machine has.
TEST(BatchSimulator, EveryLibraryCarsRandomTripsInLanesAreTheirOwnSimulators) {
  const char* env = std::getenv("PGACCS_BATCH_CARS");
  const std::size_t per_car = env ? static_cast<std::size_t>(std::max(1, std::atoi(env))) : 9;
  int vehicles = 0;
  Random rng(20261223);
  for (const auto& e : fs::directory_iterator(test::repo_path("vehicles"))) {
    // (base_*.toml hold what the cars extend, not a car.)
    if (e.path().extension() != ".toml" || e.path().stem().string().rfind("base_", 0) == 0) continue;
    const VehicleParams car = load_vehicle_file(e.path().string(), nullptr);
    std::vector<Scenario> cars = random_trips(rng.index(1u << 30), per_car);
    const double dt = std::array<double, 4>{0.005, 0.01, 0.02, 0.05}[rng.index(4)];
    for (Scenario& s : cars) {
      s.vehicle = car;
      s.dt_s = dt;
      s.name = car.name + " " + s.name;
    }
    const std::string why = BatchSimulator::why_not_in_lanes(cars.front(), cars.front());
    on_every_instruction_set(cars, car.name + " dt " + std::to_string(dt), [&](const BatchSimulator& batch, const std::string&) {
      // (A lone car runs alone: it would be slower in the lanes.)
      EXPECT_EQ(batch.lane_cars(), why.empty() && cars.size() > 1 ? cars.size() : 0u) << car.name << ": " << why;
    });
    ++vehicles;
  }
  EXPECT_GE(vehicles, 8);
}

// A cycle outside the catalogue: breakpoints 0.3-5 s apart, stops of random length, speeds up to
// 130 km/h reached at up to 3.5 m/s^2 (beyond what some cars can follow), a start at speed or at
// rest, and either regulation's tolerance.
DriveCycle random_cycle(Random& rng) {
  std::vector<double> t{0.0}, v{rng.uniform() < 0.5 ? 0.0 : rng.uniform(0.0, 30.0)};
  const double end_s = rng.uniform(100.0, 600.0);
  while (t.back() < end_s) {
    const double step_s = rng.uniform(0.3, 5.0);
    double next = 0.0;
    if (rng.uniform() < 0.1 && v.back() < 3.0) {
      next = 0.0;  // stand (or come to rest)
    } else {
      const double a = rng.uniform(0.1, 3.5);
      next = std::clamp(v.back() + rng.uniform(-a, a) * step_s, 0.0, 130.0 / 3.6);
    }
    t.push_back(t.back() + step_s);
    v.push_back(next);
  }
  DriveCycle c;
  c.name = "random";
  c.profile = SpeedProfile(std::move(t), std::move(v));
  if (rng.uniform() < 0.5) c.tolerance.speed_mps = 2.0 * 0.44704;  // 2 mi/h (else 2 km/h)
  return c;
}

// Random drive-cycle trips: each lane its own cycle (a built-in one, or one of random_cycle's),
// whole or cut short (by time or distance), from its own SOC and speed, at a time step drawn per
// batch; every car of the library with its own batch (PGACCS_BATCH_CYCLES trips a car, default 6)
// and, drawn per car, its brake strategy and whether the inverter stays on at zero torque; on
// every instruction set.
std::vector<Scenario> random_cycle_trips(const VehicleParams& library_car, Random& rng, std::size_t n) {
  static const std::vector<std::string> names = builtin_cycle_names();
  const double dt = std::array<double, 4>{0.01, 0.02, 0.05, 0.1}[rng.index(4)];
  VehicleParams car = library_car;
  if (rng.uniform() < 0.25) car.brakes.strategy = BrakeStrategy::HydraulicOnly;
  if (rng.uniform() < 0.25) car.motor.inverter_on_at_zero_torque = !car.motor.inverter_on_at_zero_torque;
  std::vector<Scenario> cars;
  for (std::size_t k = 0; k < n; ++k) {
    Scenario s;
    s.vehicle = car;
    s.cycle = rng.uniform() < 0.5 ? builtin_cycle(names[rng.index(names.size())]) : random_cycle(rng);
    s.name = car.name + " " + s.cycle->name;
    s.dt_s = dt;
    s.initial_soc = rng.uniform(0.2, 0.95);
    s.initial_speed_mps = s.cycle->profile.speed_mps(0.0);
    s.controller.set_speed_mps = rng.uniform() < 0.5 ? std::numeric_limits<double>::quiet_NaN() : kmh_to_mps(200.0);
    if (rng.uniform() < 0.3) s.stop.time_s = rng.uniform(0.2, 1.0) * s.cycle->duration_s();
    if (rng.uniform() < 0.15) s.stop.distance_m = rng.uniform(0.1, 1.0) * s.cycle->distance_m();
    // (A cruise mode has no say on a cycle: the cycle driver follows it.)
    if (rng.uniform() < 0.3) s.controller.cruise = CruiseMode::PulseAndGlide;
    cars.push_back(std::move(s));
  }
  return cars;
}

TEST(BatchSimulator, EveryLibraryCarsRandomDriveCyclesInLanesAreTheirOwnSimulators) {
  const char* env = std::getenv("PGACCS_BATCH_CYCLES");
  const std::size_t per_car = env ? static_cast<std::size_t>(std::max(1, std::atoi(env))) : 6;
  Random rng(20261225);
  int vehicles = 0;
  for (const auto& e : fs::directory_iterator(test::repo_path("vehicles"))) {
    if (e.path().extension() != ".toml" || e.path().stem().string().rfind("base_", 0) == 0) continue;
    const VehicleParams car = load_vehicle_file(e.path().string(), nullptr);
    const std::vector<Scenario> cars = random_cycle_trips(car, rng, per_car);
    const std::string why = BatchSimulator::why_not_in_lanes(cars.front(), cars.front());
    const bool shared = why.empty() && cars.size() > 1;  // (a lone car runs alone)
    on_every_instruction_set(cars, car.name + " dt " + std::to_string(cars.front().dt_s),
                             [&](const BatchSimulator& batch, const std::string& isa) {
                               EXPECT_EQ(batch.lane_cars(), shared ? cars.size() : 0u) << car.name << ": " << why;
                               if (shared) {
                                 EXPECT_GT(batch.lane_steps(), 0) << car.name << " " << isa;
                               }
                             });
    ++vehicles;
  }
  EXPECT_GE(vehicles, 8);
}

// UDDS stands still for a fifth of its time: there the car is held in the lanes (four trips), and only coming to
// rest, the first and last steps and the edges of the tolerance band are the cars' own.
TEST(BatchSimulator, OnACycleTheLanesHoldTheCarAtRest) {
  std::vector<Scenario> cars;
  for (int k = 0; k < 4; ++k) {
    Scenario s = test::shipped("udds_dclass");
    s.initial_soc = 0.5 + 0.1 * k;
    cars.push_back(s);
  }
  on_every_instruction_set(cars, "UDDS", [&](const BatchSimulator& batch, const std::string& isa) {
    EXPECT_EQ(batch.lane_cars(), cars.size()) << isa;
    const Summary s = batch.car(0).summary();
    EXPECT_GT(s.time_hold_s, 0.15 * s.duration_s) << isa;
    EXPECT_LT(static_cast<double>(batch.scalar_steps()), 0.01 * static_cast<double>(batch.lane_steps())) << isa;
  });
}

// "none" (PGACCS_SIMD=none, and the default without AVX2): every car by its own Simulator.
TEST(BatchSimulator, WithoutLanesEveryCarRunsAloneWithItsOwnSummary) {
  const std::vector<Scenario> cars = random_trips(20261224, 5);
  const std::vector<std::string> alone = summaries_alone(cars);
  ASSERT_TRUE(BatchSimulator::use_instruction_set("none"));
  EXPECT_STREQ(BatchSimulator::instruction_set(), "none");
  BatchSimulator batch(cars);
  batch.run();
  EXPECT_EQ(batch.lane_cars(), 0u);
  EXPECT_EQ(batch.lane_steps(), 0);
  expect_summaries(batch, alone, "none");
  ASSERT_TRUE(BatchSimulator::use_instruction_set(instruction_sets().front()));
}

TEST(BatchSimulator, EveryShippedScenarioAloneOrInLanesGivesItsOwnSummary) {
  std::vector<Scenario> cars;
  for (const auto& e : fs::directory_iterator(test::repo_path("scenarios"))) {
    if (e.path().extension() == ".toml") cars.push_back(load_scenario_file(e.path().string()).scenario);
  }
  ASSERT_GE(cars.size(), 14u);
  on_every_instruction_set(cars, "shipped", [](const BatchSimulator& batch, const std::string& isa) {
    // The PnG and CC trips of experiment C; the paper's car, regen first, on the NEDC and UDDS.
    EXPECT_EQ(batch.lane_cars(), 4u) << isa;
  });
}

TEST(BatchSimulator, CarsOfAnotherVehicleRunAloneAndTheReasonIsSaid) {
  const Scenario c = test::shipped("c_png_trip");
  Scenario heavier = c;
  heavier.vehicle.body.mass_kg += 100.0;
  EXPECT_EQ(BatchSimulator::why_not_in_lanes(c, c), "");
  EXPECT_NE(BatchSimulator::why_not_in_lanes(heavier, c), "");
  EXPECT_NE(BatchSimulator::why_not_in_lanes(test::shipped("a1_lead_accelerates"), c), "");
  BatchSimulator batch({c, heavier, c});
  batch.run();
  EXPECT_EQ(batch.lane_cars(), 2u);
  EXPECT_EQ(test::summary_text(batch.car(1).summary()), test::summary_text(simulate(heavier, RunOptions::summary_only()).summary));
  EXPECT_EQ(test::summary_text(batch.car(2).summary()), test::summary_text(batch.car(0).summary()));
}

// Cars alike share lanes group by group, in any order in the batch: a mixed list of two cars and
// their drive-cycle and free-road trips gives every car its own summary.
TEST(BatchSimulator, CarsAlikeShareLanesGroupByGroup) {
  std::vector<Scenario> cars = random_trips(20261226, 12);
  for (std::size_t k = 0; k < cars.size(); k += 3) cars[k].vehicle.body.mass_kg += 300.0;  // a second car
  Random rng(20261227);
  for (const Scenario& s : random_cycle_trips(cars.front().vehicle, rng, 5)) cars.push_back(s);
  Scenario one_of_a_kind = cars[1];
  one_of_a_kind.vehicle.body.road_load.frontal_area_m2 += 0.1;
  cars.push_back(one_of_a_kind);
  std::reverse(cars.begin(), cars.end());
  on_every_instruction_set(cars, "mixed", [&](const BatchSimulator& batch, const std::string& isa) {
    // The four heavier trips, the eight others and the cycles share lanes, group by group; the one
    // of a kind runs alone.
    EXPECT_EQ(batch.lane_cars(), cars.size() - 1) << isa;
  });
}

// A car that would be alone in the lanes runs alone (one register's step costs more than one car's),
// and so does the last car left in them: the same summaries either way.
TEST(BatchSimulator, ALoneCarRunsAloneAndTheLastCarFinishesAlone) {
  const Scenario c = test::shipped("c_png_trip");
  BatchSimulator one({c});
  one.run();
  EXPECT_EQ(one.lane_cars(), 0u);
  EXPECT_EQ(one.lane_steps(), 0);
  EXPECT_EQ(test::summary_text(one.car(0).summary()), test::summary_text(simulate(c, RunOptions::summary_only()).summary));
  Scenario longer = c;
  longer.stop.distance_m = 2.0 * c.stop.distance_m;
  BatchSimulator two({c, longer});
  two.run();
  EXPECT_EQ(two.lane_cars(), 2u);
  // The longer trip's second half is its own.
  EXPECT_GT(two.scalar_steps(), one.car(0).summary().steps / 2);
  EXPECT_EQ(test::summary_text(two.car(0).summary()), test::summary_text(one.car(0).summary()));
  EXPECT_EQ(test::summary_text(two.car(1).summary()), test::summary_text(simulate(longer, RunOptions::summary_only()).summary));
}

// The PnG fitness in lanes is evaluate_pulse_glide's, point by point, over experiment C's search box
// (where glides steeper than the slide brake, and pulses of 2 m/s^2 change phase every second), on
// both objectives, and evaluate_batch gives the same values on 1 and 2 threads.
TEST(BatchSimulator, PulseGlideFitnessInLanesIsTheSingleTripsOverTheSearchBox) {
  PulseGlideProblem p;
  p.trip = test::shipped("c_png_trip");
  p.trip.dt_s = 0.02;
  Random rng(4711);
  std::vector<Point> xs;
  for (int k = 0; k < 45; ++k) xs.push_back({rng.uniform(0.0, 2.0), rng.uniform(-2.0, 0.0)});
  for (const PulseGlideObjective objective : {PulseGlideObjective::TripSocCost, PulseGlideObjective::CycleAverageSocCost}) {
    p.objective = objective;
    const std::vector<PulseGlideOutcome> lanes = evaluate_pulse_glide_batch(p, xs.data(), xs.size());
    int feasible = 0;
    for (std::size_t k = 0; k < xs.size(); ++k) {
      const PulseGlideOutcome one = evaluate_pulse_glide(p, xs[k][0], xs[k][1]);
      EXPECT_EQ(lanes[k].fitness, one.fitness) << k;
      EXPECT_EQ(lanes[k].feasible, one.feasible) << k;
      EXPECT_EQ(test::summary_text(lanes[k].summary), test::summary_text(one.summary)) << k;
      feasible += one.feasible;
    }
    EXPECT_GT(feasible, 10);
    const Fitness f = pulse_glide_fitness(p);
    EXPECT_EQ(evaluate_batch(f, xs, 1), evaluate_batch(f, xs, 2));
    EXPECT_EQ(evaluate_batch(f, xs, 1)[7], evaluate_pulse_glide(p, xs[7][0], xs[7][1]).fitness);
  }
}

// A misspelt PGACCS_SIMD is refused (exit 2, naming the setting and what it may be), not taken
// for the default.
TEST(BatchSimulator, AnUnknownInstructionSetSettingIsRefused) {
  const std::string err = testing::TempDir() + "pgaccs_simd_err.txt";
  ASSERT_EQ(setenv("PGACCS_SIMD", "avx1024", 1), 0);
  const int code = test::run_cli_argv({"vehicles"}, err);
  unsetenv("PGACCS_SIMD");
  EXPECT_EQ(code, 2);
  std::ifstream in(err);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("PGACCS_SIMD = \"avx1024\" must be one of avx512, avx2, sse2, none"), std::string::npos) << text;
  EXPECT_THROW(
      {
        setenv("PGACCS_SIMD", "avx1024", 1);
        try {
          BatchSimulator::check_environment();
        } catch (...) {
          unsetenv("PGACCS_SIMD");
          throw;
        }
      },
      InputError);
  EXPECT_EQ(std::getenv("PGACCS_SIMD"), nullptr);
  BatchSimulator::check_environment();  // unset: fine
}

}  // namespace
}  // namespace pgaccs

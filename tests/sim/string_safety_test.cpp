// Strings of safe ACCs behind a lead that brakes hard, over a seeded population (each car any of
// the library's, the paper's or the EPA list's, at a random time gap, on a road of random grip, at
// 50 Hz): each car's threat is the car ahead as it drove, classified from kinematics as a lone
// car's would be (docs/safety.md); inside the authority no car of the string may touch the one
// ahead; the same with every car a PGACCS (pulse-and-glide). CI runs PGACCS_RANDOM_BRAKING_STRINGS
// (default 30 each); the documented longer run is
//   PGACCS_RANDOM_BRAKING_STRINGS=2000 ./build/tests/pgaccs_tests --gtest_filter='StringSafety.*'

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <cstdlib>
#include <random>

#include "pgaccs/experiments/maneuvers.h"
#include "pgaccs/io/library.h"
#include "pgaccs/io/scenario_file.h"
#include "pgaccs/sim/platoon.h"
#include "test_util.h"

using namespace pgaccs;

namespace {

int population(int fallback) { return test::population_size("PGACCS_RANDOM_BRAKING_STRINGS", fallback); }
using test::uniform;

// Follower k of the string as a lone car: the car ahead's recorded speed as its lead, entering at
// its starting gap (what run_platoon gives it).
Scenario as_lone_car(const Scenario& follower, const PlatoonCar& ahead, const PlatoonCar& car, double stop_time_s) {
  Scenario s = follower;
  s.initial_speed_mps = car.initial_speed_mps;
  s.stop.time_s = stop_time_s;
  s.on_collision = CollisionResponse::Stop;
  OtherVehicle lead;
  lead.name = ahead.name;
  lead.length_m = ahead.length_m;
  lead.entry_gap_m = car.initial_gap_m;
  std::vector<double> t{0.0}, v{ahead.initial_speed_mps};
  for (const TraceRow& r : ahead.run.trace) {
    t.push_back(r.t_s);
    v.push_back(r.v_mps);
  }
  lead.speed = SpeedProfile(std::move(t), std::move(v));
  s.traffic = {lead};
  return s;
}

// The population: n strings from `seed0` on, each of five cars whose controller `controller` may
// change (the safe ACC by default). Inside the authority no car may touch the one ahead.
template <class Controller>
void expect_no_string_contact_inside(int n, std::uint64_t seed0, Controller controller) {
  // The cars: the library's and the paper's by name, and every car pgaccs builds from the EPA's
  // 2022 list by file (docs/validation.md, "The whole EPA list").
  std::vector<std::string> vehicles{"preset = \"dclass_sedan\""};
  for (const LibraryVehicle& l : library_vehicles()) vehicles.push_back(fmt::format("preset = \"{}\"", l.name));
  for (const std::string& car : test::epa_fleet_cars()) vehicles.push_back(fmt::format("file = \"{}\"", car));
  int inside = 0, beyond = 0;
  for (int i = 0; i < n; ++i) {
    std::mt19937_64 rng(seed0 + static_cast<std::uint64_t>(i));
    const double v = uniform(rng, 8.0, 36.0), decel = uniform(rng, 2.0, 9.0), t0 = uniform(rng, 3.0, 12.0);
    const double mu = uniform(rng, 0.3, 0.9);
    const bool to_stop = uniform(rng, 0.0, 1.0) < 0.6;
    const double v_end = to_stop ? 0.0 : v * uniform(rng, 0.3, 0.7);
    std::vector<Scenario> cars;
    std::string drawn = fmt::format("seed {} index {}: v {:.3f} m/s braking at {:.3f} m/s^2 at {:.3f} s to {:.3f} m/s, mu {:.3f}; cars",
                                    seed0 + static_cast<std::uint64_t>(i), i, v, decel, t0, v_end, mu);
    for (int k = 0; k < 5; ++k) {
      const std::string& vehicle = vehicles[std::uniform_int_distribution<std::size_t>(0, vehicles.size() - 1)(rng)];
      const std::string text = fmt::format("[simulation]\ndt_s = 0.02\nstop_time_s = 60\n[vehicle]\n{}\n"
                                           "[start]\nspeed_kmh = 50\n[controller]\nset_speed_kmh = 100\n", vehicle);
      Scenario s = load_scenario_text(text, "car.toml", test::repo_path("scenarios")).scenario;
      s.road.tyre.friction_coefficient = mu;
      const double h = uniform(rng, 1.0, 2.5);
      s.controller.acc.time_headway_s = h;
      s.controller.set_speed_mps = v + 5.0;
      drawn += fmt::format(" {} at {:.3f} s{};", vehicle, h, controller(s, rng));
      cars.push_back(s);
    }
    Scenario first = cars.front();
    first.initial_speed_mps = v;
    first.stop.time_s = t0 + (v - v_end) / decel + 20.0;
    OtherVehicle lead;
    lead.name = "lead";
    lead.speed = SpeedProfile({0.0, t0, t0 + (v - v_end) / decel}, {v, v, v_end});
    lead.entry_gap_m = steady_following_gap_m(first.controller.car_following, first.controller.acc, first.controller.set_speed_mps, v);
    first.traffic = {lead};
    const bool first_inside = classify_threat(first).inside();
    (first_inside ? inside : beyond) += 1;
    const PlatoonResult r = run_platoon(first, {cars.begin() + 1, cars.end()}, {});
    if (first_inside) {
      EXPECT_FALSE(r.cars[0].run.summary.collision) << drawn << ": car 1 inside the authority";
    }
    for (std::size_t k = 1; k < r.cars.size(); ++k) {
      const Scenario lone = as_lone_car(cars[k], r.cars[k - 1], r.cars[k], first.stop.time_s);
      const bool in = classify_threat(lone).inside();
      (in ? inside : beyond) += 1;
      if (in) {
        EXPECT_FALSE(r.cars[k].run.summary.collision) << drawn << ": car " << k + 1 << " inside the authority";
      }
    }
  }
  ::testing::Test::RecordProperty("cars_inside", inside);
  ::testing::Test::RecordProperty("cars_beyond", beyond);
  EXPECT_GT(inside, 3 * n) << "too few cars inside the authority to say anything";
}

TEST(StringSafety, NoFollowerInsideTheAuthorityTouchesBehindALeadThatBrakesHard) {
  expect_no_string_contact_inside(population(30), 5000, [](Scenario&, std::mt19937_64&) { return std::string(); });
}

// The same with every car a PGACCS: pulse-and-glide cruise and PnG behind the car ahead, a pulse
// of 0.3-1.5 m/s^2, and in a third of the cars a radar latency of 0-0.3 s.
TEST(StringSafety, NoPgaccsInsideTheAuthorityTouchesBehindALeadThatBrakesHard) {
  expect_no_string_contact_inside(population(30), 9000, [](Scenario& s, std::mt19937_64& rng) {
    s.controller.cruise = CruiseMode::PulseAndGlide;
    s.controller.follow_pulse_glide.enabled = true;
    s.controller.pulse_glide.pulse_accel_mps2 = uniform(rng, 0.3, 1.5);
    if (uniform(rng, 0.0, 1.0) < 0.3) s.controller.radar.latency_s = uniform(rng, 0.0, 0.3);
    return fmt::format(", PnG pulsing at {:.3f} m/s^2, latency {:.3f} s", s.controller.pulse_glide.pulse_accel_mps2,
                       s.controller.radar.latency_s);
  });
}

}  // namespace

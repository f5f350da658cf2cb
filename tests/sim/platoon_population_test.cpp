// Strings over a seeded population: random leads (a dip of random depth, rate and length at a
// random speed) behind strings of five cars, a third of them safe ACCs only, the rest random drivers
// (pgaccs's safe ACC, the IDM, the production-ACC model), each at a random time gap. For every string: every car's energy books close, its norms are
// finite, no car gets through the one ahead without a recorded contact, and strings of safe ACCs
// never touch. And over random frequencies, gaps, lags and speeds the production-ACC model's
// measured amplification of a small sinusoid is its transfer function's magnitude within 2 %.
// CI runs PGACCS_RANDOM_STRINGS (default 40); the documented longer run is
//   PGACCS_RANDOM_STRINGS=1000 ./build/tests/pgaccs_tests --gtest_filter='PlatoonPopulation.*'
// A failure prints the seed and index and the drawn values, enough to rebuild the string.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>

#include "pgaccs/ctrl/car_following.h"
#include "pgaccs/sim/platoon.h"
#include "test_util.h"

using namespace pgaccs;

namespace {

int population(int fallback) { return test::population_size("PGACCS_RANDOM_STRINGS", fallback); }
using test::uniform;

TEST(PlatoonPopulation, EveryStringKeepsItsBooksAndItsOrder) {
  const Scenario base = test::shipped("platoon_dip");
  const int n = population(40);
  int safe_strings = 0;
  for (int i = 0; i < n; ++i) {
    std::mt19937_64 rng(1000 + static_cast<std::uint64_t>(i));
    const double v = uniform(rng, 12.0, 33.0), depth = uniform(rng, 1.0, std::min(8.0, v - 2.0));
    const double rate = uniform(rng, 0.3, 2.0), hold = uniform(rng, 0.0, 15.0), t0 = 10.0;
    const double ramp = depth / rate;
    std::vector<Scenario> cars;
    const bool all_safe = i % 3 == 0;  // a third of the strings are safe ACCs only, the rest mixed
    std::string drawn = fmt::format("seed {} index {}: v {:.2f} m/s, dip {:.2f} m/s at {:.2f} m/s^2, hold {:.1f} s; cars", 1000 + i, i,
                                    v, depth, rate, hold);
    for (int k = 0; k < 5; ++k) {
      Scenario s = base;
      const int law = all_safe ? 0 : std::uniform_int_distribution<int>(0, 2)(rng);
      const double h = uniform(rng, 1.0, 2.5);
      s.controller.car_following.model = law == 0 ? CarFollowingModel::Pgaccs : law == 1 ? CarFollowingModel::Idm : CarFollowingModel::LinearAcc;
      s.controller.acc.time_headway_s = s.controller.car_following.idm.time_headway_s =
          s.controller.car_following.linear_acc.time_headway_s = h;
      s.controller.set_speed_mps = v + 8.0;
      drawn += fmt::format(" {}@{:.2f}s", law, h);
      cars.push_back(s);
    }
    Scenario first = cars.front();
    first.initial_speed_mps = v;
    first.stop.time_s = t0 + 2.0 * ramp + hold + 40.0;
    first.traffic.front().speed = SpeedProfile({0.0, t0, t0 + ramp, t0 + ramp + hold, t0 + 2.0 * ramp + hold}, {v, v, v - depth, v - depth, v});
    first.traffic.front().entry_gap_m =
        steady_following_gap_m(first.controller.car_following, first.controller.acc, first.controller.set_speed_mps, v);
    PlatoonOptions o;
    const PlatoonResult r = run_platoon(first, {cars.begin() + 1, cars.end()}, o);
    for (std::size_t k = 0; k < r.cars.size(); ++k) {
      const PlatoonCar& c = r.cars[k];
      const Summary& m = c.run.summary;
      EXPECT_LT(std::abs(m.energy_balance_residual()), 1e-6) << drawn << " car " << k + 1;
      EXPECT_TRUE(std::isfinite(c.speed_deviation_l2) && std::isfinite(c.speed_deviation_linf)) << drawn;
      for (const TraceRow& row : c.run.trace) {
        if (row.lead_detected && row.gap_m < 0.0) {
          EXPECT_TRUE(m.collision) << drawn << " car " << k + 1 << " through the car ahead at " << row.t_s;
          break;
        }
      }
      if (all_safe) {
        EXPECT_FALSE(m.collision) << drawn << " car " << k + 1;
      }
    }
    safe_strings += all_safe ? 1 : 0;
  }
  RecordProperty("strings", n);
  RecordProperty("all_safe_acc_strings", safe_strings);
}

// Car k + 1 of a string on threads steps only where its look-ups of the car ahead's record find
// what they would in the whole record; so every car gets the same bits as car after car. Strings of
// 2-12 random drivers at a random step (0.01-0.1 s, so the hand-overs fall anywhere; every third
// car at a step of its own, so its look-ups fall between the points of the car ahead), behind a
// dipping lead, on a free road, on a drive cycle, stopping at a distance before its stop time (the
// followers learn their stop when the first car ends), or at a distance only (which runs car after
// car), on 2, 3 or 5 threads.
TEST(PlatoonPopulation, OnThreadsEveryCarGetsTheBitsItGetsCarAfterCar) {
  const Scenario base = test::shipped("platoon_dip");
  const Scenario cycle = test::shipped("b_nedc_regen");
  const int n = std::max(6, population(40) / 2);
  const double steps[] = {0.01, 0.02, 0.05, 0.1};
  const int threads[] = {2, 3, 5};
  for (int i = 0; i < n; ++i) {
    std::mt19937_64 rng(9000 + static_cast<std::uint64_t>(i));
    const int kind = i % 5;  // 0 a dipping lead, 1 a free road, 2 a drive cycle, 3 a distance before the time, 4 a distance
    const double v = uniform(rng, 12.0, 30.0), depth = uniform(rng, 1.0, 6.0), dt = steps[std::uniform_int_distribution<int>(0, 3)(rng)];
    const int cars = std::uniform_int_distribution<int>(2, 12)(rng);
    std::vector<Scenario> string;
    std::string drawn = fmt::format("seed {} kind {}: v {:.2f} m/s, dip {:.2f} m/s, dt {} s, {} cars:", 9000 + i, kind, v, depth, dt, cars);
    for (int k = 0; k < cars; ++k) {
      Scenario s = base;
      const int law = std::uniform_int_distribution<int>(0, 2)(rng);
      s.controller.car_following.model = law == 0 ? CarFollowingModel::Pgaccs : law == 1 ? CarFollowingModel::Idm : CarFollowingModel::LinearAcc;
      s.controller.acc.time_headway_s = s.controller.car_following.linear_acc.time_headway_s = uniform(rng, 1.0, 2.5);
      s.controller.set_speed_mps = v + 8.0;
      s.dt_s = k % 3 == 2 ? steps[std::uniform_int_distribution<int>(0, 3)(rng)] : dt;  // (some on a grid of their own)
      drawn += fmt::format(" {}@{}s", law, s.dt_s);
      string.push_back(s);
    }
    Scenario first = string.front();
    first.initial_speed_mps = v;
    first.stop.time_s = uniform(rng, 40.0, 90.0);
    first.traffic.front().speed = SpeedProfile({0.0, 10.0, 10.0 + depth, 20.0, 20.0 + depth}, {v, v, v - depth, v - depth, v});
    first.traffic.front().entry_gap_m =
        steady_following_gap_m(first.controller.car_following, first.controller.acc, first.controller.set_speed_mps, v);
    if (kind == 1) first.traffic.clear();
    if (kind == 2) {
      first = cycle;
      first.dt_s = dt;
    }
    if (kind == 3) first.stop.distance_m = 0.6 * v * first.stop.time_s;  // reached before the stop time
    if (kind == 4) first.stop = {std::numeric_limits<double>::infinity(), uniform(rng, 500.0, 1500.0)};
    const std::vector<Scenario> followers(string.begin() + 1, string.end());
    PlatoonOptions alone;
    alone.keep_traces = i % 2 == 0;
    const PlatoonResult expected = run_platoon(first, followers, alone);
    PlatoonOptions on = alone;
    on.threads = threads[i % 3];
    std::size_t reported = 0;
    on.progress = [&](std::size_t done, std::size_t all) {
      EXPECT_EQ(done, reported + 1) << drawn;
      EXPECT_EQ(all, expected.cars.size()) << drawn;
      reported = done;
    };
    const PlatoonResult got = run_platoon(first, followers, on);
    EXPECT_EQ(reported, expected.cars.size()) << drawn;
    ASSERT_EQ(got.cars.size(), expected.cars.size()) << drawn;
    EXPECT_EQ(platoon_csv(got), platoon_csv(expected)) << drawn;
    for (std::size_t k = 0; k < got.cars.size(); ++k) {
      const PlatoonCar& a = got.cars[k];
      const PlatoonCar& b = expected.cars[k];
      EXPECT_EQ(test::summary_text(a.run.summary), test::summary_text(b.run.summary)) << drawn << " car " << k + 1;
      EXPECT_EQ(a.speed_deviation_l2, b.speed_deviation_l2) << drawn << " car " << k + 1;
      EXPECT_EQ(a.speed_deviation_linf, b.speed_deviation_linf) << drawn << " car " << k + 1;
      ASSERT_EQ(a.run.trace.size(), b.run.trace.size()) << drawn << " car " << k + 1;
      for (std::size_t j = 0; j < a.run.trace.size(); ++j) {
        const TraceRow &x = a.run.trace[j], &y = b.run.trace[j];
        ASSERT_TRUE(x.t_s == y.t_s && x.x_m == y.x_m && x.v_mps == y.v_mps && x.gap_m == y.gap_m && x.lead_v_mps == y.lead_v_mps &&
                    x.accel_cmd_mps2 == y.accel_cmd_mps2 && x.battery_power_W == y.battery_power_W)
            << drawn << " car " << k + 1 << " row " << j;
      }
    }
    EXPECT_EQ(got.lead_speed_deviation_l2, expected.lead_speed_deviation_l2) << drawn;
    if (kind == 3) {
      EXPECT_LT(expected.cars.front().run.summary.duration_s, first.stop.time_s - dt) << drawn;  // (cut short)
    }
  }
  RecordProperty("strings", n);
}

TEST(PlatoonPopulation, TheProductionAccModelsGainIsItsTransferFunction) {
  Scenario base = test::shipped("platoon_dip");
  base.controller.car_following.model = CarFollowingModel::LinearAcc;
  // The transfer function is the law's with a car that does what it is asked. The drive/brake
  // decision's coast band (a_0 = 0.05 m/s^2 around the coasting deceleration, paper eq. 20) is a
  // dead zone: where the command swings through it the car coasts instead, and near resonance
  // that moves the gain by up to 12 % on this population (8 of 100 beyond 2 %; docs/platoon.md).
  // So the band is closed here; the shipped cases with it are in platoon_test.cpp.
  base.controller.drive_brake.buffer_mps2 = 0.0;
  const int n = std::max(1, population(40) / 4);
  for (int i = 0; i < n; ++i) {
    std::mt19937_64 rng(5000 + static_cast<std::uint64_t>(i));
    Scenario s = base;
    LinearAccParams& p = s.controller.car_following.linear_acc;
    p.time_headway_s = uniform(rng, 1.0, 2.5);
    p.response_lag_s = uniform(rng, 0.0, 0.8);
    const double omega = uniform(rng, 0.1, 1.2), v = uniform(rng, 15.0, 30.0), amplitude = 0.2;
    const double duration = 100.0 + 4 * 2.0 * M_PI / omega;
    std::vector<double> t, speed;
    for (double ts = 0.0; ts <= duration + 1e-9; ts += 0.05) {
      t.push_back(ts);
      speed.push_back(v + amplitude * std::sin(omega * ts));
    }
    s.traffic.front().speed = SpeedProfile(std::move(t), std::move(speed));
    s.traffic.front().entry_gap_m = steady_following_gap_m(s.controller.car_following, s.controller.acc, 40.0, v);
    s.controller.set_speed_mps = v + 10.0;
    s.initial_speed_mps = v;
    s.stop.time_s = duration;
    const PlatoonResult string = run_platoon(s, {});
    const auto& trace = string.cars.front().run.trace;
    // Fourier amplitude at omega over the last four periods, follower over lead.
    const double t_from = duration - 4 * 2.0 * M_PI / omega;
    double af = 0, bf = 0, al = 0, bl = 0, t_prev = 0.0;
    for (const TraceRow& r : trace) {
      const double dt = r.t_s - t_prev;
      t_prev = r.t_s;
      if (r.t_s <= t_from) continue;
      af += (r.v_mps - v) * std::sin(omega * r.t_s) * dt;
      bf += (r.v_mps - v) * std::cos(omega * r.t_s) * dt;
      al += (r.lead_v_mps - v) * std::sin(omega * r.t_s) * dt;
      bl += (r.lead_v_mps - v) * std::cos(omega * r.t_s) * dt;
    }
    const double measured = std::hypot(af, bf) / std::hypot(al, bl), expected = linear_acc_string_gain(p, omega);
    EXPECT_NEAR(measured / expected, 1.0, 0.02) << "seed " << 5000 + i << ": h " << p.time_headway_s << " s, lag "
                                                << p.response_lag_s << " s, omega " << omega << ", v " << v;
  }
}

}  // namespace

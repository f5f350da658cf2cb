// A string of controlled cars: each follower sees the car ahead exactly where it was (the recorded
// lead is exact), every car's books close, the disturbance norms are what they say, and the safe
// ACC damps a gentle dip from car to car.

#include "pgaccs/sim/platoon.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <vector>

#include "pgaccs/ctrl/car_following.h"
#include "pgaccs/io/errors.h"
#include "pgaccs/io/output.h"
#include "test_util.h"

using namespace pgaccs;

namespace {

TEST(Platoon, EachFollowerSeesTheCarAheadWhereItWas) {
  const Scenario s = test::shipped("platoon_dip");
  const PlatoonResult r = run_platoon(s, {s, s});
  ASSERT_EQ(r.cars.size(), 3u);
  for (std::size_t k = 1; k < r.cars.size(); ++k) {
    const auto& ahead = r.cars[k - 1].run.trace;
    const auto& me = r.cars[k].run.trace;
    ASSERT_EQ(ahead.size(), me.size());  // the same duration, step for step
    for (std::size_t i = 0; i < me.size(); ++i) {
      ASSERT_TRUE(me[i].lead_detected) << i;
      // Both start at x = 0 in their own frame: the gap is the start gap plus what each travelled.
      EXPECT_NEAR(me[i].gap_m, r.cars[k].initial_gap_m + ahead[i].x_m - me[i].x_m, 1e-6) << "car " << k + 1 << " row " << i;
    }
  }
}

TEST(Platoon, BooksCloseAndTheLeadsNormsAreTheClosedFormOfItsDip) {
  const Scenario s = test::shipped("platoon_dip");
  const PlatoonResult r = run_platoon(s, {s});
  for (const PlatoonCar& c : r.cars) {
    EXPECT_LT(std::abs(c.run.summary.energy_balance_residual()), 1e-6) << c.name;
    EXPECT_FALSE(c.run.summary.collision);
    EXPECT_GT(c.speed_deviation_linf, 0.5) << c.name;  // every car felt the dip
  }
  // The lead dips by d = 6 mi/h over T = 5.364 s, holds 10 s and comes back over T: e(t) is d t/T
  // on each ramp, so the integral of e^2 is d^2 (2 T / 3 + 10), and its L-infinity norm is d.
  const double d = 100.0 / 3.6 - 90.344 / 3.6, T = 5.364;
  EXPECT_NEAR(r.lead_speed_deviation_l2, d * std::sqrt(2.0 * T / 3.0 + 10.0), 2e-3);
  EXPECT_NEAR(r.lead_speed_deviation_linf, d, 1e-9);
  EXPECT_DOUBLE_EQ(r.cars[1].amplification_l2, r.cars[1].speed_deviation_l2 / r.cars[0].speed_deviation_l2);
  EXPECT_DOUBLE_EQ(r.string_amplification_l2, r.cars.back().speed_deviation_l2 / r.lead_speed_deviation_l2);
}

TEST(Platoon, TheSafeAccDampsAGentleDipFromCarToCar) {
  const Scenario s = test::shipped("platoon_dip");
  const PlatoonResult r = run_platoon(s, std::vector<Scenario>(5, s));
  for (const PlatoonCar& c : r.cars) {
    EXPECT_LT(c.amplification_l2, 1.0) << c.name;
    EXPECT_LT(c.amplification_linf, 1.0) << c.name;
    EXPECT_GT(c.run.summary.min_gap_m, 0.8 * c.initial_gap_m) << c.name;
  }
  EXPECT_FALSE(r.any_collision());
}

TEST(Platoon, ALeadStandingStillGivesNoRatio) {
  Scenario s = test::shipped("platoon_dip");
  s.traffic.front().speed = SpeedProfile({0.0}, {100.0 / 3.6});
  s.stop.time_s = 20.0;
  const PlatoonResult r = run_platoon(s, {s});
  EXPECT_EQ(r.lead_speed_deviation_l2, 0.0);
  EXPECT_TRUE(std::isnan(r.string_amplification_l2));
  EXPECT_LT(r.cars.back().speed_deviation_linf, 0.05);  // in equilibrium from the start
}

TEST(Platoon, AFollowerThatDrivesACycleIsRefused) {
  const Scenario s = test::shipped("platoon_dip");
  const Scenario cycle = test::shipped("b_nedc_regen");
  EXPECT_THROW((void)run_platoon(s, {cycle}), InputError);
}

// With no scripted lead the first car heads the string (a free road, or its drive cycle): the
// disturbance is its own, and the ratios start from the second car.
TEST(Platoon, AStringCanFollowAFirstCarOnAFreeRoadOrACycle) {
  Scenario follower = test::shipped("platoon_dip");
  follower.controller.set_speed_mps = 130.0 / 3.6;
  const Scenario cycle = test::shipped("b_nedc_regen");
  const PlatoonResult r = run_platoon(cycle, {follower, follower});
  EXPECT_TRUE(r.lead_name.empty());
  EXPECT_TRUE(std::isnan(r.cars[0].amplification_l2));
  EXPECT_DOUBLE_EQ(r.cars[1].amplification_l2, r.cars[1].speed_deviation_l2 / r.cars[0].speed_deviation_l2);
  EXPECT_DOUBLE_EQ(r.string_amplification_l2, r.cars[2].speed_deviation_l2 / r.cars[0].speed_deviation_l2);
  EXPECT_FALSE(r.any_collision());
  for (std::size_t k = 1; k < r.cars.size(); ++k) {
    EXPECT_GT(r.cars[k].run.summary.min_gap_m, 1.0) << k;  // it stops behind the cycle's stops, and goes on
    EXPECT_NEAR(r.cars[k].run.summary.distance_m, r.cars[0].run.summary.distance_m, 30.0) << k;
  }
}

// A first car that stops only at a distance runs alone first, then its followers all at once with
// its duration as their stop; a follower that cannot run that long is refused with the message car
// after car gives, before any follower runs.
TEST(Platoon, AFirstCarThatStopsAtADistanceRunsFirstAndItsFollowersAreCheckedWithItsDuration) {
  Scenario first = test::shipped("c_png_trip");
  first.stop.distance_m = 500.0;
  Scenario follower = test::shipped("platoon_dip");
  follower.controller.set_speed_mps = first.controller.set_speed_mps;
  PlatoonOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const PlatoonResult alone = run_platoon(first, {follower, follower, follower}, one);
  const PlatoonResult together = run_platoon(first, {follower, follower, follower}, two);
  EXPECT_EQ(platoon_csv(alone), platoon_csv(together));
  for (std::size_t k = 1; k < alone.cars.size(); ++k) {
    EXPECT_EQ(test::summary_text(alone.cars[k].run.summary), test::summary_text(together.cars[k].run.summary)) << k;
    EXPECT_EQ(together.cars[k].run.summary.duration_s, together.cars[0].run.summary.duration_s) << k;
  }
  Scenario short_follower = follower;
  short_follower.max_steps = 100;  // fewer steps than the first car's duration takes
  std::string message_alone, message_together;
  try {
    (void)run_platoon(first, {follower, short_follower}, one);
  } catch (const InputError& e) {
    message_alone = e.what();
  }
  try {
    (void)run_platoon(first, {follower, short_follower}, two);
  } catch (const InputError& e) {
    message_together = e.what();
  }
  EXPECT_NE(message_alone.find("max_steps"), std::string::npos) << message_alone;
  EXPECT_EQ(message_alone, message_together);
}

// Without traces a string holds only the car ahead's speed profile, and its numbers are the same.
TEST(Platoon, WithoutTracesTheNumbersAreTheSame) {
  const Scenario s = test::shipped("platoon_dip");
  const PlatoonResult with = run_platoon(s, {s, s});
  PlatoonOptions o;
  o.keep_traces = false;
  std::size_t reported = 0;
  o.progress = [&](std::size_t done, std::size_t all) {
    EXPECT_EQ(all, 3u);
    reported = done;
  };
  const PlatoonResult without = run_platoon(s, {s, s}, o);
  EXPECT_EQ(reported, 3u);
  EXPECT_EQ(platoon_csv(with), platoon_csv(without));
  for (const PlatoonCar& c : without.cars) EXPECT_TRUE(c.run.trace.empty());
  // (Without a trace the cars step without their rows: the same bits.)
  ASSERT_EQ(with.cars.size(), without.cars.size());
  for (std::size_t k = 0; k < with.cars.size(); ++k) {
    EXPECT_EQ(test::summary_text(with.cars[k].run.summary), test::summary_text(without.cars[k].run.summary)) << k;
    EXPECT_EQ(with.cars[k].speed_deviation_l2, without.cars[k].speed_deviation_l2) << k;
    EXPECT_EQ(with.cars[k].speed_deviation_linf, without.cars[k].speed_deviation_linf) << k;
  }
  EXPECT_EQ(with.lead_speed_deviation_l2, without.lead_speed_deviation_l2);
}

// Streamed, each car's kept rows come to the sink in order, the rows its trace would keep, and
// the string's numbers are the same.
TEST(Platoon, TracesStreamedCarByCarAreTheTracesKept) {
  const Scenario s = test::shipped("platoon_dip");
  PlatoonOptions kept;
  kept.trace_every = 3;
  const PlatoonResult with = run_platoon(s, {s, s}, kept);
  PlatoonOptions o;
  o.keep_traces = false;
  o.trace_every = 3;
  std::vector<std::vector<TraceRow>> streamed;
  o.trace_sink = [&](std::size_t car, const TraceRow& row) {
    ASSERT_TRUE(car == streamed.size() || car + 1 == streamed.size()) << "cars out of order";
    if (car == streamed.size()) streamed.emplace_back();
    streamed[car].push_back(row);
  };
  const PlatoonResult without = run_platoon(s, {s, s}, o);
  EXPECT_EQ(platoon_csv(with), platoon_csv(without));
  ASSERT_EQ(streamed.size(), with.cars.size());
  for (std::size_t k = 0; k < streamed.size(); ++k) {
    EXPECT_TRUE(without.cars[k].run.trace.empty());
    EXPECT_EQ(trace_csv(streamed[k]), trace_csv(with.cars[k].run.trace)) << "car " << k + 1;
  }
}

// On threads each car streams its own rows from its own thread, and says when they are all in.
TEST(Platoon, TracesStreamedOnThreadsAreEachCarsTraceKept) {
  const Scenario s = test::shipped("platoon_dip");
  PlatoonOptions kept;
  kept.trace_every = 3;
  const std::vector<Scenario> followers(4, s);
  const PlatoonResult with = run_platoon(s, followers, kept);
  PlatoonOptions o;
  o.keep_traces = false;
  o.trace_every = 3;
  o.threads = 2;
  std::vector<std::vector<TraceRow>> streamed(followers.size() + 1);  // a slot a car: nothing shared
  std::vector<int> done(followers.size() + 1, 0);
  o.trace_sink = [&](std::size_t car, const TraceRow& row) {
    EXPECT_EQ(done[car], 0) << "a row after its car was done";
    streamed[car].push_back(row);
  };
  o.car_done = [&](std::size_t car) { ++done[car]; };
  const PlatoonResult without = run_platoon(s, followers, o);
  EXPECT_EQ(platoon_csv(with), platoon_csv(without));
  for (std::size_t k = 0; k < streamed.size(); ++k) {
    EXPECT_EQ(done[k], 1) << "car " << k + 1;
    EXPECT_EQ(trace_csv(streamed[k]), trace_csv(with.cars[k].run.trace)) << "car " << k + 1;
  }
}

TEST(Platoon, CommandWritesItsTablesAndRefusesBothKindsOfFollowers) {
  const auto dir = std::filesystem::temp_directory_path() / "pgaccs_platoon_test";
  std::filesystem::remove_all(dir);
  const std::string scenario = test::repo_path("scenarios/platoon_dip.toml");
  EXPECT_EQ(test::run_cli_argv({"platoon", scenario, "--followers", "2", "--out", dir.string(), "--no-trace"}), 0);
  EXPECT_TRUE(std::filesystem::exists(dir / "platoon.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir / "platoon.json"));
  EXPECT_FALSE(std::filesystem::exists(dir / "car_1_trace.csv"));
  // On threads (the default without traces: all cores) the same table as car after car.
  EXPECT_EQ(test::run_cli_argv({"platoon", scenario, "--followers", "2", "--out", (dir / "one").string(), "--no-trace",
                                "--threads", "1"}),
            0);
  EXPECT_EQ(test::run_cli_argv({"platoon", scenario, "--followers", "2", "--out", (dir / "three").string(), "--no-trace",
                                "--threads", "3"}),
            0);
  EXPECT_EQ(test::slurp((dir / "one" / "platoon.csv").string()), test::slurp((dir / "three" / "platoon.csv").string()));
  EXPECT_EQ(test::slurp((dir / "one" / "platoon.csv").string()), test::slurp((dir / "platoon.csv").string()));
  // With traces too: each car's file the same.
  EXPECT_EQ(test::run_cli_argv({"platoon", scenario, "--followers", "2", "--out", (dir / "traced1").string(), "--threads", "1"}), 0);
  EXPECT_EQ(test::run_cli_argv({"platoon", scenario, "--followers", "2", "--out", (dir / "traced2").string(), "--threads", "2"}), 0);
  for (const char* f : {"platoon.csv", "car_1_trace.csv", "car_2_trace.csv", "car_3_trace.csv"}) {
    EXPECT_EQ(test::slurp((dir / "traced1" / f).string()), test::slurp((dir / "traced2" / f).string())) << f;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "traced2" / "car_4_trace.csv"));
  EXPECT_EQ(test::run_cli_argv({"platoon", scenario, "--threads", "-1", "--out", (dir / "bad").string()}), 2);
  EXPECT_EQ(test::run_cli_argv({"platoon", scenario, "--followers", "2", "--follower", scenario, "--out",
                                (dir / "both").string()}),
            2);
  EXPECT_FALSE(std::filesystem::exists(dir / "both"));
  // A follower on a drive cycle cannot follow: refused before anything is written.
  EXPECT_EQ(test::run_cli_argv({"platoon", scenario, "--follower", test::repo_path("scenarios/b_nedc_regen.toml"), "--out",
                                (dir / "cycle").string()}),
            2);
  EXPECT_FALSE(std::filesystem::exists(dir / "cycle"));
  std::filesystem::remove_all(dir);
}

// A lead cruising at V whose speed swings by A at omega, sampled every 0.05 s (a dense piecewise-linear profile).
SpeedProfile sinusoid(double v_mps, double amplitude_mps, double omega_radps, double duration_s) {
  std::vector<double> t, v;
  for (double ts = 0.0; ts <= duration_s + 1e-9; ts += 0.05) {
    t.push_back(ts);
    v.push_back(v_mps + amplitude_mps * std::sin(omega_radps * ts));
  }
  return SpeedProfile(std::move(t), std::move(v));
}

// Amplitude of the omega component of x(t) over the whole periods at the end of a trace (after the
// start-up transient): sqrt(a^2 + b^2) with a, b the Fourier coefficients on sin and cos.
template <class Get>
double amplitude_at(const std::vector<TraceRow>& trace, double omega, int periods, Get get) {
  const double t_end = trace.back().t_s, t_from = t_end - periods * 2.0 * M_PI / omega;
  double a = 0.0, b = 0.0, t_prev = 0.0;
  for (const TraceRow& r : trace) {
    const double dt = r.t_s - t_prev;
    t_prev = r.t_s;
    if (r.t_s <= t_from) continue;
    a += get(r) * std::sin(omega * r.t_s) * dt;
    b += get(r) * std::cos(omega * r.t_s) * dt;
  }
  const double span = t_end - t_from;
  return 2.0 / span * std::hypot(a, b);
}

// The follower's measured amplification of a small sinusoid: its speed's amplitude over the lead's.
double measured_string_gain(Scenario s, double omega, double v_mps, double amplitude_mps) {
  const double duration = 100.0 + 4 * 2.0 * M_PI / omega;  // 100 s for the start-up to die out, then 4 periods
  s.traffic.front().speed = sinusoid(v_mps, amplitude_mps, omega, duration);
  s.traffic.front().entry_gap_m =
      steady_following_gap_m(s.controller.car_following, s.controller.acc, s.controller.set_speed_mps, v_mps);
  s.initial_speed_mps = v_mps;
  s.stop.time_s = duration;
  const PlatoonResult r = run_platoon(s, {});
  const auto& trace = r.cars.front().run.trace;
  const double mean = v_mps;
  const double follower = amplitude_at(trace, omega, 4, [&](const TraceRow& row) { return row.v_mps - mean; });
  const double lead = amplitude_at(trace, omega, 4, [&](const TraceRow& row) { return row.lead_v_mps - mean; });
  return follower / lead;
}

// The string-stability closed form: a linear law's measured amplification of a small sinusoid is
// its transfer function's magnitude at that frequency, through the whole car (motor, brakes, road
// load), within 2 %.
TEST(Platoon, ALinearAccAmplifiesASmallSinusoidByItsTransferFunction) {
  Scenario s = test::shipped("platoon_dip");
  s.controller.car_following.model = CarFollowingModel::LinearAcc;
  for (const double lag : {0.0, 0.6}) {
    s.controller.car_following.linear_acc.response_lag_s = lag;
    for (const double omega : {0.2, 0.48, 1.0}) {
      const double expected = linear_acc_string_gain(s.controller.car_following.linear_acc, omega);
      const double measured = measured_string_gain(s, omega, 25.0, 0.3);
      EXPECT_NEAR(measured / expected, 1.0, 0.02) << "lag " << lag << " s, omega " << omega << ": |G| " << expected;
    }
  }
}

TEST(Platoon, TheIdmAmplifiesASmallSinusoidByItsLinearisedTransferFunction) {
  Scenario s = test::shipped("platoon_dip");
  s.controller.car_following.model = CarFollowingModel::Idm;
  s.controller.set_speed_mps = 30.0;
  for (const double omega : {0.1, 0.3, 0.8}) {
    const double expected = idm_string_gain(s.controller.car_following.idm, 30.0, 20.0, omega);
    const double measured = measured_string_gain(s, omega, 20.0, 0.2);
    EXPECT_NEAR(measured / expected, 1.0, 0.02) << "omega " << omega << ": |G| " << expected;
  }
}

TEST(Platoon, EveryLawHoldsAStringOfIdenticalCarsAtEquilibrium) {
  for (const CarFollowingModel m : {CarFollowingModel::Pgaccs, CarFollowingModel::Idm, CarFollowingModel::LinearAcc}) {
    Scenario s = test::shipped("platoon_dip");
    s.controller.car_following.model = m;
    s.traffic.front().speed = SpeedProfile({0.0}, {100.0 / 3.6});
    s.traffic.front().entry_gap_m = steady_following_gap_m(s.controller.car_following, s.controller.acc,
                                                           s.controller.set_speed_mps, 100.0 / 3.6);
    s.stop.time_s = 60.0;
    const PlatoonResult r = run_platoon(s, std::vector<Scenario>(3, s));
    for (const PlatoonCar& c : r.cars) {
      EXPECT_LT(c.speed_deviation_linf, 0.05) << static_cast<int>(m) << " " << c.name;
      EXPECT_NEAR(c.run.summary.min_gap_m, c.initial_gap_m, 0.05 * c.initial_gap_m) << static_cast<int>(m) << " " << c.name;
      EXPECT_LT(std::abs(c.run.summary.energy_balance_residual()), 1e-6);
    }
  }
}

}  // namespace

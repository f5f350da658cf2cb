// The safe ACC as a whole: families of maneuvers over speeds and gaps (inside the authority: no
// contact with the bare ACC; beyond: a warning, and the driver and AEB lower the impact), stops
// at d_0, resuming without a dip, collisions that end the run, the sensor's latency and noise,
// cut-outs, set-speed steps and engagement. And the whole maneuver suite in the repository.

#include <gtest/gtest.h>

#include <fmt/format.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "pgaccs/experiments/maneuvers.h"
#include "pgaccs/experiments/random_maneuvers.h"
#include "pgaccs/io/scenario_file.h"
#include "pgaccs/units.h"
#include "test_util.h"

using namespace pgaccs;
using namespace pgaccs::test;

namespace {

OtherVehicle vehicle(double gap_m, std::vector<double> t_s, std::vector<double> v_kmh, double entry_s = 0.0) {
  OtherVehicle o;
  o.name = "lead";
  o.entry_gap_m = gap_m;
  o.entry_time_s = entry_s;
  for (double& v : v_kmh) v /= 3.6;
  o.speed = SpeedProfile(std::move(t_s), std::move(v_kmh));
  return o;
}

Scenario following(double v_kmh, double seconds) {
  Scenario s;
  s.name = "family";
  s.initial_speed_mps = v_kmh / 3.6;
  s.controller.set_speed_mps = v_kmh / 3.6;
  s.stop.time_s = seconds;
  return s;
}

Summary run_bare(const Scenario& s) { return simulate(with_safety_layers(s, false, false, false), RunOptions::summary_only()).summary; }
Summary run_all(const Scenario& s) { return simulate(with_safety_layers(s, true, true, true), RunOptions::summary_only()).summary; }

// Inside the authority the bare ACC never touches; beyond it a warning comes and the layers help.
void expect_safe(const Scenario& s, const std::string& what) {
  const KinematicThreat k = classify_threat(s);
  const Summary bare = run_bare(s);
  if (k.inside()) {
    EXPECT_FALSE(bare.collision) << what << ": inside the authority (needs " << k.needed_decel_mps2 << " of "
                                 << k.authority_decel_mps2 << " m/s^2) but hits at " << bare.impact_speed_mps << " m/s";
  } else {
    const Summary warned = simulate(with_safety_layers(s, true, false, false), RunOptions::summary_only()).summary;
    EXPECT_FALSE(std::isnan(warned.first_warning_time_s)) << what << ": beyond the authority without a warning";
    const Summary all = run_all(s);
    if (bare.collision) {
      EXPECT_TRUE(!all.collision || all.impact_speed_mps < bare.impact_speed_mps) << what;
    }
  }
}

}  // namespace

TEST(SafeAcc, StopsAtTheStandstillGapBehindAStoppedCarFirstSeenAt200m) {
  for (double v : {30.0, 50.0, 80.0, 100.0}) {
    Scenario s = following(v, 60.0 + 250.0 / (v / 3.6));
    s.traffic.push_back(vehicle(250.0, {0.0}, {0.0}));
    Simulator sim(with_safety_layers(s, false, false, false));
    while (!sim.done()) (void)sim.step();
    const Summary r = sim.summary();
    ASSERT_FALSE(r.collision) << v;
    EXPECT_EQ(sim.body_state().v_mps, 0.0) << v;
    const double gap = sim.traffic_states()[0].x_m - sim.body_state().x_m;
    EXPECT_NEAR(gap, s.controller.acc.standstill_gap_m, 0.5) << v;
    // At no more than the comfortable deceleration wherever that suffices (up to 90 km/h the
    // 2 m/s^2 profile fits in 200 m; from 100 km/h the least sufficient one is about 2.3).
    EXPECT_LE(r.peak_decel_mps2, v <= 90.0 ? s.controller.acc.comfort_decel_mps2 + 0.02 : 2.5) << v;
  }
}

TEST(SafeAcc, FamilyStoppedAndSlowerLeadsFirstSeenAtTheRadarRange) {
  for (double v : {20.0, 40.0, 60.0, 80.0, 100.0, 120.0, 140.0}) {
    for (double share : {0.0, 0.3, 0.6, 0.9}) {
      Scenario s = following(v, 90.0);
      s.traffic.push_back(vehicle(230.0, {0.0}, {share * v}));
      expect_safe(s, fmt::format("{} km/h towards {} km/h", v, share * v));
    }
  }
}

TEST(SafeAcc, FamilyLeadBrakingToAStopFromFollowing) {
  for (double v : {30.0, 50.0, 70.0, 90.0, 110.0}) {
    for (double b : {1.0, 2.0, 3.0, 4.0, 6.0, 8.0}) {
      for (double headway_s : {1.0, 1.5}) {
        Scenario s = following(v, 40.0);
        const double gap = s.controller.acc.standstill_gap_m + headway_s * v / 3.6;
        s.traffic.push_back(vehicle(gap, {0.0, 8.0, 8.0 + v / 3.6 / b}, {v, v, 0.0}));
        expect_safe(s, fmt::format("{} km/h, lead braking at {} m/s^2, {} s headway", v, b, headway_s));
      }
    }
  }
}

TEST(SafeAcc, FamilyCutIns) {
  for (double v : {60.0, 100.0, 130.0}) {
    for (double slower : {0.0, 20.0, 40.0}) {
      for (double gap : {8.0, 15.0, 30.0, 60.0}) {
        Scenario s = following(v, 40.0);
        s.traffic.push_back(vehicle(gap, {0.0}, {v - slower}, 3.0));
        expect_safe(s, fmt::format("{} km/h, cut-in {} m ahead, {} km/h slower", v, gap, slower));
      }
    }
  }
}

TEST(SafeAcc, FamilyCutOutsRevealingAStoppedCar) {
  for (double v : {50.0, 80.0, 110.0}) {
    for (double ahead : {40.0, 80.0, 150.0}) {
      Scenario s = following(v, 40.0);
      const double lead_gap = 2.0 + 1.5 * v / 3.6;
      OtherVehicle lead = vehicle(lead_gap, {0.0}, {v});
      lead.exit_time_s = 3.0;
      s.traffic.push_back(lead);
      s.traffic.push_back(vehicle(lead_gap + ahead + 3.0 * v / 3.6, {0.0}, {0.0}));
      expect_safe(s, fmt::format("{} km/h, cut-out {} m before a stopped car", v, ahead));
    }
  }
}

TEST(SafeAcc, ResumesWithoutADipWhenTheLeadPullsAway) {
  // Stopped 4 m behind a stopped lead; at 5 s it pulls away at 1.5 m/s^2. The ego never brakes
  // while the lead accelerates.
  Scenario s = following(0.0, 30.0);
  s.controller.set_speed_mps = 60.0 / 3.6;
  s.traffic.push_back(vehicle(4.0, {0.0, 5.0, 5.0 + 50.0 / 3.6 / 1.5}, {0.0, 0.0, 50.0}));
  const RunResult r = simulate(s);
  bool moved = false;
  for (const TraceRow& row : r.trace) {
    if (row.t_s <= 5.0) continue;
    if (row.v_mps > 0.0) moved = true;
    if (row.t_s < 5.0 + 50.0 / 3.6 / 1.5) {
      EXPECT_GE(row.accel_mps2, -1e-9) << "braking while the lead pulls away, t = " << row.t_s;
      EXPECT_NE(row.action, Action::Brake) << row.t_s;
    }
  }
  EXPECT_TRUE(moved);
  EXPECT_FALSE(r.summary.collision);
}

TEST(SafeAcc, TheWholeManeuverSuitePasses) {
  const std::vector<ManeuverResult> results = run_maneuvers(maneuver_files(repo_path("scenarios/maneuvers")));
  EXPECT_GE(results.size(), 50u);
  for (const ManeuverResult& r : results) EXPECT_TRUE(r.pass) << r.name << ": " << r.verdict;
  // And in every one the car's own per-step jerk stays within the authority's, outside the
  // documented allowances (docs/safety.md, "Jerk"), while the bare ACC drives.
  for (const std::string& f : maneuver_files(repo_path("scenarios/maneuvers"))) {
    CarJerk j;
    (void)run_variant(load_maneuver_file(f).scenario, false, false, false, &j);
    EXPECT_LE(j.excess_mps3, 1e-6) << f;
  }
}

// The suite and the random population classify a scenario on the bare ACC's own run: the same
// threat and the same outcome (bit for bit) as classifying it and running it apart.
TEST(SafeAcc, OneBareRunGivesTheThreatAndTheOutcomeOfTwo) {
  std::vector<Scenario> scenarios;
  for (const std::string& f : maneuver_files(repo_path("scenarios/maneuvers"))) scenarios.push_back(load_maneuver_file(f).scenario);
  for (std::uint64_t i = 0; i < 27; ++i) {
    scenarios.push_back(load_scenario_text(random_maneuver_toml(3, i), "r.toml", repo_path("scenarios")).scenario);
  }
  const auto same = [](double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); };
  for (const Scenario& s : scenarios) {
    const KinematicThreat alone = classify_threat(s);
    CarJerk jerk_alone, jerk_one;
    const VariantOutcome apart = run_variant(s, false, false, false, &jerk_alone);
    KinematicThreat threat;
    const VariantOutcome one = run_bare_classified(s, threat, &jerk_one);
    EXPECT_EQ(threat.any, alone.any) << s.name;
    EXPECT_EQ(threat.vehicle, alone.vehicle) << s.name;
    EXPECT_EQ(threat.inside_authority, alone.inside_authority) << s.name;
    for (const auto& [a, b] : {std::pair{threat.start_time_s, alone.start_time_s}, {threat.ego_speed_mps, alone.ego_speed_mps},
                               {threat.gap_m, alone.gap_m}, {threat.needed_decel_mps2, alone.needed_decel_mps2},
                               {threat.authority_decel_mps2, alone.authority_decel_mps2}, {one.impact_speed_mps, apart.impact_speed_mps},
                               {one.min_gap_m, apart.min_gap_m}, {one.min_ttc_s, apart.min_ttc_s}, {one.rest_gap_m, apart.rest_gap_m},
                               {one.warning_lead_time_s, apart.warning_lead_time_s}, {one.peak_decel_mps2, apart.peak_decel_mps2},
                               {jerk_one.max_mps3, jerk_alone.max_mps3}, {jerk_one.excess_mps3, jerk_alone.excess_mps3}}) {
      EXPECT_TRUE(same(a, b)) << s.name << ": " << a << " against " << b;
    }
    EXPECT_EQ(one.contact, apart.contact) << s.name;
    EXPECT_EQ(one.warned, apart.warned) << s.name;
  }
}

TEST(Collision, EndsTheRunAtThePointOfContact) {
  Scenario s = following(130.0, 60.0);
  s.traffic.push_back(vehicle(210.0, {0.0}, {0.0}));
  Simulator sim(with_safety_layers(s, false, false, false));
  while (!sim.done()) (void)sim.step();
  const Summary r = sim.summary();
  ASSERT_TRUE(r.collision);
  EXPECT_EQ(r.stop_reason, StopReason::Collision);
  EXPECT_LE(sim.body_state().x_m, sim.traffic_states()[0].x_m + 1e-9);  // not through the car
  EXPECT_GT(r.impact_speed_mps, 1.0);
  EXPECT_LT(r.duration_s, 60.0);
  EXPECT_NEAR(r.collision_time_s, r.duration_s, s.dt_s);
}

TEST(Collision, StopAtContactHoldsTheEgoThereAndBooksTheImpact) {
  Scenario s = following(130.0, 40.0);
  s.on_collision = CollisionResponse::Stop;
  s.traffic.push_back(vehicle(210.0, {0.0}, {0.0}));
  Simulator sim(with_safety_layers(s, false, false, false));
  double x_at_contact = -1.0;
  while (!sim.done()) {
    const TraceRow& row = sim.step();
    if (sim.summary().collision && x_at_contact < 0.0) x_at_contact = row.x_m;
    if (x_at_contact >= 0.0) {
      EXPECT_EQ(row.v_mps, 0.0);
      EXPECT_EQ(row.x_m, x_at_contact);
    }
  }
  const Summary r = sim.summary();
  EXPECT_TRUE(r.collision);
  EXPECT_NEAR(r.duration_s, 40.0, 1e-9);
  EXPECT_GT(r.energy.impact_J, 0.0);
  EXPECT_LT(std::abs(r.energy_balance_residual()), 1e-9);
}

TEST(Sensor, LatencyDelaysTheMeasurementAndNoiseIsSeeded) {
  Scenario s = following(50.0, 20.0);
  s.traffic.push_back(vehicle(60.0, {0.0, 5.0, 10.0}, {50.0, 50.0, 20.0}));
  s.controller.radar.latency_s = 0.3;
  Radar radar;
  radar.reset(s.controller.radar, s.dt_s);
  std::vector<OtherVehicleState> states;
  start_traffic(s.traffic, 0.0, states);
  std::vector<double> truth;
  for (int k = 0; k < 200; ++k) {
    const double t = k * s.dt_s;
    truth.push_back(detect_lead(s.controller.radar, t, 0.0, 0.0, s.traffic, states).gap_m);
    const RadarTarget m = radar.measure(s.controller.radar, t, 0.0, 0.0, s.traffic, states);
    if (k >= 30) {
      ASSERT_TRUE(m.detected);
      EXPECT_NEAR(m.gap_m, truth[static_cast<std::size_t>(k - 30)], 1e-9) << k;
    } else {
      EXPECT_FALSE(m.detected);  // nothing has arrived yet
    }
    step_traffic(s.traffic, t, s.dt_s, 0.0, states);
  }
  // Noise: the same seed gives the same run, another seed another.
  s.controller.radar.range_noise_m = 0.5;
  s.controller.radar.range_rate_noise_mps = 0.2;
  s.controller.radar.accel_filter_time_s = 0.5;
  const Summary a = simulate(s, RunOptions::summary_only()).summary;
  const Summary b = simulate(s, RunOptions::summary_only()).summary;
  s.controller.radar.seed = 7;
  const Summary c = simulate(s, RunOptions::summary_only()).summary;
  EXPECT_EQ(a.soc_end, b.soc_end);
  EXPECT_NE(a.soc_end, c.soc_end);
  EXPECT_FALSE(a.collision);
}

TEST(Sensor, ACarNotYetVisibleIsNotFollowedAndACutOutLeavesTheLane) {
  Scenario s = following(80.0, 30.0);
  OtherVehicle hidden = vehicle(150.0, {0.0}, {40.0});
  hidden.visible_s = {{5.0, 1000.0}};
  s.traffic.push_back(hidden);
  const RunResult r = simulate(s);
  for (const TraceRow& row : r.trace) {
    if (row.t_s < 5.0 - 1e-9) {
      EXPECT_FALSE(row.lead_detected) << row.t_s;
    }
  }
  EXPECT_TRUE(r.trace.back().lead_detected);
  Scenario out = following(80.0, 20.0);
  OtherVehicle lead = vehicle(40.0, {0.0}, {60.0});
  lead.exit_time_s = 4.0;
  out.traffic.push_back(lead);
  const RunResult o = simulate(out);
  for (const TraceRow& row : o.trace) {
    if (row.t_s > 4.0 + 1e-9) {
      EXPECT_FALSE(row.lead_detected) << row.t_s;
    }
  }
  EXPECT_NEAR(o.trace.back().v_mps, 80.0 / 3.6, 0.5);  // back to the set speed
}

TEST(Engagement, SetSpeedStepsAndNoSetSpeedTurnTheSystemOff) {
  Scenario s = following(50.0, 60.0);
  s.controller.set_speed_schedule = SetSpeedSchedule({0.0, 20.0, 40.0}, {50.0 / 3.6, 70.0 / 3.6, NAN});
  const RunResult r = simulate(s);
  for (const TraceRow& row : r.trace) {
    if (row.t_s > 38.0 && row.t_s < 40.0) {
      EXPECT_NEAR(row.v_mps, 70.0 / 3.6, 0.2);
    }
    if (row.t_s > 40.0 + 1e-9) {
      EXPECT_EQ(row.mode, ActiveMode::Off) << row.t_s;
      EXPECT_EQ(row.motor_torque_Nm, 0.0);  // coasting
    }
  }
  // Engaged only at 10 s: before, the car coasts.
  Scenario late = following(50.0, 20.0);
  late.controller.engage_time_s = 10.0;
  const RunResult l = simulate(late);
  for (const TraceRow& row : l.trace) {
    if (row.t_s <= 10.0 - 1e-9) {
      EXPECT_EQ(row.mode, ActiveMode::Off);
    }
    if (row.t_s > 10.01) {
      EXPECT_EQ(row.mode, ActiveMode::ConstantSpeed);
    }
  }
}

// The tyres' force, from the car's motion: M a = F_tyre - R over the step (R the road load at
// its start speed). The wheels' force also spins the rotating parts (M_e - M) up or down, which
// the tyres do not carry, so at the grip the car brakes at (mu M g cos + R) / M, mu g and more.
double tyre_force_N(const Scenario& s, const TraceRow& before, const TraceRow& row) {
  const VehicleBodyParams& b = s.vehicle.body;
  const RoadLoad load = road_load(b, before.v_mps, s.road.grade_at(before.x_m));
  return b.mass_kg * row.accel_mps2 + load.total_N();
}

TEST(TyreGrip, TheTyreForceStaysWithinTheGripAndReachesIt) {
  // On ice (mu 0.2), on the flat and on 6 % either way: every layer braking for a stopped car.
  for (const double grade : {0.0, 0.06, -0.06}) {
    Scenario s = following(100.0, 20.0);
    s.road.tyre.friction_coefficient = 0.2;
    if (grade != 0.0) {
      s.road.x_m = {0.0};
      s.road.grade = {grade};
    }
    s.traffic.push_back(vehicle(80.0, {0.0}, {0.0}));
    const RunResult r = simulate(with_safety_layers(s, true, true, true));
    const VehicleBodyParams& b = s.vehicle.body;
    const double grip = tyre_force_limit_N(s.road.tyre, b.mass_kg, b.gravity_mps2, grade);
    double most_braking = 0.0;
    for (std::size_t i = 1; i < r.trace.size(); ++i) {
      if (r.trace[i].v_mps == 0.0) break;  // stopped in the step: the body gave up force
      const double f = tyre_force_N(s, r.trace[i - 1], r.trace[i]);
      EXPECT_LE(std::abs(f), grip * (1.0 + 1e-9)) << grade << " " << r.trace[i].t_s;
      most_braking = std::max(most_braking, -f);
    }
    EXPECT_NEAR(most_braking, grip, grip * 1e-9) << grade << ": the brakes did not reach the grip";
    EXPECT_TRUE(r.summary.collision) << grade;  // 38.6 m/s^2 of need on ice: physics, not a fault
  }
  // Launching on ice: the drive force too (a car from rest to 100 km/h behind nothing).
  Scenario go = following(0.0, 10.0);
  go.road.tyre.friction_coefficient = 0.1;
  go.controller.set_speed_mps = kmh_to_mps(100.0);
  go.controller.pi.accel_max_mps2 = 3.0;
  const RunResult g = simulate(go);
  const VehicleBodyParams& b = go.vehicle.body;
  const double grip = tyre_force_limit_N(go.road.tyre, b.mass_kg, b.gravity_mps2, 0.0);
  double most_driving = 0.0;
  for (std::size_t i = 1; i < g.trace.size(); ++i) {
    const double f = tyre_force_N(go, g.trace[i - 1], g.trace[i]);
    EXPECT_LE(f, grip * (1.0 + 1e-9)) << g.trace[i].t_s;
    most_driving = std::max(most_driving, f);
  }
  EXPECT_NEAR(most_driving, grip, grip * 1e-9) << "the drive did not reach the grip";
}

// Regression (found by `maneuvers --random` on seeds 2-5): on low grip the tyres bounded the
// wheels' force, which also brakes the rotating parts, so the car braked at mu g / 1.1 and hit a
// car it had the grip to stop for. Five such scenarios touched inside the authority; these two are
// inside it still (the other three, 20419 of seed 3, 24739 of seed 4 and 24478 of seed 5, are now
// beyond it: the ego was speeding up when the lead braked, which the classification now counts).
TEST(TyreGrip, LowGripScenariosInsideTheAuthorityEndWithoutContact) {
  for (const auto& [seed, index] : std::vector<std::pair<std::uint64_t, std::uint64_t>>{{2, 4426}, {5, 26125}}) {
    const std::string toml = random_maneuver_toml(seed, index);
    const Scenario s = load_scenario_text(toml, "r.toml", repo_path("scenarios")).scenario;
    ASSERT_TRUE(classify_threat(s).inside()) << seed << " " << index;
    EXPECT_FALSE(run_bare(s).collision) << seed << " " << index << "\n" << toml;
  }
}

// Low grip on a downhill: the tyres give less than mu g there (g (mu cos - sin)), and the
// classification must not promise what they cannot give. Low-grip scenarios of the population,
// each put on a downhill of 2-8 %: inside the authority, none may touch.
TEST(TyreGrip, OnALowGripDownhillNoScenarioInsideTheAuthorityTouches) {
  int inside = 0, beyond = 0;
  for (std::uint64_t i = 0; i < 400; ++i) {
    Scenario s = load_scenario_text(random_maneuver_toml(11, i, {"low_mu"}), "r.toml", repo_path("scenarios")).scenario;
    s.road.x_m = {0.0};
    s.road.grade = {-0.02 - 0.06 * static_cast<double>(i % 7) / 6.0};
    if (classify_threat(s).inside()) {
      ++inside;
      EXPECT_FALSE(run_bare(s).collision) << i << " on " << s.road.grade[0] << "\n" << random_maneuver_toml(11, i, {"low_mu"});
    } else {
      ++beyond;
    }
  }
  EXPECT_GT(inside, 100);
  EXPECT_GT(beyond, 20);
}

// Standing behind a standing car the ego does not creep: a small gap error stays; a larger one
// is closed to d_0 and the car stops there again.
TEST(StopAndGo, NoCreepingBehindAStandingCar) {
  for (const double excess_m : {0.2, 0.6, 0.95}) {
    Scenario s = following(0.0, 30.0);
    s.controller.set_speed_mps = kmh_to_mps(50.0);
    s.traffic.push_back(vehicle(s.controller.acc.standstill_gap_m + excess_m, {0.0}, {0.0}));
    const RunResult r = simulate(with_safety_layers(s, false, false, false));
    EXPECT_EQ(r.trace.back().x_m, 0.0) << excess_m;
  }
  for (const double excess_m : {1.5, 5.0, 20.0}) {
    Scenario s = following(0.0, 60.0);
    s.controller.set_speed_mps = kmh_to_mps(50.0);
    s.traffic.push_back(vehicle(s.controller.acc.standstill_gap_m + excess_m, {0.0}, {0.0}));
    const RunResult r = simulate(with_safety_layers(s, false, false, false));
    EXPECT_FALSE(r.summary.collision) << excess_m;
    EXPECT_NEAR(r.trace.back().gap_m, s.controller.acc.standstill_gap_m, 0.5) << excess_m;
    EXPECT_EQ(r.trace.back().v_mps, 0.0) << excess_m;
  }
}

// Regression (found by the random-scenario test): a car cruising at exactly its set speed that
// first sees a stopped or crawling car near the radar's range must brake along the profile
// through its present state, not keep its set speed until the comfortable profile catches up.
TEST(SafeAcc, AtItsSetSpeedItBrakesAtOnceForAStoppedCarAtTheRadarRange) {
  for (double v_kmh : {100.0, 110.0, 116.0, 120.0}) {
    for (double lead_kmh : {0.0, 3.0}) {
      Scenario s = following(v_kmh, 30.0);
      s.traffic.push_back(vehicle(199.0, {0.0}, {lead_kmh}));
      const std::string what = fmt::format("{} km/h behind a {} km/h car at 199 m", v_kmh, lead_kmh);
      ASSERT_TRUE(classify_threat(s).inside()) << what;
      const Summary r = run_bare(s);
      EXPECT_FALSE(r.collision) << what;
      EXPECT_GT(r.min_gap_m, 1.0) << what;
    }
  }
}

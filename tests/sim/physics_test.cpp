// Whole-model physics: steady cruise, energy balance, limits, time-step convergence, determinism.

#include <gtest/gtest.h>

#include <cmath>

#include "pgaccs/io/output.h"
#include "test_util.h"

using namespace pgaccs;
using namespace pgaccs::test;

namespace {

double wheel_force(const Scenario& s, const TraceRow& r) {
  return wheel_torque_Nm(s.vehicle.gearbox, r.gear, r.motor_torque_Nm) / s.vehicle.body.wheel_radius_m;
}

void expect_limits_hold(const Scenario& s, const std::vector<TraceRow>& trace) {
  const auto& m = s.vehicle.motor;
  for (const TraceRow& r : trace) {
    ASSERT_TRUE(std::isfinite(r.v_mps) && std::isfinite(r.soc) && std::isfinite(r.battery_current_A) &&
                std::isfinite(r.motor_torque_Nm) && std::isfinite(r.x_m) && std::isfinite(r.jerk_mps3))
        << "NaN/inf at t = " << r.t_s;
    ASSERT_GE(r.soc, 0.0);
    ASSERT_LE(r.soc, 1.0);
    ASSERT_GE(r.v_mps, 0.0);
    // The envelope holds exactly: torque, power and shaft speed at the speed the step reached.
    ASSERT_LE(std::abs(r.motor_torque_Nm), torque_limit_Nm(m, r.motor_speed_radps) + 1e-9) << r.t_s;
    ASSERT_LE(std::abs(r.motor_torque_Nm) * r.motor_speed_radps, m.power_max_W * (1.0 + 1e-12)) << r.t_s;
    ASSERT_LE(r.motor_speed_radps, m.speed_max_radps * (1.0 + 1e-12));
    // The command stays within the authority in force (+-2 m/s^2 in cruise, ISO 15622 in ACC).
    ASSERT_GE(r.accel_cmd_mps2, r.accel_min_mps2 - 1e-12) << r.t_s;
    ASSERT_LE(r.accel_cmd_mps2, r.accel_max_mps2 + 1e-12) << r.t_s;
  }
}

}  // namespace

TEST(Physics, SteadyCruiseNeedsExactlyTheResistanceForce) {
  for (double v_kmh : {30.0, 80.0, 120.0}) {
    const Scenario s = cruise_scenario(v_kmh, 30.0);
    const RunResult r = simulate(s);
    const TraceRow& last = r.trace.back();
    const RoadLoad load = road_load(s.vehicle.body, v_kmh / 3.6, 0.0);
    EXPECT_NEAR(last.v_mps, v_kmh / 3.6, 1e-9);
    EXPECT_NEAR(wheel_force(s, last), load.total_N(), 1e-6 * load.total_N()) << v_kmh << " km/h";
  }
}

TEST(Physics, EnergyBalanceClosesOverAWholeNedc) {
  // chemical energy = battery loss + motor loss + gear loss + road load + friction brake + dKE
  for (BrakeStrategy b : {BrakeStrategy::RegenFirst, BrakeStrategy::HydraulicOnly}) {
    const Summary s = simulate(nedc_scenario(b), RunOptions::summary_only()).summary;
    const EnergyLedger& e = s.energy;
    EXPECT_LT(std::abs(s.energy_balance_residual()), 0.005);  // the bar: 0.5 %
    EXPECT_LT(std::abs(s.energy_balance_residual()), 1e-9);   // what the books actually do
    // Each link of the chain closes separately too.
    EXPECT_NEAR(e.battery_chemical_J, e.battery_net_J() + e.battery_loss_J, 1e-6 * e.battery_out_J);
    EXPECT_NEAR(e.battery_net_J(), e.motor_loss_J + e.shaft_work_J, 1e-6 * e.battery_out_J);
    EXPECT_NEAR(e.shaft_work_J, e.gear_loss_J + e.wheel_work_J, 1e-6 * e.battery_out_J);
    EXPECT_NEAR(e.wheel_work_J, e.roll_J + e.aero_J + e.grade_J + e.hydraulic_J + e.kinetic_end_J - e.kinetic_start_J,
                1e-6 * e.battery_out_J);
    EXPECT_GT(e.motor_loss_J, 0.0);
    EXPECT_GT(e.gear_loss_J, 0.0);
    EXPECT_GT(e.battery_loss_J, 0.0);
    // Road load over the cycle: rolling resistance is C_r M g times the distance.
    EXPECT_NEAR(e.roll_J, 0.012 * 1458 * 9.81 * s.distance_m, 1.0);
  }
}

// Found by the random cars (python/tests/test_random_vehicles.py): a car coasting down from speed on
// an empty pack. Its books hold hundreds of kJ of kinetic energy and brake heat and no pack energy
// at all; the residual was their round-off read against 1 J (2.6e-5 for a 46 t car at 381 km/h),
// and now against the ledger's largest term.
TEST(Physics, TheResidualOfACarCoastingDownOnAnEmptyPackIsRoundOff) {
  Scenario s = cruise_scenario(40.0, 60.0);
  s.initial_speed_mps = kmh_to_mps(150.0);
  s.initial_soc = 0.0;
  s.vehicle.brakes.strategy = BrakeStrategy::HydraulicOnly;  // no regen either: the pack does nothing
  const Summary r = simulate(s, RunOptions::summary_only()).summary;
  const EnergyLedger& e = r.energy;
  EXPECT_EQ(e.battery_chemical_J, 0.0);
  EXPECT_GT(e.kinetic_start_J, 1e6);
  EXPECT_NEAR(e.kinetic_start_J - e.kinetic_end_J, e.roll_J + e.aero_J + e.hydraulic_J, 1e-9 * e.kinetic_start_J);
  EXPECT_LT(std::abs(r.energy_balance_residual()), 1e-12);
}

TEST(Physics, LimitsHoldOnEveryStep) {
  for (const Scenario& s : {nedc_scenario(), shipped("a1_lead_accelerates"), shipped("a2_cut_in")}) {
    const RunResult r = simulate(s);
    expect_limits_hold(s, r.trace);
  }
}

TEST(Physics, LimitsHoldOnASteepHillWithANearlyEmptyBattery) {
  Scenario s = cruise_scenario(100.0, 200.0);
  s.initial_soc = 0.01;
  s.road.x_m = {0.0, 500.0, 1500.0};
  s.road.grade = {0.0, 0.3, -0.3};
  const RunResult r = simulate(s);
  expect_limits_hold(s, r.trace);
  EXPECT_LT(std::abs(r.summary.energy_balance_residual()), 1e-9);
  EXPECT_GT(r.summary.battery_limited_steps, 0);  // the empty pack limited the motor
  EXPECT_EQ(r.summary.soc_min, 0.0);
}

TEST(Physics, SocCostConvergesWithTheTimeStep) {
  const double coarse = simulate(nedc_scenario(BrakeStrategy::RegenFirst, 0.01), RunOptions::summary_only()).summary.soc_cost();
  const double fine = simulate(nedc_scenario(BrakeStrategy::RegenFirst, 0.001), RunOptions::summary_only()).summary.soc_cost();
  EXPECT_NEAR(coarse, fine, 0.01 * fine);
}

TEST(Physics, SameScenarioSameBytes) {
  const Scenario s = shipped("a2_cut_in");
  const RunResult a = simulate(s), b = simulate(s);
  EXPECT_EQ(trace_csv(a.trace), trace_csv(b.trace));
  EXPECT_EQ(summary_json(a.summary).dump(), summary_json(b.summary).dump());
}

TEST(Physics, StandstillHoldsWithTheMotorOff) {
  // The NEDC starts with 11 s at rest: no battery current, no creeping.
  const RunResult r = simulate(nedc_scenario());
  for (const TraceRow& row : r.trace) {
    if (row.t_s > 10.9) break;
    EXPECT_EQ(row.v_mps, 0.0);
    EXPECT_EQ(row.battery_current_A, 0.0);
    EXPECT_EQ(row.action, Action::Hold);
  }
}

TEST(Physics, DistanceStopIsExact) {
  Scenario s = cruise_scenario(30.0, 1e9);
  s.stop.time_s = INFINITY;
  s.stop.distance_m = 5000.0;
  const Summary sum = simulate(s, RunOptions::summary_only()).summary;
  EXPECT_NEAR(sum.distance_m, 5000.0, 1e-6);
  EXPECT_NEAR(sum.duration_s, 600.0, 1e-6);
}

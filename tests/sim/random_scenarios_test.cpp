// Seeded random valid scenarios (cars, time steps from 0.005 s to 1 s, speeds, grades, SOC,
// traffic that brakes, cuts in and out, PnG, drive cycles), each checked on every step: finite
// values, SOC in [0, 1] and consistent with the battery current, torque, power and shaft speed
// inside the motor's envelope, the battery inside its power limits, the ledger closed at the end,
// and no contact where the leads never need more than the ACC's authority (for time steps up to
// 0.05 s: a controller sampled as production ACCs are).
//
// CI runs PGACCS_RANDOM_SCENARIOS (default 3000); the documented longer run is
//   PGACCS_RANDOM_SCENARIOS=100000 ./build/tests/pgaccs_tests --gtest_filter='RandomScenarios.*'

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>
#include <string>

#include "pgaccs/energy/battery.h"
#include "pgaccs/experiments/maneuvers.h"
#include "pgaccs/io/scenario_file.h"
#include "pgaccs/scenario/drive_cycle.h"
#include "pgaccs/sim/simulator.h"
#include "pgaccs/units.h"
#include "test_util.h"

namespace pgaccs {
namespace {

class Draw {
 public:
  explicit Draw(std::uint64_t seed) : rng_(seed) {}
  double uniform(double lo, double hi) { return lo + (hi - lo) * std::uniform_real_distribution<double>(0.0, 1.0)(rng_); }
  int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
  bool chance(double p) { return uniform(0.0, 1.0) < p; }
  template <class T>
  const T& pick(const std::vector<T>& v) {
    return v[static_cast<std::size_t>(integer(0, static_cast<int>(v.size()) - 1))];
  }

 private:
  std::mt19937_64 rng_;
};

std::vector<VehicleParams> cars() {
  std::vector<VehicleParams> v{VehicleParams{}};
  for (const char* name : {"tesla_model3_rwd_2022", "nissan_leaf_40kwh_2022", "bmw_i4_edrive40_2022", "mini_cooper_se_2022"}) {
    v.push_back(load_vehicle_file(test::repo_path(std::string("vehicles/") + name + ".toml"), nullptr));
  }
  return v;
}

SpeedProfile random_profile(Draw& d, double t_end, double v0_kmh) {
  std::vector<double> t{0.0}, v{kmh_to_mps(v0_kmh)};
  while (t.back() < t_end) {
    const double dt = d.uniform(2.0, 20.0);
    const double a = d.chance(0.3) ? d.uniform(-6.0, 2.0) : d.uniform(-1.0, 1.0);  // sometimes hard braking
    t.push_back(t.back() + dt);
    v.push_back(std::clamp(v.back() + a * dt, 0.0, kmh_to_mps(140.0)));
  }
  return SpeedProfile(std::move(t), std::move(v));
}

Scenario random_scenario(Draw& d, const std::vector<VehicleParams>& library, int index) {
  Scenario s;
  s.name = "random " + std::to_string(index);
  s.vehicle = d.pick(library);
  if (d.chance(0.2)) s.vehicle.brakes.strategy = BrakeStrategy::HydraulicOnly;
  if (d.chance(0.2)) s.vehicle.motor.inverter_on_at_zero_torque = true;
  if (d.chance(0.2)) s.vehicle.motor.drag_with_inverter_off = ZeroTorqueDrag::None;
  s.vehicle.accessory.power_W = d.chance(0.5) ? d.uniform(0.0, 3000.0) : 0.0;
  s.dt_s = d.pick(std::vector<double>{0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0});
  s.stop.time_s = d.uniform(5.0, 90.0);
  s.initial_soc = d.chance(0.1) ? d.uniform(0.0, 0.05) : d.chance(0.1) ? d.uniform(0.97, 1.0) : d.uniform(0.05, 1.0);
  s.initial_speed_mps = kmh_to_mps(d.uniform(0.0, 130.0));
  s.controller.set_speed_mps = kmh_to_mps(d.uniform(20.0, 130.0));
  if (d.chance(0.3)) {
    s.controller.cruise = CruiseMode::PulseAndGlide;
    s.controller.pulse_glide.pulse_accel_mps2 = d.uniform(0.1, 2.0);
    s.controller.pulse_glide.glide_accel_mps2 = d.uniform(-1.0, 0.0);
    s.controller.follow_pulse_glide.enabled = d.chance(0.5);
  }
  if (d.chance(0.3)) {
    const double x1 = d.uniform(50.0, 500.0);
    s.road.x_m = {0.0, x1, x1 + d.uniform(50.0, 800.0)};
    s.road.grade = {d.uniform(-0.08, 0.08), d.uniform(-0.12, 0.12), d.uniform(-0.08, 0.08)};
  }
  if (d.chance(0.1)) {
    s.cycle = builtin_cycle(d.pick(std::vector<std::string>{"UDDS", "HWFET", "US06", "NEDC"}));
    s.stop.time_s = std::min(s.stop.time_s * 4.0, s.cycle->duration_s());
    s.initial_speed_mps = 0.0;
  }
  const int others = d.integer(0, 2);
  for (int k = 0; k < others; ++k) {
    OtherVehicle o;
    o.name = "car " + std::to_string(k);
    o.entry_time_s = d.chance(0.6) ? 0.0 : d.uniform(0.0, s.stop.time_s);
    o.entry_gap_m = d.uniform(2.0, 150.0);
    if (d.chance(0.2)) o.exit_time_s = o.entry_time_s + d.uniform(1.0, 60.0);
    o.speed = random_profile(d, s.stop.time_s + 10.0, d.uniform(0.0, 130.0));
    s.traffic.push_back(std::move(o));
  }
  return s;
}

// Every step's invariants; the first broken one is reported with the scenario and the time.
void expect_every_step_holds(const Scenario& s, const std::string& what) {
  Simulator sim(s);
  const MotorParams& m = sim.scenario().vehicle.motor;
  const BatteryParams& b = sim.scenario().vehicle.battery;
  double soc_before = s.initial_soc, t_before = 0.0;
  while (!sim.done()) {
    const TraceRow& r = sim.step();
    const double values[] = {r.t_s, r.x_m, r.v_mps, r.accel_mps2, r.soc, r.battery_current_A, r.battery_power_W,
                             r.motor_torque_Nm, r.motor_speed_radps, r.regen_force_N, r.hydraulic_force_N};
    for (double v : values) ASSERT_TRUE(std::isfinite(v)) << what << " t = " << r.t_s;
    ASSERT_GE(r.soc, 0.0) << what;
    ASSERT_LE(r.soc, 1.0) << what;
    ASSERT_GE(r.v_mps, 0.0) << what;
    // Coulomb counting: the SOC moves by the charge the current carried (unless it is clamped).
    const double expected = soc_before - r.battery_current_A * (r.t_s - t_before) / (3600.0 * b.capacity_Ah);
    if (r.soc > 0.0 && r.soc < 1.0) {
      ASSERT_NEAR(r.soc, expected, 1e-9) << what << " t = " << r.t_s;
    }
    // The envelope at the speed the step reached.
    ASSERT_LE(std::abs(r.motor_torque_Nm), torque_limit_Nm(m, r.motor_speed_radps) + 1e-9) << what << " t = " << r.t_s;
    ASSERT_LE(std::abs(r.motor_torque_Nm * r.motor_speed_radps), m.power_max_W * (1.0 + 1e-9)) << what << " t = " << r.t_s;
    ASSERT_LE(r.motor_speed_radps, m.speed_max_radps * (1.0 + 1e-12)) << what << " t = " << r.t_s;
    // The pack within its limits.
    ASSERT_GE(r.battery_power_W, -b.charge_power_max_W * (1.0 + 1e-9) - 1e-6) << what << " t = " << r.t_s;
    if (std::isfinite(b.discharge_power_max_W)) {
      ASSERT_LE(r.battery_power_W, b.discharge_power_max_W * (1.0 + 1e-9)) << what;
    }
    soc_before = r.soc;
    t_before = r.t_s;
  }
  const Summary sum = sim.summary();
  ASSERT_LT(std::abs(sum.energy_balance_residual()), 1e-6) << what;  // round-off over long runs
}

// The row-less step (a run without a trace) gives the full step's summary, bit for bit.
void expect_row_less_step_agrees(const Scenario& s, const std::string& what) {
  const auto [with_row, without_row] = test::summaries_with_and_without_row(s);
  ASSERT_EQ(with_row, without_row) << what;
}

// PGACCS_RANDOM_TRACE=<index>: prints that scenario's traffic, threat and bare-ACC trace (1 Hz).
void print_scenario(const Scenario& s) {
  const KinematicThreat k = classify_threat(s);
  std::fprintf(stderr, "%s: dt %g, v0 %.2f m/s, set %.2f m/s, cruise %d, follow %d, cycle %d; threat %s at %.2f s: v %.2f, gap %.1f, "
               "needs %.2f of %.2f m/s^2, inside %d\n", s.name.c_str(), s.dt_s, s.initial_speed_mps, s.controller.set_speed_mps,
               static_cast<int>(s.controller.cruise), s.controller.follow_pulse_glide.enabled, s.cycle ? 1 : 0, k.vehicle.c_str(),
               k.start_time_s, k.ego_speed_mps, k.gap_m, k.needed_decel_mps2, k.authority_decel_mps2, k.inside_authority);
  for (const OtherVehicle& o : s.traffic) {
    std::fprintf(stderr, "  %s: entry %.1f s at %.1f m, exit %.1f s, speed", o.name.c_str(), o.entry_time_s, o.entry_gap_m, o.exit_time_s);
    for (double t = 0.0; t <= s.stop.time_s; t += 2.0) std::fprintf(stderr, " %.1f", o.speed.speed_mps(t));
    std::fprintf(stderr, "\n");
  }
  for (const TraceRow& r : simulate(with_safety_layers(s, false, false, false)).trace) {
    if (std::fmod(r.t_s + 1e-9, 0.5) < s.dt_s) {
      std::fprintf(stderr, "  t %.2f v %.2f a %.2f cmd %.2f gap %.2f lead %d v_lead %.2f mode %d need %.2f a_min %.2f\n", r.t_s, r.v_mps,
                   r.accel_mps2, r.accel_cmd_mps2, r.gap_m, r.lead_detected, r.lead_v_mps, static_cast<int>(r.mode), r.needed_decel_mps2,
                   r.accel_min_mps2);
    }
  }
}

TEST(RandomScenarios, EveryStepHoldsAndNoContactInsideTheAuthority) {
  const char* env = std::getenv("PGACCS_RANDOM_SCENARIOS");
  const int count = env ? std::max(1, std::atoi(env)) : 3000;
  const std::vector<VehicleParams> library = cars();
  Draw d(20261214);
  int with_traffic = 0, inside = 0, beyond = 0;
  for (int i = 0; i < count; ++i) {
    const Scenario s = random_scenario(d, library, i);
    const std::string what = s.name + " (" + s.vehicle.name + ", dt " + std::to_string(s.dt_s) + " s)";
    if (const char* t = std::getenv("PGACCS_RANDOM_TRACE"); t && std::atoi(t) == i) print_scenario(s);
    expect_every_step_holds(s, what);
    if (i % 10 == 0) expect_row_less_step_agrees(s, what);  // a sample: it doubles a run's cost
    if (HasFatalFailure()) return;
    // The safety claim is for a controller sampled as production ACCs are (20 Hz or faster); the
    // physics above holds at any step.
    if (s.traffic.empty() || s.dt_s > 0.05) continue;
    ++with_traffic;
    const KinematicThreat k = classify_threat(s);
    if (k.inside()) {
      ++inside;
      const Summary bare = simulate(with_safety_layers(s, false, false, false), RunOptions::summary_only()).summary;
      ASSERT_FALSE(bare.collision) << what << ": inside the authority, contact at " << bare.impact_speed_mps << " m/s";
    } else {
      ++beyond;
    }
  }
  // The generator must really exercise the ACC on both sides of its authority.
  EXPECT_GT(with_traffic, count / 8);
  EXPECT_GT(inside, count / 20);
  EXPECT_GT(beyond, 0);
}

}  // namespace
}  // namespace pgaccs

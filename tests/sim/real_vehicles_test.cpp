// Real vehicles on real cycles: coast-down road load against its closed form, the ledger with
// accessory and charger, the standard cycles against their published figures, cycle following
// within the regulations' tolerance, and `pgaccs validate` as a user runs it.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "pgaccs/experiments/validation.h"
#include "pgaccs/io/errors.h"
#include "pgaccs/io/scenario_file.h"
#include "pgaccs/scenario/drive_cycle.h"
#include "pgaccs/sim/simulator.h"
#include "pgaccs/units.h"
#include "test_util.h"

namespace pgaccs {
namespace {

using test::repo_path;

VehicleParams library_car(const std::string& name) {
  return load_vehicle_file(repo_path("vehicles/" + name + ".toml"), nullptr);
}

// Time to coast from v0 to v1 under m_e dv/dt = -(A + B v + C v^2), 4AC > B^2:
// t = 2 m_e / sqrt(D) [atan((2 C v0 + B) / sqrt(D)) - atan((2 C v1 + B) / sqrt(D))], D = 4AC - B^2.
double coast_time_s(double m_e, double A, double B, double C, double v0, double v1) {
  const double d = std::sqrt(4.0 * A * C - B * B);
  return 2.0 * m_e / d * (std::atan((2.0 * C * v0 + B) / d) - std::atan((2.0 * C * v1 + B) / d));
}

TEST(CoastDown, RoadLoadIsAPlusBvPlusCv2) {
  const VehicleParams v = library_car("nissan_leaf_40kwh_2022");
  const RoadLoadParams& r = v.body.road_load;
  ASSERT_EQ(r.model, RoadLoadModel::Coastdown);
  // The EPA's coefficients in lbf, lbf/(mi/h), lbf/(mi/h)^2 (row 3054): 25.89, 0.3449, 0.01945.
  constexpr double lbf = 4.4482216152605, mph = 0.44704;
  EXPECT_NEAR(r.coastdown_A_N, 25.89 * lbf, 1e-9);
  EXPECT_NEAR(r.coastdown_B_N_per_mps, 0.3449 * lbf / mph, 1e-9);
  EXPECT_NEAR(r.coastdown_C_N_per_mps2, 0.01945 * lbf / (mph * mph), 1e-9);
  for (double v_mps : {0.5, 5.0, 20.0, 35.0}) {
    const RoadLoad f = road_load(v.body, v_mps, 0.0);
    EXPECT_NEAR(f.total_N(), r.coastdown_A_N + r.coastdown_B_N_per_mps * v_mps + r.coastdown_C_N_per_mps2 * v_mps * v_mps,
                1e-9)
        << v_mps;
  }
}

// A coast-down on the simulator, with the system never engaged (the car rolls freely, its drive
// unit's drag already in A, B, C), follows the closed form.
TEST(CoastDown, SimulatedCoastMatchesClosedForm) {
  for (const char* car : {"tesla_model3_rwd_2022", "chevrolet_bolt_euv_2022", "bmw_i4_edrive40_2022"}) {
    Scenario s;
    s.vehicle = library_car(car);
    s.vehicle.accessory.power_W = 0.0;
    s.initial_speed_mps = kmh_to_mps(110.0);
    s.controller.set_speed_mps = s.initial_speed_mps;
    s.controller.engage_time_s = std::numeric_limits<double>::infinity();
    s.controller.off_behaviour = OffBehaviour::Coast;
    s.dt_s = 0.01;
    s.stop.time_s = 300.0;
    RunOptions ro;
    const RunResult r = simulate(s, ro);
    const RoadLoadParams& p = s.vehicle.body.road_load;
    const double m_e = s.vehicle.body.mass_kg * s.vehicle.body.rotating_mass_factor;
    // Find the time the trace passes 40 km/h and compare with the closed form.
    const double v1 = kmh_to_mps(40.0);
    double t_sim = NAN;
    for (std::size_t i = 1; i < r.trace.size(); ++i) {
      if (r.trace[i].v_mps <= v1 && r.trace[i - 1].v_mps > v1) {
        const double f = (r.trace[i - 1].v_mps - v1) / (r.trace[i - 1].v_mps - r.trace[i].v_mps);
        t_sim = r.trace[i - 1].t_s + f * (r.trace[i].t_s - r.trace[i - 1].t_s);
        break;
      }
    }
    const double t_exact =
        coast_time_s(m_e, p.coastdown_A_N, p.coastdown_B_N_per_mps, p.coastdown_C_N_per_mps2, s.initial_speed_mps, v1);
    ASSERT_FALSE(std::isnan(t_sim)) << car;
    EXPECT_GT(t_exact, 30.0) << car;
    EXPECT_NEAR(t_sim, t_exact, 0.02) << car;
    EXPECT_EQ(r.summary.energy.battery_out_J, 0.0) << car;
  }
}

TEST(Ledger, AccessoryAndChargerCloseTheBooks) {
  Scenario s;
  s.vehicle = library_car("mini_cooper_se_2022");
  s.vehicle.accessory.power_W = 1500.0;
  s.cycle = builtin_cycle("UDDS");
  s.controller.set_speed_mps = kmh_to_mps(200.0);
  RunOptions ro;
  ro.record_trace = false;
  const Summary sum = simulate(s, ro).summary;
  EXPECT_LT(std::abs(sum.energy_balance_residual()), 1e-9);
  EXPECT_NEAR(sum.energy.accessory_J, 1500.0 * sum.duration_s, 1e-6 * 1500.0 * sum.duration_s);
  EXPECT_DOUBLE_EQ(sum.charger_efficiency, s.vehicle.charger.efficiency);
  EXPECT_NEAR(sum.wall_energy_J(), sum.energy.battery_chemical_J / 0.86, 1e-9 * sum.wall_energy_J());
  // Every joule the cells gave is a loss, road load, brake heat, accessory or kinetic energy.
  const EnergyLedger& e = sum.energy;
  EXPECT_NEAR(e.battery_chemical_J, e.battery_loss_J + e.battery_net_J(), 1e-6 * e.battery_chemical_J);
  // More accessory power costs exactly that energy at the terminals, less what the higher current
  // costs in the cells: the difference in chemical energy is at least the accessory's energy.
  s.vehicle.accessory.power_W = 0.0;
  const Summary bare = simulate(s, ro).summary;
  EXPECT_GE(sum.energy.battery_chemical_J - bare.energy.battery_chemical_J, 1500.0 * sum.duration_s);
  EXPECT_LT(sum.energy.battery_chemical_J - bare.energy.battery_chemical_J, 1.05 * 1500.0 * sum.duration_s);
}

// Published duration (s), distance (km) and mean speed (km/h) of each cycle:
// UDDS, FTP-75, HWFET, US06: EPA, "Dynamometer Drive Schedules" (epa.gov/vehicle-and-fuel-
// emissions-testing/dynamometer-drive-schedules): UDDS 1369 s, 7.45 mi, 19.59 mi/h; FTP-75 1874 s,
// 11.04 mi, 21.2 mi/h; HWFET 765 s, 10.26 mi, 48.3 mi/h; US06 596 s, 8.01 mi, 48.4 mi/h.
// WLTC class 3b: UN GTR No. 15, Annex 1, Table A1/12: 1800 s, 23,266 m, 46.5 km/h.
// Artemis: Andre (2004), Table 3: urban 993 s, 4.874 km, 17.7 km/h; rural road 1082 s, 17.275 km,
// 57.5 km/h; motorway 130 1068 s, 28.737 km, 96.9 km/h.
struct PublishedCycle {
  const char* name;
  double duration_s, distance_km, mean_kmh;
};

TEST(Cycles, MatchTheirPublishedDurationDistanceAndMeanSpeed) {
  constexpr double km_per_mi = 1.609344;
  const PublishedCycle cycles[] = {
      {"UDDS", 1369, 7.45 * km_per_mi, 19.59 * km_per_mi},   {"FTP75", 1874, 11.04 * km_per_mi, 21.2 * km_per_mi},
      {"HWFET", 765, 10.26 * km_per_mi, 48.3 * km_per_mi},   {"US06", 596, 8.01 * km_per_mi, 48.4 * km_per_mi},
      {"WLTC3B", 1800, 23.266, 46.5},                         {"ARTEMIS_URBAN", 993, 4.874, 17.7},
      {"ARTEMIS_RURAL", 1082, 17.275, 57.5},                  {"ARTEMIS_MOTORWAY_130", 1068, 28.737, 96.9},
  };
  for (const PublishedCycle& c : cycles) {
    const DriveCycle d = builtin_cycle(c.name);
    // FASTSim pads US06 with 4 s at rest; the Artemis files count 1 Hz samples from t = 0.
    const double driven_s = std::string(c.name) == "US06" ? 596.0 : d.duration_s();
    EXPECT_NEAR(d.duration_s(), c.duration_s, std::string(c.name) == "US06" ? 4.0 : 1.0) << c.name;
    EXPECT_NEAR(d.distance_m() / 1e3, c.distance_km, 0.005 * c.distance_km) << c.name;
    EXPECT_NEAR(mps_to_kmh(d.distance_m() / driven_s), c.mean_kmh, 0.01 * c.mean_kmh) << c.name;
  }
}

TEST(Cycles, UnknownNameListsTheKnownOnes) {
  try {
    (void)builtin_cycle("WLTP");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("US06"), std::string::npos) << e.what();
  }
}

// A dyno driver follows US06 and WLTC class 3b inside the regulation's tolerance with a library
// car; with the cruise controller's 2 m/s^2 it could not follow US06.
TEST(Cycles, FollowedWithinTheRegulationsTolerance) {
  for (const char* car : {"tesla_model3_rwd_2022", "nissan_leaf_40kwh_2022", "mini_cooper_se_2022"}) {
    for (const char* cycle : {"US06", "WLTC3B", "ARTEMIS_MOTORWAY_130"}) {
      Scenario s;
      s.vehicle = library_car(car);
      s.cycle = builtin_cycle(cycle);
      s.controller.set_speed_mps = kmh_to_mps(200.0);
      RunOptions ro;
      ro.record_trace = false;
      const Summary sum = simulate(s, ro).summary;
      EXPECT_EQ(sum.cycle_tolerance_violation_s, 0.0) << car << " " << cycle;
      EXPECT_LT(sum.max_abs_speed_error_mps, kmh_to_mps(2.0)) << car << " " << cycle;
    }
  }
  Scenario s;
  s.vehicle = library_car("tesla_model3_rwd_2022");
  s.cycle = builtin_cycle("US06");
  s.controller.set_speed_mps = kmh_to_mps(200.0);
  s.controller.cycle_driver.pi.accel_max_mps2 = 2.0;
  s.controller.cycle_driver.pi.decel_max_mps2 = -2.0;
  RunOptions ro;
  ro.record_trace = false;
  EXPECT_GT(simulate(s, ro).summary.cycle_tolerance_violation_s, 5.0);
}

int run_cli(const std::string& args) { return pgaccs::test::run_cli_argv(pgaccs::test::words(args)); }

TEST(Validate, LibraryAgainstEpaIsStableAndHonest) {
  ValidationOptions o;
  o.vehicles_dir = repo_path("vehicles");
  const auto reference = load_validation_reference(repo_path("data/validation/epa_2022_unadjusted.csv"));
  ASSERT_GE(reference.size(), 12u);
  o.threads = 1;
  const ValidationResult one = run_validation(reference, o);
  o.threads = 2;
  const ValidationResult two = run_validation(reference, o);
  ASSERT_EQ(one.rows.size(), reference.size());
  for (std::size_t i = 0; i < one.rows.size(); ++i) {
    EXPECT_EQ(one.rows[i].model_wall_Wh_per_mi, two.rows[i].model_wall_Wh_per_mi) << i;
    const ValidationRow& r = one.rows[i];
    EXPECT_NEAR(r.model_wall_Wh_per_mi * 0.86, r.model_battery_Wh_per_mi, 1e-9 * r.model_wall_Wh_per_mi);
    EXPECT_NEAR(r.error_percent, 100.0 * (r.model_wall_Wh_per_mi / r.epa_wall_Wh_per_mi - 1.0), 1e-12);
    EXPECT_EQ(r.within_bound, std::abs(r.error_percent) <= 5.0);
  }
  EXPECT_EQ(one.passed(), one.mean_abs_error_percent <= 3.0 &&
                              std::all_of(one.rows.begin(), one.rows.end(), [](const auto& r) { return r.within_bound; }));
}

TEST(Validate, CommandReportsWithZeroChecksWithOneAndRefusesWithTwo) {
  const auto out = std::filesystem::temp_directory_path() / "pgaccs_validate_test";
  std::filesystem::remove_all(out);
  const std::string o = " --force --out " + out.string();
  EXPECT_EQ(run_cli("validate --check --vehicle mini_cooper_se_2022 --max-error 50 --max-mean-abs-error 50" + o), 0);
  EXPECT_TRUE(std::filesystem::exists(out / "validation.csv"));
  // Without --check a report outside the bounds is still a finished report; with it, exit 1.
  EXPECT_EQ(run_cli("validate --vehicle mini_cooper_se_2022 --max-error 0.01" + o), 0);
  EXPECT_EQ(run_cli("validate --check --vehicle mini_cooper_se_2022 --max-error 0.01" + o), 1);
  EXPECT_EQ(run_cli("validate --vehicle no_such_car" + o), 2);
  EXPECT_EQ(run_cli("validate --max-error -1" + o), 2);
  const auto bad = out / "bad.csv";
  std::filesystem::create_directories(out);
  std::ofstream(bad) << "vehicle,cycle,wall_Wh_per_mi,source_row\nmini_cooper_se_2022,UDDS,abc,1\n";
  EXPECT_EQ(run_cli("validate --reference " + bad.string() + o), 2);
  std::ofstream(bad) << "vehicle,cycle,wall_Wh_per_mi,source_row\nmini_cooper_se_2022,LA92,200,1\n";
  EXPECT_EQ(run_cli("validate --reference " + bad.string() + o), 2);
  std::filesystem::remove_all(out);
}

// A reference's groups: each subset's statistics are those of its own rows, and a malformed name is
// refused with the file and line.
TEST(Validate, EachGroupsErrorsAreThoseOfItsOwnRows) {
  const auto dir = std::filesystem::temp_directory_path() / "pgaccs_validate_groups";
  std::filesystem::create_directories(dir);
  const auto ref = dir / "reference.csv";
  std::ofstream(ref) << "vehicle,cycle,wall_Wh_per_mi,source_row,groups\n"
                        "mini_cooper_se_2022,UDDS,190,1,small+city\n"
                        "mini_cooper_se_2022,HWFET,240,2,small\n"
                        "nissan_leaf_40kwh_2022,UDDS,200,3,city\n";
  ValidationOptions o;
  o.vehicles_dir = repo_path("vehicles");
  const ValidationResult r = run_validation(load_validation_reference(ref.string()), o);
  ASSERT_EQ(r.rows.size(), 3u);
  ASSERT_EQ(r.by_group.size(), 2u);
  EXPECT_EQ(r.by_group[0].name, "small");
  EXPECT_EQ(r.by_group[0].points, 2);
  EXPECT_NEAR(r.by_group[0].mean_error_percent, 0.5 * (r.rows[0].error_percent + r.rows[1].error_percent), 1e-12);
  EXPECT_EQ(r.by_group[1].name, "city");
  EXPECT_NEAR(r.by_group[1].max_abs_error_percent,
              std::max(std::abs(r.rows[0].error_percent), std::abs(r.rows[2].error_percent)), 1e-12);
  ASSERT_EQ(r.by_cycle.size(), 2u);
  EXPECT_EQ(r.by_cycle[0].name, "UDDS");
  EXPECT_EQ(r.by_cycle[0].points, 2);
  std::ofstream(ref) << "vehicle,cycle,wall_Wh_per_mi,source_row,groups\nmini_cooper_se_2022,UDDS,190,1,Small Cars\n";
  try {
    (void)load_validation_reference(ref.string());
    ADD_FAILURE() << "a malformed group name was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("groups"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("reference.csv"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace pgaccs

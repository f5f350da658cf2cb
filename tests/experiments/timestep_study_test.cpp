// `pgaccs timestep`'s study: the finest step is the reference, every step's energy is within a
// stated bound of it on a drive cycle (the integration converges), and the table is complete.

#include "pgaccs/experiments/timestep_study.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "pgaccs/io/errors.h"
#include "test_util.h"

namespace pgaccs {
namespace {

TEST(TimestepStudy, FinestStepIsTheReferenceAndCoarserStepsConvergeOnNedc) {
  TimestepStudyOptions o;
  o.dts_s = {0.1, 0.01, 0.05, 0.005};  // in any order: sorted, the finest first
  o.repeats = 1;
  const std::vector<TimestepRow> rows = run_timestep_study({test::shipped("b_nedc_regen")}, o);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_DOUBLE_EQ(rows[0].dt_s, 0.005);
  EXPECT_EQ(rows[0].energy_error_percent, 0.0);
  EXPECT_EQ(rows[0].soc_cost_error_percent, 0.0);
  for (const TimestepRow& r : rows) {
    // The cycle lasts 1180 s: one step per dt (the last one shortened to end on time).
    EXPECT_NEAR(static_cast<double>(r.steps), std::ceil(1180.0 / r.dt_s - 1e-6), 1.0) << r.dt_s;
    // First-order integration of a smooth cycle: 0.1 s is still within 0.1 % of 5 ms on energy,
    // and the driver covers the same distance within 0.1 %.
    EXPECT_LT(std::abs(r.energy_error_percent), 0.1) << r.dt_s;
    EXPECT_LT(std::abs(r.distance_error_percent), 0.1) << r.dt_s;
    EXPECT_GT(r.battery_net_Wh, 0.0);
    EXPECT_GT(r.seconds_per_run, 0.0);
  }
  // The same study twice gives the same physics (only the times differ).
  const std::vector<TimestepRow> again = run_timestep_study({test::shipped("b_nedc_regen")}, o);
  for (std::size_t k = 0; k < rows.size(); ++k) EXPECT_EQ(again[k].battery_net_Wh, rows[k].battery_net_Wh);
}

TEST(TimestepStudy, CsvHasOneRowPerScenarioAndStep) {
  TimestepStudyOptions o;
  o.dts_s = {0.05, 0.1};
  o.repeats = 1;
  const std::string csv = timestep_csv(run_timestep_study({test::shipped("c_png_trip")}, o));
  EXPECT_EQ(csv.rfind("scenario,dt_s,steps,distance_m,end_speed_kmh,gear_shifts,battery_net_Wh,wh_per_km,soc_cost,energy_error_percent,", 0), 0u);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);
}

TEST(TimestepStudy, RefusesAStepOutsideTheRange) {
  TimestepStudyOptions o;
  o.dts_s = {0.01, 2.0};
  EXPECT_THROW((void)run_timestep_study({test::shipped("c_png_trip")}, o), InputError);
  o.dts_s = {};
  EXPECT_THROW((void)run_timestep_study({test::shipped("c_png_trip")}, o), InputError);
}

}  // namespace
}  // namespace pgaccs

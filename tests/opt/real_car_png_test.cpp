// The paper's question on production EVs: the glide's motor state changes PnG, never CC.

#include "pgaccs/experiments/real_car_png.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "test_util.h"

namespace pgaccs {
namespace {

TEST(RealCarPng, GlideDragOrdersTheSavingAndLeavesCcAlone) {
  RealCarPngOptions o;
  o.vehicles_dir = test::repo_path("vehicles");
  o.vehicles = {"tesla_model3_rwd_2022"};
  o.speeds_kmh = {30.0, 70.0};
  o.trip_template = test::shipped("c_png_trip");
  o.cmaes_too = false;
  o.measured_zero_torque_losses = load_zero_torque_loss_data(test::repo_path("data/motor_maps/advisor/fits.csv"),
                                                             test::repo_path("data/validation/epa_2022_road_load.csv"));
  const std::vector<RealCarPngRow> rows = run_real_car_png(o);
  ASSERT_EQ(rows.size(), 6u);
  for (std::size_t s = 0; s < 2; ++s) {
    const RealCarPngRow& off = rows[3 * s];
    const RealCarPngRow& spin = rows[3 * s + 1];
    const RealCarPngRow& on = rows[3 * s + 2];
    EXPECT_EQ(off.state, GlideMotorState::InverterOff);
    EXPECT_EQ(on.state, GlideMotorState::InverterOn);
    // CC runs at torque all the time: the glide state cannot touch it.
    EXPECT_DOUBLE_EQ(off.cc_Wh_per_km, spin.cc_Wh_per_km);
    EXPECT_DOUBLE_EQ(off.cc_Wh_per_km, on.cc_Wh_per_km);
    // More drag in the glide can only cost (up to the optimisers' spread).
    EXPECT_GE(off.cycle_average_saving_percent + 0.3, spin.cycle_average_saving_percent) << off.speed_kmh;
    EXPECT_GE(spin.cycle_average_saving_percent + 0.3, on.cycle_average_saving_percent) << off.speed_kmh;
    // The measured band at the same optimum. A glide that sheds the drag (inverter off) or the
    // standing loss (inverter off or spin losses) gains from either at the high end; a glide with
    // the inverter on pays the standing loss as CC does, and the drag is in the road load of both.
    EXPECT_GT(off.band_high_saving_percent, off.band_low_saving_percent) << off.speed_kmh;
    EXPECT_GT(spin.band_high_saving_percent, spin.band_low_saving_percent) << off.speed_kmh;
    EXPECT_NEAR(on.band_high_saving_percent, on.band_low_saving_percent, 0.05) << off.speed_kmh;
    // The low end's drag is the car's own for the glides that drag it: the row's own saving.
    EXPECT_NEAR(spin.band_low_saving_percent, spin.cycle_average_saving_percent, 0.05) << off.speed_kmh;
    EXPECT_NEAR(on.band_low_saving_percent, on.cycle_average_saving_percent, 0.05) << off.speed_kmh;
    for (const RealCarPngRow* r : {&off, &spin, &on}) {
      EXPECT_LE(r->band_drag_low_W, r->band_drag_high_W);
      EXPECT_GT(r->band_standing_high_W, 0.0);
      EXPECT_GT(r->png_Wh_per_km, 0.0);
      EXPECT_GE(r->pulse_accel_mps2, 0.0);
      EXPECT_LE(r->glide_accel_mps2, 0.0);
    }
  }
}

TEST(RealCarPng, ACarWithoutAnEpaLineKeepsItsRowsAndSaysWhyItHasNoBand) {
  // A car a user adds to vehicles/ (here the Model 3 under another name) is not in the EPA's
  // road-load list.
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("pgaccs_real_car_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  fs::copy_file(test::repo_path("vehicles/base_ev.toml"), dir / "base_ev.toml", fs::copy_options::overwrite_existing);
  fs::copy_file(test::repo_path("vehicles/tesla_model3_rwd_2022.toml"), dir / "my_ev.toml",
                fs::copy_options::overwrite_existing);
  RealCarPngOptions o;
  o.vehicles_dir = dir.string();
  o.vehicles = {"my_ev"};
  o.speeds_kmh = {50.0};
  o.trip_template = test::shipped("c_png_trip");
  o.trip_template.stop.distance_m = 1500.0;
  o.cmaes_too = false;
  o.swarm_size = 6;
  o.iterations = 4;
  o.measured_zero_torque_losses = load_zero_torque_loss_data(test::repo_path("data/motor_maps/advisor/fits.csv"),
                                                             test::repo_path("data/validation/epa_2022_road_load.csv"));
  const std::vector<RealCarPngRow> rows = run_real_car_png(o);
  ASSERT_EQ(rows.size(), 3u);
  for (const RealCarPngRow& r : rows) {
    EXPECT_GT(r.png_Wh_per_km, 0.0);
    EXPECT_NE(r.band_gap.find("no EPA target and set road load"), std::string::npos) << r.band_gap;
    EXPECT_TRUE(std::isnan(r.band_low_saving_percent));
    EXPECT_TRUE(std::isnan(r.band_high_saving_percent));
  }
  const std::string csv = real_car_png_csv(rows);
  EXPECT_EQ(csv.find("nan"), std::string::npos) << csv;  // an empty cell, not a number
  EXPECT_EQ(real_car_png_json(rows)[0]["band_gap"], rows[0].band_gap);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace pgaccs

// A sweep's points run together (scenario points in the batch engine's lanes, grouped by car,
// step and controller) give each point the row it gets alone, errors included.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "pgaccs/experiments/sweep.h"
#include "pgaccs/io/sweep_file.h"
#include "test_util.h"

namespace pgaccs {
namespace {

namespace fs = std::filesystem;

// A random design over the per-car keys the lanes hold (speed, band, cruise mode, trip length)
// and one they share (the road's friction: two groups). A set speed below the band is refused
// only in combination, so some points are errors.
SweepSpec random_png_sweep(const fs::path& dir) {
  fs::create_directories(dir);
  const fs::path file = dir / "sweep.toml";
  std::ofstream(file) << "name = \"lanes\"\n"
                      << "scenario = \"" << test::repo_path("scenarios/c_png_trip.toml") << "\"\n"
                      << "[design]\nkind = \"random\"\nsamples = 40\nseed = 3\n"
                      << "[[axis]]\nkeys = [\"controller.set_speed_kmh\", \"start.speed_kmh\"]\n"
                      << "values = [60.0, 20.0, 45.0, 90.0, 110.0]\n"
                      << "[[axis]]\nkey = \"controller.pulse_glide.band_kmh\"\nrange = [1.0, 25.0]\n"
                      << "[[axis]]\nkey = \"controller.cruise\"\nvalues = [\"png\", \"cc\"]\n"
                      << "[[axis]]\nkey = \"road.friction_coefficient\"\nvalues = [0.8, 0.5]\n"
                      << "[[axis]]\nkey = \"simulation.stop_distance_m\"\nvalues = [300.0, 600.0]\n";
  return load_sweep_file(file.string());
}

TEST(SweepPoints, TogetherEachPointGetsItsRowAlone) {
  const fs::path dir = fs::temp_directory_path() / ("pgaccs_sweep_points_" + std::to_string(::getpid()));
  const SweepSpec s = random_png_sweep(dir);
  const std::vector<SweepPoint> points = sweep_points(s);
  std::vector<const SweepPoint*> all;
  for (const SweepPoint& p : points) all.push_back(&p);
  const std::vector<nlohmann::json> together = run_sweep_points(s, all);
  ASSERT_EQ(together.size(), points.size());
  int errors = 0;
  for (std::size_t k = 0; k < points.size(); ++k) {
    const nlohmann::json alone = run_sweep_point(s, points[k]);
    EXPECT_EQ(together[k].dump(), alone.dump()) << "point " << k;  // every figure's digits
    errors += alone.contains("error") ? 1 : 0;
  }
  EXPECT_GT(errors, 0);  // the refused combinations are in the population
  EXPECT_LT(errors, 20);
  // The table holds the errors' text (with its commas and quotes) one cell each.
  const std::string csv = sweep_results_csv(s, together);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), static_cast<long>(points.size() + 1));
  EXPECT_NE(csv.find("must be below"), std::string::npos);
  fs::remove_all(dir);
}

// The shipped drive-cycle sweep (eight cycles from four SOCs, every point in the lanes): each
// point's row together is its row alone.
TEST(SweepPoints, DriveCyclesTogetherEachPointGetsItsRowAlone) {
  const SweepSpec s = load_sweep_file(test::repo_path("experiments/sweeps/cycles_soc.toml"));
  const std::vector<SweepPoint> points = sweep_points(s);
  ASSERT_EQ(points.size(), 32u);
  std::vector<const SweepPoint*> all;
  for (const SweepPoint& p : points) all.push_back(&p);
  const std::vector<nlohmann::json> together = run_sweep_points(s, all);
  ASSERT_EQ(together.size(), points.size());
  for (std::size_t k = 0; k < points.size(); ++k) {
    EXPECT_EQ(together[k].dump(), run_sweep_point(s, points[k]).dump()) << "point " << k;
    EXPECT_FALSE(together[k].contains("error")) << "point " << k;
  }
}

}  // namespace
}  // namespace pgaccs

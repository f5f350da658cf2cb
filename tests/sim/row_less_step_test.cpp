// The row-less step (Simulator::advance, what a run without a trace uses) is the full step less
// the trace row: on every shipped scenario and maneuver it gives the same summary, bit for bit.
// (The random population of random_scenarios_test.cpp checks a sample of its scenarios alike.)

#include <gtest/gtest.h>

#include <filesystem>

#include "pgaccs/experiments/maneuvers.h"
#include "pgaccs/io/scenario_file.h"
#include "pgaccs/sim/simulator.h"
#include "test_util.h"

namespace pgaccs {
namespace {

namespace fs = std::filesystem;

void expect_same_summary(const Scenario& s, const std::string& what) {
  const auto [with_row, without_row] = test::summaries_with_and_without_row(s);
  EXPECT_EQ(with_row, without_row) << what;
  // And run() without a trace (which takes the row-less step) agrees with both.
  EXPECT_EQ(with_row, test::summary_text(simulate(s, RunOptions::summary_only()).summary)) << what;
}

TEST(RowLessStep, SameSummaryOnEveryShippedScenario) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(test::repo_path("scenarios"))) {
    if (e.path().extension() != ".toml") continue;
    expect_same_summary(load_scenario_file(e.path().string()).scenario, e.path().filename().string());
    ++n;
  }
  EXPECT_GE(n, 14);
}

TEST(RowLessStep, SameSummaryOnEveryManeuver) {
  const std::vector<std::string> files = maneuver_files(test::repo_path("scenarios/maneuvers"));
  ASSERT_GE(files.size(), 60u);
  for (const std::string& f : files) expect_same_summary(load_scenario_file(f).scenario, f);
}

}  // namespace
}  // namespace pgaccs

// The PnG problem (paper Sec. V.C) and experiments C and D on our model.

#include "pgaccs/opt/pulse_glide_problem.h"

#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <vector>

#include "pgaccs/experiments/png_experiment.h"
#include "pgaccs/io/optimize_file.h"
#include "pgaccs/opt/baselines.h"
#include "test_util.h"

using namespace pgaccs;
using namespace pgaccs::test;

namespace {

PulseGlideProblem problem(PulseGlideObjective objective, double dt_s) {
  PulseGlideProblem p;
  p.trip = shipped("c_png_trip");
  p.trip.dt_s = dt_s;
  p.objective = objective;
  return p;
}

}  // namespace

TEST(PulseGlideTrip, CoversExactlyTheDistanceAndStaysInTheBand) {
  RunResult r;
  const PulseGlideProblem p = problem(PulseGlideObjective::TripSocCost, 0.01);
  const PulseGlideOutcome o = evaluate_pulse_glide(p, 0.8, -0.128, &r);
  ASSERT_TRUE(o.feasible);
  EXPECT_NEAR(o.summary.distance_m, 5000.0, 1e-6);
  EXPECT_EQ(o.fitness, o.summary.soc_cost());
  bool reached_top = false;
  for (const TraceRow& row : r.trace) {
    reached_top = reached_top || row.v_mps >= 35.0 / 3.6 - 0.1 / 3.6;
    if (reached_top) {  // after start-up the speed stays in 25-35 km/h (0.5 km/h tracking margin)
      EXPECT_GE(row.v_mps * 3.6, 24.5) << row.t_s;
      EXPECT_LE(row.v_mps * 3.6, 35.5) << row.t_s;
    }
  }
  EXPECT_TRUE(reached_top);
}

TEST(PulseGlideTrip, InfeasibleTripsGetAFiniteOrderedPenalty) {
  const PulseGlideProblem p = problem(PulseGlideObjective::TripSocCost, 0.05);
  const PulseGlideOutcome no_pulse = evaluate_pulse_glide(p, 0.0, -0.1);   // never leaves V_c
  const PulseGlideOutcome no_glide = evaluate_pulse_glide(p, 0.5, 0.0);    // never falls from the top
  const PulseGlideOutcome slow = evaluate_pulse_glide(p, 0.5, -0.004);     // gets half-way down
  for (const auto& o : {no_pulse, no_glide, slow}) {
    EXPECT_FALSE(o.feasible);
    EXPECT_TRUE(std::isfinite(o.fitness));
    EXPECT_GT(o.fitness, 1.0);
  }
  EXPECT_NEAR(no_pulse.fitness, 2.0, 1e-12);
  EXPECT_NEAR(no_glide.fitness, 1.0 + 2.0 / 3.0, 1e-9);  // a third of the cycle done
  EXPECT_LT(slow.fitness, no_glide.fitness);             // nearer to feasible, better
  const PulseGlideOutcome fine = evaluate_pulse_glide(p, 0.8, -0.128);
  EXPECT_LT(fine.fitness, 0.1);
}

TEST(PulseGlideTrip, CycleAverageNeedsAWholeCycleAndMatchesTheTripScale) {
  const PulseGlideProblem avg = problem(PulseGlideObjective::CycleAverageSocCost, 0.02);
  const PulseGlideProblem trip = problem(PulseGlideObjective::TripSocCost, 0.02);
  const PulseGlideOutcome a = evaluate_pulse_glide(avg, 0.8, -0.128);
  const PulseGlideOutcome t = evaluate_pulse_glide(trip, 0.8, -0.128);
  ASSERT_TRUE(a.feasible);
  EXPECT_NEAR(a.fitness, t.fitness, 0.05 * t.fitness);  // same quantity, without the end effects
  // A glide so slow that only one bottom is reached in 5 km is feasible for the trip measure only.
  const PulseGlideOutcome slow_avg = evaluate_pulse_glide(avg, 2.0, -0.006);
  const PulseGlideOutcome slow_trip = evaluate_pulse_glide(trip, 2.0, -0.006);
  EXPECT_TRUE(slow_trip.feasible);
  EXPECT_FALSE(slow_avg.feasible);
}

TEST(PulseGlideTrip, IgpsoWithThePaperBudgetLandsNearTheGridOptimum) {
  // Cycle-averaged objective (smooth) at a coarse step so the test stays quick; the study over
  // 20 seeds and both objectives is `pgaccs baselines`.
  const PulseGlideProblem p = problem(PulseGlideObjective::CycleAverageSocCost, 0.05);
  const Fitness f = pulse_glide_fitness(p);
  const GridResult grid = grid_search(f, p.box, {0.1, 0.02}, {0.01, 0.002}, 0);
  int within = 0;
  const int seeds = 6;
  for (int seed = 1; seed <= seeds; ++seed) {
    IgpsoParams ip;  // paper Table III: 20 x 20
    ip.seed = static_cast<std::uint64_t>(seed);
    const IgpsoResult r = igpso_minimize(f, p.box, ip);
    EXPECT_LE(r.evaluations, 400);
    if (r.best_fitness <= grid.best_fitness * 1.005) ++within;
  }
  EXPECT_GE(within, seeds / 2 + 1) << within << " of " << seeds << " seeds within 0.5 % of the grid's "
                                   << grid.best_fitness;
}

TEST(PaperC, OptimalPulseAndGlideBeatsCcWithASlidingGlide) {
  OptimizeConfig c = load_optimize_file(repo_path("experiments/d_png_regen_glide.toml"));
  const PngExperimentResult r = run_png_experiment(c);
  const PulseGlideComparison& o = r.optimum;
  EXPECT_NEAR(o.png.summary.distance_m, 5000.0, 1e-6);
  EXPECT_NEAR(o.cc.summary.distance_m, 5000.0, 1e-6);
  EXPECT_GT(o.soc_saving_percent, 5.0);             // PnG saves against CC (paper: 28.3 %)
  EXPECT_GT(o.corrected_energy_saving_percent, 5.0);  // also with the end speed credited
  EXPECT_EQ(o.png.glide_execution, "slide");        // paper: the optimal glide uses no regen
  EXPECT_LT(o.png.summary.energy.battery_in_J, 0.01 * o.png.summary.energy.battery_out_J);
  // D: a glide at -0.5 m/s^2 needs the brakes; it costs more than the optimum and than CC.
  ASSERT_TRUE(r.imposed.has_value());
  EXPECT_EQ(r.imposed->png.glide_execution, "brake (regen)");
  EXPECT_GT(r.imposed->png.summary.energy.battery_in_J, 0.0);
  EXPECT_GT(r.imposed->png.summary.soc_cost(), o.png.summary.soc_cost());
  EXPECT_GT(r.imposed->png.summary.soc_cost(), o.cc.summary.soc_cost());
}

// The PnG fitness is dt-converged (issue 7): at the optimum the trip's SOC cost at the search's
// 0.02 s and at 0.005 s agree within 0.1 %, and so does experiment D's imposed glide.
TEST(PaperC, OptimumAndExperimentDAreTimeStepConverged) {
  const OptimizeConfig c = load_optimize_file(repo_path("experiments/d_png_regen_glide.toml"));
  const PngExperimentResult r = run_png_experiment(c);
  const double a1 = r.igpso.best_point[0], a2 = r.igpso.best_point[1];
  auto soc_cost_at = [&](double dt_s, double glide) {
    Scenario s = with_pulse_glide(c.report_trip, a1, glide);
    s.dt_s = dt_s;
    return simulate(s, RunOptions::summary_only()).summary.soc_cost();
  };
  const double coarse = soc_cost_at(0.02, a2), fine = soc_cost_at(0.005, a2);
  EXPECT_NEAR(coarse, fine, 0.001 * fine) << "a_x1 = " << a1 << ", a_x2 = " << a2;
  ASSERT_TRUE(c.imposed_glide_accel_mps2.has_value());
  const double d_coarse = soc_cost_at(0.02, *c.imposed_glide_accel_mps2);
  const double d_mid = soc_cost_at(0.01, *c.imposed_glide_accel_mps2);
  const double d_fine = soc_cost_at(0.005, *c.imposed_glide_accel_mps2);
  EXPECT_NEAR(d_coarse, d_fine, 0.001 * d_fine);
  EXPECT_NEAR(d_mid, d_fine, 0.001 * d_fine);
}

TEST(GridSearch, PlansAtMostWhatItEvaluatesAndExactlyThatForAnInteriorBest) {
  const Box box{{0.0, -2.0}, {2.0, 0.0}};
  const std::vector<double> coarse{0.1, 0.02}, fine{0.01, 0.002};
  const std::size_t planned = planned_grid_evaluations(box, coarse, fine);
  EXPECT_EQ(planned, 21u * 101u + 41u * 41u);  // the coarse grid, then +-2 coarse steps at the fine step
  for (const auto& [best, interior] : {std::pair{Point{0.73, -1.31}, true}, std::pair{Point{0.0, -1.31}, false},
                                       std::pair{Point{2.0, 0.0}, false}}) {
    const Fitness bowl = [best = best](const Point& x) {
      return (x[0] - best[0]) * (x[0] - best[0]) + (x[1] - best[1]) * (x[1] - best[1]);
    };
    const GridResult r = grid_search(bowl, box, coarse, fine, 1);
    if (interior) {
      EXPECT_EQ(static_cast<std::size_t>(r.evaluations), planned);
    } else {
      EXPECT_LT(static_cast<std::size_t>(r.evaluations), planned);  // the fine grid is cut at the box's edge
    }
  }
}

TEST(BaselineStudy, CountsTripsSoThatTheLastReportIsTheWholeWork) {
  OptimizeConfig c = load_optimize_file(repo_path("experiments/c_png_igpso_cycle_average.toml"));
  c.problem.trip.dt_s = 0.1;  // a small study: the counting, not the optimum, is under test
  c.igpso.swarm_size = 6;  // DE needs 5
  c.igpso.iterations = 3;
  c.grid_coarse_step = {0.5, 0.5};
  c.grid_fine_step = {0.25, 0.25};
  std::vector<std::pair<std::size_t, std::size_t>> reports;
  const BaselineStudy s = run_baseline_study(c, 2, [&](std::size_t done, std::size_t all) { reports.emplace_back(done, all); }, 1);
  ASSERT_GE(reports.size(), 3u);
  const std::size_t runs = s.runs.size();  // 2 IGPSO seeds and 4 pagmo algorithms x 1 seed
  EXPECT_EQ(runs, 6u);
  const std::size_t all = static_cast<std::size_t>(s.grid.evaluations) + runs * static_cast<std::size_t>(s.budget);
  EXPECT_EQ(reports.front().first, 0u);
  EXPECT_GE(reports.front().second, all);  // planned before the grid: at most the fine grid too many
  EXPECT_EQ(reports[1], std::make_pair(static_cast<std::size_t>(s.grid.evaluations), all));
  EXPECT_EQ(reports.back(), std::make_pair(all, all));
  for (std::size_t k = 2; k < reports.size(); ++k) EXPECT_GT(reports[k].first, reports[k - 1].first);
}

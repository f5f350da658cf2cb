// pagmo2's CMA-ES run one generation at a time, each generation's points evaluated as one batch
// (modules/pagmo): the same run, evaluation for evaluation, as one evolve() asking point by point.

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <memory>
#include <vector>

#include "pgaccs/opt/baselines.h"
#include "pgaccs/opt/pulse_glide_problem.h"
#include "test_util.h"

using namespace pgaccs;
using namespace pgaccs::test;

namespace {

// The batch sizes a fitness was asked for, one entry per call of Fitness::many.
struct Calls {
  std::vector<std::size_t> sizes;
};

// f with a batch evaluation that gives f's own values and counts its calls.
Fitness counted(const Fitness::One& f, const std::shared_ptr<Calls>& calls) {
  return Fitness(f, [f, calls](const Point* xs, std::size_t n, double* out) {
    calls->sizes.push_back(n);
    for (std::size_t k = 0; k < n; ++k) out[k] = f(xs[k]);
  });
}

void expect_same_run(const OptimizerRun& batched, const OptimizerRun& alone) {
  EXPECT_EQ(batched.evaluations, alone.evaluations);
  EXPECT_EQ(batched.best_point, alone.best_point);
  EXPECT_EQ(batched.best_fitness, alone.best_fitness);
  EXPECT_EQ(batched.best_so_far, alone.best_so_far);  // every evaluation's value, in order
}

// Rosenbrock's valley, with a ripple so that a run's path depends on every digit.
double valley(const Point& x) {
  double v = 0.0;
  for (std::size_t d = 0; d + 1 < x.size(); ++d) {
    v += 100.0 * std::pow(x[d + 1] - x[d] * x[d], 2) + std::pow(1.0 - x[d], 2);
  }
  return v + 0.01 * std::sin(37.0 * x[0]);
}

}  // namespace

TEST(PagmoCmaes, ByGenerationIsTheSameRunAsOneEvolve) {
  const Box box{{-2.0, -1.0}, {2.0, 3.0}};
  for (const int population : {6, 10, 20}) {
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
      SCOPED_TRACE(::testing::Message() << "population " << population << ", seed " << seed);
      auto calls = std::make_shared<Calls>();
      const OptimizerRun batched = run_pagmo("cmaes", counted(valley, calls), box, population, 15, seed);
      const OptimizerRun alone = run_pagmo("cmaes", Fitness(valley), box, population, 15, seed);
      expect_same_run(batched, alone);
      // The initial population, then one batch per generation, each the whole population.
      ASSERT_EQ(calls->sizes.size(), 16u);
      for (const std::size_t n : calls->sizes) EXPECT_EQ(n, static_cast<std::size_t>(population));
    }
  }
}

TEST(PagmoCmaes, AnOddCountOfDeviatesPerGenerationRunsAsOneEvolve) {
  // 3 dimensions x 5 points: 15 normal deviates a generation, so a generation's draws would not
  // start where one evolve()'s do; the points are then evaluated as asked.
  const Box box{{-2.0, -1.0, -1.0}, {2.0, 3.0, 3.0}};
  auto calls = std::make_shared<Calls>();
  const OptimizerRun batched = run_pagmo("cmaes", counted(valley, calls), box, 5, 10, 3);
  expect_same_run(batched, run_pagmo("cmaes", Fitness(valley), box, 5, 10, 3));
  EXPECT_TRUE(calls->sizes.empty());
}

TEST(PagmoCmaes, ThePngTripInTheLanesIsTheSameRunAsPointByPoint) {
  PulseGlideProblem p;
  p.trip = shipped("c_png_trip");
  p.trip.dt_s = 0.05;
  p.objective = PulseGlideObjective::CycleAverageSocCost;
  const Fitness lanes = pulse_glide_fitness(p);
  ASSERT_TRUE(lanes.many());
  const Fitness one_by_one([&lanes](const Point& x) { return lanes(x); });
  for (const std::uint64_t seed : {1u, 7u}) {
    SCOPED_TRACE(::testing::Message() << "seed " << seed);
    expect_same_run(run_pagmo("cmaes", lanes, p.box, 10, 6, seed), run_pagmo("cmaes", one_by_one, p.box, 10, 6, seed));
  }
}

// A FitnessPool gathers the points of runs that each ask for one at a time into batches, and every
// run gets the values it would get alone, whatever the batching: runs of different lengths, a run
// that throws, and a run that never calls all end.

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <stdexcept>

#include "pgaccs/opt/fitness_pool.h"

namespace pgaccs {
namespace {

double bowl(const Point& x) { return (x[0] - 0.3) * (x[0] - 0.3) + std::sin(3.0 * x[1]); }

TEST(FitnessPool, EveryRunGetsItsOwnValuesAndThePointsAreBatched) {
  std::atomic<long long> batched{0}, largest{0};
  const Fitness f(bowl, [&](const Point* xs, std::size_t n, double* out) {
    for (std::size_t k = 0; k < n; ++k) out[k] = bowl(xs[k]);
    batched += static_cast<long long>(n);
    long long seen = largest.load();
    while (static_cast<long long>(n) > seen && !largest.compare_exchange_weak(seen, static_cast<long long>(n))) {
    }
  });
  constexpr std::size_t kRuns = 40;
  FitnessPool pool(f, 2);
  const Fitness pooled = pool.caller();
  std::vector<double> sums(kRuns, 0.0), expected(kRuns, 0.0);
  std::size_t finished = 0;
  run_pooled(pool, kRuns, [&](std::size_t i) {
    // A run whose next point depends on the last value, for 10 + i points.
    Point x{0.01 * static_cast<double>(i), 0.5};
    for (std::size_t k = 0; k < 10 + i; ++k) {
      const double v = pooled(x);
      sums[i] += v;
      x = {x[0] + 0.1 * v, x[1] - 0.01};
    }
  }, [&](std::size_t done, std::size_t all) {
    EXPECT_EQ(all, kRuns);
    finished = done;
  });
  for (std::size_t i = 0; i < kRuns; ++i) {
    Point x{0.01 * static_cast<double>(i), 0.5};
    for (std::size_t k = 0; k < 10 + i; ++k) {
      const double v = bowl(x);
      expected[i] += v;
      x = {x[0] + 0.1 * v, x[1] - 0.01};
    }
  }
  EXPECT_EQ(sums, expected);
  EXPECT_EQ(finished, kRuns);
  EXPECT_EQ(pool.points(), batched.load());
  EXPECT_EQ(pool.points(), static_cast<long long>(kRuns * 10 + kRuns * (kRuns - 1) / 2));
  EXPECT_GT(largest.load(), 8);  // points of many runs went together
  EXPECT_LT(pool.batches(), pool.points() / 4);
}

TEST(FitnessPool, ARunThatThrowsOrNeverCallsDoesNotHoldTheOthers) {
  FitnessPool pool(Fitness(bowl), 2);
  const Fitness pooled = pool.caller();
  std::atomic<int> calls{0};
  EXPECT_THROW(run_pooled(pool, 6, [&](std::size_t i) {
    if (i == 2) throw std::runtime_error("run 2 fails");
    if (i == 4) return;  // never calls
    for (int k = 0; k < 5; ++k) {
      (void)pooled({0.1 * k, 0.2});
      ++calls;
    }
  }), std::runtime_error);
  EXPECT_EQ(calls.load(), 20);
}

}  // namespace
}  // namespace pgaccs

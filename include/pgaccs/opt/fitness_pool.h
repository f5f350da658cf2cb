#pragma once
/// @file
/// One fitness called from many optimiser runs at once, each asking for one point at a time (the
/// pagmo2 algorithms of a baseline study, one run per thread): the points that wait are evaluated
/// together, up to kFitnessBatch at a time, by the fitness's batch evaluation (Fitness::many, the
/// PnG trip's SIMD lanes). A caller blocks until its value is ready. The values are the fitness's
/// own, so no run's outcome depends on which points shared a batch, or on the thread count.

#include <condition_variable>
#include <cstddef>
#include <mutex>
#include <vector>

#include "pgaccs/opt/search_space.h"

namespace pgaccs {

class FitnessPool {
 public:
  /// @param evaluators how many batches may be evaluated at once (the cores to use, >= 1)
  FitnessPool(const Fitness& f, int evaluators);
  FitnessPool(const FitnessPool&) = delete;
  FitnessPool& operator=(const FitnessPool&) = delete;

  /// A run that will call the pool; a batch is evaluated when every entered run waits on it.
  void enter();
  /// The run has ended and calls no more.
  void leave();
  /// The fitness a run calls (one point at a time): the pool's.
  [[nodiscard]] Fitness caller();
  /// f(x), evaluated with the points other runs wait on.
  double operator()(const Point& x);

  /// Batches evaluated and the points in them (how well the pool batched; read once the runs are done).
  [[nodiscard]] long long batches() const noexcept { return batches_; }
  [[nodiscard]] long long points() const noexcept { return points_; }

 private:
  struct Request {
    const Point* x;
    double value;
    bool done;
  };
  // Takes up to kFitnessBatch waiting requests and evaluates them with the lock released.
  void evaluate_some(std::unique_lock<std::mutex>& lock);
  [[nodiscard]] bool batch_ready() const noexcept;

  Fitness f_;
  int evaluators_;
  std::mutex m_;
  std::condition_variable cv_;
  std::vector<Request*> queue_;
  int live_ = 0;        // runs entered and not left
  int waiting_ = 0;     // callers whose value is not yet ready (queued or in a batch)
  int evaluating_ = 0;  // batches being evaluated
  long long batches_ = 0, points_ = 0;
};

/// Runs body(0) .. body(n - 1) each on its own thread, all at once (runs that wait on a
/// FitnessPool, entered before and left after each body). The first exception is rethrown after
/// all finish; finished(done, n) is told after each body, one call at a time.
void run_pooled(FitnessPool& pool, std::size_t n, const std::function<void(std::size_t)>& body,
                const std::function<void(std::size_t done, std::size_t all)>& finished = {});

}  // namespace pgaccs

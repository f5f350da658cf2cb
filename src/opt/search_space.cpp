#include "pgaccs/opt/search_space.h"

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/info.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <mutex>
#include <optional>

namespace pgaccs {

void Box::clamp(Point& x) const noexcept {
  for (std::size_t d = 0; d < x.size(); ++d) x[d] = std::clamp(x[d], lower[d], upper[d]);
}

void parallel_for(std::size_t n, int threads, const std::function<void(std::size_t)>& body) {
  const int workers = worker_count(threads);
  if (workers <= 1 || n <= 1) {
    for (std::size_t i = 0; i < n; ++i) body(i);
    return;
  }
  // oneTBB's scheduler (work stealing, nesting-safe); each index once, results land in the
  // caller's slots, so the outcome does not depend on the thread count. The first exception
  // cancels the rest and is rethrown here.
  // More threads than cores is what the caller asked for: without room in oneTBB's thread pool (one
  // worker fewer than the cores) the arena would get fewer, and oneTBB would print a warning.
  std::optional<tbb::global_control> room;
  if (workers > tbb::info::default_concurrency()) room.emplace(tbb::global_control::max_allowed_parallelism, workers);
  tbb::task_arena arena(workers);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t i = r.begin(); i != r.end(); ++i) body(i);
                      },
                      tbb::simple_partitioner());
  });
}

void parallel_for(std::size_t n, int threads, const std::function<void(std::size_t)>& body,
                  const std::function<void(std::size_t done, std::size_t all)>& finished) {
  if (!finished) {
    parallel_for(n, threads, body);
    return;
  }
  std::size_t done = 0;
  std::mutex m;
  parallel_for(n, threads, [&](std::size_t i) {
    body(i);
    const std::lock_guard<std::mutex> lock(m);
    finished(++done, n);
  });
}

std::vector<double> evaluate_batch(const Fitness& f, const std::vector<Point>& xs, int threads) {
  std::vector<double> out(xs.size());
  if (!f.many() || xs.size() < 2) {
    parallel_for(xs.size(), threads, [&](std::size_t i) { out[i] = f(xs[i]); });
    return out;
  }
  parallel_for_shares(xs.size(), threads,
                      [&](std::size_t first, std::size_t n) { f.many()(xs.data() + first, n, out.data() + first); });
  return out;
}

void parallel_for_shares(std::size_t n, int threads, const std::function<void(std::size_t first, std::size_t count)>& body) {
  if (n == 0) return;
  const auto workers = static_cast<std::size_t>(worker_count(threads));
  const std::size_t share = std::clamp<std::size_t>((n + workers - 1) / workers, 1, kFitnessBatch);
  parallel_for((n + share - 1) / share, threads, [&](std::size_t k) {
    const std::size_t first = k * share;
    body(first, std::min(share, n - first));
  });
}

double Random::normal() noexcept {
  double u1 = uniform();
  while (u1 <= 0.0) u1 = uniform();
  const double u2 = uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * 3.14159265358979323846 * u2);
}

}  // namespace pgaccs

#pragma once
/// @file
/// What every optimizer here works on: a box of any dimension and a fitness to minimise, plus a
/// deterministic parallel evaluator and the seeded random numbers they share.

#include <cstdint>
#include <functional>
#include <random>
#include <type_traits>
#include <utility>
#include <vector>

#include "pgaccs/threads.h"

namespace pgaccs {

using Point = std::vector<double>;

struct Box {
  Point lower, upper;
  [[nodiscard]] std::size_t dim() const noexcept { return lower.size(); }
  [[nodiscard]] double width(std::size_t d) const noexcept { return upper[d] - lower[d]; }
  /// Clamps x into the box.
  void clamp(Point& x) const noexcept;
};

/// A fitness to minimise. It must be safe to call from several threads at once, and finite
/// (infeasible points get a finite penalty). It may also evaluate many points in one call (a batch
/// engine behind it, such as the PnG trip's lanes): `many` must give each point what `one` gives,
/// bit for bit, so that where evaluate_batch splits the points never changes a result.
class Fitness {
 public:
  using One = std::function<double(const Point&)>;
  using Many = std::function<void(const Point* xs, std::size_t n, double* out)>;
  Fitness() = default;
  template <class F, class = std::enable_if_t<std::is_invocable_r_v<double, const F&, const Point&> &&
                                              !std::is_same_v<std::decay_t<F>, Fitness>>>
  Fitness(F one) : one_(std::move(one)) {}  // NOLINT: a lambda is a fitness
  Fitness(One one, Many many) : one_(std::move(one)), many_(std::move(many)) {}
  double operator()(const Point& x) const { return one_(x); }
  [[nodiscard]] explicit operator bool() const noexcept { return static_cast<bool>(one_); }
  [[nodiscard]] const Many& many() const noexcept { return many_; }

 private:
  One one_;
  Many many_;
};

/// Runs body(0) .. body(n - 1) on `threads` threads (<= 0: all cores), each index once. The first
/// exception thrown by a body is rethrown after all threads finish.
void parallel_for(std::size_t n, int threads, const std::function<void(std::size_t)>& body);

/// The same, telling `finished(done, n)` after each body returns: one call at a time, with the
/// count of bodies done so far (progress for long work; null for none).
void parallel_for(std::size_t n, int threads, const std::function<void(std::size_t)>& body,
                  const std::function<void(std::size_t done, std::size_t all)>& finished);

/// The most points (trips) that run together as one batch.
inline constexpr std::size_t kFitnessBatch = 64;

/// Items [0, n) in consecutive shares, one share a thread at least and at most kFitnessBatch items
/// each: body(first, count) for each share, on `threads` threads (<= 0: all cores). What a share
/// holds depends on n and the thread count only, never on timing.
void parallel_for_shares(std::size_t n, int threads, const std::function<void(std::size_t first, std::size_t count)>& body);

/// f at each point, on `threads` threads (<= 0: all cores). Each result lands in its own slot, so
/// the output is the same for any thread count. A fitness that evaluates many points at once gets
/// them in shares (parallel_for_shares).
[[nodiscard]] std::vector<double> evaluate_batch(const Fitness& f, const std::vector<Point>& xs,
                                                 int threads);

/// Random numbers that are the same on every standard library: mt19937_64's sequence is fixed by
/// the standard; the conversions below are ours (std distributions are not portable).
class Random {
 public:
  explicit Random(std::uint64_t seed) : g_(seed) {}
  double uniform() noexcept { return static_cast<double>(g_() >> 11) * 0x1.0p-53; }  ///< [0, 1)
  double uniform(double lo, double hi) noexcept { return lo + (hi - lo) * uniform(); }
  double normal() noexcept;  ///< standard normal (Box-Muller)
  std::size_t index(std::size_t n) noexcept { return static_cast<std::size_t>(uniform() * static_cast<double>(n)); }

 private:
  std::mt19937_64 g_;
};

}  // namespace pgaccs

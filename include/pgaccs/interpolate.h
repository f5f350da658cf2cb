#pragma once
/// @file
/// Piecewise-linear lookup shared by tables over time, position and SOC: linear between points,
/// the end values held outside them.

#include <algorithm>
#include <vector>

namespace pgaccs {

/// y(v) for ascending x (same length as y, at least one point).
[[nodiscard]] inline double interpolate_clamped(const std::vector<double>& x, const std::vector<double>& y,
                                                double v) noexcept {
  if (v <= x.front()) return y.front();
  if (v >= x.back()) return y.back();
  const auto k = static_cast<std::size_t>(std::upper_bound(x.begin(), x.end(), v) - x.begin());
  const double f = (v - x[k - 1]) / (x[k] - x[k - 1]);
  return y[k - 1] + f * (y[k] - y[k - 1]);
}

/// Inside one cell of a table, [x_lo, x_hi) with values y_lo, y_hi: how far v is along it, and the
/// value there. T: double, or lanes (pgaccs/lanes.h), each with its own cell.
template <class T>
[[nodiscard]] inline T cell_fraction(T v, T x_lo, T x_hi) noexcept {
  return (v - x_lo) / (x_hi - x_lo);
}
template <class T>
[[nodiscard]] inline T cell_value(T y_lo, T y_hi, T f) noexcept {
  return y_lo + f * (y_hi - y_lo);
}

/// Where v falls on ascending x: k, the first point after v (as std::upper_bound), and f, the
/// fraction of the way from x[k-1] to x[k] (0 outside the table: the end value holds there).
struct TablePosition {
  std::size_t k = 0;
  double f = 0.0;
  /// y at this position, for any y over the same x: several curves share one search.
  [[nodiscard]] double of(const std::vector<double>& y) const noexcept {
    if (k == 0) return y.front();
    if (k == y.size()) return y.back();
    return cell_value(y[k - 1], y[k], f);
  }
};

/// The position of v, from a cursor the caller keeps between calls (k as in TablePosition):
/// O(1) while v moves by small steps, as SOC does in a run.
[[nodiscard]] inline TablePosition locate_from(const std::vector<double>& x, double v, std::size_t& k) noexcept {
  const std::size_t n = x.size();
  if (k > n) k = n;
  while (k > 0 && x[k - 1] > v) --k;
  while (k < n && x[k] <= v) ++k;
  if (k == 0 || k == n) return {k, 0.0};
  return {k, cell_fraction(v, x[k - 1], x[k])};
}


}  // namespace pgaccs

#pragma once
/// @file
/// One physics for one car and for many. The blocks that run on every step are templates over
/// their number type T: double for one car (the Simulator), a SIMD batch of doubles for a batch of
/// cars stepped in lockstep (sim/batch_simulator.h), one car per lane. A branch on a car's state
/// is written as a select: both sides are computed and each lane keeps one, which gives the same
/// bits as the branch (IEEE arithmetic is correctly rounded on every instruction set, and nothing
/// is contracted into FMA). LaneOps<T> is what such a type offers: double's is here, the SIMD
/// batches' is in src/sim/batch_kernel.h (and a pair of them, stepped as one, in
/// src/sim/lane_twin.h), which only the batch kernels include.

#include <cmath>
#include <cstddef>
#include <type_traits>

namespace pgaccs {

template <class T>
struct LaneOps;

template <>
struct LaneOps<double> {
  using Mask = bool;
  static double select(bool c, double a, double b) noexcept { return c ? a : b; }
  static double abs(double x) noexcept { return std::abs(x); }
  static double sqrt(double x) noexcept { return std::sqrt(x); }
  static double copysign(double magnitude, double sign) noexcept { return std::copysign(magnitude, sign); }
  static bool isfinite(double x) noexcept { return std::isfinite(x); }
  static bool any(bool c) noexcept { return c; }
  static bool all(bool c) noexcept { return c; }
  /// Toward zero, for 0 <= x < 2^63 (a table cell: one conversion each way, no libm call).
  static double trunc(double x) noexcept { return static_cast<double>(static_cast<std::ptrdiff_t>(x)); }
  /// table[i] for a whole number i >= 0 held as a double (lanes gather one entry each).
  static double gather(const double* table, double i) noexcept { return table[static_cast<std::ptrdiff_t>(i)]; }
};

/// What a comparison of two T gives: bool for one car, one bit per lane for many.
template <class T>
using MaskOf = typename LaneOps<T>::Mask;

/// c ? a : b, lane by lane.
template <class T, class M>
[[nodiscard]] inline T lane_select(const M& c, const T& a, const T& b) noexcept {
  return LaneOps<T>::select(c, a, b);
}
/// c ? a() : b(), lane by lane, computing a side only where some lane takes it: for one car a
/// branch; for lanes that all agree, one side (most steps: all cars drive, or all spin below the
/// corner speed), else both and a select. The same bits as either.
template <class M, class A, class B>
[[nodiscard]] inline auto lane_if(const M& c, A a, B b) noexcept {
  using T = decltype(a());
  if constexpr (std::is_same_v<T, double>) {
    return c ? a() : b();
  } else {
    if (LaneOps<T>::all(c)) return a();
    if (!LaneOps<T>::any(c)) return b();
    return LaneOps<T>::select(c, a(), b());
  }
}

/// std::min's rule, (b < a) ? b : a, so that NaN and -0 come out as std::min gives them.
template <class T>
[[nodiscard]] inline T lane_min(const T& a, const T& b) noexcept {
  return lane_select(b < a, b, a);
}
/// std::max's rule, (a < b) ? b : a.
template <class T>
[[nodiscard]] inline T lane_max(const T& a, const T& b) noexcept {
  return lane_select(a < b, b, a);
}
/// std::clamp's rule, (v < lo) ? lo : (hi < v) ? hi : v.
template <class T>
[[nodiscard]] inline T lane_clamp(const T& v, const T& lo, const T& hi) noexcept {
  return lane_select(v < lo, lo, lane_select(hi < v, hi, v));
}
template <class T>
[[nodiscard]] inline T lane_abs(const T& x) noexcept {
  return LaneOps<T>::abs(x);
}
template <class T>
[[nodiscard]] inline T lane_sqrt(const T& x) noexcept {
  return LaneOps<T>::sqrt(x);
}

}  // namespace pgaccs

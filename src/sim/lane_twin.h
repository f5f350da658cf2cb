#pragma once
// Two registers of lanes stepped as one number type, so that the lanes' step runs two groups of
// cars side by side. The step is one long chain of dependent operations (demand, gear, torque,
// speed, power, current, SOC), so a lone register waits on each result's latency; a second,
// independent register fills those waits. Every operation is its halves' operation, lane by lane,
// so each lane's bits are the ones it gets in a lone register (docs/batch-engine.md).
// Private to the batch kernels: B is an xsimd batch whose LaneOps the kernel header defines.

#include <cstddef>

#include "pgaccs/lanes.h"

namespace pgaccs {

template <class BM>
struct LaneTwinMask {
  BM lo, hi;
  LaneTwinMask() = default;
  LaneTwinMask(bool c) : lo(c), hi(c) {}  // NOLINT(google-explicit-constructor): as the batches' masks
  LaneTwinMask(const BM& l, const BM& h) : lo(l), hi(h) {}
  friend LaneTwinMask operator&&(const LaneTwinMask& x, const LaneTwinMask& y) { return {x.lo && y.lo, x.hi && y.hi}; }
  friend LaneTwinMask operator||(const LaneTwinMask& x, const LaneTwinMask& y) { return {x.lo || y.lo, x.hi || y.hi}; }
  friend LaneTwinMask operator==(const LaneTwinMask& x, const LaneTwinMask& y) { return {x.lo == y.lo, x.hi == y.hi}; }
  friend LaneTwinMask operator!=(const LaneTwinMask& x, const LaneTwinMask& y) { return {x.lo != y.lo, x.hi != y.hi}; }
  friend LaneTwinMask operator!(const LaneTwinMask& x) { return {!x.lo, !x.hi}; }
};

template <class B>
struct LaneTwin {
  using Mask = LaneTwinMask<typename LaneOps<B>::Mask>;
  B lo, hi;
  LaneTwin() = default;
  LaneTwin(double x) : lo(x), hi(x) {}  // NOLINT(google-explicit-constructor): as the batches' broadcast
  LaneTwin(const B& l, const B& h) : lo(l), hi(h) {}

#define PGACCS_TWIN_ARITHMETIC(op)                                                                      \
  friend LaneTwin operator op(const LaneTwin& x, const LaneTwin& y) { return {x.lo op y.lo, x.hi op y.hi}; } \
  LaneTwin& operator op##=(const LaneTwin& y) { return *this = *this op y; }
  PGACCS_TWIN_ARITHMETIC(+)
  PGACCS_TWIN_ARITHMETIC(-)
  PGACCS_TWIN_ARITHMETIC(*)
  PGACCS_TWIN_ARITHMETIC(/)
#undef PGACCS_TWIN_ARITHMETIC
  friend LaneTwin operator-(const LaneTwin& x) { return {-x.lo, -x.hi}; }

#define PGACCS_TWIN_COMPARISON(op) \
  friend Mask operator op(const LaneTwin& x, const LaneTwin& y) { return {x.lo op y.lo, x.hi op y.hi}; }
  PGACCS_TWIN_COMPARISON(<)
  PGACCS_TWIN_COMPARISON(<=)
  PGACCS_TWIN_COMPARISON(>)
  PGACCS_TWIN_COMPARISON(>=)
  PGACCS_TWIN_COMPARISON(==)
  PGACCS_TWIN_COMPARISON(!=)
#undef PGACCS_TWIN_COMPARISON
};

template <class B>
struct LaneOps<LaneTwin<B>> {
  using T = LaneTwin<B>;
  using Mask = typename T::Mask;
  using Half = LaneOps<B>;
  static T load(const double* p) noexcept { return {Half::load(p), Half::load(p + B::size)}; }
  static void store(double* p, const T& x) noexcept {
    Half::store(p, x.lo);
    Half::store(p + B::size, x.hi);
  }
  static T select(const Mask& c, const T& a, const T& b) noexcept {
    return {Half::select(c.lo, a.lo, b.lo), Half::select(c.hi, a.hi, b.hi)};
  }
  static T abs(const T& x) noexcept { return {Half::abs(x.lo), Half::abs(x.hi)}; }
  static T sqrt(const T& x) noexcept { return {Half::sqrt(x.lo), Half::sqrt(x.hi)}; }
  static T copysign(const T& m, const T& s) noexcept { return {Half::copysign(m.lo, s.lo), Half::copysign(m.hi, s.hi)}; }
  static Mask isfinite(const T& x) noexcept { return {Half::isfinite(x.lo), Half::isfinite(x.hi)}; }
  static bool any(const Mask& c) noexcept { return Half::any(c.lo || c.hi); }
  static bool all(const Mask& c) noexcept { return Half::all(c.lo && c.hi); }
  static T trunc(const T& x) noexcept { return {Half::trunc(x.lo), Half::trunc(x.hi)}; }
  static T gather(const double* table, const T& i) noexcept { return {Half::gather(table, i.lo), Half::gather(table, i.hi)}; }
  static void gather_cell(const double* table, const T& i, std::size_t row, T& c00, T& c01, T& c10, T& c11) noexcept {
    Half::gather_cell(table, i.lo, row, c00.lo, c01.lo, c10.lo, c11.lo);
    Half::gather_cell(table, i.hi, row, c00.hi, c01.hi, c10.hi, c11.hi);
  }
};

}  // namespace pgaccs

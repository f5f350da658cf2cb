#pragma once
/// @file
/// A speed over time, linear between breakpoints: the form of drive cycles and of the other
/// vehicles' speed profiles. Before the first point it holds the first speed, after the last the
/// last one.

#include <cstddef>
#include <string>
#include <vector>

namespace pgaccs {

struct SpeedSample {
  double v_mps = 0.0;
  double accel_mps2 = 0.0;  ///< slope of the segment in use (feed-forward for the speed PI)
};

class SpeedProfile {
 public:
  SpeedProfile() = default;
  /// @param t_s strictly ascending; @param v_mps >= 0, same length (checked by the loaders)
  SpeedProfile(std::vector<double> t_s, std::vector<double> v_mps);

  /// Speed at t and the mean slope over [t, t + dt] (exact feed-forward for one step, also
  /// across a breakpoint).
  [[nodiscard]] SpeedSample at(double t_s, double dt_s) const noexcept;
  [[nodiscard]] double speed_mps(double t_s) const noexcept;
  /// Distance covered from t0 to t1, integrated exactly (trapezoids between breakpoints).
  [[nodiscard]] double distance_m(double t0_s, double t1_s) const noexcept;

  /// Least and greatest speed over [t0, t1] (the tolerance band of a drive cycle).
  void range_mps(double t0_s, double t1_s, double& lo_mps, double& hi_mps) const noexcept;

  /// The same lookups with a cursor that the caller keeps between calls: when time only moves
  /// forward by small steps (a run), each costs O(1) instead of a binary search.
  [[nodiscard]] double speed_mps(double t_s, std::size_t& cursor) const noexcept;
  [[nodiscard]] SpeedSample at(double t_s, double dt_s, std::size_t& cursor) const noexcept;
  void range_mps(double t0_s, double t1_s, double& lo_mps, double& hi_mps, std::size_t& cursor) const noexcept;
  /// Distance from t0 to t1 with t0's cursor (left at t1).
  [[nodiscard]] double distance_m(double t0_s, double t1_s, std::size_t& cursor) const noexcept;

  /// Distance covered since a fixed start time, read at times that only grow: each reading is
  /// distance_m(t0, t1) to the bit (which is one reading of a fresh odometer), at O(1) a reading
  /// where distance_m(t0, t1) walks every point from t0 again. For many readings out from one
  /// moment (the maneuver suite's threat classification, a cycle's grade rows).
  class Odometer {
   public:
    Odometer(const SpeedProfile& profile, double t0_s) noexcept;
    /// distance_m(t0, t1_s); t1_s must not be less than the previous reading's.
    [[nodiscard]] double distance_m(double t1_s) noexcept;

   private:
    const SpeedProfile* profile_;
    double t0_s_;
    double whole_m_ = 0.0;  // the trapezoids between the points passed so far
    double t_s_, v_mps_;    // the last point passed (t0 and its speed at first)
    std::size_t k_;         // the next point
    std::size_t speed_cursor_ = 0;  // for the speed at each reading (the same value as speed_mps(t))
  };

  /// A point after the last (a speed recorded as it is driven: a string's car ahead). Look-ups
  /// already made are not redone: a reader must not have looked beyond the last point before.
  void append(double t_s, double v_mps) {
    t_.push_back(t_s);
    v_.push_back(v_mps);
  }
  void reserve(std::size_t points) {
    t_.reserve(points);
    v_.reserve(points);
  }
  /// No points, its room kept (a record reused for the next car: no fresh pages to fault in).
  void clear() noexcept {
    t_.clear();
    v_.clear();
  }

  [[nodiscard]] double start_s() const noexcept { return t_.empty() ? 0.0 : t_.front(); }
  [[nodiscard]] double end_s() const noexcept { return t_.empty() ? 0.0 : t_.back(); }
  [[nodiscard]] const std::vector<double>& times_s() const noexcept { return t_; }
  [[nodiscard]] const std::vector<double>& speeds_mps() const noexcept { return v_; }
  [[nodiscard]] bool empty() const noexcept { return t_.empty(); }

 private:
  // First index whose time is after t (as std::upper_bound), found by walking from `cursor`.
  [[nodiscard]] std::size_t after(double t_s, std::size_t& cursor) const noexcept;
  [[nodiscard]] double speed_at_index(double t_s, std::size_t k) const noexcept;
  std::vector<double> t_, v_;
};

}  // namespace pgaccs

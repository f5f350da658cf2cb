#pragma once
/// @file
/// Lead tracking: what the controller is told about the lead, made from the radar's raw
/// measurements (docs/safety.md, "Sensor and tracker").
///
/// A production ACC does not act on raw radar returns: a tracker filters range and range rate,
/// estimates the lead's acceleration and, since it knows the measurement's age, predicts the lead
/// to the present. Two trackers:
/// - Difference (exact without noise): the lead's acceleration is the difference of successive
///   lead speeds, through a first-order filter of time constant `accel_filter_time_s` (0: none).
/// - Kalman: a constant-acceleration Kalman filter on [gap, lead speed, lead acceleration] with the
///   ego's own travel as a known input (the car knows its wheel speed and odometer exactly),
///   measurement noise from the radar's own standard deviations, and white jerk of spectral
///   density j^2 x 1 s as process noise (a lead whose acceleration changes by about j in a second,
///   a hard brake for j = 5 m/s^3). The textbook model (Bar-Shalom, Li, Kirubarajan, "Estimation
///   with Applications to Tracking and Navigation", 2001, sec. 6.2.3, the continuous white-noise
///   jerk model).
/// Latency compensation: the measurement describes the lead `latency_s` ago; the track is predicted
/// forward over that time, the lead at its estimated acceleration until it stops, the ego by its own
/// odometer, so that the gap and the speeds the controller gets are those of now.

#include <array>

#include "pgaccs/sense/radar.h"

namespace pgaccs {

/// The tracker's memory. update() allocates nothing.
class LeadTracker {
 public:
  void reset();
  /// @param measured the radar's measurement, raw
  /// @param measured_at_ego_x_m, age_s where the ego was when it was made, and how long ago
  ///        (Radar::measured_at_ego_x_m(), Radar::age_s())
  /// @param ego_x_m, ego_speed_mps the ego now (odometer and wheel speed)
  /// @return the lead as the controller uses it: filtered, with its acceleration, predicted to now
  [[nodiscard]] RadarTarget update(const RadarParams& p, const RadarTarget& measured, double measured_at_ego_x_m,
                                   double age_s, double dt_s, double ego_x_m, double ego_speed_mps) noexcept;

 private:
  void kalman_start(const RadarParams& p, const RadarTarget& m) noexcept;
  void kalman_step(const RadarParams& p, const RadarTarget& m, double dt_s, double ego_moved_m) noexcept;
  int prev_index_ = -1;
  double prev_lead_speed_mps_ = 0.0, accel_estimate_mps2_ = 0.0;
  double prev_ego_x_m_ = 0.0;             // the ego's odometer at the last measurement
  std::array<double, 3> x_{};             // Kalman state: gap, lead speed, lead acceleration
  std::array<std::array<double, 3>, 3> P_{};  // its covariance
};

}  // namespace pgaccs

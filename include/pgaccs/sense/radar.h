#pragma once
/// @file
/// Forward range sensor (model spec §3.6): the nearest visible vehicle ahead in the ego lane within
/// d_max gives the gap d and the lead speed; none means free road. Optionally the measurement is
/// late (latency) and noisy (seeded Gaussian noise on range and range rate); the lead's speed is
/// the ego's speed at the measurement plus the measured range rate. What the controller gets is
/// the lead tracker's estimate made from these (sense/lead_tracker.h).

#include <cstdint>
#include <random>
#include <vector>

#include "pgaccs/scenario/traffic.h"

namespace pgaccs {

/// How the lead tracker estimates the lead (sense/lead_tracker.h).
enum class LeadTracking : std::uint8_t { Difference, Kalman };

struct RadarParams {
  double range_max_m = 200.0;  ///< d_max (paper: 200 m)
  double latency_s = 0.0;      ///< age of the measurement the controller gets
  double range_noise_m = 0.0;  ///< standard deviation of the range noise
  double range_rate_noise_mps = 0.0;
  std::uint64_t seed = 1;
  /// Time constant of the first-order filter on the lead's acceleration (0: the raw difference
  /// of successive lead speeds, exact without noise).
  double accel_filter_time_s = 0.0;
  LeadTracking tracking = LeadTracking::Difference;
  /// The Kalman tracker's process noise: white jerk of spectral density j^2 x 1 s.
  double tracker_jerk_mps3 = 5.0;
  /// Predict the track forward over the measurement's age (latency_s) to the present.
  bool latency_compensation = true;
  /// Whether the lead brakes is asked of its estimated acceleration minus this many standard
  /// deviations of the estimate (Kalman tracker; the difference tracker has none).
  double braking_caution_sigma = 2.0;
};

struct RadarTarget {
  bool detected = false;
  int index = -1;          ///< which other vehicle
  double gap_m = 0.0;      ///< d
  double lead_x_m = 0.0;
  double lead_speed_mps = 0.0;
  double range_rate_mps = 0.0;  ///< d' = V_lead - v_ego
  double lead_accel_mps2 = 0.0;  ///< the tracker's estimate (the raw measurement has none)
  double lead_accel_sigma_mps2 = 0.0;  ///< its standard deviation (Kalman tracker; 0 otherwise)
};

/// The truth: nearest visible in-lane vehicle ahead within range, at time t.
[[nodiscard]] RadarTarget detect_lead(const RadarParams& p, double t_s, double ego_x_m, double ego_v_mps,
                                      const std::vector<OtherVehicle>& vehicles,
                                      const std::vector<OtherVehicleState>& others) noexcept;

/// The sensor with its memory (latency line, noise generator). Sized once by reset(); measure()
/// allocates nothing. It returns the raw measurement, latency_s old.
class Radar {
 public:
  void reset(const RadarParams& p, double dt_s);
  /// @param nearest the nearest in-lane vehicle ahead (true positions), if the caller knows it;
  ///        when it is visible it is the one the sensor sees, without a second search
  [[nodiscard]] RadarTarget measure(const RadarParams& p, double t_s, double ego_x_m, double ego_v_mps,
                                    const std::vector<OtherVehicle>& vehicles,
                                    const std::vector<OtherVehicleState>& others, int nearest = -1) noexcept;
  /// The ego's odometer when the last measurement returned was made, and that measurement's age.
  [[nodiscard]] double measured_at_ego_x_m() const noexcept { return measured_at_ego_x_m_; }
  [[nodiscard]] double age_s() const noexcept { return age_s_; }

 private:
  double gaussian() noexcept;
  struct Detection {
    RadarTarget target;
    double ego_x_m = 0.0;  // where the ego was when it was made
  };
  std::vector<Detection> line_;  // ring buffer of true detections
  double measured_at_ego_x_m_ = 0.0, age_s_ = 0.0;
  std::size_t head_ = 0, filled_ = 0, delay_steps_ = 0;
  std::mt19937_64 rng_;
  bool have_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace pgaccs

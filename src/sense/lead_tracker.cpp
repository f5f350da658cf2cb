#include "pgaccs/sense/lead_tracker.h"

#include <algorithm>
#include <cmath>

namespace pgaccs {
namespace {

// A noise-free channel still gets a small variance: the filter's update stays well posed.
constexpr double kNoiseFloor = 1e-3;

}  // namespace

void LeadTracker::reset() {
  prev_index_ = -1;
  prev_lead_speed_mps_ = accel_estimate_mps2_ = prev_ego_x_m_ = 0.0;
  x_ = {};
  P_ = {};
}

void LeadTracker::kalman_start(const RadarParams& p, const RadarTarget& m) noexcept {
  // A new track: where it is measured, its acceleration unknown (about j x 1 s either way).
  const double sr = std::max(p.range_noise_m, kNoiseFloor), sv = std::max(p.range_rate_noise_mps, kNoiseFloor);
  x_ = {m.gap_m, m.lead_speed_mps, 0.0};
  P_ = {};
  P_[0][0] = sr * sr;
  P_[1][1] = sv * sv;
  P_[2][2] = p.tracker_jerk_mps3 * p.tracker_jerk_mps3;
}

void LeadTracker::kalman_step(const RadarParams& p, const RadarTarget& m, double dt, double ego_moved_m) noexcept {
  // Predict: gap' = V_lead - v_ego, V_lead' = a_lead, a_lead' = white jerk; the ego's travel is known.
  const double F[3][3] = {{1.0, dt, 0.5 * dt * dt}, {0.0, 1.0, dt}, {0.0, 0.0, 1.0}};
  const std::array<double, 3> x = x_;
  for (int i = 0; i < 3; ++i) x_[i] = F[i][0] * x[0] + F[i][1] * x[1] + F[i][2] * x[2];
  x_[0] -= ego_moved_m;
  double FP[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) FP[i][j] = F[i][0] * P_[0][j] + F[i][1] * P_[1][j] + F[i][2] * P_[2][j];
  const double q = p.tracker_jerk_mps3 * p.tracker_jerk_mps3;  // m^2/s^5: j^2 over 1 s
  const double d2 = dt * dt, d3 = d2 * dt, d4 = d3 * dt, d5 = d4 * dt;
  const double Q[3][3] = {{d5 / 20.0, d4 / 8.0, d3 / 6.0}, {d4 / 8.0, d3 / 3.0, d2 / 2.0}, {d3 / 6.0, d2 / 2.0, dt}};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) P_[i][j] = FP[i][0] * F[j][0] + FP[i][1] * F[j][1] + FP[i][2] * F[j][2] + q * Q[i][j];
  // Update with the measured gap and lead speed (H picks the first two states).
  const double sr = std::max(p.range_noise_m, kNoiseFloor), sv = std::max(p.range_rate_noise_mps, kNoiseFloor);
  const double S00 = P_[0][0] + sr * sr, S01 = P_[0][1], S11 = P_[1][1] + sv * sv;
  const double det = S00 * S11 - S01 * S01;
  const double I00 = S11 / det, I01 = -S01 / det, I11 = S00 / det;
  double K[3][2];
  for (int i = 0; i < 3; ++i) {
    K[i][0] = P_[i][0] * I00 + P_[i][1] * I01;
    K[i][1] = P_[i][0] * I01 + P_[i][1] * I11;
  }
  const double r0 = m.gap_m - x_[0], r1 = m.lead_speed_mps - x_[1];
  for (int i = 0; i < 3; ++i) x_[i] += K[i][0] * r0 + K[i][1] * r1;
  double P[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) P[i][j] = P_[i][j] - K[i][0] * P_[0][j] - K[i][1] * P_[1][j];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) P_[i][j] = 0.5 * (P[i][j] + P[j][i]);  // symmetric against round-off
}

RadarTarget LeadTracker::update(const RadarParams& p, const RadarTarget& measured, double measured_at_ego_x_m,
                                double age_s, double dt_s, double ego_x_m, double ego_speed_mps) noexcept {
  RadarTarget m = measured;
  if (!m.detected) {
    prev_index_ = -1;
    prev_lead_speed_mps_ = 0.0;
    return m;
  }
  const bool same_track = m.index == prev_index_;
  if (p.tracking == LeadTracking::Kalman) {
    if (same_track) {
      kalman_step(p, m, dt_s, measured_at_ego_x_m - prev_ego_x_m_);
    } else {
      kalman_start(p, m);
    }
    m.gap_m = std::max(0.0, x_[0]);
    m.lead_speed_mps = std::max(0.0, x_[1]);
    m.lead_accel_mps2 = x_[2];
    m.lead_accel_sigma_mps2 = std::sqrt(std::max(0.0, P_[2][2]));
  } else {
    if (same_track) {
      const double raw = (m.lead_speed_mps - prev_lead_speed_mps_) / dt_s;
      const double k = p.accel_filter_time_s > 0.0 ? dt_s / (p.accel_filter_time_s + dt_s) : 1.0;
      accel_estimate_mps2_ += k * (raw - accel_estimate_mps2_);
    } else {
      accel_estimate_mps2_ = 0.0;
    }
    m.lead_accel_mps2 = accel_estimate_mps2_;
  }
  prev_index_ = m.index;
  prev_lead_speed_mps_ = measured.lead_speed_mps;
  prev_ego_x_m_ = measured_at_ego_x_m;

  if (p.latency_compensation && age_s > 0.0) {
    // To the present: the lead at its estimated acceleration until it stops, the ego by its odometer.
    const double tau = age_s;
    const double v = m.lead_speed_mps, a = m.lead_accel_mps2;
    double moved = v * tau + 0.5 * a * tau * tau, v_now = v + a * tau;
    if (v_now < 0.0) {  // it stops within the latency
      moved = a < 0.0 ? v * v / (-2.0 * a) : 0.0;
      v_now = 0.0;
    }
    m.gap_m = std::max(0.0, m.gap_m + moved - (ego_x_m - measured_at_ego_x_m));
    m.lead_x_m += moved;
    m.lead_speed_mps = v_now;
    if (v_now <= 0.0) m.lead_accel_mps2 = std::max(0.0, m.lead_accel_mps2);
  }
  m.range_rate_mps = m.lead_speed_mps - ego_speed_mps;
  return m;
}

}  // namespace pgaccs

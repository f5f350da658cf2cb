// The lead tracker: exact without noise (the difference of lead speeds, latency compensated by
// closed-form prediction), and with noise a Kalman filter whose estimates are unbiased, tighter
// than the raw measurement, and quick to see a lead start to brake.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "pgaccs/sense/lead_tracker.h"
#include "pgaccs/sense/radar.h"

namespace pgaccs {
namespace {

// A lead `gap0` ahead at v0, braking at `decel` from t_brake until it stops.
OtherVehicle braking_lead(double gap0, double v0, double t_brake, double decel) {
  OtherVehicle o;
  o.name = "lead";
  o.entry_gap_m = gap0;
  o.speed = SpeedProfile({0.0, t_brake, t_brake + v0 / decel}, {v0, v0, 0.0});
  return o;
}

struct Track {
  std::vector<double> t, true_gap, true_speed, true_accel, gap, speed, accel;
};

// The ego at a constant speed; the radar and tracker as the simulator wires them.
Track track(RadarParams p, const OtherVehicle& lead, double ego_v, double seconds, double dt = 0.02) {
  const std::vector<OtherVehicle> traffic{lead};
  std::vector<OtherVehicleState> states;
  start_traffic(traffic, 0.0, states);
  Radar radar;
  LeadTracker tracker;
  radar.reset(p, dt);
  tracker.reset();
  Track r;
  double ego_x = 0.0;
  for (int k = 0; k * dt < seconds; ++k) {
    const double t = k * dt;
    const RadarTarget raw = radar.measure(p, t, ego_x, ego_v, traffic, states, 0);
    const RadarTarget m = tracker.update(p, raw, radar.measured_at_ego_x_m(), radar.age_s(), dt, ego_x, ego_v);
    if (m.detected) {
      r.t.push_back(t);
      r.true_gap.push_back(states[0].x_m - ego_x);
      r.true_speed.push_back(states[0].v_mps);
      r.true_accel.push_back(lead.speed.at(t + 1e-9, dt).accel_mps2);
      r.gap.push_back(m.gap_m);
      r.speed.push_back(m.lead_speed_mps);
      r.accel.push_back(m.lead_accel_mps2);
    }
    step_traffic(traffic, t, dt, ego_x, states);
    ego_x += ego_v * dt;
  }
  return r;
}

TEST(LeadTracker, WithoutNoiseTheDifferenceIsExactAndLatencyIsPredictedAway) {
  RadarParams p;
  const OtherVehicle lead = braking_lead(80.0, 25.0, 3.0, 3.0);
  const Track now = track(p, lead, 20.0, 8.0);
  ASSERT_FALSE(now.t.empty());
  p.latency_s = 0.3;
  const Track late = track(p, lead, 20.0, 8.0);
  ASSERT_EQ(late.t.size() + 15, now.t.size());  // nothing for the first 0.3 s
  // Away from the moment the lead starts to brake (which the sensor learns 0.3 s late), the
  // compensated track is the truth: constant-acceleration prediction is exact for a constant
  // acceleration.
  for (std::size_t i = 0; i < late.t.size(); ++i) {
    const double t = late.t[i];
    if (t > 3.0 && t < 3.0 + 0.3 + 0.05) continue;
    EXPECT_NEAR(late.gap[i], late.true_gap[i], 1e-6) << t;
    EXPECT_NEAR(late.speed[i], late.true_speed[i], 1e-9) << t;
  }
  // Uncompensated, the gap and the lead speed are those of 0.3 s (15 steps) ago, exactly.
  p.latency_compensation = false;
  const Track raw = track(p, lead, 20.0, 8.0);
  ASSERT_EQ(raw.t.size(), now.t.size() - 15);
  for (std::size_t i = 0; i < raw.t.size(); ++i) {
    EXPECT_NEAR(raw.gap[i], now.true_gap[i], 1e-9) << raw.t[i];
    EXPECT_NEAR(raw.speed[i], now.true_speed[i], 1e-9) << raw.t[i];
  }
  EXPECT_GT(std::abs(raw.gap.back() - raw.true_gap.back()), 0.5);  // which is not the gap now
}

TEST(LeadTracker, TheKalmanTrackIsUnbiasedAndTighterThanTheRadar) {
  RadarParams p;
  p.range_noise_m = 0.5;
  p.range_rate_noise_mps = 0.3;
  p.tracking = LeadTracking::Kalman;
  // A lead braking steadily at 2 m/s^2 for 10 s: after a second to settle, the errors.
  const Track r = track(p, braking_lead(100.0, 30.0, 0.0, 2.0), 30.0, 11.0);
  double gap_sq = 0.0, speed_sq = 0.0, accel_sum = 0.0, accel_sq = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    if (r.t[i] < 1.0 || r.t[i] > 10.0) continue;
    gap_sq += std::pow(r.gap[i] - r.true_gap[i], 2);
    speed_sq += std::pow(r.speed[i] - r.true_speed[i], 2);
    accel_sum += r.accel[i] - r.true_accel[i];
    accel_sq += std::pow(r.accel[i] - r.true_accel[i], 2);
    ++n;
  }
  ASSERT_GT(n, 400);
  EXPECT_LT(std::sqrt(gap_sq / n), 0.5 / 2.0);   // tighter than one range measurement
  EXPECT_LT(std::sqrt(speed_sq / n), 0.3 / 2.0);  // and than one range-rate measurement
  EXPECT_LT(std::abs(accel_sum / n), 0.15);       // unbiased acceleration
  EXPECT_LT(std::sqrt(accel_sq / n), 1.0);
}

TEST(LeadTracker, TheKalmanTrackSeesAHardBrakeWithinAFewTenthsOfASecond) {
  // A lead that brakes at 6 m/s^2: the estimate passes -3 m/s^2 (half of it) within 0.4 s in
  // every one of 50 noise seeds. The price of that speed: at this noise a steady lead can look
  // like braking by up to about 3 m/s^2 for a moment (never 3.5, and the ACC asks no more of it
  // than stopping behind where such a lead would stop).
  RadarParams p;
  p.range_noise_m = 0.5;
  p.range_rate_noise_mps = 0.3;
  p.tracking = LeadTracking::Kalman;
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    p.seed = seed;
    const Track r = track(p, braking_lead(100.0, 30.0, 5.0, 6.0), 30.0, 6.0);
    double seen = 1e9, false_alarm = 0.0;
    for (std::size_t i = 0; i < r.t.size(); ++i) {
      if (r.t[i] > 1.0 && r.t[i] < 5.0) false_alarm = std::min(false_alarm, r.accel[i]);
      if (r.t[i] >= 5.0 && r.accel[i] < -3.0) seen = std::min(seen, r.t[i] - 5.0);
    }
    EXPECT_LT(seen, 0.4) << "seed " << seed;
    EXPECT_GT(false_alarm, -3.5) << "seed " << seed;
  }
}

}  // namespace
}  // namespace pgaccs

// The odometer of a speed profile: each reading, and distance_m(t0, t1), is the distance by its
// definition to the bit, over random profiles and random rising times (on the profile's points,
// between them, before the first and after the last, and repeated).

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <random>
#include <vector>

#include "pgaccs/scenario/speed_profile.h"

using namespace pgaccs;

namespace {

SpeedProfile random_profile(std::mt19937_64& rng) {
  std::uniform_int_distribution<int> count(1, 30);
  std::uniform_real_distribution<double> step(0.05, 8.0), speed(0.0, 40.0), start(-5.0, 10.0);
  std::vector<double> t, v;
  double time = start(rng);
  for (int i = count(rng); i > 0; --i) {
    t.push_back(time);
    v.push_back(rng() % 5 == 0 ? 0.0 : speed(rng));  // standstills too
    time += step(rng);
  }
  return SpeedProfile(std::move(t), std::move(v));
}

// The distance by its definition: the trapezoids from t0 to each point after it, then to t1.
double plain_distance(const SpeedProfile& p, double t0, double t1) {
  const std::vector<double>& t = p.times_s();
  const std::vector<double>& v = p.speeds_mps();
  if (t.empty() || t1 <= t0) return 0.0;
  double total = 0.0, at = t0, speed = p.speed_mps(t0);
  auto k = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), t0) - t.begin());
  for (; k < t.size() && t[k] < t1; ++k) {
    total += 0.5 * (speed + v[k]) * (t[k] - at);
    at = t[k];
    speed = v[k];
  }
  total += 0.5 * (speed + p.speed_mps(t1)) * (t1 - at);
  return total;
}

}  // namespace

TEST(SpeedProfileOdometer, EveryReadingIsDistanceFromTheStartToTheBit) {
  std::mt19937_64 rng(20261225);
  std::uniform_real_distribution<double> gap(0.0, 0.7), t0_draw(-10.0, 60.0);
  long readings = 0;
  for (int c = 0; c < 400; ++c) {
    const SpeedProfile p = random_profile(rng);
    const double t0 = rng() % 4 == 0 ? p.times_s()[rng() % p.times_s().size()] : t0_draw(rng);
    SpeedProfile::Odometer odometer(p, t0);
    double t1 = t0 - 1.0;  // from before the start: no distance yet
    while (t1 < p.end_s() + 20.0) {
      const double want = plain_distance(p, t0, t1);
      const double got = odometer.distance_m(t1);
      ASSERT_EQ(std::bit_cast<std::uint64_t>(want), std::bit_cast<std::uint64_t>(got))
          << "case " << c << ", t0 = " << t0 << ", t1 = " << t1 << ": " << want << " against " << got;
      ASSERT_EQ(std::bit_cast<std::uint64_t>(want), std::bit_cast<std::uint64_t>(p.distance_m(t0, t1)));
      ++readings;
      // The next time: on a point of the profile, a small or large step, or the same time again.
      const int how = static_cast<int>(rng() % 6);
      if (how == 0) {
        for (double pt : p.times_s()) {
          if (pt > t1) {
            t1 = pt;
            break;
          }
        }
      } else if (how != 1) {
        t1 += how == 2 ? 1e-9 : gap(rng);
      }
      if (how == 1 && rng() % 2 == 0) t1 += 0.002;  // a repeated time, or a step of the search's grid
    }
  }
  EXPECT_GT(readings, 10000);
}

TEST(SpeedProfileOdometer, AnEmptyProfileCoversNothing) {
  const SpeedProfile empty;
  SpeedProfile::Odometer odometer(empty, 0.0);
  EXPECT_EQ(odometer.distance_m(5.0), 0.0);
}

TEST(SpeedProfileOdometer, ConstantSpeedCoversSpeedTimesTime) {
  const SpeedProfile p({0.0, 100.0}, {20.0, 20.0});
  SpeedProfile::Odometer odometer(p, 10.0);
  EXPECT_DOUBLE_EQ(odometer.distance_m(15.0), 100.0);
  EXPECT_DOUBLE_EQ(odometer.distance_m(150.0), 20.0 * 140.0);  // held after the last point
}

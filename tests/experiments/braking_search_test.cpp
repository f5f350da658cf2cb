// The threat classification's braking search (include/pgaccs/experiments/braking_search.h) against
// its definition stepped plainly: the lead's path integrated again from t0 at each 2 ms step, every
// trial stepped to its end, a bisection one probe after another. Over a seeded population of
// leads (holding, braking to a stop, stop-and-go, wandering, leaving the lane) and ego states, the
// answers are the same to the bit: every least deceleration, and each trial at decelerations
// around it (where the look-ahead is nearest its round-off bound) and at random.
//
// CI runs PGACCS_BRAKING_CASES (default 300) cases; the documented long run is
//   PGACCS_BRAKING_CASES=20000 ./build/tests/pgaccs_tests --gtest_filter='BrakingSearch*'

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "pgaccs/ctrl/threat.h"
#include "pgaccs/experiments/braking_search.h"

using namespace pgaccs;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The definition: the ego's acceleration ego_a held through the delay, then braking at decel
// (reached at jerk from there, never beyond limit(v)), stepped 2 ms at a time to its end, the lead
// where its profile has taken it since t0.
template <class Limit>
bool plain_avoids(double decel, double jerk, double t0, double ego_x, double ego_v, double ego_a, const OtherVehicle& o,
                  double lead_x, Limit limit, double delay) {
  constexpr double dt = 0.002;
  double x = ego_x, v = ego_v, t = t0, a = -ego_a;
  while (v > 0.0 && t < t0 + 120.0) {
    a = t < t0 + delay ? -ego_a : std::min({decel, limit(v), a + jerk * dt});
    const double v1 = std::max(0.0, v - a * dt);
    x += 0.5 * (v + v1) * dt;
    v = v1;
    t += dt;
    if (t >= o.exit_time_s) return true;
    if (x >= lead_x + o.speed.distance_m(t0, t)) return false;
  }
  return true;
}

double plain_least(double jerk, double t0, double ego_x, double ego_v, double ego_a, const OtherVehicle& o, double lead_x,
                   double delay) {
  const auto none = [](double) { return kInf; };
  if (plain_avoids(0.0, jerk, t0, ego_x, ego_v, ego_a, o, lead_x, none, delay)) return 0.0;
  if (!plain_avoids(30.0, jerk, t0, ego_x, ego_v, ego_a, o, lead_x, none, delay)) return kInf;
  double lo = 0.0, hi = 30.0;
  for (int k = 0; k < 40; ++k) {
    const double mid = 0.5 * (lo + hi);
    (plain_avoids(mid, jerk, t0, ego_x, ego_v, ego_a, o, lead_x, none, delay) ? hi : lo) = mid;
  }
  return hi;
}

struct Case {
  std::string kind;
  OtherVehicle lead;
  double t0 = 0.0, ego_x = 0.0, ego_v = 0.0, ego_a = 0.0, lead_x = 0.0, jerk = 0.0, delay = 0.0;
};

Case random_case(std::mt19937_64& rng, int index) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const auto in = [&](double lo, double hi) { return lo + (hi - lo) * u(rng); };
  Case c;
  const double v = in(0.5, 40.0);
  std::vector<double> t{0.0}, speed{std::max(0.0, v * in(0.3, 1.2))};
  auto to = [&](double dt_s, double v_mps) {
    t.push_back(t.back() + dt_s);
    speed.push_back(std::max(0.0, v_mps));
  };
  switch (index % 5) {
    case 0:
      c.kind = "holding";
      to(200.0, speed.back());
      break;
    case 1:
      c.kind = "braking to a stop";
      to(in(0.0, 10.0), speed.back());
      to(speed.back() / in(1.0, 10.0), 0.0);
      break;
    case 2:
      c.kind = "stop-and-go";
      while (t.back() < 150.0) {
        to(in(1.0, 8.0), speed.back());
        to(in(1.0, 3.0), 0.0);
        to(in(1.0, 6.0), 0.0);
        to(in(1.0, 2.5), in(4.0, 15.0));
      }
      break;
    case 3:
      c.kind = "wandering";
      while (t.back() < 150.0) {
        to(in(2.0, 8.0), speed.back());
        to(in(0.3, 1.5), std::clamp(speed.back() + in(-6.0, 6.0), 0.0, 45.0));
      }
      break;
    default:
      c.kind = "braking, then leaving the lane";
      to(in(0.0, 5.0), speed.back());
      to(in(1.0, 8.0), speed.back() * in(0.0, 0.8));
      c.lead.exit_time_s = in(1.0, 15.0);  // after the threat begins (below)
      break;
  }
  c.lead.name = "lead";
  c.lead.speed = SpeedProfile(std::move(t), std::move(speed));
  c.t0 = in(0.0, 30.0);  // the threat begins somewhere in the run
  c.lead.exit_time_s += c.t0;
  c.ego_x = in(0.0, 2000.0);
  c.ego_v = v;
  c.lead_x = c.ego_x + in(0.3, 150.0);
  const double jerks[] = {2.5, 5.0, 1e3, in(0.5, 20.0)};
  c.jerk = jerks[rng() % 4];
  c.delay = rng() % 3 == 0 ? 0.0 : in(0.0, 0.6);
  c.ego_a = rng() % 2 == 0 ? 0.0 : in(0.0, 2.5);  // speeding up when the threat begins (drawn last: the rest as before)
  return c;
}

std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

}  // namespace

TEST(BrakingSearch, EveryAnswerIsTheStepByStepDefinitionsToTheBit) {
  const char* env = std::getenv("PGACCS_BRAKING_CASES");
  const int cases = env ? std::max(5, std::atoi(env)) : 300;
  std::mt19937_64 rng(17);
  std::vector<LeadPath::Point> room;
  int finite = 0;
  for (int i = 0; i < cases; ++i) {
    const Case c = random_case(rng, i);
    const std::string what = "case " + std::to_string(i) + " (" + c.kind + ")";
    LeadPath path(c.lead, c.t0, c.lead_x, room);
    const double want = plain_least(c.jerk, c.t0, c.ego_x, c.ego_v, c.ego_a, c.lead, c.lead_x, c.delay);
    const double got = least_avoiding_decel_mps2(c.jerk, c.ego_x, c.ego_v, c.ego_a, path, c.delay);
    ASSERT_EQ(bits(want), bits(got)) << what << ": least deceleration " << want << " against " << got;
    finite += std::isfinite(want) && want > 0.0;
    // Single trials: at the edge (the look-ahead nearest its bound), either side of it, at random.
    std::vector<double> decels{std::uniform_real_distribution<double>(0.0, 12.0)(rng)};
    if (std::isfinite(want) && want > 0.0) {
      for (double f : {1.0, 1.0 - 1e-12, 1.0 + 1e-12, 1.0 - 1e-6, 1.0 + 1e-6, 0.9, 1.1}) decels.push_back(want * f);
    }
    for (double d : decels) {
      const bool plain = plain_avoids(d, c.jerk, c.t0, c.ego_x, c.ego_v, c.ego_a, c.lead, c.lead_x, [](double) { return kInf; }, c.delay);
      ASSERT_EQ(plain, avoids_contact(d, c.jerk, c.ego_x, c.ego_v, c.ego_a, path, NoSpeedLimit{}, c.delay))
          << what << ": braking at " << d;
    }
    // A trial under a limit that depends on the speed (as the ACC's authority does) steps plainly.
    const auto limit = [](double v) { return v < 10.0 ? 5.0 : 3.5; };
    ASSERT_EQ(plain_avoids(kInf, c.jerk, c.t0, c.ego_x, c.ego_v, c.ego_a, c.lead, c.lead_x, limit, c.delay),
              avoids_contact(kInf, c.jerk, c.ego_x, c.ego_v, c.ego_a, path, limit, c.delay))
        << what << ": the speed-limited trial";
  }
  EXPECT_GT(finite, cases / 3) << "too few cases that need braking: the population tests little";
}

// The least deceleration against the closed form of ctrl/threat.h (continuous braking from now on,
// no latency): behind a lead that holds its speed or brakes to a stop, with the jerk so high that
// the ramp is a few steps. They differ by the 2 ms steps and the ramp only.
TEST(BrakingSearch, LeastDecelerationIsTheClosedFormsWithoutLatency) {
  std::vector<LeadPath::Point> room;
  struct Row {
    double v, vl, gap, lead_decel;
  };
  for (const Row& r : {Row{30.0, 20.0, 20.0, 0.0}, Row{25.0, 10.0, 30.0, 0.0}, Row{20.0, 20.0, 30.0, 6.0},
                       Row{30.0, 25.0, 15.0, 4.0}, Row{15.0, 0.0, 40.0, 0.0}}) {
    OtherVehicle lead;
    const double stop_s = r.lead_decel > 0.0 ? r.vl / r.lead_decel : 200.0;
    lead.speed = r.lead_decel > 0.0 ? SpeedProfile({0.0, stop_s}, {r.vl, 0.0}) : SpeedProfile({0.0, 200.0}, {r.vl, r.vl});
    LeadPath path(lead, 0.0, 100.0 + r.gap, room);
    const double need = least_avoiding_decel_mps2(1e4, 100.0, r.v, 0.0, path, 0.0);
    const double closed = needed_deceleration_mps2(r.gap, r.v, r.vl, -r.lead_decel);
    EXPECT_NEAR(need, closed, 0.01 * closed) << "v " << r.v << ", lead " << r.vl << " braking at " << r.lead_decel << ", gap " << r.gap;
  }
}

#include "pgaccs/sim/platoon.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "pgaccs/ctrl/acc.h"
#include "pgaccs/io/errors.h"

namespace pgaccs {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The L2 and L-infinity norms of v(t) - v0, v piecewise constant per step at the step's end speed,
// summed as the steps come.
struct DeviationNorms {
  double v0 = 0.0, sum = 0.0, worst = 0.0, t_prev = 0.0;
  void add(double t_s, double v_mps) noexcept {
    const double e = v_mps - v0;
    sum += e * e * (t_s - t_prev);
    worst = std::max(worst, std::abs(e));
    t_prev = t_s;
  }
  [[nodiscard]] double l2() const noexcept { return std::sqrt(sum); }
};

double ratio(double num, double den) { return den > 0.0 ? num / den : kNaN; }

// A car's speed, one point per step from t = 0: the profile of the lead the next car sees.
struct SpeedRecord {
  std::vector<double> t_s, v_mps;
  void add(double t, double v) {
    if (t <= t_s.back()) return;  // a shortened last step of zero length adds no point
    t_s.push_back(t);
    v_mps.push_back(v);
  }
};

// The car ahead as a lead vehicle: its recorded speed, entering at the follower's gap.
OtherVehicle recorded_lead(const PlatoonCar& car, SpeedRecord&& ahead, double gap_m) {
  OtherVehicle lead;
  lead.name = car.name;
  lead.length_m = car.length_m;
  lead.entry_gap_m = gap_m;
  lead.speed = SpeedProfile(std::move(ahead.t_s), std::move(ahead.v_mps));
  return lead;
}

// The scripted vehicle the first car follows: the nearest one in its lane at t = 0 (-1: none).
int first_lead(const Scenario& first) noexcept {
  int lead_index = -1;
  for (std::size_t i = 0; i < first.traffic.size(); ++i) {
    const OtherVehicle& o = first.traffic[i];
    if (o.entry_time_s <= 0.0 && o.exit_time_s > 0.0 &&
        (lead_index < 0 || o.entry_gap_m < first.traffic[static_cast<std::size_t>(lead_index)].entry_gap_m)) {
      lead_index = static_cast<int>(i);
    }
  }
  return lead_index;
}

}  // namespace

bool PlatoonResult::any_collision() const noexcept {
  for (const PlatoonCar& c : cars) {
    if (c.run.summary.collision) return true;
  }
  return false;
}

double PlatoonResult::battery_net_Wh() const noexcept {
  double sum = 0.0;
  for (const PlatoonCar& c : cars) sum += c.run.summary.energy.battery_net_J() / 3600.0;
  return sum;
}

SpeedDeviation speed_deviation(const std::vector<double>& t_s, const std::vector<double>& v_mps) {
  if (t_s.empty()) return {};
  DeviationNorms n{v_mps.front(), 0.0, 0.0, t_s.front()};
  for (std::size_t k = 1; k < t_s.size(); ++k) n.add(t_s[k], v_mps[k]);
  return {n.l2(), n.worst};
}

void check_platoon(const Scenario& /*first*/, const std::vector<Scenario>& followers) {
  for (const Scenario& f : followers) {
    if (f.cycle) throw InputError(fmt::format("platoon: follower {}: drives a cycle; a follower follows the car ahead", f.name));
  }
}

PlatoonResult run_platoon(const Scenario& first, const std::vector<Scenario>& followers, const PlatoonOptions& options) {
  check_platoon(first, followers);
  const int lead_index = first_lead(first);
  const OtherVehicle* lead = lead_index >= 0 ? &first.traffic[static_cast<std::size_t>(lead_index)] : nullptr;

  PlatoonResult out;
  out.lead_name = lead ? (lead->name.empty() ? "lead" : lead->name) : "";
  out.cars.reserve(followers.size() + 1);
  const std::size_t total = followers.size() + 1;
  DeviationNorms lead_norms{lead ? lead->speed.speed_mps(0.0) : 0.0};
  std::size_t lead_cursor = 0;
  SpeedRecord ahead;
  double duration_s = 0.0;
  for (std::size_t k = 0; k < total; ++k) {
    Scenario s = k == 0 ? first : followers[k - 1];
    PlatoonCar car;
    if (k == 0) {
      car.name = s.name;
      car.initial_gap_m = lead ? lead->entry_gap_m : kNaN;
    } else {
      const PlatoonCar& before = out.cars.back();
      car.name = fmt::format("{} {}", s.name, k + 1);
      s.initial_speed_mps = before.initial_speed_mps;  // in equilibrium: the speed of the car ahead,
      car.initial_gap_m = steady_following_gap_m(s.controller.car_following, s.controller.acc,
                                                 s.controller.set_speed_mps, s.initial_speed_mps);  // at its own gap
      // (Moved in: a brace list would copy the recorded profile, a point per step.)
      s.traffic.clear();
      s.traffic.push_back(recorded_lead(before, std::move(ahead), car.initial_gap_m));
      s.stop = {duration_s, std::numeric_limits<double>::infinity()};
    }
    car.initial_speed_mps = s.initial_speed_mps;
    car.length_m = s.vehicle.body.length_m;
    s.on_collision = CollisionResponse::Stop;  // a car that hits stays where it hit, for the one behind
    // Its own disturbance and its speed for the next car, step by step, kept or not.
    DeviationNorms own{s.initial_speed_mps};
    Simulator sim(std::move(s));  // (moved: the scenario holds the car ahead's whole profile)
    // Room for every step's point at once: grown step by step the record is copied over and over
    // and faults in fresh pages (a third of a string's time).
    ahead = SpeedRecord{};
    ahead.t_s.reserve(static_cast<std::size_t>(sim.expected_steps()) + 1);
    ahead.v_mps.reserve(ahead.t_s.capacity());
    ahead.t_s.push_back(0.0);
    ahead.v_mps.push_back(sim.scenario().initial_speed_mps);
    RunOptions o;
    o.record_trace = options.keep_traces;
    o.trace_every = options.trace_every;
    if (options.trace_sink) o.trace_sink = [&options, k](const TraceRow& r) { options.trace_sink(k, r); };
    o.on_step = [&](const TraceRow& r) {
      own.add(r.t_s, r.v_mps);
      ahead.add(r.t_s, r.v_mps);
      if (k == 0 && lead) lead_norms.add(r.t_s, lead->speed.speed_mps(r.t_s, lead_cursor));
    };
    car.run = sim.run(o);
    if (k == 0) duration_s = car.run.summary.duration_s;
    car.speed_deviation_l2 = own.l2();
    car.speed_deviation_linf = own.worst;
    out.cars.push_back(std::move(car));
    if (options.progress) options.progress(k + 1, total);
  }

  // The disturbance each car passes on, against the one it received (the first car's, from a lead).
  out.lead_speed_deviation_l2 = lead_norms.l2();
  out.lead_speed_deviation_linf = lead_norms.worst;
  double l2_ahead = lead ? out.lead_speed_deviation_l2 : kNaN, linf_ahead = lead ? out.lead_speed_deviation_linf : kNaN;
  for (PlatoonCar& c : out.cars) {
    c.amplification_l2 = ratio(c.speed_deviation_l2, l2_ahead);
    c.amplification_linf = ratio(c.speed_deviation_linf, linf_ahead);
    out.string_stable_l2 = out.string_stable_l2 && !(c.amplification_l2 > 1.0);
    out.string_stable_linf = out.string_stable_linf && !(c.amplification_linf > 1.0);
    l2_ahead = c.speed_deviation_l2;
    linf_ahead = c.speed_deviation_linf;
  }
  const PlatoonCar& source = out.cars.front();
  out.string_amplification_l2 =
      ratio(out.cars.back().speed_deviation_l2, lead ? out.lead_speed_deviation_l2 : source.speed_deviation_l2);
  out.string_amplification_linf =
      ratio(out.cars.back().speed_deviation_linf, lead ? out.lead_speed_deviation_linf : source.speed_deviation_linf);
  return out;
}

std::string platoon_csv(const PlatoonResult& r) {
  std::string s =
      "position,vehicle,initial_gap_m,initial_speed_kmh,speed_deviation_l2,speed_deviation_linf_mps,amplification_l2,"
      "amplification_linf,wh_per_km,battery_net_Wh,min_gap_m,min_ttc_s,collision,impact_speed_kmh,max_abs_jerk_mps3,"
      "rms_jerk_mps3,first_warning_time_s,length_m\n";
  if (!r.lead_name.empty()) {
    s += fmt::format("0,{},,,{:.6f},{:.4f},,,,,,,,,,,,\n", r.lead_name, r.lead_speed_deviation_l2,
                     r.lead_speed_deviation_linf);
  }
  for (std::size_t k = 0; k < r.cars.size(); ++k) {
    const PlatoonCar& c = r.cars[k];
    const Summary& m = c.run.summary;
    s += fmt::format("{},{},{},{:.3f},{:.6f},{:.4f},{:.6f},{:.6f},{:.3f},{:.4f},{:.3f},{:.3f},{},{:.3f},{:.3f},{:.4f},{},{:.2f}\n",
                     k + 1, c.name, std::isnan(c.initial_gap_m) ? std::string() : fmt::format("{:.3f}", c.initial_gap_m),
                     3.6 * c.initial_speed_mps, c.speed_deviation_l2,
                     c.speed_deviation_linf, c.amplification_l2, c.amplification_linf, m.wh_per_km(),
                     m.energy.battery_net_J() / 3600.0, m.min_gap_m, m.min_ttc_s, m.collision ? 1 : 0,
                     3.6 * m.impact_speed_mps, m.max_abs_jerk_mps3, m.rms_jerk_mps3,
                     std::isnan(m.first_warning_time_s) ? std::string() : fmt::format("{:.2f}", m.first_warning_time_s),
                     c.length_m);
  }
  return s;
}

}  // namespace pgaccs

#include "pgaccs/sim/platoon.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <limits>
#include <memory>
#include <mutex>
#include <thread>

#include "pgaccs/ctrl/acc.h"
#include "pgaccs/io/errors.h"
#include "pgaccs/threads.h"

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

// A car's speed, one point per step from t = 0: the profile of the lead the next car sees (on
// threads, the points not yet handed over).
struct SpeedRecord {
  SpeedProfile points;
  double last_t_s = 0.0;
  void start(double v0_mps) {
    points.append(0.0, v0_mps);
    last_t_s = 0.0;
  }
  // True when the step added a point.
  bool add(double t, double v) {
    if (t <= last_t_s) return false;  // a shortened last step of zero length adds no point
    points.append(t, v);
    last_t_s = t;
    return true;
  }
};

// What a car's run books step by step: its own disturbance, the scripted lead's (the first car's
// only), and its speed for the car behind.
struct CarRecorder {
  DeviationNorms own;
  SpeedRecord record;
  DeviationNorms* lead_norms = nullptr;
  const SpeedProfile* lead_speed = nullptr;
  std::size_t lead_cursor = 0;
  // True when the step added a point to the record.
  bool add(const TraceRow& r) {
    own.add(r.t_s, r.v_mps);
    if (lead_norms) lead_norms->add(r.t_s, lead_speed->speed_mps(r.t_s, lead_cursor));
    return record.add(r.t_s, r.v_mps);
  }
};

CarRecorder recorder_for(std::size_t k, double v0_mps, const OtherVehicle* lead, DeviationNorms& lead_norms) {
  CarRecorder rec;
  rec.own = DeviationNorms{v0_mps};
  if (k == 0 && lead) {
    rec.lead_norms = &lead_norms;
    rec.lead_speed = &lead->speed;
  }
  return rec;
}

void append_points(SpeedProfile& to, const SpeedProfile& from) {
  for (std::size_t i = 0; i < from.times_s().size(); ++i) to.append(from.times_s()[i], from.speeds_mps()[i]);
}

// The car ahead as a lead vehicle: its recorded speed, entering at the follower's gap.
OtherVehicle recorded_lead(const PlatoonCar& car, SpeedRecord&& ahead, double gap_m) {
  OtherVehicle lead;
  lead.name = car.name;
  lead.length_m = car.length_m;
  lead.entry_gap_m = gap_m;
  lead.speed = std::move(ahead.points);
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

namespace {

// The string's cars: each one's row before it runs, and its scenario (a follower's without its lead
// yet), built when the car starts rather than all held at once (a thousand cars' loss maps).
class StringCars {
 public:
  StringCars(const Scenario& first, const std::vector<Scenario>& followers, const OtherVehicle* lead)
      : first_(first), followers_(followers) {
    rows.resize(followers.size() + 1);
    rows[0].name = first.name;
    rows[0].initial_gap_m = lead ? lead->entry_gap_m : kNaN;
    rows[0].initial_speed_mps = first.initial_speed_mps;
    rows[0].length_m = first.vehicle.body.length_m;
    for (std::size_t k = 1; k < rows.size(); ++k) {
      const Scenario& s = followers[k - 1];
      PlatoonCar& car = rows[k];
      car.name = fmt::format("{} {}", s.name, k + 1);
      car.initial_speed_mps = rows[k - 1].initial_speed_mps;  // in equilibrium: the speed of the car ahead,
      car.initial_gap_m = steady_following_gap_m(s.controller.car_following, s.controller.acc, s.controller.set_speed_mps,
                                                 car.initial_speed_mps);  // at its own gap
      car.length_m = s.vehicle.body.length_m;
    }
  }
  [[nodiscard]] std::size_t size() const noexcept { return rows.size(); }
  [[nodiscard]] const Scenario& given(std::size_t k) const noexcept { return k == 0 ? first_ : followers_[k - 1]; }
  [[nodiscard]] Scenario scenario(std::size_t k) const {
    Scenario s = given(k);
    if (k > 0) {
      s.initial_speed_mps = rows[k].initial_speed_mps;
      s.traffic.clear();  // (its lead is the car ahead)
    }
    s.on_collision = CollisionResponse::Stop;  // a car that hits stays where it hit, for the one behind
    return s;
  }
  std::vector<PlatoonCar> rows;

 private:
  const Scenario& first_;
  const std::vector<Scenario>& followers_;
};

// A follower's stop: as long as the first car ran.
void stop_at(Scenario& s, double duration_s) { s.stop = {duration_s, std::numeric_limits<double>::infinity()}; }

RunOptions car_run_options(const PlatoonOptions& options, std::size_t k) {
  RunOptions o;
  o.record_trace = options.keep_traces;
  o.trace_every = options.trace_every;
  if (options.trace_sink) o.trace_sink = [&options, k](const TraceRow& r) { options.trace_sink(k, r); };
  return o;
}

}  // namespace

// The pipeline's hand-over from a car to the one behind it: the car's speed record as it is driven,
// in chunks (one lock a chunk), and whether it is complete (the car has finished).
struct PlatoonFeed {
  std::mutex m;
  std::condition_variable cv;
  SpeedProfile pending;  // published, not yet taken
  bool complete = false;
  double duration_s = 0.0;  // once complete

  // Room for a whole record (a car behind that starts late takes it all at once): grown chunk by
  // chunk it is copied over and over and faults in fresh pages.
  void reserve(std::size_t points) {
    const std::lock_guard<std::mutex> lock(m);
    pending.reserve(points);
  }

  // A chunk (emptied); with `last`, the record is complete and `duration` the car's.
  void publish(SpeedProfile& chunk, bool last, double duration = 0.0) {
    {
      const std::lock_guard<std::mutex> lock(m);
      append_points(pending, chunk);
      complete = last;
      duration_s = duration;
    }
    cv.notify_all();
    chunk.clear();
  }

  // Takes what is published into `into` (waiting for some if nothing is); true once complete.
  bool take(SpeedProfile& into) {
    std::unique_lock<std::mutex> lock(m);
    cv.wait(lock, [&] { return !pending.empty() || complete; });
    append_points(into, pending);
    pending.clear();
    // Freed once taken whole: a thousand feeds kept at a record's size would be 820 MB for 1,000
    // cars on two threads.
    if (complete) pending = SpeedProfile();
    return complete;
  }

  // The car's duration, once it has finished (the first car's is the followers' stop).
  double final_duration_s() {
    std::unique_lock<std::mutex> lock(m);
    cv.wait(lock, [&] { return complete; });
    return duration_s;
  }

  // A follower's lead, the car ahead as recorded so far, which the feed extends; and its stop.
  static SpeedProfile& lead_profile(Simulator& sim) { return sim.scenario_.traffic.front().speed; }
  static void set_stop(Simulator& sim, double duration_s) {
    stop_at(sim.scenario_, duration_s);
    sim.stop_time_s_ = duration_s;
  }
};

namespace {

// Every follower's checks with its stop (the first car's duration, or its stop time, which it may
// reach sooner, never later). @throws InputError the first follower's, as car after car throws it
void check_followers(const StringCars& cars, double stop_s) {
  for (std::size_t k = 1; k < cars.size(); ++k) {
    Scenario s = cars.scenario(k);  // (no lead yet: one at a time)
    stop_at(s, stop_s);
    validate_scenario(s);
  }
}

// Whether a follower's look-ups up to `horizon_s` find what they would in the whole record: a point
// beyond the horizon (each look-up reads the points up to the first after its time), or the end.
bool covers(const SpeedProfile& p, double horizon_s, bool complete) { return complete || p.end_s() > horizon_s; }

// The string on `workers` threads: car k on thread k mod workers, a chunk of its record at a time
// handed to car k + 1 (PlatoonFeed), which steps only where its look-ups find the points it would
// in the whole record (covers). The same arithmetic in the same order as car after car.
// Until the first car ends, a follower's stop is the first car's stop time (it may end sooner,
// never later; a follower cannot get there before the record of the car ahead is complete).
void run_pipeline(StringCars& cars, std::size_t workers, double first_stop_s, const PlatoonOptions& options,
                  const OtherVehicle* lead, DeviationNorms& lead_norms, std::vector<DeviationNorms>& norms) {
  constexpr std::size_t kChunk = 4096;  // points a hand-over (a lock each)
  const std::size_t total = cars.size();
  std::vector<std::unique_ptr<PlatoonFeed>> feeds;
  for (std::size_t k = 0; k < total; ++k) feeds.push_back(std::make_unique<PlatoonFeed>());
  std::mutex progress_mutex;
  std::size_t finished = 0;
  std::exception_ptr error;
  auto run_car = [&](std::size_t k) {
    Scenario s = cars.scenario(k);
    PlatoonCar& car = cars.rows[k];
    // (Kept on the car's own thread until it ends: the neighbouring cars' norms share a cache line.)
    CarRecorder rec = recorder_for(k, s.initial_speed_mps, lead, lead_norms);
    const double look_ahead_s = std::max(s.dt_s, 1e-3);  // a step, or the lead's start (start_traffic)
    bool lead_complete = false;
    std::unique_ptr<Simulator> sim;
    if (k == 0) {
      sim = std::make_unique<Simulator>(std::move(s));
    } else {
      const PlatoonCar& before = cars.rows[k - 1];
      s.traffic.push_back(recorded_lead(before, SpeedRecord{}, car.initial_gap_m));
      stop_at(s, first_stop_s);
      // Room for the whole record of the car ahead: a point a step of its own (on a finer step
      // than this car's, more than this car's steps).
      const Scenario& given_ahead = cars.given(k - 1);
      // (A follower too stops where the first car does.)
      const double ahead_steps = k > 1 ? planned_steps(first_stop_s, given_ahead.dt_s) : planned_steps(given_ahead);
      SpeedProfile& p = s.traffic.front().speed;
      p.reserve(static_cast<std::size_t>(std::min(ahead_steps, static_cast<double>(given_ahead.max_steps))) + 1);
      while (!covers(p, look_ahead_s, lead_complete)) lead_complete = feeds[k - 1]->take(p);
      if (lead_complete) stop_at(s, feeds[0]->final_duration_s());
      sim = std::make_unique<Simulator>(std::move(s));
    }
    RunOptions o = car_run_options(options, k);
    if (k > 0) {
      o.before_step = [&](double t_s) {
        SpeedProfile& p = PlatoonFeed::lead_profile(*sim);
        while (!covers(p, t_s + look_ahead_s, lead_complete)) {
          lead_complete = feeds[k - 1]->take(p);
          if (lead_complete) PlatoonFeed::set_stop(*sim, feeds[0]->final_duration_s());  // (before its last step)
        }
      };
    }
    feeds[k]->reserve(static_cast<std::size_t>(sim->expected_steps()) + 1);
    rec.record.points.reserve(kChunk);
    rec.record.start(sim->scenario().initial_speed_mps);
    o.on_step = [&](const TraceRow& r) {
      if (rec.add(r) && rec.record.points.times_s().size() >= kChunk) feeds[k]->publish(rec.record.points, false);
    };
    car.run = sim->run(o);
    norms[k] = rec.own;
    feeds[k]->publish(rec.record.points, true, car.run.summary.duration_s);
    if (options.car_done) options.car_done(k);
    if (options.progress) {
      const std::lock_guard<std::mutex> lock(progress_mutex);
      options.progress(++finished, total);
    }
  };
  // A first car that stops at a distance runs alone first: then its duration, the followers'
  // stop, is known, and they are checked with it before any of them runs.
  const bool first_alone = std::isnan(first_stop_s);
  if (first_alone) {
    run_car(0);
    first_stop_s = feeds[0]->final_duration_s();
    check_followers(cars, first_stop_s);
  }
  std::vector<std::thread> threads;
  std::mutex error_mutex;
  for (std::size_t w = 0; w < workers; ++w) {
    threads.emplace_back([&, w] {
      for (std::size_t k = w == 0 && first_alone ? workers : w; k < total; k += workers) {
        try {
          run_car(k);
        } catch (...) {
          // (The set-up was validated before; a car that fails still lets the one behind finish.)
          {
            const std::lock_guard<std::mutex> lock(error_mutex);
            if (!error) error = std::current_exception();
          }
          SpeedProfile none;
          feeds[k]->publish(none, true);
        }
      }
    });
  }
  for (std::thread& t : threads) t.join();
  if (error) std::rethrow_exception(error);
}

// Whether the string may run as a pipeline: its followers' stop (the first car's stop time, which
// it may reach sooner, never later) passes the followers' checks, so that no error arrives
// elsewhere than car after car.
// A first car that stops only at a distance has no stop time to give: its followers' stop is known
// when it ends, so it runs first, alone, and the followers are checked then (first_stop_s NaN).
bool pipeline_possible(const StringCars& cars, double& first_stop_s) {
  if (cars.size() < 2) return false;
  const Scenario first = cars.scenario(0);
  double stop_s = first.stop.time_s;
  if (first.cycle && !std::isfinite(stop_s)) stop_s = first.cycle->duration_s();
  try {
    validate_scenario(first);
    if (std::isfinite(stop_s)) check_followers(cars, stop_s);
  } catch (const InputError&) {
    return false;  // car after car tells which car and why
  }
  first_stop_s = std::isfinite(stop_s) ? stop_s : kNaN;
  return true;
}

}  // namespace

PlatoonResult run_platoon(const Scenario& first, const std::vector<Scenario>& followers, const PlatoonOptions& options) {
  check_platoon(first, followers);
  const int lead_index = first_lead(first);
  const OtherVehicle* lead = lead_index >= 0 ? &first.traffic[static_cast<std::size_t>(lead_index)] : nullptr;

  PlatoonResult out;
  out.lead_name = lead ? (lead->name.empty() ? "lead" : lead->name) : "";
  StringCars cars(first, followers, lead);
  const std::size_t total = cars.size();
  DeviationNorms lead_norms{lead ? lead->speed.speed_mps(0.0) : 0.0};
  std::vector<DeviationNorms> norms(total);  // each car's own disturbance
  const auto workers = std::min(total, static_cast<std::size_t>(worker_count(options.threads)));
  double first_stop_s = 0.0;
  if (workers > 1 && pipeline_possible(cars, first_stop_s)) {
    run_pipeline(cars, workers, first_stop_s, options, lead, lead_norms, norms);
  } else {
    SpeedRecord ahead;
    SpeedProfile spare;  // a record done with, whose room the next one takes
    double duration_s = 0.0;
    for (std::size_t k = 0; k < total; ++k) {
      Scenario s = cars.scenario(k);
      if (k > 0) {
        // (Moved in: a copy would copy the recorded profile, a point per step.)
        s.traffic.push_back(recorded_lead(cars.rows[k - 1], std::move(ahead), cars.rows[k].initial_gap_m));
        stop_at(s, duration_s);
      }
      CarRecorder rec = recorder_for(k, s.initial_speed_mps, lead, lead_norms);
      Simulator sim(std::move(s));
      // Room for every step's point at once: grown step by step the record is copied over and over
      // and faults in fresh pages (a third of a string's time). The record of two cars ahead, done
      // with, lends its room (its pages already in).
      rec.record.points = std::move(spare);
      rec.record.points.clear();
      rec.record.points.reserve(static_cast<std::size_t>(sim.expected_steps()) + 1);
      rec.record.start(sim.scenario().initial_speed_mps);
      RunOptions o = car_run_options(options, k);
      o.on_step = [&](const TraceRow& r) { rec.add(r); };
      cars.rows[k].run = sim.run(o);
      norms[k] = rec.own;
      ahead = std::move(rec.record);
      if (k > 0) spare = std::move(PlatoonFeed::lead_profile(sim));
      if (k == 0) duration_s = cars.rows[k].run.summary.duration_s;
      if (options.car_done) options.car_done(k);
      if (options.progress) options.progress(k + 1, total);
    }
  }
  out.cars.reserve(total);
  for (std::size_t k = 0; k < total; ++k) {
    PlatoonCar& car = cars.rows[k];
    car.speed_deviation_l2 = norms[k].l2();
    car.speed_deviation_linf = norms[k].worst;
    out.cars.push_back(std::move(car));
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

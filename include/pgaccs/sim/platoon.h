#pragma once
/// @file
/// A string of controlled cars: the first follows its scenario's traffic, each next one follows the
/// car ahead of it. Car-following couples one way only (a car reacts to the one ahead, never to the
/// one behind), so the string is simulated car after car (or, on threads, all at once, each car a
/// little behind the one ahead): each car's recorded speed, one point per step, becomes the speed
/// profile of the lead the next car sees, entering at the follower's starting gap. The profile is integrated exactly (trapezoids between the points), as the body
/// step integrates the car itself, so the follower's lead is where the car ahead was. Every car is
/// the single-car Simulator, its radar, controller and safety layers unchanged.

#include <functional>
#include <string>
#include <vector>

#include "pgaccs/scenario/scenario.h"
#include "pgaccs/sim/simulator.h"

namespace pgaccs {

struct PlatoonCar {
  std::string name;
  double initial_gap_m = 0.0;     ///< bumper gap to the car ahead at t = 0 (its desired gap)
  double initial_speed_mps = 0.0;
  double length_m = 0.0;          ///< bumper to bumper: the car behind sees a vehicle this long
  RunResult run;                  ///< the whole trace, one row per step
  /// The speed disturbance: v(t) - v(0), over the run, as an L2 norm (sqrt of the integral of its
  /// square, m/s x sqrt(s)) and an L-infinity norm (its largest magnitude, m/s).
  double speed_deviation_l2 = 0.0, speed_deviation_linf = 0.0;
  /// This car's norms over the car ahead's (the scripted lead's for the first): above 1, the
  /// disturbance grows from car to car (string instability in that norm). NaN when the car ahead
  /// had none.
  double amplification_l2 = 0.0, amplification_linf = 0.0;
};

struct PlatoonOptions {
  /// Keep each car's trace (every trace_every-th step and the last) in its RunResult; without,
  /// a string holds two speed profiles at a time whatever its length.
  bool keep_traces = true;
  int trace_every = 1;
  /// Called with each car's kept rows (each car's rows as it runs) instead of keeping them in its
  /// RunResult: a string's traces streamed to files in bounded memory. Car after car the cars come
  /// in order; on threads each car's rows come from its own thread, several cars at once.
  std::function<void(std::size_t car, const TraceRow&)> trace_sink;
  /// Called after each car's run with its place in the string (from its own thread on threads):
  /// its rows are all in (a sink may close its file). Null for none.
  std::function<void(std::size_t car)> car_done;
  /// Called after each car with the cars done and the string's length; null for none (on threads:
  /// one call at a time, from the thread that finished the car).
  std::function<void(std::size_t, std::size_t)> progress;
  /// Threads (<= 0: all cores). On more than one, the cars run at once in a pipeline, each a little
  /// behind the car ahead, reading its speed record as it is driven: the same result, bit for bit,
  /// as car after car (each step reads only points the car ahead has driven past). A string whose
  /// first car stops at a distance (the followers' stop time is known only when it ends) runs car
  /// after car.
  int threads = 1;
};

struct PlatoonResult {
  /// The scripted vehicle the first car follows; empty when the first car leads the string itself
  /// (a free road or a drive cycle): the lead's norms are then 0, the first car's ratios NaN, and
  /// the string's amplification is the last car's over the first car's.
  std::string lead_name;
  double lead_speed_deviation_l2 = 0.0, lead_speed_deviation_linf = 0.0;
  std::vector<PlatoonCar> cars;  ///< in string order, the first behind the lead first
  /// The last car's norms over the lead's (NaN when the lead has no disturbance).
  double string_amplification_l2 = 0.0, string_amplification_linf = 0.0;
  /// No car amplifies in that norm (a nan ratio, nothing to amplify, does not count against it).
  bool string_stable_l2 = true, string_stable_linf = true;
  [[nodiscard]] bool any_collision() const noexcept;
  [[nodiscard]] double battery_net_Wh() const noexcept;  ///< the string's total
};

/// Checks that the string can run: no follower drives a cycle (it follows the car ahead).
/// @throws InputError naming the scenario
void check_platoon(const Scenario& first, const std::vector<Scenario>& followers);

/// Runs the string (check_platoon first): `first` with its own traffic (or on a free road, or on
/// its drive cycle), then each of `followers` behind the car ahead. Each follower keeps its
/// vehicle and controller; its traffic and stop are replaced (it starts at the car ahead's speed,
/// at its own steady following gap, and runs as long as the first).
/// @throws InputError when a follower drives a cycle
[[nodiscard]] PlatoonResult run_platoon(const Scenario& first, const std::vector<Scenario>& followers,
                                        const PlatoonOptions& options = {});

/// The L2 and L-infinity norms of v - v(0) for a speed given at sample times t (from t[0]), each
/// value held over the interval that ends at it: the norms platoon.csv reports for each car.
struct SpeedDeviation {
  double l2 = 0.0, linf = 0.0;
};
[[nodiscard]] SpeedDeviation speed_deviation(const std::vector<double>& t_s, const std::vector<double>& v_mps);

/// platoon.csv: one row per vehicle, the scripted lead first (columns in docs/platoon.md).
[[nodiscard]] std::string platoon_csv(const PlatoonResult& r);

}  // namespace pgaccs

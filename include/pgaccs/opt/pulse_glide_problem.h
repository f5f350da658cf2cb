#pragma once
/// @file
/// The paper's PnG problem (Sec. V.C): choose a_x1 (pulse) and a_x2 (glide) for the least SOC
/// cost over a trip of fixed distance, and the fair comparison with constant-speed cruise (CC).

#include <cstdint>
#include <string>

#include "pgaccs/opt/search_space.h"
#include "pgaccs/scenario/scenario.h"
#include "pgaccs/sim/simulator.h"

namespace pgaccs {

/// A trip is a scenario in PnG cruise with a stop distance (for example scenarios/c_png_trip.toml,
/// the paper's 5 km at V_c = 30 km/h, band +-5 km/h, starting at V_c with a pulse).
/// What a trip's fitness measures.
enum class PulseGlideObjective : std::uint8_t {
  /// The paper's: SOC at the start minus SOC at the end of the trip. Which phase the trip ends in
  /// (a pulse just paid for, or a glide just enjoyed) moves it by about +-3 %, so it is jagged in
  /// (a_x1, a_x2) at scales finer than 0.01 m/s^2.
  TripSocCost,
  /// SOC used per metre between the first and the last time the glide reaches the band's bottom
  /// (whole cycles only), times the trip distance: the same units, without end effects.
  CycleAverageSocCost,
};

struct PulseGlideProblem {
  Scenario trip;
  PulseGlideObjective objective = PulseGlideObjective::TripSocCost;
  Box box{{0.0, -2.0}, {2.0, 0.0}};  ///< [a_x1; a_x2] bounds, paper: [0, 2] x [-2, 0]
  /// Fitness of a trip that never completes the cycles its objective needs (TripSocCost: one pulse
  /// from the start to the band's top and a glide to its bottom; CycleAverageSocCost: one more
  /// whole cycle, bottom to bottom): penalty + (1 - share of that done). Above any SOC cost a real
  /// trip can have, finite, and ordered so that nearer-to-feasible is better.
  double infeasible_penalty = 1.0;
};

/// @throws InputError unless the trip is PnG cruise on a free road with a finite stop distance
void validate(const PulseGlideProblem& p);

struct PulseGlideOutcome {
  double fitness = 0.0;     ///< SOC cost when feasible, else the penalty
  bool feasible = false;
  double cycle_share = 0.0;  ///< share of the cycles needed that were completed (1 when feasible)
  double trip_soc_cost = 0.0;  ///< the paper's measure, whatever the objective
  Summary summary;
};

/// One trip with these accelerations (trace only if asked for).
[[nodiscard]] PulseGlideOutcome evaluate_pulse_glide(const PulseGlideProblem& p, double pulse_accel_mps2,
                                                     double glide_accel_mps2, RunResult* trace = nullptr);

/// The same for n points [a_x1, a_x2] at once, in the batch engine's lanes (sim/batch_simulator.h):
/// each outcome is evaluate_pulse_glide's for its point, bit for bit.
[[nodiscard]] std::vector<PulseGlideOutcome> evaluate_pulse_glide_batch(const PulseGlideProblem& p, const Point* xs,
                                                                        std::size_t n);

/// The fitness over [a_x1, a_x2], safe to call from several threads; it evaluates a batch of
/// points in the lanes (Fitness::many).
[[nodiscard]] Fitness pulse_glide_fitness(const PulseGlideProblem& p);

/// The trip with the given pulse and glide.
[[nodiscard]] Scenario with_pulse_glide(const Scenario& trip, double pulse_accel_mps2, double glide_accel_mps2);
/// The same trip under constant-speed cruise at V_c.
[[nodiscard]] Scenario constant_speed_twin(const Scenario& trip);

/// One trip's figures for a comparison table.
struct TripFigures {
  double pulse_accel_mps2 = 0.0, glide_accel_mps2 = 0.0;  ///< 0, 0 for CC
  Summary summary;
  double end_kinetic_J = 0.0;
  std::string glide_execution;  ///< how the glides ran: "slide", "drive", "brake (regen)" or "mixed", "-" for CC
};

/// PnG against CC over the same distance (model spec §4: fair comparison).
struct PulseGlideComparison {
  TripFigures png, cc;
  double soc_saving_percent = 0.0;     ///< (CC - PnG) / CC on SOC cost
  double energy_saving_percent = 0.0;  ///< on net battery energy at the terminals
  double end_kinetic_difference_J = 0.0;  ///< PnG - CC at the end of the trip
  /// Energy saving with the PnG trip's extra end-speed kinetic energy credited back at par
  /// (1 J kinetic = 1 J of battery energy; a lower bound on the correction).
  double corrected_energy_saving_percent = 0.0;
};

/// @param trace_every the trace keeps every n-th step and the last (RunOptions::trace_every)
[[nodiscard]] TripFigures run_trip(const Scenario& s, double pulse_accel_mps2, double glide_accel_mps2,
                                   RunResult* trace = nullptr, int trace_every = 1);
/// @param threads the PnG and the CC trip at once on two threads where > 1 or <= 0 (all cores);
/// 1 (for a caller that is itself one of many parallel jobs) runs them one after the other
[[nodiscard]] PulseGlideComparison compare_with_cc(const Scenario& trip, double pulse_accel_mps2,
                                                   double glide_accel_mps2, RunResult* png_trace = nullptr,
                                                   RunResult* cc_trace = nullptr, int trace_every = 1, int threads = 1);

}  // namespace pgaccs

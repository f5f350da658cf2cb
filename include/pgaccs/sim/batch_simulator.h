#pragma once
/// @file
/// Many cars stepped in lockstep, one per SIMD lane (structure of arrays), with the same physics
/// and the same results, bit for bit, as one Simulator each.
///
/// The lanes run the step of a car with no traffic on a flat road, cruising (constant speed or
/// pulse-and-glide) or following a drive cycle (each lane its own cycle, read before each step),
/// through the same block functions the Simulator calls, instantiated over a batch of doubles
/// (pgaccs/lanes.h). A step that leaves that path in some lane (a pulse-and-glide phase change, a
/// battery or grip limit, regen cut by the charge limit, the edge of a cycle's tolerance band, the
/// first and the last step, coming to a stop) is not kept for that lane: the lane's own Simulator makes it,
/// from the same state, and the lane goes on from there. Cars alike (the same car, step and
/// controller: every parameter the lanes' step reads) share lanes, group by group; a car that
/// cannot be batched at all, or has no other like it, runs as its own Simulator. A finished car
/// leaves the lanes and costs nothing more, and the last one left finishes alone.
///
/// The instruction set (AVX-512, AVX2 or SSE2) is chosen at run time; every path gives the same
/// bits (no FMA contraction anywhere).

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "pgaccs/sim/simulator.h"

namespace pgaccs {

struct BatchLanes;

class BatchSimulator {
 public:
  /// @throws InputError if a scenario is inconsistent (as Simulator)
  explicit BatchSimulator(std::vector<Scenario> cars);
  ~BatchSimulator();
  BatchSimulator(const BatchSimulator&) = delete;
  BatchSimulator& operator=(const BatchSimulator&) = delete;

  /// Called after every step a car's own Simulator makes (in a lane that left the fast path, or
  /// for a car outside the lanes). The lanes' fast path changes no pulse-and-glide phase or pulse
  /// count, so an observer of those sees every change here. (Gear shifts, braking and holding at
  /// rest do happen in the lanes: their counts and times are in each car's summary.)
  std::function<void(std::size_t car, const Simulator& sim)> after_scalar_step;

  /// Runs every car to its stop condition.
  void run();

  [[nodiscard]] std::size_t size() const noexcept { return cars_.size(); }
  /// Car k (its state once run() has returned: summary(), pulse_glide_state(), ...).
  [[nodiscard]] const Simulator& car(std::size_t k) const noexcept { return cars_[k]; }
  /// How many cars ran in the lanes (the others ran alone: those outside the lanes' class, and
  /// those with no other car alike in the batch).
  [[nodiscard]] std::size_t lane_cars() const noexcept { return lane_cars_; }
  /// Car-steps made in the lanes and by the cars' own Simulators (the scalar path).
  [[nodiscard]] long long lane_steps() const noexcept { return lane_steps_; }
  [[nodiscard]] long long scalar_steps() const noexcept { return scalar_steps_; }

  /// Why scenario s cannot share lanes with `first` (another car of the batch), or "" if it can.
  [[nodiscard]] static std::string why_not_in_lanes(const Scenario& s, const Scenario& first);
  /// The instruction set the lanes use on this machine: "avx512", "avx2", "sse2", or "none" (every
  /// car runs alone: the default on a machine with neither AVX-512 nor AVX2).
  [[nodiscard]] static const char* instruction_set() noexcept;
  /// @throws InputError if PGACCS_SIMD is set to a name that is not an instruction set (the CLI
  /// checks it at start: a misspelt setting must not pass for the default)
  static void check_environment();
  /// Makes later batches use this instruction set ("avx512", "avx2", "sse2", "none") if the machine has it;
  /// false (and no change) if not. For tests and comparisons: every set gives the same bits.
  static bool use_instruction_set(const std::string& name) noexcept;

 private:
  void load_lane(std::size_t lane);   // the lane's Simulator's state into the lanes
  void store_lane(std::size_t lane);  // the lanes' state into the lane's Simulator
  void scalar_step(std::size_t lane);
  void run_alone(std::size_t car);  // car k by its own Simulator to its stop
  void run_lanes(const std::vector<std::size_t>& cars);  // cars alike, in the lanes, to their stops
  void find_cycles();  // the lanes' distinct drive cycles
  void read_cycles();  // each lane's drive-cycle inputs for its next step
  [[nodiscard]] bool lane_done(std::size_t lane) const noexcept;
  void move_lane(std::size_t from, std::size_t to);
  void shadow_last_lane();

  std::vector<Simulator> cars_;
  std::unique_ptr<BatchLanes> lanes_;
  std::size_t lane_cars_ = 0;
  std::size_t width_ = 1;  // lanes per register
  long long lane_steps_ = 0, scalar_steps_ = 0;
};

}  // namespace pgaccs

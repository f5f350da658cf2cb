#pragma once
// The lanes' storage (structure of arrays: one array per quantity, one entry per lane) and the
// step over it. Private to sim/: batch_simulator.cpp fills and empties the lanes, the
// batch_kernel_<isa>.cpp files step them.

#include <cstddef>
#include <cstdint>
#include <vector>
#include <xsimd/memory/xsimd_aligned_allocator.hpp>

#include "pgaccs/scenario/scenario.h"

namespace pgaccs {

// One quantity across the lanes, on 64-byte boundaries: a register's lanes are never split
// across two cache lines, whatever the instruction set (the kernels load and store aligned).
using LaneArray = std::vector<double, xsimd::aligned_allocator<double, 64>>;

// Every state quantity the lanes' fast path moves on, with where the car's Simulator holds it
// (`sim`): the one list that moves a car into its lane and back.
#define PGACCS_LANE_STATE(X)                                              \
  X(t_s, sim.t_s_)                                                        \
  X(x_m, sim.body_.x_m)                                                   \
  X(v_mps, sim.body_.v_mps)                                               \
  X(soc, sim.battery_.soc)                                                \
  X(gear, sim.shift_.gear)                                                \
  X(gear_shifts, sim.totals_.gear_shifts)                                 \
  X(time_in_gear_s, sim.shift_.time_in_gear_s)                            \
  X(time_since_decision_s, sim.shift_.time_since_decision_s)              \
  X(demand_time_s, sim.shift_.demand_time_s)                              \
  X(demand_sign, sim.shift_.demand_sign)                                  \
  X(integral_m, sim.pi_.integral_m)                                       \
  X(v_ref_mps, sim.png_.v_ref_mps)                                        \
  X(last_accel_mps2, sim.last_accel_mps2_)                                \
  X(last_cmd_mps2, sim.last_cmd_mps2_)                                    \
  X(ramp_from_mps2, sim.ramp_from_mps2_)                                  \
  X(off_speed_mps, sim.off_speed_mps_)                                    \
  X(prev_dt_s, sim.prev_dt_s_)                                            \
  X(jerk_sq, sim.jerk_sq_)                                                \
  X(accel_sq, sim.accel_sq_)                                              \
  X(speed_err_sq, sim.speed_err_sq_)                                      \
  X(steps, sim.totals_.steps)                                             \
  X(duration_s, sim.totals_.duration_s)                                   \
  X(distance_m, sim.totals_.distance_m)                                   \
  X(soc_end, sim.totals_.soc_end)                                         \
  X(soc_min, sim.totals_.soc_min)                                         \
  X(soc_max, sim.totals_.soc_max)                                         \
  X(end_speed_mps, sim.totals_.end_speed_mps)                             \
  X(max_abs_speed_error_mps, sim.totals_.max_abs_speed_error_mps)         \
  X(max_abs_jerk_mps3, sim.totals_.max_abs_jerk_mps3)                     \
  X(peak_decel_mps2, sim.totals_.peak_decel_mps2)                         \
  X(time_cc_s, sim.totals_.time_cc_s)                                     \
  X(time_png_s, sim.totals_.time_png_s)                                   \
  X(time_cycle_s, sim.totals_.time_cycle_s)                               \
  X(time_drive_s, sim.totals_.time_drive_s)                               \
  X(time_slide_s, sim.totals_.time_slide_s)                               \
  X(time_hold_s, sim.totals_.time_hold_s)                                 \
  X(time_brake_s, sim.totals_.time_brake_s)                               \
  X(glide_brake_s, sim.totals_.glide_brake_s)                             \
  X(hydraulic_saturated_steps, sim.totals_.hydraulic_saturated_steps)     \
  X(glide_drive_s, sim.totals_.glide_drive_s)                             \
  X(glide_slide_s, sim.totals_.glide_slide_s)                             \
  X(torque_limited_steps, sim.totals_.torque_limited_steps)               \
  X(battery_chemical_J, sim.totals_.energy.battery_chemical_J)            \
  X(battery_loss_J, sim.totals_.energy.battery_loss_J)                    \
  X(battery_out_J, sim.totals_.energy.battery_out_J)                      \
  X(battery_in_J, sim.totals_.energy.battery_in_J)                        \
  X(accessory_J, sim.totals_.energy.accessory_J)                          \
  X(motor_loss_J, sim.totals_.energy.motor_loss_J)                        \
  X(shaft_work_J, sim.totals_.energy.shaft_work_J)                        \
  X(wheel_work_J, sim.totals_.energy.wheel_work_J)                        \
  X(gear_loss_J, sim.totals_.energy.gear_loss_J)                          \
  X(roll_J, sim.totals_.energy.roll_J)                                    \
  X(aero_J, sim.totals_.energy.aero_J)                                    \
  X(grade_J, sim.totals_.energy.grade_J)                                  \
  X(hydraulic_J, sim.totals_.energy.hydraulic_J)                          \
  X(kinetic_end_J, sim.totals_.energy.kinetic_end_J)

// What a lane reads but does not move on: its car's own settings, and what its discrete state
// (gear, phase, the SOC cell) gives, refreshed whenever the car's Simulator has made a step.
// A drive cycle's reference (its speed now and its slope over the step) and its speed at the
// step's end (for the tolerance check) are the lane's cycle's, read before every step.
#define PGACCS_LANE_INPUTS(X)                                                           \
  X(set_speed_mps) X(top_mps) X(bottom_mps) X(pulse_accel_mps2) X(glide_accel_mps2)   \
  X(pulse_and_glide) X(stop_time_s) X(stop_distance_m) X(overall_ratio) X(gear_efficiency) \
  X(pulsing) X(first_step) X(soc_lo) X(soc_hi) X(ocv_lo_V) X(ocv_hi_V) X(rd_lo_ohm)    \
  X(rd_hi_ohm) X(rc_lo_ohm) X(rc_hi_ohm) X(max_steps) X(ended)                          \
  X(cycle_v_mps) X(cycle_accel_mps2) X(cycle_v_end_mps) X(cycle_tolerance_mps)

// A drive cycle at a step from t after n steps, by the cycle's own look-ups: its speed, its mean
// slope over [t, t + dt] and its speed after n + 1 whole steps, what a car's step there reads. The
// lanes step in lockstep, so the lanes on one cycle are at the same step: one look-up serves them.
struct CycleAtStep {
  const SpeedProfile* profile = nullptr;  // the first lane's (the others' are equal to it)
  double t_s = -1.0, steps = -1.0;        // where the values below are (-1: nowhere yet)
  double v_mps = 0.0, accel_mps2 = 0.0, v_end_mps = 0.0;
  std::size_t cursor = 0, end_cursor = 0;
};

struct BatchLanes {
#define PGACCS_LANE_ARRAY(name, ...) LaneArray name;
  PGACCS_LANE_STATE(PGACCS_LANE_ARRAY)
#undef PGACCS_LANE_ARRAY
#define PGACCS_LANE_ARRAY(name) LaneArray name;
  PGACCS_LANE_INPUTS(PGACCS_LANE_ARRAY)
#undef PGACCS_LANE_ARRAY
  LaneArray scalar;                  // 1: the lane's step left the fast path; its car makes it
  std::vector<std::size_t> car;      // which car each lane holds
  std::vector<std::size_t> cycle;    // which of `cycles` each lane follows
  std::vector<CycleAtStep> cycles;
  std::size_t active = 0;            // lanes [0, active) hold cars still running
  // What the last step saw, so that the lanes are scanned only when there is something to find:
  bool any_scalar = false;           // a lane is flagged in `scalar`
  bool any_done = false;             // a lane kept on the fast path reached its stop (as lane_done tests it)

  void resize(std::size_t n) {
#define PGACCS_LANE_RESIZE(name, ...) name.assign(n, 0.0);
    PGACCS_LANE_STATE(PGACCS_LANE_RESIZE)
    PGACCS_LANE_INPUTS(PGACCS_LANE_RESIZE)
#undef PGACCS_LANE_RESIZE
    scalar.assign(n, 0.0);
    car.assign(n, 0);
    cycle.assign(n, 0);
  }
};

// What every lane shares, read from the group's first car (as its Simulator holds it).
struct LaneModel {
  const Scenario* scenario = nullptr;
  bool follows_cycle = false;  // every lane follows its own drive cycle (else: every lane cruises)
  std::vector<double> overall_ratio, gear_efficiency;  // gear k's at k - 1
  double max_motor_loss_W = 0.0;
  double grip_N = 0.0;
};

// One step of lanes [0, lanes.active) in registers of this instruction set: each lane's step is
// kept where it stayed on the fast path, and flagged in lanes.scalar where it did not.
void step_lanes_avx512(const LaneModel& m, BatchLanes& lanes) noexcept;
void step_lanes_avx2(const LaneModel& m, BatchLanes& lanes) noexcept;
void step_lanes_sse2(const LaneModel& m, BatchLanes& lanes) noexcept;

}  // namespace pgaccs

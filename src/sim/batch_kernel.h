#pragma once
// The lanes' step: the Simulator's step without traffic (Simulator::advance_impl<false, false> for
// a car cruising or following a drive cycle on a flat road) through the same block functions, over
// a register of doubles or two (LaneTwin).
// Included only by the batch_kernel_<isa>.cpp files, each compiled for its instruction set; it
// instantiates nothing over double, so nothing built for AVX can stand in for the scalar code.

#include <immintrin.h>
#include <xsimd/xsimd.hpp>

#include <cstddef>
#include <type_traits>

#include "batch_state.h"
#include "lane_twin.h"
#include "pgaccs/ctrl/drive_brake_split.h"
#include "pgaccs/ctrl/pulse_glide.h"
#include "pgaccs/ctrl/speed_pi.h"
#include "pgaccs/energy/battery.h"
#include "pgaccs/interpolate.h"
#include "pgaccs/lanes.h"
#include "pgaccs/plant/gearbox.h"
#include "pgaccs/plant/brake.h"
#include "pgaccs/plant/motor.h"
#include "pgaccs/plant/road_load.h"
#include "pgaccs/plant/shift_strategy.h"
#include "pgaccs/plant/vehicle.h"

namespace pgaccs {

template <class A>
struct LaneOps<xsimd::batch<double, A>> {
  using T = xsimd::batch<double, A>;
  using Mask = xsimd::batch_bool<double, A>;
  static T load(const double* p) noexcept { return T::load_aligned(p); }
  static void store(double* p, const T& x) noexcept { x.store_aligned(p); }
  static T select(const Mask& c, const T& a, const T& b) noexcept { return xsimd::select(c, a, b); }
  static T abs(const T& x) noexcept { return xsimd::abs(x); }
  static T sqrt(const T& x) noexcept {
    // AVX-512: the masked form (all lanes), the same instruction; the plain intrinsic's undefined
    // source trips GCC 12's -Wuninitialized once inlined into the kernel.
    if constexpr (std::is_base_of_v<xsimd::avx512f, A>) return _mm512_mask_sqrt_pd(x, 0xFF, x);
    else return xsimd::sqrt(x);
  }
  static T copysign(const T& magnitude, const T& sign) noexcept { return xsimd::copysign(magnitude, sign); }
  static Mask isfinite(const T& x) noexcept { return xsimd::isfinite(x); }
  static bool any(const Mask& c) noexcept { return xsimd::any(c); }
  static bool all(const Mask& c) noexcept { return xsimd::all(c); }
  static T trunc(const T& x) noexcept { return xsimd::to_float(xsimd::to_int(x)); }
  static T gather(const double* table, const T& i) noexcept {
    T out;
    gather_from({table}, i, &out);
    return out;
  }
  // AVX-512: a cell's corners as two 16-byte pairs per lane ((i, j), (i, j + 1) and the same a row
  // on), loaded whole and sorted into corners by shuffles, half the loads of four gathers of one
  // (64 PnG trips 45.7 -> 43.6-44.2 ms). AVX2 gained 1 % from the same, so it keeps its gathers.
  static void gather_cell(const double* table, const T& i, std::size_t row, T& c00, T& c01, T& c10, T& c11) noexcept {
    if constexpr (std::is_base_of_v<xsimd::avx512f, A>) {
      alignas(64) long long at[8];
      _mm512_store_si512(at, _mm512_cvttpd_epi64(i));
      // [lane l0's pair, l0 + 1's, l0 + 2's, l0 + 3's]
      auto pairs = [&](const double* base, std::size_t l0) {
        __m512d v = _mm512_castpd128_pd512(_mm_loadu_pd(base + at[l0]));
        v = _mm512_insertf64x2(v, _mm_loadu_pd(base + at[l0 + 1]), 1);
        v = _mm512_insertf64x2(v, _mm_loadu_pd(base + at[l0 + 2]), 2);
        return _mm512_insertf64x2(v, _mm_loadu_pd(base + at[l0 + 3]), 3);
      };
      const __m512i first = _mm512_set_epi64(14, 12, 10, 8, 6, 4, 2, 0), second = _mm512_set_epi64(15, 13, 11, 9, 7, 5, 3, 1);
      const __m512d lo0 = pairs(table, 0), lo1 = pairs(table, 4), hi0 = pairs(table + row, 0), hi1 = pairs(table + row, 4);
      c00 = _mm512_permutex2var_pd(lo0, first, lo1);
      c01 = _mm512_permutex2var_pd(lo0, second, lo1);
      c10 = _mm512_permutex2var_pd(hi0, first, hi1);
      c11 = _mm512_permutex2var_pd(hi0, second, hi1);
    } else {
      T c[4];
      gather_from({table, table + 1, table + row, table + row + 1}, i, c);
      c00 = c[0];
      c01 = c[1];
      c10 = c[2];
      c11 = c[3];
    }
  }
  // base[k][i] for each base: the gather instructions themselves (xsimd 8's generic gather inserts
  // lane by lane), the index converted to integers once for all the bases.
  template <std::size_t N>
  static void gather_from(const double* const (&base)[N], const T& i, T* out) noexcept {
    if constexpr (std::is_base_of_v<xsimd::avx512f, A>) {
      const __m512i k = _mm512_cvttpd_epi64(i);
      for (std::size_t b = 0; b < N; ++b) out[b] = _mm512_i64gather_pd(k, base[b], 8);
    } else if constexpr (std::is_base_of_v<xsimd::avx2, A>) {
      // AVX2 has no double -> int64 conversion; a table index fits 32 bits, and the 32-bit one is
      // one instruction.
      const __m128i k = _mm256_cvttpd_epi32(i);
      for (std::size_t b = 0; b < N; ++b) out[b] = _mm256_i32gather_pd(base[b], k, 8);
    } else {
      alignas(16) double at[2];
      i.store_aligned(at);
      const auto k0 = static_cast<std::ptrdiff_t>(at[0]), k1 = static_cast<std::ptrdiff_t>(at[1]);
      for (std::size_t b = 0; b < N; ++b) {
        alignas(16) const double got[2] = {base[b][k0], base[b][k1]};
        out[b] = T::load_aligned(got);
      }
    }
  }
};

// One register's (or twin's) lanes from i0, flattened as the Simulator's step: every block inlines into it.
// kCycle: the lanes follow drive cycles, and may stop and be held at rest; a cruising car on a free
// road never stops in the lanes (its step is the old one, with none of the hold's selects).
template <class T, bool kCycle>
__attribute__((flatten)) void step_group(const LaneModel& m, BatchLanes& L, std::size_t i0) noexcept {
  using Ops = LaneOps<T>;
  using M = typename Ops::Mask;
  const Scenario& s = *m.scenario;
  const VehicleParams& veh = s.vehicle;
  const ControllerParams& ctl = s.controller;
  const VehicleBodyParams& body = veh.body;
  const double dt = s.dt_s;
  const double r = body.wheel_radius_m;
  const double p_aux = veh.accessory.power_W;
  const bool shifts = veh.gearbox.gear_count() > 1;
  const bool inverter_on = veh.motor.inverter_on_at_zero_torque;

  auto in = [i0](const LaneArray& a) { return Ops::load(a.data() + i0); };
  auto keep = [i0](LaneArray& a, const M& fast, const T& now) {
    if (Ops::all(fast)) {
      Ops::store(a.data() + i0, now);
    } else {
      Ops::store(a.data() + i0, lane_select(fast, now, Ops::load(a.data() + i0)));
    }
  };
  const T t0 = in(L.t_s), x0 = in(L.x_m), v0 = in(L.v_mps), soc0 = in(L.soc);
  // The first and a shortened last step are the Simulator's (the run ends exactly at its stop).
  M slow = in(L.first_step) != 0.0;
  slow = slow || (in(L.stop_time_s) - t0 < dt) || (v0 * dt > in(L.stop_distance_m) - x0 && v0 > 0.0);

  const RoadLoadOf<T> load = road_load_of<T>(body.road_load, body.mass_kg, body.gravity_mps2, v0, 0.0);
  const T a_slide = slide_accel_mps2(ctl.drive_brake, body, load);
  // The pack at this SOC, inside the cell the lane's car last found it in (else: a new cell).
  const T soc_lo = in(L.soc_lo), soc_hi = in(L.soc_hi);
  slow = slow || !(soc_lo <= soc0) || !(soc0 < soc_hi);
  const T f_soc = cell_fraction(soc0, soc_lo, soc_hi);
  BatteryPointOf<T> pack;
  pack.soc = soc0;
  pack.ocv_V = cell_value(in(L.ocv_lo_V), in(L.ocv_hi_V), f_soc);
  pack.discharge_resistance_ohm = cell_value(in(L.rd_lo_ohm), in(L.rd_hi_ohm), f_soc);
  pack.charge_resistance_ohm = cell_value(in(L.rc_lo_ohm), in(L.rc_hi_ohm), f_soc);

  // The reference: the lane's drive cycle (its speed now, its slope over the step as feed-forward,
  // for the cycle driver), or the pulse-and-glide sawtooth inside its phase, or the set speed.
  constexpr bool cycle = kCycle;
  const M png = in(L.pulse_and_glide) != 0.0;
  const M pulsing = in(L.pulsing) != 0.0;
  const T v_ref0 = in(L.v_ref_mps);
  // (A cycle has no pulse-and-glide: its lanes skip the sawtooth and its books.)
  const PulseGlideAdvanceOf<T> saw =
      cycle ? PulseGlideAdvanceOf<T>{v_ref0, M(false)}
            : pulse_glide_advance<T>(pulsing, in(L.pulse_accel_mps2), in(L.glide_accel_mps2), in(L.top_mps), in(L.bottom_mps),
                                     v_ref0, dt);
  slow = slow || (png && saw.phase_ends);
  const T ref_v = cycle ? in(L.cycle_v_mps) : lane_select(png, v_ref0, in(L.set_speed_mps));
  const T ref_a = cycle ? in(L.cycle_accel_mps2) : lane_select(png, (saw.v1_mps - v_ref0) / dt, T(0.0));
  T integral = in(L.integral_m);
  const SpeedPiOutputOf<T> pi = speed_pi_of<T>(cycle ? ctl.cycle_driver.pi : ctl.pi, ref_v, v0, ref_a, dt, integral);
  const T accel_cmd = pi.accel_cmd_mps2;

  // Drive, brake, slide or hold, as Simulator::actuate: at standstill only a real launch demand
  // drives, else the brakes hold the car (in the lanes a car at rest on a cycle; one still
  // crawling, or at rest on a free road, is the Simulator's).
  const M wants_drive = drives(ctl.drive_brake, accel_cmd, a_slide);
  const M at_rest = v0 <= ctl.standstill_speed_mps && (!wants_drive || accel_cmd <= ctl.drive_brake.buffer_mps2);
  const M hold = cycle ? at_rest && v0 == 0.0 : M(false);
  slow = slow || (cycle ? at_rest && !hold : at_rest);
  const M drive = cycle ? wants_drive && !hold : wants_drive;
  const M brake = cycle ? brakes(ctl.drive_brake, accel_cmd, a_slide) && !hold : brakes(ctl.drive_brake, accel_cmd, a_slide);
  // Held by the brakes there is no speed error to integrate: the integral does not wind down.
  if (cycle && Ops::any(hold)) integral = lane_select(hold, lane_max(T(0.0), integral), integral);
  const T drive_demand_N = lane_select(
      drive, lane_clamp(drive_force_N(body, load, accel_cmd), T(0.0), drive_force_limit_N(body, load, m.grip_N)), T(0.0));
  const T brake_demand_N =
      lane_select(brake, lane_min(brake_force_N(body, load, accel_cmd), brake_force_limit_N(body, load, m.grip_N)), T(0.0));
  const T motor_wheel_demand_N = veh.brakes.strategy == BrakeStrategy::RegenFirst
                                     ? lane_select(drive, drive_demand_N, lane_select(brake, T(-brake_demand_N), T(0.0)))
                                     : drive_demand_N;  // (a slide's demand is +0, as the Simulator's)
  ShiftClocksOf<T> clocks{in(L.time_in_gear_s), in(L.time_since_decision_s), in(L.demand_time_s), in(L.demand_sign)};
  T gear = in(L.gear), ratio = in(L.overall_ratio), eta = in(L.gear_efficiency);
  M shifted(false);
  if (shifts) {
    const M due = advance_shift_clocks(veh.shift, motor_wheel_demand_N, dt, clocks);
    shifted = decide_shift_of(veh.shift, veh.gearbox, veh.motor, v0, motor_wheel_demand_N, r, due, ratio, eta, gear, clocks);
    if (Ops::any(shifted)) {
      const T index = gear - 1.0;
      ratio = Ops::gather(m.overall_ratio.data(), index);
      eta = Ops::gather(m.gear_efficiency.data(), index);
    }
  }
  const T w0 = motor_speed_radps(v0, ratio, r);
  // The envelope at the higher of the step's two speeds.
  const T wanted = motor_torque_for_wheel_Nm(drive_demand_N * r, ratio, eta);
  T torque = lane_min(wanted, torque_limit_of(veh.motor, w0));
  const T v1_envelope = speed_after_step_mps(body, v0, load, wheel_torque_Nm(torque, ratio, eta) / r, T(0.0), dt);
  const T w_hi = lane_max(w0, motor_speed_radps(v1_envelope, ratio, r));
  torque = lane_min(torque, torque_limit_of(veh.motor, w_hi));
  const M torque_limited = drive && wanted > torque;
  const T p_max = lane_max(T(0.0), max_discharge_power_of(veh.battery, pack) - p_aux);
  // The pack's limit cuts the torque by bisection: the Simulator's.
  // (Near the limit only: the map's largest loss bounds the draw, as in Simulator::actuate.)
  const M near_limit = drive && torque > 0.0 && torque * w_hi + m.max_motor_loss_W > p_max;
  if (Ops::any(near_limit)) slow = slow || (near_limit && electrical_power_of(veh.motor, torque, w_hi) > p_max);
  // Regen first, the friction brake for the rest (a cut by the charge limit is the Simulator's).
  auto no_cut = [](const T& t, const T&, const T&) { return t; };
  const BrakeSplitOf<T> split = Ops::any(brake) ? split_brake_of(veh.brakes, veh.motor, ratio, eta, veh.battery,
                                                                   brake_demand_N, v0, r, soc0, p_aux, no_cut)
                                                  : BrakeSplitOf<T>{};
  slow = slow || (brake && split.regen_power_limited);
  const M hydraulic_saturated = brake && split.hydraulic_saturated;
  const M slide = cycle ? !drive && !brake && !hold : !drive && !brake;
  const T slide_torque = inverter_on || !Ops::any(slide) ? T(0.0) : spin_drag_torque_of(veh.motor, w0);
  const T torque_Nm = lane_select(
      drive, torque, lane_select(brake, split.motor_torque_Nm, cycle ? lane_select(slide, slide_torque, T(0.0)) : slide_torque));
  const T hydraulic_N = lane_select(brake, split.hydraulic_force_N, T(0.0));
  const T wheel_N = wheel_torque_Nm(torque_Nm, ratio, eta) / r;
  slow = slow || w0 > 0.9 * veh.motor.speed_max_radps;  // near the top speed the friction brake may act

  // The body (a stop inside the step is the Simulator's).
  // (Held, the car stays at rest: step_body's stop, with no force doing work.)
  const T v1_free = speed_after_step_mps(body, v0, load, wheel_N, hydraulic_N, dt);
  const T v1 = cycle ? lane_select(hold, T(0.0), v1_free) : v1_free;
  slow = slow || (cycle ? v1 <= 1e-9 && !hold : v1 <= 1e-9);
  // Near the cycle's tolerance band the Simulator looks at the whole band (and books a violation).
  if (cycle) slow = slow || lane_abs(v1 - in(L.cycle_v_end_mps)) >= in(L.cycle_tolerance_mps);
  const BodyMotionOf<T> moved = body_motion(v0, v1, dt);
  const T ramp_from = lane_select(torque_limited || hydraulic_saturated, moved.accel_mps2, accel_cmd);

  // Electrical side at the step's mean shaft speed.
  const T w_mean = motor_speed_radps(moved.distance_m / dt, ratio, r);
  const T p_shaft = torque_Nm * w_mean;
  const M energised = inverter_on ? (cycle ? drive || brake || slide : M(true)) : (drive || brake);
  const T p_motor = lane_select(energised, electrical_power_of(veh.motor, torque_Nm, w_mean), T(0.0));
  T soc1 = soc0;
  const BatteryStepOf<T> batt = battery_step_of(veh.battery, pack, p_motor + p_aux, dt, soc1);
  slow = slow || batt.power_limited;
  const T motor_got = batt.power_W - p_aux;

  const M fast = !slow;
  Ops::store(L.scalar.data() + i0, lane_select(slow, T(1.0), T(0.0)));
  L.any_scalar = L.any_scalar || Ops::any(slow);
  // The ledger: each force's work over the distance it acted (Simulator::advance_impl's books).
  const T d = moved.distance_m;
  keep(L.battery_chemical_J, fast, in(L.battery_chemical_J) + (batt.power_W + batt.loss_W) * dt);
  keep(L.battery_loss_J, fast, in(L.battery_loss_J) + batt.loss_W * dt);
  const M out = batt.power_W >= 0.0;
  const T exchanged = lane_abs(batt.power_W) * dt;
  keep(L.battery_out_J, fast, lane_select(out, in(L.battery_out_J) + exchanged, in(L.battery_out_J)));
  keep(L.battery_in_J, fast, lane_select(out, in(L.battery_in_J), in(L.battery_in_J) + exchanged));
  keep(L.accessory_J, fast, in(L.accessory_J) + p_aux * dt);
  keep(L.motor_loss_J, fast, in(L.motor_loss_J) + (motor_got - p_shaft) * dt);
  keep(L.shaft_work_J, fast, in(L.shaft_work_J) + p_shaft * dt);
  keep(L.wheel_work_J, fast, in(L.wheel_work_J) + wheel_N * d);
  keep(L.gear_loss_J, fast, in(L.gear_loss_J) + (p_shaft * dt - wheel_N * d));
  keep(L.roll_J, fast, in(L.roll_J) + load.roll_N * d);
  keep(L.aero_J, fast, in(L.aero_J) + load.aero_N * d);
  keep(L.grade_J, fast, in(L.grade_J) + load.grade_N * d);
  keep(L.hydraulic_J, fast, in(L.hydraulic_J) + hydraulic_N * d);
  keep(L.kinetic_end_J, fast, 0.5 * body.equivalent_mass_kg() * v1 * v1);

  // The state.
  const T steps = in(L.steps) + 1.0;
  const T t1 = steps * dt;  // whole steps: time as step count x dt
  const T x1 = x0 + d;
  keep(L.steps, fast, steps);
  keep(L.t_s, fast, t1);
  keep(L.x_m, fast, x1);
  // The stop rule on the kept values (a flagged lane is tested after its own step; `ended` is set
  // only there).
  L.any_done = L.any_done ||
               Ops::any(fast && stop_reached(t1, in(L.stop_time_s), x1, in(L.stop_distance_m), steps, in(L.max_steps)));
  keep(L.v_mps, fast, v1);
  keep(L.soc, fast, soc1);
  keep(L.integral_m, fast, integral);
  if (!cycle) keep(L.v_ref_mps, fast, lane_select(png, saw.v1_mps, v_ref0));
  if (shifts) {
    keep(L.gear, fast, gear);
    keep(L.overall_ratio, fast, ratio);
    keep(L.gear_efficiency, fast, eta);
    keep(L.gear_shifts, fast, lane_select(shifted, in(L.gear_shifts) + 1.0, in(L.gear_shifts)));
    keep(L.time_in_gear_s, fast, clocks.time_in_gear_s);
    keep(L.time_since_decision_s, fast, clocks.time_since_decision_s);
    keep(L.demand_time_s, fast, clocks.demand_time_s);
    keep(L.demand_sign, fast, clocks.demand_sign);
  }
  const T jerk = (moved.accel_mps2 - in(L.last_accel_mps2)) / dt;
  keep(L.last_accel_mps2, fast, moved.accel_mps2);
  keep(L.last_cmd_mps2, fast, accel_cmd);
  keep(L.ramp_from_mps2, fast, ramp_from);
  keep(L.off_speed_mps, fast, v0);
  keep(L.prev_dt_s, fast, T(dt));

  // Statistics.
  keep(L.duration_s, fast, t1);
  keep(L.distance_m, fast, x1);
  keep(L.soc_end, fast, soc1);
  keep(L.soc_min, fast, lane_min(in(L.soc_min), soc1));
  keep(L.soc_max, fast, lane_max(in(L.soc_max), soc1));
  keep(L.end_speed_mps, fast, v1);
  keep(L.jerk_sq, fast, in(L.jerk_sq) + jerk * jerk * dt);
  keep(L.accel_sq, fast, in(L.accel_sq) + moved.accel_mps2 * moved.accel_mps2 * dt);
  const T err = ref_v - v0;
  keep(L.speed_err_sq, fast, in(L.speed_err_sq) + err * err * dt);
  keep(L.max_abs_speed_error_mps, fast, lane_max(in(L.max_abs_speed_error_mps), lane_abs(err)));
  keep(L.max_abs_jerk_mps3, fast, lane_max(in(L.max_abs_jerk_mps3), lane_abs(jerk)));
  keep(L.peak_decel_mps2, fast, lane_max(in(L.peak_decel_mps2), T(-moved.accel_mps2)));
  if (cycle) {
    keep(L.time_cycle_s, fast, in(L.time_cycle_s) + dt);
  } else {
    keep(L.time_png_s, fast, lane_select(png, in(L.time_png_s) + dt, in(L.time_png_s)));
    keep(L.time_cc_s, fast, lane_select(png, in(L.time_cc_s), in(L.time_cc_s) + dt));
  }
  keep(L.time_drive_s, fast, lane_select(drive, in(L.time_drive_s) + dt, in(L.time_drive_s)));
  keep(L.time_brake_s, fast, lane_select(brake, in(L.time_brake_s) + dt, in(L.time_brake_s)));
  keep(L.time_slide_s, fast, lane_select(slide, in(L.time_slide_s) + dt, in(L.time_slide_s)));
  if (cycle) keep(L.time_hold_s, fast, lane_select(hold, in(L.time_hold_s) + dt, in(L.time_hold_s)));
  if (!cycle) {
    const M gliding = png && !pulsing;
    keep(L.glide_drive_s, fast, lane_select(gliding && drive, in(L.glide_drive_s) + dt, in(L.glide_drive_s)));
    keep(L.glide_slide_s, fast, lane_select(gliding && slide, in(L.glide_slide_s) + dt, in(L.glide_slide_s)));
    keep(L.glide_brake_s, fast, lane_select(gliding && brake, in(L.glide_brake_s) + dt, in(L.glide_brake_s)));
  }
  keep(L.hydraulic_saturated_steps, fast,
       lane_select(hydraulic_saturated, in(L.hydraulic_saturated_steps) + 1.0, in(L.hydraulic_saturated_steps)));
  keep(L.torque_limited_steps, fast,
       lane_select(torque_limited, in(L.torque_limited_steps) + 1.0, in(L.torque_limited_steps)));
}

// One step of lanes [0, L.active): two registers at a time (LaneTwin: two independent chains in
// flight), a last lone register where an odd one is left. The lanes are padded to whole registers.
template <class A>
void step_lanes(const LaneModel& m, BatchLanes& L) noexcept {
  using B = xsimd::batch<double, A>;
  constexpr std::size_t W = B::size;
  L.any_scalar = false;
  L.any_done = false;
  std::size_t i0 = 0;
  auto run = [&](auto on_cycle) {
    constexpr bool kCycle = decltype(on_cycle)::value;
    for (; i0 + W < L.active; i0 += 2 * W) step_group<LaneTwin<B>, kCycle>(m, L, i0);
    if (i0 < L.active) step_group<B, kCycle>(m, L, i0);
  };
  if (m.follows_cycle) {
    run(std::true_type{});
  } else {
    run(std::false_type{});
  }
}

}  // namespace pgaccs

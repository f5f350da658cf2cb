#include "pgaccs/sim/batch_simulator.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <type_traits>
#include <utility>

#include "batch_state.h"
#include "pgaccs/io/errors.h"
#include "pgaccs/plant/tyre.h"

namespace pgaccs {
namespace {

using StepLanes = void (*)(const LaneModel&, BatchLanes&) noexcept;

struct InstructionSet {
  const char* name;
  std::size_t width;
  StepLanes step;
};

constexpr InstructionSet kAvx512{"avx512", 8, step_lanes_avx512};
constexpr InstructionSet kAvx2{"avx2", 4, step_lanes_avx2};
constexpr InstructionSet kSse2{"sse2", 2, step_lanes_sse2};
constexpr InstructionSet kNoLanes{"none", 1, nullptr};  // every car alone, by its own Simulator

bool supported(const InstructionSet& isa) noexcept {
  __builtin_cpu_init();
  if (&isa == &kAvx512) {
    return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512cd") && __builtin_cpu_supports("avx512dq") &&
           __builtin_cpu_supports("avx512bw");
  }
  if (&isa == &kAvx2) return __builtin_cpu_supports("avx2");
  return true;  // every x86-64 has SSE2, and any can run cars alone
}

constexpr std::array<const InstructionSet*, 4> kWidestFirst{&kAvx512, &kAvx2, &kSse2, &kNoLanes};

// The widest this machine has of AVX-512 and AVX2, else no lanes: SSE2's lanes step at about
// the cars' own pace (docs/batch-engine.md), so they run only when asked for. PGACCS_SIMD
// (avx512, avx2, sse2, none) picks one if the machine has it, else the widest it has below it:
// every path gives the same bits, and the tests run each.
const InstructionSet* detected() noexcept {
  static const InstructionSet* isa = [] {
    const char* forced = std::getenv("PGACCS_SIMD");
    for (std::size_t k = 0; forced && k < kWidestFirst.size(); ++k) {
      if (std::strcmp(forced, kWidestFirst[k]->name) != 0) continue;
      for (std::size_t j = k; j < kWidestFirst.size(); ++j) {
        if (supported(*kWidestFirst[j])) return kWidestFirst[j];
      }
    }
    for (const InstructionSet* wide : {&kAvx512, &kAvx2}) {
      if (supported(*wide)) return wide;
    }
    return &kNoLanes;
  }();
  return isa;
}

std::atomic<const InstructionSet*> g_isa{nullptr};

const InstructionSet& chosen() noexcept {
  const InstructionSet* isa = g_isa.load(std::memory_order_relaxed);
  return isa ? *isa : *detected();
}

// Everything the lanes' step reads from the batch's first car rather than from each lane: cars
// share lanes only when these are the same (the scalars here, the tables in same_tables).
std::vector<double> shared_scalars(const Scenario& s) {
  const VehicleParams& v = s.vehicle;
  const VehicleBodyParams& b = v.body;
  const RoadLoadParams& rl = b.road_load;
  const MotorParams& m = v.motor;
  const ControllerParams& c = s.controller;
  std::vector<double> p{s.dt_s,
                        b.mass_kg,
                        b.rotating_mass_factor,
                        b.gravity_mps2,
                        b.wheel_radius_m,
                        static_cast<double>(rl.model),
                        rl.drag_coefficient,
                        rl.frontal_area_m2,
                        rl.air_density_kgpm3,
                        rl.rolling_resistance_coefficient,
                        rl.coastdown_A_N,
                        rl.coastdown_B_N_per_mps,
                        rl.coastdown_C_N_per_mps2,
                        rl.headwind_mps,
                        s.road.tyre.friction_coefficient,
                        c.drive_brake.buffer_mps2,
                        c.drive_brake.slide_uses_equivalent_mass ? 1.0 : 0.0,
                        c.pi.kp_per_s,
                        c.pi.ti_s,
                        c.pi.accel_max_mps2,
                        c.pi.decel_max_mps2,
                        c.standstill_speed_mps,
                        v.shift.decision_period_s,
                        static_cast<double>(v.gearbox.gear_count()),
                        m.torque_max_Nm,
                        m.power_max_W,
                        m.speed_max_radps,
                        m.inverter_on_at_zero_torque ? 1.0 : 0.0,
                        static_cast<double>(m.drag_with_inverter_off),
                        m.spin_drag_in_road_load ? 1.0 : 0.0,
                        v.battery.capacity_Ah,
                        v.battery.discharge_power_max_W,
                        v.battery.charge_power_max_W,
                        v.accessory.power_W};
  const BrakeParams& br = v.brakes;
  const ShiftParams& sh = v.shift;
  p.insert(p.end(), {static_cast<double>(br.strategy), br.torque_per_pressure_NmpMPa, br.pressure_max_MPa,
                     br.regen_fade_start_mps, br.regen_fade_end_mps, br.regen_only_when_net_charge ? 1.0 : 0.0,
                     static_cast<double>(sh.strategy), sh.min_dwell_s, sh.min_demand_time_s,
                     sh.shift_when_starved ? 1.0 : 0.0, sh.efficiency_hysteresis, static_cast<double>(sh.fixed_gear),
                     v.gearbox.final_drive_ratio});
  // Cars on drive cycles share lanes with cars on drive cycles (each lane its own cycle).
  const SpeedPiParams& driver = c.cycle_driver.pi;
  p.insert(p.end(), {s.cycle ? 1.0 : 0.0, driver.kp_per_s, driver.ti_s, driver.accel_max_mps2, driver.decel_max_mps2});
  return p;
}

// The tables, compared where they are (a loss map's is tens of kB: not copied to compare).
bool same_tables(const Scenario& a, const Scenario& b) {
  auto tables = [](const Scenario& s) {
    const VehicleParams& v = s.vehicle;
    const MotorParams& m = v.motor;
    return std::array<const std::vector<double>*, 6>{&v.gearbox.ratios, &v.gearbox.efficiencies, &m.losses.torque_grid_Nm(),
                                                     &m.losses.speed_grid_radps(), &m.losses.loss_table_W(), &m.spin_losses.table_W()};
  };
  const auto ta = tables(a), tb = tables(b);
  for (std::size_t k = 0; k < ta.size(); ++k) {
    if (*ta[k] != *tb[k]) return false;
  }
  return true;
}

bool share_lanes(const Scenario& a, const Scenario& b) { return shared_scalars(a) == shared_scalars(b) && same_tables(a, b); }

// The free-road class the lanes' step covers (its own conditions, whatever the batch).
std::string outside_lanes(const Scenario& s) {
  const ControllerParams& c = s.controller;
  if (!s.traffic.empty()) return "it has traffic";
  if (std::any_of(s.road.grade.begin(), s.road.grade.end(), [](double g) { return g != 0.0; })) return "its road has grades";
  if (c.cruise != CruiseMode::PulseAndGlide && c.cruise != CruiseMode::ConstantSpeed) return "its cruise mode";
  // (On a drive cycle the cycle's speed is the set speed.)
  if (!s.cycle && (!c.set_speed_schedule.empty() || !std::isfinite(c.set_speed_mps))) return "its set speed changes or is absent";
  if (c.engage_time_s > 0.0) return "the system engages later";
  if (c.driver_override.any()) return "a driver overrides";
  if (c.off_behaviour == OffBehaviour::Driver) return "a driver supervises";
  if (c.car_following.model != CarFollowingModel::Pgaccs) return "another car-following model drives";
  if (!s.vehicle.motor.losses.uniform()) return "its loss map's grid is uneven";
  if (s.vehicle.shift.strategy == ShiftStrategy::SpeedSchedule) return "its gears follow a speed schedule";
  if (!(s.dt_s >= 1e-9)) return "its step is below 1 ns";
  return {};
}

}  // namespace

std::string BatchSimulator::why_not_in_lanes(const Scenario& s, const Scenario& first) {
  std::string own = outside_lanes(s);
  if (!own.empty()) return own;
  if (&s != &first && !share_lanes(s, first)) {
    return "its car, step or controller differs from the batch's first";
  }
  return {};
}

const char* BatchSimulator::instruction_set() noexcept { return chosen().name; }

void BatchSimulator::check_environment() {
  const char* forced = std::getenv("PGACCS_SIMD");
  if (!forced) return;
  for (const InstructionSet* c : kWidestFirst) {
    if (std::strcmp(forced, c->name) == 0) return;
  }
  throw InputError(fmt::format("environment: PGACCS_SIMD = \"{}\" must be one of avx512, avx2, sse2, none (or unset: "
                               "the widest of AVX-512 and AVX2 this machine has, else none)",
                               forced));
}

bool BatchSimulator::use_instruction_set(const std::string& name) noexcept {
  for (const InstructionSet* c : kWidestFirst) {
    if (name == c->name && supported(*c)) {
      g_isa.store(c, std::memory_order_relaxed);
      return true;
    }
  }
  return false;
}

BatchSimulator::BatchSimulator(std::vector<Scenario> cars) : lanes_(std::make_unique<BatchLanes>()) {
  cars_.reserve(cars.size());
  for (Scenario& s : cars) cars_.emplace_back(std::move(s));
}

BatchSimulator::~BatchSimulator() = default;

void BatchSimulator::load_lane(std::size_t i) {
  BatchLanes& L = *lanes_;
  const Simulator& sim = cars_[L.car[i]];
#define PGACCS_LANE_LOAD(name, expr) L.name[i] = static_cast<double>(expr);
  PGACCS_LANE_STATE(PGACCS_LANE_LOAD)
#undef PGACCS_LANE_LOAD
  const Scenario& s = sim.scenario_;
  const ControllerParams& c = s.controller;
  L.set_speed_mps[i] = c.set_speed_mps;
  L.top_mps[i] = c.set_speed_mps + c.pulse_glide.band_mps;
  L.bottom_mps[i] = c.set_speed_mps - c.pulse_glide.band_mps;
  L.pulse_accel_mps2[i] = c.pulse_glide.pulse_accel_mps2;
  L.glide_accel_mps2[i] = c.pulse_glide.glide_accel_mps2;
  L.pulse_and_glide[i] = c.cruise == CruiseMode::PulseAndGlide && !s.cycle ? 1.0 : 0.0;  // a cycle has no PnG
  L.cycle_tolerance_mps[i] = s.cycle ? s.cycle->tolerance.speed_mps : 0.0;
  L.stop_time_s[i] = sim.stop_time_s_;
  L.stop_distance_m[i] = s.stop.distance_m;
  const int gear = sim.shift_.gear;
  L.overall_ratio[i] = overall_ratio(s.vehicle.gearbox, gear);
  L.gear_efficiency[i] = s.vehicle.gearbox.efficiencies[static_cast<std::size_t>(gear - 1)];
  L.pulsing[i] = sim.png_.phase == PulseGlidePhase::Pulse ? 1.0 : 0.0;
  L.first_step[i] = sim.first_step_ ? 1.0 : 0.0;
  L.max_steps[i] = static_cast<double>(s.max_steps);
  L.ended[i] = sim.ended_ ? 1.0 : 0.0;
  // The SOC cell the car's last look-up found (outside the table: never on the fast path).
  const BatteryParams& b = s.vehicle.battery;
  const std::size_t k = sim.battery_.cursor;
  if (k > 0 && k < b.soc.size()) {
    L.soc_lo[i] = b.soc[k - 1];
    L.soc_hi[i] = b.soc[k];
    L.ocv_lo_V[i] = b.ocv_V[k - 1];
    L.ocv_hi_V[i] = b.ocv_V[k];
    L.rd_lo_ohm[i] = b.discharge_resistance_ohm[k - 1];
    L.rd_hi_ohm[i] = b.discharge_resistance_ohm[k];
    L.rc_lo_ohm[i] = b.charge_resistance_ohm[k - 1];
    L.rc_hi_ohm[i] = b.charge_resistance_ohm[k];
  } else {
    L.soc_lo[i] = std::numeric_limits<double>::infinity();
    L.soc_hi[i] = -std::numeric_limits<double>::infinity();
  }
}

void BatchSimulator::store_lane(std::size_t i) {
  const BatchLanes& L = *lanes_;
  Simulator& sim = cars_[L.car[i]];
#define PGACCS_LANE_STORE(name, expr) expr = static_cast<std::remove_reference_t<decltype(expr)>>(L.name[i]);
  PGACCS_LANE_STATE(PGACCS_LANE_STORE)
#undef PGACCS_LANE_STORE
}

void BatchSimulator::move_lane(std::size_t from, std::size_t to) {
  BatchLanes& L = *lanes_;
#define PGACCS_LANE_MOVE(name, ...) L.name[to] = L.name[from];
  PGACCS_LANE_STATE(PGACCS_LANE_MOVE)
  PGACCS_LANE_INPUTS(PGACCS_LANE_MOVE)
#undef PGACCS_LANE_MOVE
  L.car[to] = L.car[from];
  L.cycle[to] = L.cycle[from];
}

// The lanes after the last running one, up to the end of its register, hold copies of it: they
// are never kept, and as copies they take the same side of every select, so that they do not make
// the register compute both sides (a stale copy would).
void BatchSimulator::shadow_last_lane() {
  BatchLanes& L = *lanes_;
  const std::size_t end = (L.active + width_ - 1) / width_ * width_;
  for (std::size_t i = L.active; i < end; ++i) move_lane(L.active - 1, i);
}

void BatchSimulator::scalar_step(std::size_t i) {
  const std::size_t k = lanes_->car[i];
  store_lane(i);
  cars_[k].advance();
  ++scalar_steps_;
  load_lane(i);
  if (after_scalar_step) after_scalar_step(k, cars_[k]);
}

// The lanes' distinct drive cycles (lanes on equal cycles share one, see CycleAtStep).
void BatchSimulator::find_cycles() {
  BatchLanes& L = *lanes_;
  L.cycles.clear();
  for (std::size_t i = 0; i < L.active; ++i) {
    const SpeedProfile& profile = cars_[L.car[i]].scenario_.cycle->profile;
    auto same = std::find_if(L.cycles.begin(), L.cycles.end(), [&](const CycleAtStep& c) {
      return c.profile->times_s() == profile.times_s() && c.profile->speeds_mps() == profile.speeds_mps();
    });
    if (same == L.cycles.end()) same = L.cycles.insert(same, CycleAtStep{&profile});
    L.cycle[i] = static_cast<std::size_t>(same - L.cycles.begin());
  }
}

// Each lane's drive cycle at its step: the reference the Simulator's step reads (the speed now, the
// slope over the step) and the speed at the step's end (its tolerance check), by the cycle's own
// look-ups, once a step for all the lanes on that cycle. A look-up's value does not depend on its
// cursor, so a step the car then makes itself reads the same.
void BatchSimulator::read_cycles() {
  BatchLanes& L = *lanes_;
  const double dt = cars_[L.car[0]].scenario_.dt_s;  // (the lanes share their step)
  for (std::size_t i = 0; i < L.active; ++i) {
    CycleAtStep& c = L.cycles[L.cycle[i]];
    if (c.t_s != L.t_s[i] || c.steps != L.steps[i]) {
      c.t_s = L.t_s[i];
      c.steps = L.steps[i];
      const SpeedSample ref = c.profile->at(c.t_s, dt, c.cursor);
      c.v_mps = ref.v_mps;
      c.accel_mps2 = ref.accel_mps2;
      c.v_end_mps = c.profile->speed_mps((c.steps + 1.0) * dt, c.end_cursor);  // t after a whole step
    }
    L.cycle_v_mps[i] = c.v_mps;
    L.cycle_accel_mps2[i] = c.accel_mps2;
    L.cycle_v_end_mps[i] = c.v_end_mps;
  }
  const std::size_t end = (L.active + width_ - 1) / width_ * width_;
  for (std::size_t i = L.active; i < end; ++i) {  // the shadows' (see shadow_last_lane)
    L.cycle_v_mps[i] = L.cycle_v_mps[L.active - 1];
    L.cycle_accel_mps2[i] = L.cycle_accel_mps2[L.active - 1];
    L.cycle_v_end_mps[i] = L.cycle_v_end_mps[L.active - 1];
  }
}

bool BatchSimulator::lane_done(std::size_t i) const noexcept {
  // Simulator::done() on the lane's values.
  const BatchLanes& L = *lanes_;
  return L.ended[i] != 0.0 || stop_reached(L.t_s[i], L.stop_time_s[i], L.x_m[i], L.stop_distance_m[i], L.steps[i], L.max_steps[i]);
}

void BatchSimulator::run() {
  // Which cars share lanes: those of the lanes' class, in groups of cars alike (as each group's
  // first car decides), one group after another. A car alone in a register costs more than alone
  // (a register's step costs 1.5-1.8 car-steps, docs/batch-engine.md): a group of one runs alone,
  // as does the last car left in the lanes (run_lanes).
  const InstructionSet& isa = chosen();
  std::vector<std::vector<std::size_t>> groups;
  std::vector<std::size_t> alone;
  for (std::size_t k = 0; k < cars_.size(); ++k) {
    const Scenario& s = cars_[k].scenario();
    if (!isa.step || cars_[k].done() || !outside_lanes(s).empty()) {
      alone.push_back(k);
      continue;
    }
    auto g = std::find_if(groups.begin(), groups.end(),
                          [&](const std::vector<std::size_t>& group) { return share_lanes(s, cars_[group.front()].scenario()); });
    if (g == groups.end()) {
      groups.push_back({k});
    } else {
      g->push_back(k);
    }
  }
  for (const std::vector<std::size_t>& group : groups) {
    if (group.size() == 1) alone.push_back(group.front());
  }
  for (std::size_t k : alone) run_alone(k);
  for (const std::vector<std::size_t>& group : groups) {
    if (group.size() > 1) run_lanes(group);
  }
}

void BatchSimulator::run_lanes(const std::vector<std::size_t>& in_lanes) {
  const InstructionSet& isa = chosen();
  lane_cars_ += in_lanes.size();
  const Simulator* first = &cars_[in_lanes.front()];
  BatchLanes& L = *lanes_;
  const std::size_t padded = (in_lanes.size() + isa.width - 1) / isa.width * isa.width;
  L.resize(padded);
  for (std::size_t i = 0; i < in_lanes.size(); ++i) {
    L.car[i] = in_lanes[i];
    load_lane(i);
  }
  L.active = in_lanes.size();
  width_ = isa.width;
  shadow_last_lane();

  const Scenario& shared = first->scenario_;
  LaneModel model;
  model.scenario = &shared;
  model.follows_cycle = shared.cycle.has_value();
  if (model.follows_cycle) find_cycles();
  model.max_motor_loss_W = first->max_motor_loss_W_;
  for (int k = 1; k <= shared.vehicle.gearbox.gear_count(); ++k) {
    model.overall_ratio.push_back(overall_ratio(shared.vehicle.gearbox, k));
    model.gear_efficiency.push_back(shared.vehicle.gearbox.efficiencies[static_cast<std::size_t>(k - 1)]);
  }
  model.grip_N = tyre_force_limit_N(shared.road.tyre, shared.vehicle.body.mass_kg, shared.vehicle.body.gravity_mps2, 0.0);
  while (L.active > 0) {
    if (model.follows_cycle) read_cycles();
    isa.step(model, L);
    if (!L.any_scalar) {
      lane_steps_ += L.active;
      if (!L.any_done) continue;  // nothing to hand over, nobody finished: the next step
    } else {
      for (std::size_t i = 0; i < L.active; ++i) {
        if (L.scalar[i] != 0.0) {
          scalar_step(i);
          if (i + 1 == L.active) shadow_last_lane();
        } else {
          ++lane_steps_;
        }
      }
    }
    // A finished car leaves the lanes: the last running lane takes its place.
    const std::size_t before = L.active;
    for (std::size_t i = 0; i < L.active;) {
      if (!lane_done(i)) {
        ++i;
        continue;
      }
      store_lane(i);
      --L.active;
      if (i != L.active) move_lane(L.active, i);
    }
    if (L.active == 1) {
      store_lane(0);  // the last car finishes alone
      run_alone(L.car[0]);
      L.active = 0;
    }
    if (L.active != before && L.active > 0) shadow_last_lane();
  }
}

void BatchSimulator::run_alone(std::size_t k) {
  Simulator& sim = cars_[k];
  while (!sim.done()) {
    sim.advance();
    ++scalar_steps_;
    if (after_scalar_step) after_scalar_step(k, sim);
  }
}

}  // namespace pgaccs

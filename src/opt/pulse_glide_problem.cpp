#include "pgaccs/opt/pulse_glide_problem.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "pgaccs/io/errors.h"
#include "pgaccs/sim/batch_simulator.h"

namespace pgaccs {

void validate(const PulseGlideProblem& p) {
  const Scenario& s = p.trip;
  if (s.controller.cruise != CruiseMode::PulseAndGlide) {
    throw InputError(fmt::format("{}: a PnG trip needs controller.cruise = \"png\"", s.name));
  }
  if (!std::isfinite(s.stop.distance_m)) {
    throw InputError(fmt::format("{}: a PnG trip needs simulation.stop_distance_m (trips compare over a distance)", s.name));
  }
  if (s.cycle || !s.traffic.empty()) {
    throw InputError(fmt::format("{}: a PnG trip is on a free road: no drive_cycle, no traffic", s.name));
  }
  if (p.box.dim() != 2) throw InputError("PnG search box: needs two dimensions, [a_x1, a_x2]");
  if (p.box.lower[0] < 0.0 || p.box.upper[1] > 0.0) {
    throw InputError(fmt::format("PnG search box: pulse_accel_mps2 must be >= 0 (lower {}) and glide_accel_mps2 <= 0 "
                                 "(upper {})", p.box.lower[0], p.box.upper[1]));
  }
}

Scenario with_pulse_glide(const Scenario& trip, double pulse_accel_mps2, double glide_accel_mps2) {
  Scenario s = trip;
  s.controller.cruise = CruiseMode::PulseAndGlide;
  s.controller.pulse_glide.pulse_accel_mps2 = pulse_accel_mps2;
  s.controller.pulse_glide.glide_accel_mps2 = glide_accel_mps2;
  return s;
}

Scenario constant_speed_twin(const Scenario& trip) {
  Scenario s = trip;
  s.controller.cruise = CruiseMode::ConstantSpeed;
  s.name = trip.name + " (CC)";
  return s;
}

namespace {

// SOC and position each time the glide reaches the bottom (a new pulse begins), watched step by
// step.
struct PulseBottoms {
  int bottoms = 0;
  double soc_first = 0.0, x_first = 0.0, soc_last = 0.0, x_last = 0.0;
  int pulses = 0;
  explicit PulseBottoms(const Simulator& sim) : pulses(sim.pulse_glide_state().pulses_started) {}
  void observe(const Simulator& sim) {
    const int now = sim.pulse_glide_state().pulses_started;
    if (now > pulses && now >= 2) {
      (bottoms++ == 0 ? soc_first : soc_last) = sim.battery_state().soc;
      (bottoms == 1 ? x_first : x_last) = sim.body_state().x_m;
    }
    pulses = now;
  }
};

// The trip's fitness from its end state and its bottoms.
PulseGlideOutcome outcome_of(const PulseGlideProblem& p, const Simulator& sim, const PulseBottoms& b) {
  PulseGlideOutcome out;
  out.summary = sim.summary();
  out.trip_soc_cost = out.summary.soc_cost();

  const ControllerParams& c = p.trip.controller;
  const double top = c.set_speed_mps + c.pulse_glide.band_mps, bottom = c.set_speed_mps - c.pulse_glide.band_mps;
  const double start = std::clamp(p.trip.initial_speed_mps, bottom, top);
  const double band2 = top - bottom;
  const PulseGlideState& x = sim.pulse_glide_state();
  // Reference travel (in speed) that the objective needs: to the first bottom, plus one whole
  // cycle for the cycle average.
  const bool averaged = p.objective == PulseGlideObjective::CycleAverageSocCost;
  const double needed = (top - start) + band2 + (averaged ? 2.0 * band2 : 0.0);
  double done = 0.0;
  if (x.pulses_started <= 1) {
    done = x.phase == PulseGlidePhase::Pulse ? x.v_ref_mps - start : (top - start) + (top - x.v_ref_mps);
  } else {
    const double in_cycle = x.phase == PulseGlidePhase::Pulse ? x.v_ref_mps - bottom : band2 + (top - x.v_ref_mps);
    done = (top - start) + band2 + 2.0 * band2 * (x.pulses_started - 2) + in_cycle;
  }
  out.feasible = done >= needed - 1e-12 && (averaged ? b.bottoms >= 2 : x.pulses_started >= 2);
  if (!out.feasible) {
    out.cycle_share = std::clamp(done / needed, 0.0, 1.0);
    out.fitness = p.infeasible_penalty + (1.0 - out.cycle_share);
    return out;
  }
  out.cycle_share = 1.0;
  out.fitness = averaged ? (b.soc_first - b.soc_last) / (b.x_last - b.x_first) * p.trip.stop.distance_m : out.trip_soc_cost;
  return out;
}

}  // namespace

PulseGlideOutcome evaluate_pulse_glide(const PulseGlideProblem& p, double pulse_accel_mps2, double glide_accel_mps2,
                                       RunResult* trace) {
  Simulator sim(with_pulse_glide(p.trip, pulse_accel_mps2, glide_accel_mps2));
  if (trace) {
    trace->trace.clear();
    trace->trace.reserve(static_cast<std::size_t>(sim.expected_steps()));
  }
  PulseBottoms bottoms(sim);
  while (!sim.done()) {
    if (trace) {
      trace->trace.push_back(sim.step());
    } else {
      sim.advance();  // the fitness reads the state, not the row
    }
    bottoms.observe(sim);
  }
  PulseGlideOutcome out = outcome_of(p, sim, bottoms);
  if (trace) trace->summary = out.summary;
  return out;
}

std::vector<PulseGlideOutcome> evaluate_pulse_glide_batch(const PulseGlideProblem& p, const Point* xs, std::size_t n) {
  std::vector<Scenario> trips;
  trips.reserve(n);
  for (std::size_t k = 0; k < n; ++k) trips.push_back(with_pulse_glide(p.trip, xs[k][0], xs[k][1]));
  BatchSimulator batch(std::move(trips));
  std::vector<PulseBottoms> bottoms;
  bottoms.reserve(n);
  for (std::size_t k = 0; k < n; ++k) bottoms.emplace_back(batch.car(k));
  // A new pulse begins only on a step the car's own Simulator makes (a phase change).
  batch.after_scalar_step = [&bottoms](std::size_t car, const Simulator& sim) { bottoms[car].observe(sim); };
  batch.run();
  std::vector<PulseGlideOutcome> out;
  out.reserve(n);
  for (std::size_t k = 0; k < n; ++k) out.push_back(outcome_of(p, batch.car(k), bottoms[k]));
  return out;
}

namespace {

// A point is a scenario's two accelerations: what the scenario file allows them, and no other
// length (the optimisers' boxes lie inside; a caller from Python may give anything).
void check_pulse_glide_point(const Point& x) {
  if (x.size() != 2) {
    throw InputError(fmt::format("PnG fitness: a point is [a_x1, a_x2] (2 values), not {} values", x.size()));
  }
  if (!(x[0] >= 0.0 && x[0] <= kPulseAccelMax_mps2)) {
    throw InputError(fmt::format("PnG fitness: a_x1 = {} must be in [0, {}] (controller.pulse_glide.pulse_accel_mps2)", x[0],
                                 kPulseAccelMax_mps2));
  }
  if (!(x[1] >= kGlideAccelMin_mps2 && x[1] <= 0.0)) {
    throw InputError(fmt::format("PnG fitness: a_x2 = {} must be in [{}, 0] (controller.pulse_glide.glide_accel_mps2)", x[1],
                                 kGlideAccelMin_mps2));
  }
}

}  // namespace

Fitness pulse_glide_fitness(const PulseGlideProblem& p) {
  validate(p);
  auto one = [p](const Point& x) {
    check_pulse_glide_point(x);
    return evaluate_pulse_glide(p, x[0], x[1]).fitness;
  };
  auto many = [p](const Point* xs, std::size_t n, double* out) {
    for (std::size_t k = 0; k < n; ++k) check_pulse_glide_point(xs[k]);
    const std::vector<PulseGlideOutcome> r = evaluate_pulse_glide_batch(p, xs, n);
    for (std::size_t k = 0; k < n; ++k) out[k] = r[k].fitness;
  };
  return Fitness(one, many);
}

TripFigures run_trip(const Scenario& s, double pulse_accel_mps2, double glide_accel_mps2, RunResult* trace,
                     int trace_every) {
  TripFigures t;
  t.pulse_accel_mps2 = pulse_accel_mps2;
  t.glide_accel_mps2 = glide_accel_mps2;
  RunResult local;
  RunResult& r = trace ? *trace : local;
  RunOptions with_trace;
  with_trace.trace_every = trace_every;
  r = simulate(s, trace ? with_trace : RunOptions::summary_only());
  t.summary = r.summary;
  t.end_kinetic_J = r.summary.energy.kinetic_end_J;
  if (s.controller.cruise != CruiseMode::PulseAndGlide) {
    t.glide_execution = "-";
  } else {
    const Summary& m = r.summary;
    const double total = m.glide_drive_s + m.glide_slide_s + m.glide_brake_s;
    auto share = [total](double v) { return total > 0.0 ? v / total : 0.0; };
    if (share(m.glide_slide_s) >= 0.9) t.glide_execution = "slide";
    else if (share(m.glide_drive_s) >= 0.9) t.glide_execution = "drive";
    else if (share(m.glide_brake_s) >= 0.9) t.glide_execution = "brake (regen)";
    else t.glide_execution = fmt::format("mixed: {:.0f} % slide, {:.0f} % drive, {:.0f} % brake", 100 * share(m.glide_slide_s),
                                         100 * share(m.glide_drive_s), 100 * share(m.glide_brake_s));
  }
  return t;
}

PulseGlideComparison compare_with_cc(const Scenario& trip, double pulse_accel_mps2, double glide_accel_mps2,
                                     RunResult* png_trace, RunResult* cc_trace, int trace_every, int threads) {
  PulseGlideComparison c;
  // The two trips at once where the caller gives the threads (each lands in its own slot).
  parallel_for(2, threads, [&](std::size_t k) {
    if (k == 0) {
      c.png = run_trip(with_pulse_glide(trip, pulse_accel_mps2, glide_accel_mps2), pulse_accel_mps2, glide_accel_mps2,
                       png_trace, trace_every);
    } else {
      c.cc = run_trip(constant_speed_twin(trip), 0.0, 0.0, cc_trace, trace_every);
    }
  });
  const double soc_png = c.png.summary.soc_cost(), soc_cc = c.cc.summary.soc_cost();
  const double e_png = c.png.summary.energy.battery_net_J(), e_cc = c.cc.summary.energy.battery_net_J();
  c.soc_saving_percent = 100.0 * (soc_cc - soc_png) / soc_cc;
  c.energy_saving_percent = 100.0 * (e_cc - e_png) / e_cc;
  c.end_kinetic_difference_J = c.png.end_kinetic_J - c.cc.end_kinetic_J;
  c.corrected_energy_saving_percent = 100.0 * (e_cc - (e_png - c.end_kinetic_difference_J)) / e_cc;
  return c;
}

}  // namespace pgaccs

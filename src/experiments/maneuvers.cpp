#include "pgaccs/experiments/maneuvers.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <vector>

#include "pgaccs/experiments/braking_search.h"
#include "pgaccs/io/output.h"
#include "pgaccs/opt/search_space.h"
#include "pgaccs/plant/brake.h"
#include "pgaccs/units.h"

namespace pgaccs {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

VariantOutcome outcome_of(const Summary& s, double end_speed_mps, double end_gap_m) {
  VariantOutcome o;
  o.contact = s.collision;
  o.impact_speed_mps = s.impact_speed_mps;
  o.min_gap_m = std::isfinite(s.min_gap_m) ? s.min_gap_m : kNaN;
  o.min_ttc_s = s.min_ttc_s;
  o.warned = !std::isnan(s.first_warning_time_s);
  o.warning_lead_time_s = s.warning_lead_time_s;
  o.rest_gap_m = end_speed_mps < 1e-6 && !s.collision ? end_gap_m : kNaN;
  o.peak_decel_mps2 = s.peak_decel_mps2;
  return o;
}

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json variant_json(const VariantOutcome& v) {
  return {{"contact", v.contact},
          {"impact_speed_kmh", mps_to_kmh(v.impact_speed_mps)},
          {"min_gap_m", number_or_null(v.min_gap_m)},
          {"min_time_to_collision_s", number_or_null(v.min_ttc_s)},
          {"warned", v.warned},
          {"warning_lead_time_s", number_or_null(v.warning_lead_time_s)},
          {"rest_gap_m", number_or_null(v.rest_gap_m)},
          {"peak_decel_mps2", v.peak_decel_mps2}};
}

std::string num(double v, const char* fmt_spec = "{:.2f}") {
  return std::isfinite(v) ? fmt::format(fmt::runtime(fmt_spec), v) : std::string();
}

// Pass or fail against the file's expectations, with the reason.
void judge(ManeuverResult& r) {
  const ManeuverExpectation& x = r.file.expect;
  std::vector<std::string> misses;
  const std::string kin = r.threat.inside() ? "inside" : "beyond";
  if (kin != x.authority) misses.push_back(fmt::format("kinematics say {} the authority, the file says {}", kin, x.authority));
  if (r.acc.contact != x.contact) {
    misses.push_back(r.acc.contact ? fmt::format("the bare ACC hits at {:.1f} km/h", mps_to_kmh(r.acc.impact_speed_mps))
                                   : "the bare ACC avoids the contact the file expects");
  }
  if (x.stop_gap_m) {
    const auto& g = *x.stop_gap_m;
    if (!(r.acc.rest_gap_m >= g[0] && r.acc.rest_gap_m <= g[1])) {
      misses.push_back(fmt::format("comes to rest at {} m, outside [{}, {}]", num(r.acc.rest_gap_m), g[0], g[1]));
    }
  }
  if (x.warning && *x.warning != r.warning.warned) {
    misses.push_back(*x.warning ? "no take-over request" : "an unneeded take-over request");
  }
  if (x.authority == "beyond") {
    if (!r.warning.warned) misses.push_back("beyond authority without a warning");
    const bool better = !r.all.contact || r.all.impact_speed_mps < r.acc.impact_speed_mps - 1e-9;
    if (r.acc.contact && !better) misses.push_back("the driver and AEB do not lower the impact speed");
  }
  r.pass = misses.empty();
  r.verdict = r.pass ? "pass" : fmt::format("{}", fmt::join(misses, "; "));
}

// The ACC's deceleration limit at this speed: ISO 15622's authority, or the speed PI's limit.
double acc_decel_limit_mps2(const ControllerParams& ctl, double v_mps) noexcept {
  return ctl.acc_authority.iso15622 ? -acc_limits_at(ctl.acc_authority, v_mps).accel_min_mps2 : -ctl.pi.decel_max_mps2;
}

// The threats a bare-ACC run meets, and the worst of them (KinematicThreat): each vehicle is
// considered when it becomes the one the sensor sees, or brakes harder than when last considered.
// The system has no authority while it is not engaged (before `engage_time_s`, or without a set
// speed): a threat met then is considered when the system is handed the car, as the car and the
// vehicle ahead (seen or hidden) are then, and a contact before that is beyond any authority of
// the system.
class ThreatWatch {
 public:
  explicit ThreatWatch(const Scenario& s)
      : s_(s), was_nearest_(s.traffic.size(), false), accel_at_threat_(s.traffic.size(), 0.0) {}

  /// Before each step of the bare ACC's run.
  void observe(const Simulator& sim) {
    const ControllerParams& ctl = s_.controller;
    const double t = sim.time_s();
    const bool engaged = sim.system_engaged();
    if (!sim.collided()) engaged_before_contact_ = engaged;
    // Handed the car, the system is handed the vehicle ahead as it is, seen or hidden.
    const int handed = engaged && !was_engaged_ ? nearest_ahead(sim.traffic_states(), sim.body_state().x_m) : -1;
    was_engaged_ = engaged;
    const RadarTarget seen_now = detect_lead(ctl.radar, t, sim.body_state().x_m, sim.body_state().v_mps, s_.traffic,
                                             sim.traffic_states());
    for (std::size_t i = 0; i < s_.traffic.size(); ++i) {
      const OtherVehicleState& o = sim.traffic_states()[i];
      const bool nearest = engaged && seen_now.detected && seen_now.index == static_cast<int>(i);
      const double a = o.in_lane ? o.accel_mps2 : 0.0;
      // A new threat from here: the vehicle becomes the one the sensor sees (first seen, revealed
      // by a cut-out or by the car in front of it leaving), or the one seen brakes harder than
      // when it was last considered.
      if ((nearest && (!was_nearest_[i] || a < std::min(accel_at_threat_[i], 0.0) - 0.3)) || handed == static_cast<int>(i)) {
        accel_at_threat_[i] = a;
        consider(sim, i, t);
      }
      if (!nearest || a > accel_at_threat_[i]) accel_at_threat_[i] = std::min(a, 0.0);
      was_nearest_[i] = nearest;
    }
  }
  /// After the run: a contact the system was not engaged for is beyond its authority, whatever
  /// the threats it was handed.
  void finish(const Simulator& sim) {
    if (!sim.collided() || engaged_before_contact_) return;
    const VehicleBodyState& ego = sim.body_state();
    const double authority = acc_decel_limit_mps2(sim.scenario().controller, ego.v_mps);
    // The vehicle hit: the one in the lane nearest the ego, which stopped at its bumper.
    std::string hit;
    double nearest = kInf;
    for (std::size_t i = 0; i < s_.traffic.size(); ++i) {
      const OtherVehicleState& o = sim.traffic_states()[i];
      if (o.in_lane && std::abs(o.x_m - ego.x_m) < nearest) {
        nearest = std::abs(o.x_m - ego.x_m);
        hit = s_.traffic[i].name;
      }
    }
    worst_ = {true, hit, sim.summary().collision_time_s, ego.v_mps, 0.0, kInf, authority, false};
  }
  [[nodiscard]] const KinematicThreat& worst() const noexcept { return worst_; }

 private:
  void consider(const Simulator& sim, std::size_t i, double t) {
    const Scenario& s = s_;
    const ControllerParams& ctl = sim.scenario().controller;  // the ACC as fitted to its car (fit_to_brakes)
    const VehicleBodyState& ego = sim.body_state();
    const OtherVehicleState& o = sim.traffic_states()[i];
    const AuthorityLimits lim = acc_limits_at(ctl.acc_authority, ego.v_mps);
    const double jerk = ctl.acc_authority.iso15622 ? lim.jerk_max_mps3 : 1e3;
    // What the tyres can give on this road bounds any authority: mu g on the flat, less on the
    // steepest downhill ahead (the rolling and air resistance that add to it are not counted).
    // And so do the car's own brakes: at least what the friction brakes give alone on that downhill
    // (regen and the rolling and air resistance add to it); a car whose brakes cannot reach the
    // ACC's authority is not given it.
    const double least_grade = s.road.least_grade_from(ego.x_m);
    const double car = std::min(grip_decel_mps2(s.road.tyre, s.vehicle.body.gravity_mps2, least_grade),
                                friction_brake_decel_mps2(s.vehicle.brakes, s.vehicle.body, least_grade));
    const double authority = std::min(car, acc_decel_limit_mps2(ctl, ego.v_mps));
    // A controller acts on what its sensor has told it: from the first control step after the event
    // (one step), plus the measurement's age. Until then it does what it did (avoids_contact).
    const double delay = ctl.radar.latency_s + s.dt_s;
    const double accel = sim.accel_mps2();
    // The lead's path on the search's grid: up to 60,000 points, its room kept by each thread from
    // one scenario to the next (a population runs thousands).
    thread_local std::vector<LeadPath::Point> room;
    LeadPath path(s.traffic[i], t, o.x_m, room);
    const double need = least_avoiding_decel_mps2(jerk, ego.x_m, ego.v_mps, accel, path, delay);
    // Inside when the ACC's whole authority (which grows as the speed falls, never beyond the
    // grip) applied from the threat's start plus the sensor's latency avoids contact.
    const bool inside = avoids_contact(kInf, jerk, ego.x_m, ego.v_mps, accel, path,
                                       [&](double v) { return std::min(car, acc_decel_limit_mps2(ctl, v)); }, delay);
    // The worst threat: beyond before inside, then the one furthest beyond (or least inside).
    const double margin = need - authority;
    const bool worse = !worst_.any || (worst_.inside_authority && !inside) ||
                       (worst_.inside_authority == inside && margin > worst_.needed_decel_mps2 - worst_.authority_decel_mps2);
    if (worse) worst_ = {true, s.traffic[i].name, t, ego.v_mps, o.x_m - ego.x_m, need, authority, inside};
  }

  const Scenario& s_;
  std::vector<bool> was_nearest_;
  std::vector<double> accel_at_threat_;  // the vehicle's acceleration when last considered
  bool was_engaged_ = true;  // at the start the car is not handed over: a run starts engaged or not
  bool engaged_before_contact_ = true;   // the system's state before the step of any contact
  KinematicThreat worst_;
};

// One run with the given layers; `threat`, if given (the bare ACC only), watches it.
VariantOutcome run_with(const Scenario& s, bool warning, bool driver, bool aeb, CarJerk* jerk, ThreatWatch* threat) {
  Simulator sim(with_safety_layers(s, warning, driver, aeb));
  CarJerk j;
  TraceRow prev;
  bool first = true;
  const ControllerParams& ctl = s.controller;
  while (!sim.done()) {
    if (threat) threat->observe(sim);
    const TraceRow& r = sim.step();
    if (sim.collided()) continue;  // a contact ends the comfort question (not the run)
    j.max_mps3 = std::max(j.max_mps3, std::abs(r.jerk_mps3));
    if (!first && ctl.acc_authority.iso15622 && !s.traffic.empty()) {
      const bool standstill = r.v_mps == 0.0 || prev.v_mps == 0.0 || r.action == Action::Hold || prev.action == Action::Hold;
      const bool band = (r.action == Action::Slide) != (prev.action == Action::Slide);
      const bool drive_cut = prev.accel_cmd_mps2 > 0.0 && r.accel_cmd_mps2 < prev.accel_cmd_mps2;
      // The motor at its torque, power or speed limit: the car does what the plant can.
      const bool plant_limited = r.torque_limited || prev.torque_limited;
      // Pulse-and-glide switches between pulse and glide at once: that is the law (the paper's).
      const bool png_switch = r.png_phase != prev.png_phase;
      // Into or out of the slide band the car's acceleration jumps by a_0 and by eq. 19's use of M
      // where the car coasts with M_e.
      const double a_slide = r.action == Action::Slide ? r.accel_mps2 : prev.accel_mps2;
      const double mass_ratio = s.vehicle.body.equivalent_mass_kg() / s.vehicle.body.mass_kg;
      const double band_jump = ctl.drive_brake.buffer_mps2 + std::abs(a_slide) * std::abs(mass_ratio - 1.0);
      const double bound = acc_limits_at(ctl.acc_authority, prev.v_mps).jerk_max_mps3 + (band ? band_jump / s.dt_s : 0.0);
      if (!standstill && !drive_cut && !plant_limited && !png_switch) j.excess_mps3 = std::max(j.excess_mps3, std::abs(r.jerk_mps3) - bound);
    }
    prev = r;
    first = false;
  }
  if (jerk) *jerk = j;
  if (threat) threat->finish(sim);
  const int lead = nearest_ahead(sim.traffic_states(), sim.body_state().x_m);
  const double gap = lead >= 0 ? sim.traffic_states()[static_cast<std::size_t>(lead)].x_m - sim.body_state().x_m : kNaN;
  return outcome_of(sim.summary(), sim.body_state().v_mps, gap);
}

}  // namespace

VariantOutcome run_variant(const Scenario& s, bool warning, bool driver, bool aeb, CarJerk* jerk) {
  return run_with(s, warning, driver, aeb, jerk, nullptr);
}

VariantOutcome run_bare_classified(const Scenario& s, KinematicThreat& threat, CarJerk* jerk) {
  ThreatWatch watch(s);
  const VariantOutcome out = run_with(s, false, false, false, jerk, &watch);
  threat = watch.worst();
  return out;
}

Scenario with_safety_layers(const Scenario& s, bool warning, bool driver, bool aeb) {
  Scenario out = s;
  out.controller.supervisor.warning_enabled = warning;
  out.controller.supervisor.driver.enabled = driver;
  out.controller.supervisor.aeb.enabled = aeb;
  return out;
}

KinematicThreat classify_threat(const Scenario& s) {
  ThreatWatch watch(s);
  Simulator sim(with_safety_layers(s, false, false, false));
  while (!sim.done()) {
    watch.observe(sim);
    (void)sim.step();
  }
  watch.finish(sim);
  return watch.worst();
}

std::vector<std::string> maneuver_files(const std::string& dir) {
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.is_regular_file() && e.path().extension() == ".toml") files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::vector<ManeuverResult> run_maneuvers(const std::vector<std::string>& files,
                                          const std::function<void(const std::string&)>& progress) {
  std::vector<ManeuverResult> results(files.size());
  for (std::size_t i = 0; i < files.size(); ++i) {
    results[i].file = load_maneuver_file(files[i]);  // bad input fails before any run
    results[i].name = results[i].file.scenario.name;
  }
  parallel_for(results.size(), 0, [&](std::size_t i) {
    ManeuverResult& r = results[i];
    const Scenario& s = r.file.scenario;
    r.acc = run_bare_classified(s, r.threat);
    r.warning = run_variant(s, true, false, false);
    r.driver = run_variant(s, true, true, false);
    r.aeb = run_variant(s, false, false, true);
    r.all = run_variant(s, true, true, true);
    judge(r);
  });
  if (progress) progress(fmt::format("{} maneuvers", results.size()));
  return results;
}

std::string maneuvers_csv(const std::vector<ManeuverResult>& results) {
  std::string out =
      "maneuver,source,authority,needed_decel_mps2,authority_decel_mps2,threat_start_s,pass,contact,min_gap_m,"
      "min_ttc_s,impact_speed_kmh,rest_gap_m,warning_lead_time_s,impact_driver_kmh,impact_aeb_kmh,impact_all_kmh,"
      "verdict\n";
  for (const ManeuverResult& r : results) {
    const std::string need = std::isfinite(r.threat.needed_decel_mps2) ? num(r.threat.needed_decel_mps2, "{:.3f}") : "inf";
    // (Names, sources and verdicts are free text: a comma or quote in them stays inside its cell.)
    out += fmt::format("{},{},{},{},{},{},{},{:d},{},{},{},{},{},{},{},{},{}\n", csv_cell(r.name), csv_cell(r.file.expect.source),
                       r.threat.inside() ? "inside" : "beyond", r.threat.any ? need : "0",
                       num(r.threat.authority_decel_mps2, "{:.3f}"), num(r.threat.start_time_s), r.pass ? "pass" : "fail",
                       r.acc.contact, num(r.acc.min_gap_m, "{:.3f}"), num(r.acc.min_ttc_s, "{:.3f}"),
                       num(mps_to_kmh(r.acc.impact_speed_mps)), num(r.acc.rest_gap_m, "{:.3f}"),
                       num(r.warning.warning_lead_time_s, "{:.3f}"), num(mps_to_kmh(r.driver.impact_speed_mps)),
                       num(mps_to_kmh(r.aeb.impact_speed_mps)), num(mps_to_kmh(r.all.impact_speed_mps)), csv_cell(r.verdict));
  }
  return out;
}

nlohmann::json maneuvers_json(const std::vector<ManeuverResult>& results) {
  nlohmann::json list = nlohmann::json::array();
  int passed = 0;
  for (const ManeuverResult& r : results) {
    passed += r.pass;
    list.push_back({{"maneuver", r.name},
                    {"file", std::filesystem::path(r.file.path).filename().string()},
                    {"description", r.file.description},
                    {"source", r.file.expect.source},
                    {"expected_authority", r.file.expect.authority},
                    {"authority", r.threat.inside() ? "inside" : "beyond"},
                    {"threat", {{"vehicle", r.threat.vehicle},
                                {"start_time_s", r.threat.start_time_s},
                                {"ego_speed_kmh", mps_to_kmh(r.threat.ego_speed_mps)},
                                {"gap_m", r.threat.gap_m},
                                {"needed_decel_mps2", number_or_null(r.threat.needed_decel_mps2)},
                                {"authority_decel_mps2", r.threat.authority_decel_mps2}}},
                    {"acc", variant_json(r.acc)},
                    {"warning", variant_json(r.warning)},
                    {"driver", variant_json(r.driver)},
                    {"aeb", variant_json(r.aeb)},
                    {"all_layers", variant_json(r.all)},
                    {"pass", r.pass},
                    {"verdict", r.verdict}});
  }
  return {{"maneuvers", list}, {"passed", passed}, {"total", results.size()}};
}

}  // namespace pgaccs

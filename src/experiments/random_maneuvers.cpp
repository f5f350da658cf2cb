#include "pgaccs/experiments/random_maneuvers.h"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>

#include "pgaccs/io/errors.h"
#include "pgaccs/io/output.h"
#include "pgaccs/io/paths.h"
#include "pgaccs/io/scenario_file.h"
#include "pgaccs/opt/search_space.h"
#include "pgaccs/units.h"

namespace pgaccs {
namespace {

// The cars a random scenario may use: the paper's and the library's (docs/vehicle-library.md).
const std::vector<std::string> kPresets{"dclass_sedan",          "nissan_leaf_40kwh_2022", "tesla_model3_rwd_2022",
                                        "chevrolet_bolt_euv_2022", "vw_id4_pro_rwd_2022",    "bmw_i4_edrive40_2022",
                                        "ford_mach_e_rwd_2022",    "mini_cooper_se_2022"};

constexpr double kDt_s = 0.02;     // a controller sampled at 50 Hz, as production ACCs are
constexpr double kStop_s = 45.0;
constexpr double kMaxLeadKmh = 140.0;

// splitmix64: one independent stream per (seed, index), whatever the thread that draws it.
std::uint64_t mix(std::uint64_t seed, std::uint64_t index) {
  std::uint64_t z = seed * 0x9E3779B97F4A7C15ULL + index + 0x632BE59BD9B4E019ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// A speed profile as [[t_s, v_kmh], ...], built segment by segment.
struct Profile {
  std::vector<std::pair<double, double>> points;  // (t_s, v_mps)
  void at(double t, double v) { points.emplace_back(t, std::max(0.0, v)); }
  double last_t() const { return points.back().first; }
  double last_v() const { return points.back().second; }
  // From the last point, change speed to v at |a| (then hold).
  // Points at least 0.01 s apart, so that they stay strictly rising as the file writes them (1 ms).
  void ramp_to(double v, double a) {
    const double dv = v - last_v();
    if (std::abs(dv) < 1e-9) return;
    at(last_t() + std::max(std::abs(dv) / a, 0.01), v);
  }
  void hold(double s) { at(last_t() + std::max(s, 0.01), last_v()); }
  std::string toml() const {
    std::string out = "[";
    for (std::size_t i = 0; i < points.size(); ++i) {
      out += fmt::format("{}[{:.3f}, {:.3f}]", i ? ", " : "", points[i].first, mps_to_kmh(points[i].second));
    }
    return out + "]";
  }
};

std::string traffic(const std::string& name, double gap_m, const Profile& p, const std::string& extra = {}) {
  return fmt::format("\n[[traffic]]\nname = \"{}\"\ngap_m = {:.3f}\nspeed_profile_kmh = {}\n{}", name, gap_m, p.toml(),
                     extra);
}

// The parts every class shares: the car, the start, the set speed, the following distance.
struct Base {
  std::string preset;
  double v0 = 0.0;  // ego speed, m/s
  double set = 0.0;
  double d_des(double v_lead) const { return 2.0 + 1.5 * v_lead; }  // the ACC's defaults (docs/scenario-format.md)
};

Base draw_base(Random& r, double v_lo, double v_hi) {
  Base b;
  b.preset = kPresets[r.index(kPresets.size())];
  b.v0 = r.uniform(v_lo, v_hi);
  b.set = b.v0 * r.uniform(1.0, 1.15);
  return b;
}

// A lead that brakes hard from a gap of up to 150 m (the class the issue found most failures in).
std::string hard_brake(Random& r, const Base& b, double* brake_time_s = nullptr) {
  Profile lead;
  const double v = std::min(b.v0 * r.uniform(0.8, 1.05), kmh_to_mps(kMaxLeadKmh));
  lead.at(0.0, v);
  const double t_brake = r.uniform(1.0, 6.0);
  lead.at(t_brake, v);
  const double v_end = r.uniform() < 0.6 ? 0.0 : v * r.uniform(0.0, 0.7);
  lead.ramp_to(v_end, r.uniform(3.0, 9.0));
  if (brake_time_s) *brake_time_s = t_brake;
  const double gap = r.uniform(0.8 * b.d_des(v), 150.0);
  return traffic("lead", gap, lead);
}

struct Drawn {
  Base base;
  std::string text;  // the traffic, road and radar tables
};

Drawn body(const std::string& cls, Random& r) {
  if (cls == "gentle") {
    const Base b = draw_base(r, 8.0, 36.0);
    Profile lead;
    double v = std::min(b.v0 * r.uniform(0.6, 1.05), kmh_to_mps(kMaxLeadKmh));
    lead.at(0.0, v);
    while (lead.last_t() < kStop_s) {
      lead.hold(r.uniform(2.0, 8.0));
      v = std::clamp(v + r.uniform(-6.0, 6.0), 0.0, kmh_to_mps(kMaxLeadKmh));
      lead.ramp_to(v, r.uniform(0.3, 1.5));
    }
    return {b, traffic("lead", r.uniform(b.d_des(v), 150.0), lead)};
  }
  if (cls == "hard_brake" || cls == "grade" || cls == "low_mu" || cls == "latency_noise") {
    const Base b = draw_base(r, 8.0, 36.0);
    std::string extra = hard_brake(r, b);
    if (cls == "grade") {
      const double g = r.uniform(-0.08, 0.08);
      extra += fmt::format("\n[road]\ngrade_profile = [[0.0, {:.4f}], [100000.0, {:.4f}]]\n", g, g);
    } else if (cls == "low_mu") {
      extra += fmt::format("\n[road]\nfriction_coefficient = {:.3f}\n", r.uniform(0.3, 0.9));
    } else if (cls == "latency_noise") {
      extra += fmt::format("\n[controller.radar]\nlatency_s = {:.3f}\nrange_noise_m = {:.3f}\nrange_rate_noise_mps = {:.3f}\n"
                           "accel_filter_time_s = 0.5\nseed = {}\n",
                           r.uniform(0.0, 0.3), r.uniform(0.0, 0.5), r.uniform(0.0, 0.3), r.index(1000000) + 1);
    }
    return {b, extra};
  }
  if (cls == "dropout") {
    const Base b = draw_base(r, 8.0, 36.0);
    double t_brake = 0.0;
    std::string lead = hard_brake(r, b, &t_brake);
    const double from = t_brake + r.uniform(0.0, 1.5), to = from + r.uniform(0.5, 2.0);
    lead += fmt::format("visible_s = [[0.0, {:.3f}], [{:.3f}, 1000000.0]]\n", from, to);
    return {b, lead};
  }
  if (cls == "cut_in") {
    const Base b = draw_base(r, 10.0, 36.0);
    Profile far, in;
    far.at(0.0, b.v0);
    const double t_in = r.uniform(2.0, 8.0), v_in = b.v0 * r.uniform(0.5, 1.0);
    in.at(0.0, v_in);
    if (r.uniform() < 0.5) {  // and then brakes
      in.at(t_in + r.uniform(0.5, 3.0), v_in);
      in.ramp_to(v_in * r.uniform(0.0, 0.7), r.uniform(1.0, 5.0));
    }
    return {b, traffic("far", 150.0, far) + traffic("cutter", r.uniform(5.0, 60.0), in) +
                   fmt::format("entry_time_s = {:.3f}\n", t_in)};
  }
  if (cls == "cut_out") {
    const Base b = draw_base(r, 10.0, 36.0);
    Profile lead, hidden;
    lead.at(0.0, b.v0);
    const double gap = r.uniform(b.d_des(b.v0), 60.0), t_out = r.uniform(2.0, 8.0);
    const double v_hidden = r.uniform() < 0.4 ? 0.0 : b.v0 * r.uniform(0.0, 0.7);
    hidden.at(0.0, v_hidden);
    // Where the hidden car is when the lead leaves: far enough that the lead did not pass through it.
    const double ahead_at_out = gap + r.uniform(20.0, 120.0);
    const double gap_hidden = ahead_at_out + (b.v0 - v_hidden) * t_out;
    return {b, traffic("lead", gap, lead) + fmt::format("exit_time_s = {:.3f}\n", t_out) +
                   traffic("hidden", gap_hidden, hidden)};
  }
  if (cls == "stop_and_go") {
    const Base b = draw_base(r, 3.0, 15.0);
    Profile lead;
    lead.at(0.0, b.v0);
    while (lead.last_t() < 2.0 * kStop_s) {
      lead.hold(r.uniform(2.0, 8.0));
      lead.ramp_to(0.0, r.uniform(1.0, 3.0));
      lead.hold(r.uniform(1.0, 6.0));
      lead.ramp_to(r.uniform(4.0, 15.0), r.uniform(1.0, 2.5));
    }
    return {b, traffic("lead", r.uniform(b.d_des(b.v0), 40.0), lead)};
  }
  throw InputError(fmt::format("unknown random maneuver class '{}' (classes: {})", cls,
                               fmt::join(random_maneuver_classes(), ", ")));
}

std::string num(double v, const char* spec = "{:.3f}") {
  return std::isfinite(v) ? fmt::format(fmt::runtime(spec), v) : std::string();
}

}  // namespace

const std::vector<std::string>& random_maneuver_classes() {
  static const std::vector<std::string> classes{"gentle",  "hard_brake", "cut_in", "cut_out",      "stop_and_go",
                                                "dropout", "grade",      "low_mu", "latency_noise"};
  return classes;
}

std::string random_maneuver_toml(std::uint64_t seed, std::uint64_t index, const std::vector<std::string>& classes) {
  const std::vector<std::string>& from = classes.empty() ? random_maneuver_classes() : classes;
  const std::string& cls = from[index % from.size()];
  Random r(mix(seed, index));
  const Drawn d = body(cls, r);
  const double stop = cls == "stop_and_go" ? 2.0 * kStop_s : kStop_s;
  // The [expect] block is filled in by the judgement (a placeholder here: the file loads as it is).
  return fmt::format("# pgaccs maneuvers --random: seed {}, scenario {} (class {})\n"
                     "name = \"random_{}_{}_{}\"\n"
                     "description = \"random {} scenario {} of seed {}\"\n\n"
                     "[simulation]\ndt_s = {}\nstop_time_s = {}\n\n"
                     "[vehicle]\npreset = \"{}\"\n\n"
                     "[controller]\nset_speed_kmh = {:.3f}\n\n"
                     "[start]\nspeed_kmh = {:.3f}\n{}",
                     seed, index, cls, cls, seed, index, cls, index, seed, kDt_s, stop, d.base.preset,
                     mps_to_kmh(d.base.set), mps_to_kmh(d.base.v0), d.text);
}

std::vector<RandomManeuverResult> run_random_maneuvers(const RandomManeuverOptions& o) {
  for (const std::string& c : o.classes) {
    const auto& all = random_maneuver_classes();
    if (std::find(all.begin(), all.end(), c) == all.end()) {
      throw InputError(fmt::format("unknown random maneuver class '{}' (classes: {})", c, fmt::join(all, ", ")));
    }
  }
  std::vector<RandomManeuverResult> results(static_cast<std::size_t>(o.count));
  std::atomic<std::uint64_t> done{0};
  std::mutex report;
  parallel_for(results.size(), o.threads, [&](std::size_t i) {
    RandomManeuverResult& r = results[i];
    r.index = i;
    const std::vector<std::string>& from = o.classes.empty() ? random_maneuver_classes() : o.classes;
    r.maneuver_class = from[i % from.size()];
    const std::string text = random_maneuver_toml(o.seed, i, o.classes);
    const std::string name = fmt::format("random_{}_{}.toml", o.seed, i);
    Scenario s;
    try {
      s = load_scenario_text(text, name, data_root()).scenario;
    } catch (const InputError& e) {
      // A generator fault, not a safety result: reported as a failure with its file, never lost.
      r.toml = text;
      r.verdict = fmt::format("the generator made an invalid scenario: {}", e.what());
      ++done;
      return;
    }
    r.acc = run_bare_classified(s, r.threat, &r.car_jerk);
    const bool inside = r.threat.inside();
    std::vector<std::string> misses;
    if (inside && r.acc.contact) {
      misses.push_back(fmt::format("inside the authority, the bare ACC hits at {:.1f} km/h", mps_to_kmh(r.acc.impact_speed_mps)));
    }
    if (!inside) {
      // Beyond the authority: where the bare ACC cannot avoid the contact, a warning must come and
      // the layers must lower the impact (a car that copes needs no alarm).
      r.all = run_variant(s, true, true, true);
      if (r.acc.contact && !r.all.warned) misses.push_back("beyond the authority, a contact without a warning");
      if (r.acc.contact && r.all.contact && !(r.all.impact_speed_mps < r.acc.impact_speed_mps - 1e-9)) {
        misses.push_back("the driver and AEB do not lower the impact speed");
      }
    }
    r.pass = misses.empty();
    r.verdict = r.pass ? "pass" : fmt::format("{}", fmt::join(misses, "; "));
    // The reproducer: a maneuver file whose [expect] is what this judgement expected.
    r.toml = text + fmt::format("\n[expect]\nsource = \"pgaccs maneuvers --random, seed {}, scenario {}\"\n"
                                "authority = \"{}\"\ncontact = {}\n",
                                o.seed, i, inside ? "inside" : "beyond", inside ? false : r.acc.contact);
    const std::uint64_t n = ++done;
    if (o.progress) {
      const std::lock_guard<std::mutex> lock(report);
      o.progress(n, o.count);
    }
  });
  return results;
}

std::string random_maneuvers_csv(const std::vector<RandomManeuverResult>& results) {
  std::string out = "index,class,authority,needed_decel_mps2,authority_decel_mps2,threat_start_s,threat_gap_m,"
                    "threat_ego_speed_kmh,pass,contact,impact_speed_kmh,min_gap_m,max_car_jerk_mps3,car_jerk_excess_mps3,warned_all_layers,"
                    "contact_all_layers,impact_all_layers_kmh,verdict\n";
  for (const RandomManeuverResult& r : results) {
    const bool inside = r.threat.inside();
    out += fmt::format("{},{},{},{},{},{},{},{},{},{:d},{},{},{},{},{},{},{},{}\n", r.index, r.maneuver_class,
                       inside ? "inside" : "beyond",
                       r.threat.any ? (std::isfinite(r.threat.needed_decel_mps2) ? num(r.threat.needed_decel_mps2) : "inf") : "0",
                       num(r.threat.authority_decel_mps2), num(r.threat.start_time_s), num(r.threat.gap_m),
                       num(mps_to_kmh(r.threat.ego_speed_mps)), r.pass ? "pass" : "fail", r.acc.contact,
                       num(mps_to_kmh(r.acc.impact_speed_mps), "{:.2f}"), num(r.acc.min_gap_m), num(r.car_jerk.max_mps3, "{:.1f}"), num(r.car_jerk.excess_mps3, "{:.2f}"),
                       inside ? "" : (r.all.warned ? "1" : "0"), inside ? "" : (r.all.contact ? "1" : "0"),
                       inside ? "" : num(mps_to_kmh(r.all.impact_speed_mps), "{:.2f}"), csv_cell(r.verdict));
  }
  return out;
}

nlohmann::json random_maneuvers_json(const std::vector<RandomManeuverResult>& results) {
  nlohmann::json classes = nlohmann::json::object();
  auto count = [](nlohmann::json& c, const char* key) { c[key] = c.value(key, 0) + 1; };
  for (const std::string& name : random_maneuver_classes()) {
    classes[name] = {{"scenarios", 0}, {"inside", 0}, {"inside_contacts", 0}, {"beyond", 0}, {"beyond_warned", 0},
                     {"beyond_contacts_bare", 0}, {"beyond_contacts_all_layers", 0}, {"failed", 0}};
  }
  double max_jerk = 0.0, max_excess = 0.0;
  for (const RandomManeuverResult& r : results) {
    nlohmann::json& c = classes[r.maneuver_class];
    count(c, "scenarios");
    if (r.threat.inside()) {
      count(c, "inside");
      if (r.acc.contact) count(c, "inside_contacts");
    } else {
      count(c, "beyond");
      if (r.all.warned) count(c, "beyond_warned");
      if (r.acc.contact) count(c, "beyond_contacts_bare");
      if (r.all.contact) count(c, "beyond_contacts_all_layers");
    }
    if (!r.pass) count(c, "failed");
    max_jerk = std::max(max_jerk, r.car_jerk.max_mps3);
    max_excess = std::max(max_excess, r.car_jerk.excess_mps3);
  }
  int failed = 0;
  for (const RandomManeuverResult& r : results) failed += r.pass ? 0 : 1;
  return {{"scenarios", results.size()}, {"failed", failed}, {"classes", classes}, {"max_car_jerk_mps3", max_jerk},
          {"car_jerk_excess_mps3", max_excess}};
}

}  // namespace pgaccs

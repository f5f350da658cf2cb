#include "pgaccs/experiments/sweep.h"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <numeric>
#include <set>
#include <sstream>
#include <utility>

#include "pgaccs/experiments/png_experiment.h"
#include "pgaccs/io/errors.h"
#include "pgaccs/io/optimize_file.h"
#include "pgaccs/io/output.h"
#include "pgaccs/io/scenario_file.h"
#include "pgaccs/io/toml_edit.h"
#include "pgaccs/opt/search_space.h"
#include "pgaccs/sim/batch_simulator.h"
#include "pgaccs/sim/platoon.h"
#include "pgaccs/sim/simulator.h"
#include "pgaccs/units.h"

namespace pgaccs {
namespace {

namespace fs = std::filesystem;

std::vector<nlohmann::json> factorial_values(const SweepAxis& a) {
  if (!a.is_range()) return a.values;
  std::vector<nlohmann::json> v;
  for (int k = 0; k < a.steps; ++k) {
    const double x = a.lo + (a.hi - a.lo) * static_cast<double>(k) / static_cast<double>(a.steps - 1);
    if (a.integer) {
      v.emplace_back(static_cast<long long>(std::llround(x)));
    } else {
      v.emplace_back(x);
    }
  }
  return v;
}

// A value of a range axis at u in [0, 1).
nlohmann::json range_value(const SweepAxis& a, double u) {
  if (a.integer) {
    const auto lo = static_cast<long long>(std::ceil(a.lo)), hi = static_cast<long long>(std::floor(a.hi));
    return std::min(hi, lo + static_cast<long long>(u * static_cast<double>(hi - lo + 1)));
  }
  return a.lo + (a.hi - a.lo) * u;
}

// Figures of a run's summary, flattened ("energy_J.aero"), without the run's identity blocks.
void flatten(const nlohmann::json& j, const std::string& prefix, nlohmann::json& out) {
  for (const auto& [k, v] : j.items()) {
    if (prefix.empty() && (k == "scenario" || k == "provenance")) continue;
    const std::string name = prefix.empty() ? k : prefix + "." + k;
    if (v.is_object()) {
      flatten(v, name, out);
    } else if (!v.is_array()) {
      out[name] = v;
    }
  }
}

std::string csv_cell(const nlohmann::json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) {
    return pgaccs::csv_cell(v.get<std::string>());  // (the text rule; unqualified, this would call itself)
  }
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number_integer()) return fmt::format("{}", v.get<long long>());
  return fmt::format("{}", v.get<double>());  // shortest text that reads back to the same double
}

std::string point_file(const std::string& dir, int index) {
  return (fs::path(dir) / "points" / fmt::format("{:07d}.json", index)).string();
}

nlohmann::json optimization_figures(const OptimizeConfig& c, const PngExperimentResult& r) {
  const PulseGlideComparison& o = r.optimum;
  nlohmann::json f{{"optimum_pulse_accel_mps2", r.igpso.best_point[0]},
                   {"optimum_glide_accel_mps2", r.igpso.best_point[1]},
                   {"optimum_fitness", r.igpso.best_fitness},
                   {"evaluations", r.igpso.evaluations},
                   {"png_soc_cost", o.png.summary.soc_cost()},
                   {"cc_soc_cost", o.cc.summary.soc_cost()},
                   {"soc_saving_percent", o.soc_saving_percent},
                   {"energy_saving_percent", o.energy_saving_percent},
                   {"corrected_energy_saving_percent", o.corrected_energy_saving_percent},
                   {"png_battery_Wh_per_km", o.png.summary.battery_Wh_per_km()},
                   {"cc_battery_Wh_per_km", o.cc.summary.battery_Wh_per_km()},
                   {"glide_execution", o.png.glide_execution}};
  if (c.problem.objective == PulseGlideObjective::CycleAverageSocCost) {
    f["cycle_average_saving_percent"] = 100.0 * (o.cc.summary.soc_cost() - r.igpso.best_fitness) / o.cc.summary.soc_cost();
  }
  return f;
}

}  // namespace

nlohmann::json SweepPoint::overrides(const SweepSpec& s) const {
  nlohmann::json o = nlohmann::json::object();
  for (std::size_t a = 0; a < s.axes.size(); ++a) {
    o[s.axes[a].key] = values[a];
    for (const std::string& k : s.axes[a].also) o[k] = values[a];
  }
  return o;
}

std::vector<SweepPoint> sweep_points(const SweepSpec& s) {
  std::vector<SweepPoint> points;
  const std::size_t n_axes = s.axes.size();
  if (s.design == SweepDesign::Factorial) {
    std::vector<std::vector<nlohmann::json>> values;
    std::size_t total = 1;
    for (const SweepAxis& a : s.axes) {
      values.push_back(factorial_values(a));
      total *= values.back().size();
    }
    for (std::size_t i = 0; i < total; ++i) {
      SweepPoint p;
      p.index = static_cast<int>(i);
      p.values.resize(n_axes);
      std::size_t rest = i;
      for (std::size_t a = n_axes; a-- > 0;) {  // the last axis changes fastest
        p.values[a] = values[a][rest % values[a].size()];
        rest /= values[a].size();
      }
      points.push_back(std::move(p));
    }
    return points;
  }
  Random rng(s.seed);
  const auto n = static_cast<std::size_t>(s.samples);
  // Latin hypercube: on each axis one sample per stratum, strata shuffled per axis.
  std::vector<std::vector<std::size_t>> strata(n_axes);
  if (s.design == SweepDesign::LatinHypercube) {
    for (auto& st : strata) {
      st.resize(n);
      std::iota(st.begin(), st.end(), std::size_t{0});
      for (std::size_t k = n; k > 1; --k) std::swap(st[k - 1], st[rng.index(k)]);  // Fisher-Yates
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    SweepPoint p;
    p.index = static_cast<int>(i);
    for (std::size_t a = 0; a < n_axes; ++a) {
      const SweepAxis& ax = s.axes[a];
      const double u = s.design == SweepDesign::LatinHypercube
                           ? (static_cast<double>(strata[a][i]) + rng.uniform()) / static_cast<double>(n)
                           : rng.uniform();
      if (ax.is_range()) {
        p.values.push_back(range_value(ax, u));
      } else {
        const auto k = std::min(ax.values.size() - 1, static_cast<std::size_t>(u * static_cast<double>(ax.values.size())));
        p.values.push_back(ax.values[k]);
      }
    }
    points.push_back(std::move(p));
  }
  return points;
}

namespace {

nlohmann::json empty_row(const SweepPoint& p) {
  return {{"point", p.index}, {"values", p.values}, {"figures", nlohmann::json::object()}};
}

Scenario point_scenario(const SweepSpec& s, const SweepPoint& p) {
  return load_scenario_with_overrides(s.base_text, s.base_path, p.overrides(s)).scenario;
}

// A scenario point's figures from its run, and the per-point files asked for.
void finish_scenario_row(const SweepSpec& s, const Scenario& sc, const RunResult& r, const SweepPoint& p,
                         const std::string& dir, nlohmann::json& row) {
  nlohmann::json summary = summary_json(r.summary);
  flatten(summary, "", row["figures"]);
  if (s.point_outputs && !dir.empty()) {
    const std::string pdir = (fs::path(dir) / "points" / fmt::format("{:07d}", p.index)).string();
    summary["scenario"] = scenario_json(sc);
    if (s.point_traces) write_file_atomically((fs::path(pdir) / "trace.csv").string(), trace_csv(r.trace));
    write_file_atomically((fs::path(pdir) / "summary.json").string(), summary.dump(2) + "\n");
  }
}

// Points that want only their summary (a scenario, no trace, no string) can share SIMD lanes.
bool in_lanes(const SweepSpec& s) {
  return s.base_kind == SweepBase::Scenario && s.string_followers == 0 && !s.point_traces;
}

}  // namespace

nlohmann::json run_sweep_point(const SweepSpec& s, const SweepPoint& p, const std::string& dir) {
  nlohmann::json row = empty_row(p);
  try {
    if (s.base_kind == SweepBase::Scenario) {
      const Scenario sc = point_scenario(s, p);
      RunOptions ro;
      ro.record_trace = s.point_traces;
      RunResult r;
      if (s.string_followers > 0) {
        // A string of the point's car and copies of it: its first car's summary, and the string's figures.
        PlatoonOptions po;
        po.keep_traces = false;
        PlatoonResult string = run_platoon(sc, std::vector<Scenario>(static_cast<std::size_t>(s.string_followers), sc), po);
        double min_gap = std::numeric_limits<double>::infinity();
        for (const PlatoonCar& c : string.cars) min_gap = std::min(min_gap, c.run.summary.min_gap_m);
        row["figures"]["string.amplification_l2"] = string.string_amplification_l2;
        row["figures"]["string.amplification_linf"] = string.string_amplification_linf;
        row["figures"]["string.stable_l2"] = string.string_stable_l2;
        row["figures"]["string.stable_linf"] = string.string_stable_linf;
        row["figures"]["string.battery_net_Wh"] = string.battery_net_Wh();
        row["figures"]["string.collision"] = string.any_collision();
        row["figures"]["string.min_gap_m"] = min_gap;
        row["figures"]["string.cars"] = string.cars.size();
        r = std::move(string.cars.front().run);
      } else {
        r = simulate(sc, ro);
      }
      finish_scenario_row(s, sc, r, p, dir, row);
    } else {
      OptimizeConfig c = load_optimize_text(s.base_text, s.base_path, p.overrides(s));
      c.igpso.threads = 1;  // the sweep is the parallel loop
      const PngExperimentResult r = run_png_experiment(c);
      row["figures"] = optimization_figures(c, r);
    }
  } catch (const InputError& e) {
    row["error"] = e.what();
  }
  return row;
}

std::vector<nlohmann::json> run_sweep_points(const SweepSpec& s, const std::vector<const SweepPoint*>& points,
                                             const std::string& dir) {
  std::vector<nlohmann::json> rows;
  rows.reserve(points.size());
  if (!in_lanes(s)) {
    for (const SweepPoint* p : points) rows.push_back(run_sweep_point(s, *p, dir));
    return rows;
  }
  // Each point's scenario; a refused one gets its error, as alone.
  std::vector<Scenario> scenarios;
  std::vector<std::size_t> row_of;  // scenario -> row
  for (std::size_t k = 0; k < points.size(); ++k) {
    rows.push_back(empty_row(*points[k]));
    try {
      Scenario sc = point_scenario(s, *points[k]);
      validate_scenario(sc);
      scenarios.push_back(std::move(sc));
      row_of.push_back(k);
    } catch (const InputError& e) {
      rows.back()["error"] = e.what();
    }
  }
  // Points whose car, step and controller are the same share lanes (a speed or band axis); a
  // point outside the lanes' class, or with no other point alike, runs alone.
  BatchSimulator batch(std::move(scenarios));
  batch.run();
  for (std::size_t i = 0; i < batch.size(); ++i) {
    const std::size_t k = row_of[i];
    RunResult r;
    r.summary = batch.car(i).summary();
    finish_scenario_row(s, batch.car(i).scenario(), r, *points[k], dir, rows[k]);
  }
  return rows;
}

std::string sweep_results_csv(const SweepSpec& s, const std::vector<nlohmann::json>& rows) {
  std::set<std::string> figure_names;
  for (const nlohmann::json& r : rows) {
    for (const auto& [k, v] : r["figures"].items()) figure_names.insert(k);
  }
  std::string out = "point";
  for (const SweepAxis& a : s.axes) out += "," + a.key;
  for (const std::string& f : figure_names) out += "," + f;
  out += ",error\n";
  for (const nlohmann::json& r : rows) {
    out += fmt::format("{}", r["point"].get<int>());
    for (const nlohmann::json& v : r["values"]) out += "," + csv_cell(v);
    const nlohmann::json& f = r["figures"];
    for (const std::string& name : figure_names) out += "," + (f.contains(name) ? csv_cell(f[name]) : std::string());
    out += "," + (r.contains("error") ? csv_cell(r["error"]) : std::string()) + "\n";
  }
  return out;
}

namespace {

// A JSON file the sweep kept; a corrupt one is refused by name (results are never rebuilt from
// a file that is not what the sweep wrote).
nlohmann::json read_kept_json(const std::string& f, const char* what) {
  std::ifstream in(f, std::ios::binary);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const std::exception&) {
    j = nullptr;
  }
  if (!j.is_object()) {
    throw InputError(fmt::format("{}: not {} (corrupt or not written by pgaccs); delete it, or add --force to start "
                                 "the sweep over", f, what));
  }
  return j;
}

// A kept point's row, or null when it is not there.
nlohmann::json kept_row(const SweepSpec& s, const std::string& dir, int index) {
  const std::string f = point_file(dir, index);
  std::error_code ec;
  if (!fs::exists(f, ec)) return nullptr;
  const nlohmann::json kept = read_kept_json(f, "a pgaccs sweep point");
  const auto identity = kept.find("identity");
  if (identity == kept.end() || !identity->is_string() || !kept.contains("row") || !kept["row"].is_object() ||
      !kept["row"].contains("point") || !kept["row"]["point"].is_number_integer() || !kept["row"].contains("values") ||
      !kept["row"].contains("figures")) {
    throw InputError(fmt::format("{}: not a pgaccs sweep point (no identity or row); delete it, or add --force to "
                                 "start the sweep over", f));
  }
  if (identity->get<std::string>() != s.identity) {
    throw InputError(fmt::format("output directory {}: holds points of another sweep ({}); add --force to start "
                                 "over, or choose another --out", dir, f));
  }
  return kept["row"];
}

}  // namespace

OutputDirectory prepare_sweep_directory(const SweepSpec& s, const std::string& dir, bool force) {
  std::error_code ec;
  const fs::path meta = fs::path(dir) / "sweep.json";
  if (force) {
    fs::remove_all(fs::path(dir) / "points", ec);  // start over
  } else if (fs::exists(meta, ec)) {
    // The same sweep again (finished or not): its points are kept and its table is rebuilt.
    const nlohmann::json j = read_kept_json(meta.string(), "a pgaccs sweep record");
    if (j.value("identity", "") == s.identity) {
      for (const char* f : {".pgaccs-outputs", "results.csv", "sweep.json"}) fs::remove(fs::path(dir) / f, ec);
    }
  }
  return prepare_output_directory(dir, force);
}

void write_sweep_point(const SweepSpec& s, const std::string& out_dir, const nlohmann::json& row) {
  write_file_atomically(point_file(out_dir, row.at("point").get<int>()),
                        nlohmann::json{{"identity", s.identity}, {"row", row}}.dump() + "\n");
}

std::vector<int> pending_sweep_points(const SweepSpec& s, const std::string& out_dir) {
  std::vector<int> pending;
  for (const SweepPoint& p : sweep_points(s)) {
    if (kept_row(s, out_dir, p.index).is_null()) pending.push_back(p.index);
  }
  return pending;
}

SweepOutcome run_sweep(const SweepSpec& s, const SweepOptions& o) {
  const std::vector<SweepPoint> points = sweep_points(s);
  std::vector<nlohmann::json> rows(points.size());
  std::vector<std::size_t> pending;
  SweepOutcome out;
  out.points = points.size();
  // What an interrupted earlier run of this spec finished.
  for (std::size_t i = 0; i < points.size(); ++i) {
    rows[i] = kept_row(s, o.out_dir, points[i].index);
    if (rows[i].is_null()) {
      pending.push_back(i);
    } else {
      ++out.resumed;
    }
  }
  std::atomic<std::size_t> done{out.resumed};
  std::mutex report;
  if (o.progress) o.progress(done, points.size(), out.resumed);
  // The pending points in shares of at most kFitnessBatch, one share a thread at least: a share's
  // points run together (in SIMD lanes where they can share them) and are kept when it is done.
  parallel_for_shares(pending.size(), o.threads, [&](std::size_t first, std::size_t count) {
    std::vector<const SweepPoint*> mine;
    for (std::size_t j = first; j < first + count; ++j) mine.push_back(&points[pending[j]]);
    std::vector<nlohmann::json> ran = run_sweep_points(s, mine, o.out_dir);
    for (std::size_t j = 0; j < mine.size(); ++j) {
      const std::size_t i = pending[first + j];
      rows[i] = std::move(ran[j]);
      // Kept at once: a killed sweep loses at most the shares running when it died.
      write_sweep_point(s, o.out_dir, rows[i]);
    }
    const std::size_t n = done += mine.size();
    if (o.progress) {
      const std::lock_guard<std::mutex> lock(report);
      o.progress(n, points.size(), out.resumed);
    }
  });
  out.run = pending.size();
  for (const nlohmann::json& r : rows) out.failed += r.contains("error") ? 1 : 0;
  write_file_atomically((fs::path(o.out_dir) / "results.csv").string(), sweep_results_csv(s, rows));
  nlohmann::json meta{{"name", s.name},
                      {"sweep_file", s.file},
                      {"base", s.base_path},
                      {"identity", s.identity},
                      {"points", out.points},
                      {"failed_points", out.failed},
                      {"axes", nlohmann::json::array()}};
  for (const SweepAxis& a : s.axes) meta["axes"].push_back(a.key);
  write_file_atomically((fs::path(o.out_dir) / "sweep.json").string(), meta.dump(2) + "\n");
  return out;
}

}  // namespace pgaccs

// pgaccs: the command line. Every subcommand validates its input first, then its output directory,
// then works; bad input is exit code 2 with one message naming file, line, key and value.

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <memory>
#include <optional>
#include <regex>

#include "pgaccs/experiments/maneuvers.h"
#include "pgaccs/experiments/random_maneuvers.h"
#include "pgaccs/experiments/png_experiment.h"
#include "pgaccs/experiments/reproduce.h"
#include "pgaccs/experiments/timestep_study.h"
#include "pgaccs/sim/platoon.h"
#include "pgaccs/experiments/sweep.h"
#include "pgaccs/experiments/validation.h"
#include "pgaccs/io/errors.h"
#include "pgaccs/io/library.h"
#include "pgaccs/io/optimize_file.h"
#include "pgaccs/io/output.h"
#include "pgaccs/io/paths.h"
#include "pgaccs/io/provenance.h"
#include "pgaccs/io/scenario_file.h"
#include "pgaccs/io/sweep_file.h"
#include "pgaccs/sim/batch_simulator.h"
#include "pgaccs/sim/simulator.h"
#include "pgaccs/version.h"
#include "progress.h"
#include "python_child.h"

namespace fs = std::filesystem;
using namespace pgaccs;
using pgaccs::cli::Progress;
using pgaccs::cli::counter;
using pgaccs::cli::elapsed_and_eta;
using pgaccs::cli::run_python_module;

namespace {

constexpr int kExitBadInput = 2;

// A number option in [lo, hi]: CLI11's Range lets NaN through (every comparison with it is false).
CLI::Validator finite_in(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        // Decimal only: std::stod would also take leading blanks, hexadecimal and "infinity".
        static const std::regex decimal(R"(^[+-]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][+-]?[0-9]+)?$)");
        double v = 0.0;
        try {
          if (!std::regex_match(text, decimal)) return fmt::format("'{}' is not a number", text);
          v = std::stod(text);
        } catch (const std::exception&) {  // beyond a double's range
          return fmt::format("{} is not in [{}, {}]", text, lo, hi);
        }
        if (!std::isfinite(v)) return fmt::format("{} is not finite", text);
        if (v < lo || v > hi) return fmt::format("{} is not in [{}, {}]", text, lo, hi);
        return {};
      },
      fmt::format("FLOAT in [{}, {}]", lo, hi));
}

CLI::Validator integer_in(long long lo, long long hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        static const std::regex whole(R"(^[+-]?[0-9]+$)");
        try {
          if (!std::regex_match(text, whole)) return fmt::format("'{}' is not a whole number in [{}, {}]", text, lo, hi);
          const long long v = std::stoll(text);
          if (v < lo || v > hi) return fmt::format("{} is not in [{}, {}]", text, lo, hi);
        } catch (const std::exception&) {
          return fmt::format("'{}' is not a whole number in [{}, {}]", text, lo, hi);
        }
        return {};
      },
      fmt::format("INT in [{}, {}]", lo, hi));
}

// A file, directory or name: an empty one names nothing (and must not fall back to a default).
CLI::Validator named(const std::string& what) {
  return CLI::Validator(
      [what](std::string& text) -> std::string { return text.empty() ? fmt::format("is empty: give {}", what) : std::string(); },
      "");
}

// A Dask scheduler's address, tcp://HOST:PORT or tls://HOST:PORT (Python checks that one answers).
CLI::Validator dask_address() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        static const std::regex address(R"(^(tcp|tls)://(\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9.-]+):([0-9]{1,5})$)");
        std::smatch m;
        if (!std::regex_match(text, m, address) || std::stoi(m[3].str()) < 1 || std::stoi(m[3].str()) > 65535) {
          return fmt::format("'{}' is not a Dask scheduler address tcp://HOST:PORT (port 1-65535)", text);
        }
        return {};
      },
      "tcp://HOST:PORT");
}

// What every command that writes files takes.
struct Common {
  std::string out_dir;
  bool force = false;
  bool quiet = false;
};

void add_common(CLI::App* cmd, Common& c, const std::string& default_out) {
  c.out_dir = default_out;
  cmd->add_option("--out,-o", c.out_dir, "output directory")->capture_default_str();
  cmd->add_flag("--force", c.force, "replace the results of an earlier run in the output directory");
  cmd->add_flag("--quiet,-q", c.quiet, "print nothing but errors");
}

std::string out_file(const std::string& dir, const std::string& name) { return (fs::path(dir) / name).string(); }

std::string command_line(int argc, char** argv) {
  std::string s;
  for (int i = 0; i < argc; ++i) {
    std::string a = argv[i];
    if (a.empty() || a.find_first_of(" \t\"'$\\") != std::string::npos) a = "'" + a + "'";
    s += (i ? " " : "") + a;
  }
  return s;
}

struct TraceOptions {
  int trace_every = 1;
  bool no_trace = false;
};

void add_trace_options(CLI::App* cmd, TraceOptions& t) {
  cmd->add_option("--trace-every", t.trace_every, "keep every n-th step in trace.csv")
      ->check(integer_in(1, 1'000'000))
      ->capture_default_str();
  cmd->add_flag("--no-trace", t.no_trace, "write summary.json only");
}

int run_and_write(const Scenario& scenario, const LoadedScenario* loaded, const std::vector<std::string>& inputs,
                  const Common& c, const TraceOptions& t, const std::string& cmdline) {
  if (loaded) {
    for (const auto& w : loaded->warnings) fmt::print(stderr, "warning: {}\n", w);
  }
  Simulator sim(scenario);
  const OutputDirectory out = prepare_output_directory(c.out_dir, c.force);
  RunOptions ro;
  ro.trace_every = t.trace_every;
  // The trace goes to its file as the run makes it: a long run's does not have to fit in memory.
  std::optional<TraceCsvFile> trace;
  if (!t.no_trace) {
    trace.emplace(out_file(c.out_dir, "trace.csv"));
    ro.trace_sink = [&trace](const TraceRow& row) { trace->add(row); };
  }
  Progress progress(c.quiet || sim.expected_steps() < 2'000'000);
  if (progress.enabled()) {
    // In thousandths of the planned steps, for the time to go at the pace so far.
    ro.progress = [&, t0 = std::chrono::steady_clock::now()](double f) {
      const auto done = static_cast<std::size_t>(1000.0 * f);
      progress.update(fmt::format("{}: {:3.0f} % {}", scenario.name, 100.0 * f, elapsed_and_eta(t0, done, 1000)), f >= 1.0);
    };
  }
  const RunResult r = sim.run(ro);
  progress.done();
  nlohmann::json j = summary_json(r.summary);
  j["scenario"] = scenario_json(scenario);
  j["provenance"] = provenance_json(inputs, cmdline);
  const std::string summary_text = j.dump(2) + "\n";  // before any file: nothing half written if it fails
  if (trace) trace->commit();
  write_file_atomically(out_file(c.out_dir, "summary.json"), summary_text);  // last: it describes the rest
  finish_output_directory(out);
  if (!c.quiet) {
    const Summary& s = r.summary;
    fmt::print("{}: {:.1f} s, {:.3f} km, SOC {:.4f} -> {:.4f} (cost {:.4f}), {:.1f} Wh/km, "
               "energy balance residual {:.1e}\n",
               scenario.name, s.duration_s, s.distance_m / 1e3, s.soc_start, s.soc_end, s.soc_cost(), s.wh_per_km(),
               s.energy_balance_residual());
    fmt::print("wrote {}\n", c.out_dir);
  }
  if (r.summary.collision) fmt::print(stderr, "warning: {}: the ego collided with a lead vehicle\n", scenario.name);
  if (r.summary.cycle_tolerance_violation_s > 0.0) {
    fmt::print(stderr, "warning: {}: {:.1f} s outside the cycle's speed tolerance (a test driver would void this run)\n",
               scenario.name, r.summary.cycle_tolerance_violation_s);
  }
  return 0;
}

int optimize(const std::string& config_path, const Common& c, int trace_every, const std::string& cmdline) {
  InputRecord record;
  const OptimizeConfig cfg = load_optimize_file(config_path);
  for (const auto& w : cfg.warnings) fmt::print(stderr, "warning: {}\n", w);
  const OutputDirectory out = prepare_output_directory(c.out_dir, c.force);
  Progress progress(c.quiet);
  const auto t0 = std::chrono::steady_clock::now();
  const PngExperimentResult r = run_png_experiment(cfg, [&](const IgpsoIteration& it) {
    progress.update(fmt::format("{}: iteration {:2d}/{} ({:>4}) best SOC cost {:.6f} at a_x1 = {:.4f}, a_x2 = {:.4f}",
                                cfg.name, it.iteration + 1, cfg.igpso.iterations, it.step, it.best_fitness,
                                it.best_point[0], it.best_point[1]));
  }, trace_every);
  progress.done();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  nlohmann::json j = png_experiment_json(cfg, r);
  j["provenance"] = provenance_json(record.files(), cmdline);
  const std::string result_text = j.dump(2) + "\n";  // before any file: nothing half written if it fails
  write_file_atomically(out_file(c.out_dir, "history.csv"), igpso_history_csv(r.igpso));
  write_file_atomically(out_file(c.out_dir, "population.csv"), igpso_population_csv(r.igpso));
  // The traces were kept every trace_every-th step as they ran (the same steps as `run --trace-every`).
  // (Formatted at once on the cores there are: tens of thousands of rows each.)
  const std::vector<std::pair<const char*, const std::vector<TraceRow>*>> traces{
      {"png_trace.csv", &r.png_trace.trace}, {"cc_trace.csv", &r.cc_trace.trace}, {"imposed_trace.csv", &r.imposed_trace.trace}};
  parallel_for(r.imposed ? 3 : 2, cfg.igpso.threads, [&](std::size_t k) {
    write_file_atomically(out_file(c.out_dir, traces[k].first), trace_csv(*traces[k].second));
  });
  write_file_atomically(out_file(c.out_dir, "result.json"), result_text);  // last
  finish_output_directory(out);
  if (!c.quiet) {
    const auto& o = r.optimum;
    fmt::print("{}: optimum a_x1 = {:.4f}, a_x2 = {:.4f} m/s^2 after {} trips in {:.2f} s (seed {})\n", cfg.name,
               r.igpso.best_point[0], r.igpso.best_point[1], r.igpso.evaluations, seconds, cfg.igpso.seed);
    fmt::print("  PnG SOC cost {:.5f} vs CC {:.5f}: {:.1f} % less SOC, {:.1f} % less energy ({:.1f} % with the "
               "end-speed kinetic energy credited); glide: {}\n",
               o.png.summary.soc_cost(), o.cc.summary.soc_cost(), o.soc_saving_percent, o.energy_saving_percent,
               o.corrected_energy_saving_percent, o.png.glide_execution);
    if (r.imposed) {
      fmt::print("  imposed glide a_x2 = {:.3f}: SOC cost {:.5f} ({:+.1f} % against CC); glide: {}\n",
                 *cfg.imposed_glide_accel_mps2, r.imposed->png.summary.soc_cost(), -r.imposed->soc_saving_percent,
                 r.imposed->png.glide_execution);
    }
    fmt::print("wrote {}\n", c.out_dir);
  }
  return 0;
}

int baselines(const std::string& config_path, const Common& c, int seeds, const std::string& cmdline) {
  InputRecord record;
  const OptimizeConfig cfg = load_optimize_file(config_path, OptimizeUse::Baselines);
  const OutputDirectory out = prepare_output_directory(c.out_dir, c.force);
  Progress progress(c.quiet);
  const auto t0 = std::chrono::steady_clock::now();
  const BaselineStudy s = run_baseline_study(cfg, seeds, [&](std::size_t done, std::size_t all) {
    // Counted in trips, the grid's with the runs', so that the time to go holds from the first line.
    progress.update(done == 0 ? fmt::format("{}: {} trips, the grid's first", cfg.name, all)
                              : fmt::format("{}: {} of {} trips {}", cfg.name, done, all, elapsed_and_eta(t0, done, all)),
                    done == all);
  });
  progress.done();
  nlohmann::json j = baseline_study_json(s);
  j["provenance"] = provenance_json(record.files(), cmdline);
  write_file_atomically(out_file(c.out_dir, "convergence.csv"), baseline_convergence_csv(s));
  write_file_atomically(out_file(c.out_dir, "baselines.json"), j.dump(2) + "\n");
  finish_output_directory(out);
  if (!c.quiet) {
    fmt::print("{}: grid best SOC cost {:.6f} at ({:.2f}, {:.2f}) from {} trips; budget {} trips per run, {} seeds each\n",
               cfg.name, s.grid.best_fitness, s.grid.best_point[0], s.grid.best_point[1], s.grid.evaluations, s.budget,
               seeds);
    for (const auto& [name, a] : j["algorithms"].items()) {
      fmt::print("  {:6}: median {:.6f}, worst {:.6f}, within 0.5 % of the grid for {} of {} seeds\n", name,
                 a["median"].get<double>(), a["worst"].get<double>(), a["within_tolerance_of_grid"].get<int>(),
                 a["runs"].size());
    }
    fmt::print("wrote {}\n", c.out_dir);
  }
  return 0;
}

// `maneuvers --random N`: seeded random scenarios, one table, a reproducer for each failure.
int random_maneuvers(const RandomManeuverOptions& given, const Common& c, const std::string& cmdline) {
  for (const std::string& k : given.classes) {
    const auto& all = random_maneuver_classes();
    if (std::find(all.begin(), all.end(), k) == all.end()) {
      throw InputError(fmt::format("--class {}: not a class (classes: {})", k, fmt::join(all, ", ")));
    }
  }
  const OutputDirectory out = prepare_output_directory(c.out_dir, c.force);
  Progress progress(c.quiet);
  RandomManeuverOptions o = given;
  o.progress = counter(progress, "random maneuvers", "");
  const std::vector<RandomManeuverResult> results = run_random_maneuvers(o);
  progress.done();
  int failed = 0;
  for (const RandomManeuverResult& r : results) {
    if (r.pass) continue;
    ++failed;
    write_file_atomically(out_file(out_file(c.out_dir, "failures"), fmt::format("random_{}_{}.toml", o.seed, r.index)), r.toml);
  }
  nlohmann::json j = random_maneuvers_json(results);
  j["seed"] = o.seed;
  j["provenance"] = provenance_json({}, cmdline);
  write_file_atomically(out_file(c.out_dir, "random.csv"), random_maneuvers_csv(results));
  write_file_atomically(out_file(c.out_dir, "random.json"), j.dump(2) + "\n");
  finish_output_directory(out);
  if (!c.quiet) {
    fmt::print("{:14} {:>9} {:>7} {:>16} {:>7} {:>7} {:>14} {:>14} {:>7}\n", "class", "scenarios", "inside",
               "inside contacts", "beyond", "warned", "contacts bare", "contacts all", "failed");
    for (const auto& [name, k] : j["classes"].items()) {
      fmt::print("{:14} {:>9} {:>7} {:>16} {:>7} {:>7} {:>14} {:>14} {:>7}\n", name, k["scenarios"].get<int>(),
                 k["inside"].get<int>(), k["inside_contacts"].get<int>(), k["beyond"].get<int>(), k["beyond_warned"].get<int>(),
                 k["beyond_contacts_bare"].get<int>(), k["beyond_contacts_all_layers"].get<int>(), k["failed"].get<int>());
    }
    fmt::print("{} of {} random scenarios pass (seed {}); largest per-step jerk of the car {:.1f} m/s^3, {:.2f} m/s^3 "
               "over the authority's outside the allowances; wrote {}{}\n",
               results.size() - static_cast<std::size_t>(failed), results.size(), o.seed, j["max_car_jerk_mps3"].get<double>(),
               j["car_jerk_excess_mps3"].get<double>(),
               c.out_dir, failed ? fmt::format(" (a reproducer per failure in {})", out_file(c.out_dir, "failures")) : "");
  }
  return failed == 0 ? 0 : 1;
}

int maneuvers(const std::string& dir, const Common& c, const std::string& cmdline) {
  const std::vector<std::string> files = maneuver_files(dir);
  if (files.empty()) throw InputError(fmt::format("{}: no maneuver files (*.toml)", dir));
  InputRecord record;
  for (const std::string& f : files) (void)load_maneuver_file(f);  // every file valid before any run
  const OutputDirectory out = prepare_output_directory(c.out_dir, c.force);
  const std::vector<ManeuverResult> results = run_maneuvers(files);
  write_file_atomically(out_file(c.out_dir, "maneuvers.csv"), maneuvers_csv(results));
  nlohmann::json j = maneuvers_json(results);
  j["provenance"] = provenance_json(record.files(), cmdline);
  write_file_atomically(out_file(c.out_dir, "maneuvers.json"), j.dump(2) + "\n");
  finish_output_directory(out);
  int failed = 0;
  for (const ManeuverResult& r : results) failed += !r.pass;
  if (!c.quiet) {
    for (const ManeuverResult& r : results) {
      fmt::print("{:45} {:6} {:4} {}\n", r.name, r.threat.inside() ? "inside" : "beyond", r.pass ? "pass" : "FAIL",
                 r.pass ? "" : r.verdict);
    }
    fmt::print("{} of {} maneuvers pass; wrote {}\n", results.size() - failed, results.size(), c.out_dir);
  }
  return failed == 0 ? 0 : 1;
}

// Exit 0 once reported; with --check, 1 when a point misses its bound (so that CI can hold the
// library to it).
int validate(const std::string& reference_path, const ValidationOptions& o, const Common& c, const std::string& cmdline,
             bool check) {
  InputRecord record;
  const std::vector<ValidationReferencePoint> reference = load_validation_reference(reference_path);
  ValidationOptions checked = o;
  checked.dry_run = true;
  (void)run_validation(reference, checked);  // every vehicle file valid before the output is touched
  const OutputDirectory out = prepare_output_directory(c.out_dir, c.force);
  ValidationOptions run = o;
  Progress progress(c.quiet);
  run.progress = counter(progress, "validate", "runs");
  const ValidationResult r = run_validation(reference, run);
  progress.done();
  nlohmann::json j = validation_json(r);
  j["provenance"] = provenance_json(record.files(), cmdline);
  write_file_atomically(out_file(c.out_dir, "validation.csv"), validation_csv(r));
  write_file_atomically(out_file(c.out_dir, "validation.json"), j.dump(2) + "\n");
  finish_output_directory(out);
  if (!c.quiet) {
    fmt::print("{:26} {:6} {:>9} {:>9} {:>9} {:>9} {:>7}\n", "vehicle", "cycle", "model", "EPA", "model", "EPA", "error");
    fmt::print("{:26} {:6} {:>9} {:>9} {:>9} {:>9} {:>7}\n", "", "", "battery", "battery", "wall", "wall", "%");
    for (const ValidationRow& row : r.rows) {
      fmt::print("{:26} {:6} {:9.1f} {:9.1f} {:9.1f} {:9.1f} {:+7.1f}{}\n", row.vehicle, row.cycle,
                 row.model_battery_Wh_per_mi, row.epa_battery_Wh_per_mi, row.model_wall_Wh_per_mi,
                 row.epa_wall_Wh_per_mi, row.error_percent,
                 row.within_bound ? "" : (row.cycle_tolerance_violation_s > 0.0 ? "  outside the cycle's tolerance" : "  MISS"));
    }
    for (const SubsetError& b : r.by_cycle) {
      fmt::print("{}: mean error {:+.1f} %, mean absolute error {:.1f} % over {} vehicles\n", b.name, b.mean_error_percent,
                 b.mean_abs_error_percent, b.points);
    }
    for (const SubsetError& b : r.by_group) {
      fmt::print("group {}: mean error {:+.1f} %, mean absolute error {:.1f} %, largest {:.1f} % over {} points\n", b.name,
                 b.mean_error_percent, b.mean_abs_error_percent, b.max_abs_error_percent, b.points);
    }
    double accessory_lo = 1e300, accessory_hi = 0.0;
    for (const ValidationRow& row : r.rows) {
      accessory_lo = std::min(accessory_lo, row.accessory_Wh_per_mi);
      accessory_hi = std::max(accessory_hi, row.accessory_Wh_per_mi);
    }
    if (!r.rows.empty()) {
      fmt::print("accessory load in the model's battery energy: {:.1f}-{:.1f} Wh/mi (each car's [accessory] power_W)\n",
                 accessory_lo, accessory_hi);
    }
    fmt::print("Wh/mi. mean error {:+.1f} %, mean absolute error {:.1f} % (bound {:.1f} %), largest {:.1f} % "
               "(bound {:.1f} % on each); {}\nwrote {}\n",
               r.mean_error_percent, r.mean_abs_error_percent, o.max_mean_abs_error_percent, r.max_abs_error_percent,
               o.max_error_percent, r.passed() ? "within the bounds" : "OUTSIDE the bounds", c.out_dir);
  }
  return !check || r.passed() ? 0 : 1;
}

int timestep(std::vector<std::string> files, const TimestepStudyOptions& options, const Common& c,
             const std::string& cmdline) {
  InputRecord record;
  if (files.empty()) {
    for (const char* f : {"b_nedc_regen.toml", "udds_dclass.toml", "c_png_trip.toml"}) {
      files.push_back((fs::path(data_root()) / "scenarios" / f).string());
    }
  }
  std::vector<Scenario> scenarios;
  for (const std::string& f : files) scenarios.push_back(load_scenario_file(f).scenario);
  TimestepStudyOptions o = options;
  check_timestep_study(scenarios, o);  // every point valid before the output is touched
  const OutputDirectory out = prepare_output_directory(c.out_dir, c.force);
  Progress progress(c.quiet);
  o.progress = counter(progress, "timestep", "runs");
  const std::vector<TimestepRow> rows = run_timestep_study(scenarios, o);
  progress.done();
  nlohmann::json j;
  j["provenance"] = provenance_json(record.files(), cmdline);
  j["repeats"] = o.repeats;
  write_file_atomically(out_file(c.out_dir, "timestep.csv"), timestep_csv(rows));
  write_file_atomically(out_file(c.out_dir, "timestep.json"), j.dump(2) + "\n");
  finish_output_directory(out);
  if (!c.quiet) {
    fmt::print("{:22} {:>6} {:>9} {:>6} {:>10} {:>9} {:>9} {:>10} {:>9}\n", "scenario", "dt_s", "steps", "gear",
               "Wh", "energy", "SOC cost", "time/run", "Msteps");
    fmt::print("{:22} {:>6} {:>9} {:>6} {:>10} {:>9} {:>9} {:>10} {:>9}\n", "", "", "", "shifts", "battery",
               "error %", "error %", "ms", "per s");
    for (const TimestepRow& r : rows) {
      fmt::print("{:22} {:6.3f} {:9} {:6} {:10.3f} {:+9.3f} {:+9.3f} {:10.2f} {:9.2f}\n", r.scenario, r.dt_s, r.steps,
                 r.gear_shifts, r.battery_net_Wh, r.energy_error_percent, r.soc_cost_error_percent,
                 1e3 * r.seconds_per_run, 1e-6 * r.steps_per_second);
    }
    fmt::print("errors against each scenario's finest step; times: median of {} runs on one thread, this machine\n"
               "wrote {}\n", o.repeats, c.out_dir);
  }
  return 0;
}

int platoon(const std::string& path, int copies, const std::vector<std::string>& follower_files, int threads, const Common& c,
            const TraceOptions& t, const std::string& cmdline) {
  InputRecord record;
  const LoadedScenario first = load_scenario_file(path);
  for (const auto& w : first.warnings) fmt::print(stderr, "warning: {}\n", w);
  std::vector<Scenario> followers;
  for (const std::string& f : follower_files) followers.push_back(load_scenario_file(f).scenario);
  if (followers.empty()) followers.assign(static_cast<std::size_t>(copies), first.scenario);
  check_platoon(first.scenario, followers);  // before the output is touched
  const OutputDirectory out = prepare_output_directory(c.out_dir, c.force);
  PlatoonOptions po;
  po.keep_traces = false;
  po.trace_every = t.trace_every;
  po.threads = threads;
  // Each car's trace goes to its file as the car runs, closed when the car is done and all
  // committed at the end: a long string's traces do not have to fit in memory. On threads each car
  // writes its own file from its own thread (a slot each, made before the run: nothing shared).
  std::vector<std::unique_ptr<TraceCsvFile>> traces(followers.size() + 1);
  auto trace_file = [&](std::size_t k) -> TraceCsvFile& {
    if (!traces[k]) traces[k] = std::make_unique<TraceCsvFile>(out_file(c.out_dir, fmt::format("car_{}_trace.csv", k + 1)));
    return *traces[k];
  };
  if (!t.no_trace) {
    po.trace_sink = [&](std::size_t k, const TraceRow& row) { trace_file(k).add(row); };
    po.car_done = [&](std::size_t k) { trace_file(k).close(); };  // (a car that kept no row still gets its header)
  }
  Progress progress(c.quiet || followers.size() < 50);
  po.progress = counter(progress, "platoon", "cars");
  const PlatoonResult r = run_platoon(first.scenario, followers, po);
  progress.done();
  nlohmann::json cars = nlohmann::json::array();
  for (const PlatoonCar& car : r.cars) {
    nlohmann::json s = summary_json(car.run.summary);
    s["vehicle"] = car.name;
    cars.push_back(std::move(s));
  }
  nlohmann::json j;
  j["lead"] = r.lead_name.empty() ? nlohmann::json() : nlohmann::json(r.lead_name);
  j["cars"] = r.cars.size();
  j["string_amplification_l2"] = r.string_amplification_l2;
  j["string_amplification_linf"] = r.string_amplification_linf;
  j["string_stable_l2"] = r.string_stable_l2;
  j["string_stable_linf"] = r.string_stable_linf;
  j["battery_net_Wh"] = r.battery_net_Wh();
  j["collision"] = r.any_collision();
  j["summaries"] = std::move(cars);
  j["provenance"] = provenance_json(record.files(), cmdline);
  const std::string text = j.dump(2) + "\n";
  if (!t.no_trace) {
    for (const auto& f : traces) f->commit();
  }
  write_file_atomically(out_file(c.out_dir, "platoon.csv"), platoon_csv(r));
  write_file_atomically(out_file(c.out_dir, "platoon.json"), text);
  finish_output_directory(out);
  if (!c.quiet) {
    fmt::print("{:3} {:24} {:>9} {:>9} {:>8} {:>8} {:>8} {:>8}\n", "pos", "vehicle", "dev L2", "dev Linf", "amp L2",
               "amp Linf", "Wh/km", "min gap");
    if (!r.lead_name.empty()) {
      fmt::print("{:3} {:24} {:9.3f} {:9.3f}\n", 0, r.lead_name, r.lead_speed_deviation_l2, r.lead_speed_deviation_linf);
    }
    for (std::size_t k = 0; k < r.cars.size(); ++k) {
      const PlatoonCar& car = r.cars[k];
      fmt::print("{:3} {:24} {:9.3f} {:9.3f} {:8.3f} {:8.3f} {:8.1f} {:8.1f}{}\n", k + 1, car.name, car.speed_deviation_l2,
                 car.speed_deviation_linf, car.amplification_l2, car.amplification_linf, car.run.summary.wh_per_km(),
                 car.run.summary.min_gap_m, car.run.summary.collision ? "  CONTACT" : "");
    }
    fmt::print("speed deviation from the start: L2 m/s sqrt(s), Linf m/s; amplification over the car ahead.\n"
               "string: x{:.3f} (L2), x{:.3f} (Linf) from the {} to the last car; {} in L2, {} in Linf{}\nwrote {}\n",
               r.string_amplification_l2, r.string_amplification_linf, r.lead_name.empty() ? "first" : "lead", r.string_stable_l2 ? "stable" : "UNSTABLE",
               r.string_stable_linf ? "stable" : "UNSTABLE", r.any_collision() ? "; a contact in the string" : "", c.out_dir);
  }
  return 0;
}

int list_vehicles() {
  const std::vector<LibraryVehicle> vehicles = library_vehicles();
  for (const LibraryVehicle& v : vehicles) {
    fmt::print("{:28} {}\n", v.name, v.description);
    if (!v.source.empty() && v.source != v.description) fmt::print("{:28} source: {}\n", "", v.source);
  }
  fmt::print("{} vehicles in {}/vehicles; use a name as --vehicle NAME or [vehicle] preset = \"NAME\"\n",
             vehicles.size(), data_root());
  return 0;
}

int list_cycles() {
  const std::vector<BuiltinCycleInfo> cycles = builtin_cycles();
  fmt::print("{:22} {:>8} {:>9}  {}\n", "cycle", "s", "km", "source");
  for (const BuiltinCycleInfo& c : cycles) {
    fmt::print("{:22} {:8.0f} {:9.3f}  {}{}\n", c.name, c.duration_s, c.distance_m / 1e3, c.source,
               c.alias.empty() ? "" : fmt::format(" (also: {})", c.alias));
  }
  fmt::print("{} built-in cycles; use a name as pgaccs cycle NAME or [drive_cycle] builtin = \"NAME\"\n", cycles.size());
  return 0;
}

int sweep(const std::string& path, const Common& c, int threads, const std::optional<std::string>& scheduler, int batch) {
  const SweepSpec spec = load_sweep_file(path);
  (void)sweep_points(spec);
  if (scheduler) {
    // On a Dask cluster: the Python package drives it (the same points, the same table).
    // Options as --key=value and the file after "--": no name, even one starting with '-', is an option.
    std::vector<std::string> args{"--out=" + c.out_dir, "--scheduler=" + *scheduler, "--batch=" + std::to_string(batch)};
    if (c.force) args.emplace_back("--force");
    if (c.quiet) args.emplace_back("--quiet");
    args.insert(args.end(), {"--", path});
    return run_python_module("pgaccs.sweep_runner", args, false);
  }
  const OutputDirectory out = prepare_sweep_directory(spec, c.out_dir, c.force);
  Progress progress(c.quiet);
  SweepOptions o;
  o.out_dir = c.out_dir;
  o.threads = threads;
  const auto t0 = std::chrono::steady_clock::now();
  o.progress = [&](std::size_t done, std::size_t all, std::size_t resumed) {
    // The pace counts only the points this run computes, not those kept from an interrupted one.
    progress.update(fmt::format("{}: {} of {} points {}{}", spec.name, done, all,
                                elapsed_and_eta(t0, done - std::min(done, resumed), all - std::min(all, resumed)),
                                resumed ? fmt::format(" ({} from the interrupted run)", resumed) : ""),
                    done == all);
  };
  const SweepOutcome r = run_sweep(spec, o);
  progress.done();
  finish_output_directory(out);
  if (!c.quiet) {
    fmt::print("{}: {} points ({} run now, {} kept from an interrupted run){}; wrote {}\n", spec.name, r.points, r.run,
               r.resumed, r.failed ? fmt::format(", {} refused (see the error column)", r.failed) : "",
               out_file(c.out_dir, "results.csv"));
  }
  return r.failed == 0 ? 0 : 1;
}

int reproduce(const Common& c, int seeds, int pagmo_seeds, bool no_report, bool quick) {
  ReproduceOptions o;
  o.quick = quick;
  o.out_dir = c.out_dir;
  o.data_root = data_root();
  o.seeds = seeds;
  o.pagmo_seeds = pagmo_seeds < 0 ? seeds : pagmo_seeds;
  const OutputDirectory out = prepare_output_directory(c.out_dir, c.force);
  const auto t0 = std::chrono::steady_clock::now();
  auto stage_t0 = t0;
  Progress within(c.quiet);  // counts inside a long stage: in place on a terminal, every 5 s in a log
  const int stages = kReproduceStages + (no_report ? 0 : 1);
  int stage = 0;
  o.progress = [&](const std::string& what) {
    within.done();
    ++stage;
    if (!c.quiet) {
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      fmt::print(stderr, "[{:5.1f} s] {:2}/{} {}\n", s, stage, stages, what);  // progress on stderr, as every command's
    }
    stage_t0 = std::chrono::steady_clock::now();
  };
  o.count = [&](std::size_t done, std::size_t all, const char* unit) {
    if (done > 0) within.update(fmt::format("          {} of {} {} {}", done, all, unit, elapsed_and_eta(stage_t0, done, all)), done == all);
  };
  (void)reproduce_paper(o);
  if (!no_report) {
    o.progress("figures and report");
    if (const int rc = run_python_module("pgaccs.report", {"--", c.out_dir}, c.quiet); rc != 0) return rc;
  }
  finish_output_directory(out);
  if (!c.quiet && no_report) fmt::print("summary: {}\n", out_file(c.out_dir, "summary.json"));
  return 0;
}

const std::vector<std::string> kCommands{"run",   "cycle", "optimize", "baselines", "reproduce", "maneuvers", "validate",
                                         "sweep", "plot",  "compare",  "vehicles",  "cycles", "timestep", "platoon"};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"pgaccs: a pulse-and-glide adaptive cruise control simulator for electric vehicles"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("pgaccs ") + kVersion);
  const std::string cmdline = command_line(argc, argv);

  Common run_c;
  TraceOptions run_t;
  std::string scenario_path;
  auto* run = app.add_subcommand("run", "run a scenario file");
  run->add_option("scenario", scenario_path, "scenario TOML file")->required()->check(named("a scenario file"));
  add_common(run, run_c, "out");
  add_trace_options(run, run_t);

  Common cyc_c;
  TraceOptions cyc_t;
  std::string cycle_name, vehicle_name, brakes;
  double dt_s = 0.01, soc = 0.9;
  CycleDriverParams driver;
  auto* cyc = app.add_subcommand("cycle", "drive a cycle (a built-in one or a CSV of time_s,speed_kmh)");
  cyc->add_option("cycle", cycle_name, "built-in cycle name (" + fmt::format("{}", fmt::join(builtin_cycle_names(), ", ")) +
                                           ") or CSV file")
      ->required();
  cyc->add_option("--vehicle", vehicle_name, "vehicle TOML file or library name (pgaccs vehicles; default: the paper's D-class sedan)")
      ->check(named("a vehicle file or a library vehicle's name (pgaccs vehicles)"));
  cyc->add_option("--brakes", brakes, "brake strategy")->check(CLI::IsMember({"regen_first", "hydraulic_only"}));
  cyc->add_option("--dt", dt_s, "time step, s")->check(finite_in(1e-4, 1.0))->capture_default_str();
  cyc->add_option("--soc", soc, "initial SOC")->check(finite_in(0.0, 1.0))->capture_default_str();
  cyc->add_option("--driver-accel-max", driver.pi.accel_max_mps2, "the driver's largest acceleration, m/s^2")
      ->check(finite_in(0.1, 20.0))
      ->capture_default_str();
  cyc->add_option("--driver-decel-max", driver.pi.decel_max_mps2, "the driver's largest deceleration, m/s^2 (< 0)")
      ->check(finite_in(-20.0, -0.1))
      ->capture_default_str();
  cyc->add_option("--driver-kp", driver.pi.kp_per_s, "the driver's speed gain, 1/s")
      ->check(finite_in(0.01, 100.0))
      ->capture_default_str();
  add_common(cyc, cyc_c, "out");
  add_trace_options(cyc, cyc_t);

  Common opt_c;
  std::string optimize_config;
  int opt_trace_every = 10;
  auto* opt = app.add_subcommand("optimize", "tune pulse-and-glide with IGPSO and compare with CC (experiments C, D)");
  opt->add_option("config", optimize_config, "optimisation TOML file (experiments/*.toml)")->required()->check(named("an optimisation file"));
  opt->add_option("--trace-every", opt_trace_every, "keep every n-th step in the traces (1: all)")
      ->check(integer_in(1, 1'000'000))
      ->capture_default_str();
  add_common(opt, opt_c, "out/optimize");

  Common base_c;
  std::string base_config;
  int base_seeds = 20;
  auto* base = app.add_subcommand("baselines", "grid, IGPSO and pagmo's PSO/SGA/DE/CMA-ES on one budget and the same seeds");
  base->add_option("config", base_config, "optimisation TOML file")->required()->check(named("an optimisation file"));
  base->add_option("--seeds", base_seeds, "seeds 1..n for every algorithm")->check(integer_in(1, 1000))->capture_default_str();
  add_common(base, base_c, "out/baselines");

  Common repro_c;
  int repro_seeds = 20, repro_pagmo_seeds = -1;
  bool repro_no_report = false, repro_quick = false;
  auto* repro = app.add_subcommand("reproduce", "re-run every experiment of the paper, with figures and a report");
  repro->add_option("--seeds", repro_seeds, "seeds per optimiser in the baseline study")
      ->check(integer_in(1, 1000))
      ->capture_default_str();
  repro->add_option("--pagmo-seeds", repro_pagmo_seeds, "seeds per pagmo algorithm (default: --seeds, the fair comparison; 0: none)")
      ->check(integer_in(0, 1000));
  repro->add_flag("--no-report", repro_no_report, "numbers and traces only, no figures");
  repro->add_flag("--quick", repro_quick,
                  "smoke run: coarser search step, grid and sensitivity, 3 seeds unless --seeds (not for reading)");
  add_common(repro, repro_c, "out/paper");

  Common man_c;
  std::string man_dir = data_root() + "/scenarios/maneuvers";
  auto* man = app.add_subcommand("maneuvers", "run the maneuver suite (bare ACC and with the safety layers), one table");
  man->add_option("--dir", man_dir, "directory of maneuver files")->check(CLI::ExistingDirectory)->capture_default_str();
  RandomManeuverOptions man_random;
  man_random.count = 0;
  man->add_option("--random", man_random.count, "instead of the suite: this many seeded random scenarios (docs/safety.md)")
      ->check(integer_in(1, 100'000'000));
  man->add_option("--seed", man_random.seed, "seed of the random scenarios")->check(integer_in(0, 9'000'000'000'000'000'000LL))
      ->capture_default_str();
  man->add_option("--class", man_random.classes, "only this class of random scenario (repeatable)");
  man->add_option("--threads", man_random.threads, "threads for the random scenarios (0: all cores)")
      ->check(integer_in(0, 4096))
      ->capture_default_str();
  add_common(man, man_c, "out/maneuvers");

  Common val_c;
  ValidationOptions val;
  val.vehicles_dir = data_root() + "/vehicles";
  std::string val_reference = data_root() + "/data/validation/epa_2022_unadjusted.csv";
  auto* valc = app.add_subcommand("validate", "drive the vehicle library on UDDS and HWFET and compare with the EPA's results");
  valc->add_option("--reference", val_reference, "CSV of measured results (vehicle, cycle, wall_Wh_per_mi, source_row)")
      ->check(named("a CSV file"))
      ->capture_default_str();
  valc->add_option("--vehicles-dir", val.vehicles_dir, "directory of <vehicle>.toml files")
      ->check(named("a directory"))
      ->capture_default_str();
  valc->add_option("--vehicle", val.vehicles, "only this vehicle (repeatable)")->check(named("a vehicle's name"));
  valc->add_option("--max-error", val.max_error_percent, "bound on each point's error, %")
      ->check(finite_in(0.0, 100.0))
      ->capture_default_str();
  valc->add_option("--max-mean-abs-error", val.max_mean_abs_error_percent, "bound on the mean absolute error, %")
      ->check(finite_in(0.0, 100.0))
      ->capture_default_str();
  valc->add_option("--dt", val.dt_s, "time step, s")->check(finite_in(1e-4, 1.0))->capture_default_str();
  bool val_check = false;
  valc->add_flag("--check", val_check, "exit 1 when a point misses --max-error or the mean misses --max-mean-abs-error");
  add_common(valc, val_c, "out/validate");

  Common pl_c;
  TraceOptions pl_t;
  std::string platoon_path;
  int platoon_copies = 5, platoon_threads = 0;
  std::vector<std::string> platoon_followers;
  auto* plc = app.add_subcommand("platoon", "a string of controlled cars behind a scenario's lead: per-car energy, gaps and string stability");
  plc->add_option("scenario", platoon_path, "scenario file: the first car and the lead it follows")
      ->required()
      ->check(named("a scenario file"));
  plc->add_option("--followers", platoon_copies, "copies of the first car behind it (when no --follower is given)")
      ->check(integer_in(0, 1000))
      ->capture_default_str();
  plc->add_option("--follower", platoon_followers, "a follower's scenario file: its vehicle and controller (repeatable, in order)")
      ->check(named("a scenario file"));
  plc->add_option("--threads", platoon_threads, "threads: the cars run at once, each behind the car ahead (0: all cores)")
      ->check(integer_in(0, 4096))
      ->capture_default_str();
  add_trace_options(plc, pl_t);
  add_common(plc, pl_c, "out/platoon");

  Common ts_c;
  std::vector<std::string> ts_files;
  TimestepStudyOptions ts;
  auto* tsc = app.add_subcommand("timestep", "accuracy against cost of the time step: scenarios at several dt_s, errors and run times");
  tsc->add_option("scenarios", ts_files, "scenario files (default: the NEDC of B, UDDS, the PnG trip of C)")
      ->check(named("a scenario file"));
  tsc->add_option("--dt", ts.dts_s, "time steps, s (comma-separated; the finest is the reference)")
      ->delimiter(',')
      ->check(finite_in(1e-4, 1.0))
      ->capture_default_str();
  tsc->add_option("--repeats", ts.repeats, "timed runs per point (the median is reported)")
      ->check(integer_in(1, 100))
      ->capture_default_str();
  add_common(tsc, ts_c, "out/timestep");

  auto* vehicles_cmd = app.add_subcommand("vehicles", "list the vehicle library (names for --vehicle and preset) with sources");
  auto* cycles_cmd = app.add_subcommand("cycles", "list the built-in drive cycles with duration, distance and source");

  Common sw_c;
  std::string sweep_path, scheduler;
  int sweep_threads = 0, sweep_batch = 32;
  auto* sw = app.add_subcommand("sweep", "run a sweep file: a base scenario or optimisation over axes of any of its keys");
  sw->add_option("sweep", sweep_path, "sweep TOML file (docs/sweep-format.md)")->required()->check(named("a sweep file"));
  sw->add_option("--threads", sweep_threads, "threads (0: all cores)")->check(integer_in(0, 4096))->capture_default_str();
  auto* sw_scheduler = sw->add_option("--scheduler", scheduler, "run on a Dask cluster at this address (tcp://HOST:PORT)")
                           ->check(dask_address());
  sw->add_option("--batch", sweep_batch, "points per Dask task")->check(integer_in(1, 100000))->capture_default_str();
  add_common(sw, sw_c, "out/sweep");

  Common plot_c;
  std::string plot_dir;
  auto* plot = app.add_subcommand("plot", "plot a run: speed, gap, SOC, torque, power and PnG state (PNG and SVG)");
  plot->add_option("run", plot_dir, "directory with trace.csv and summary.json")->required()->check(CLI::ExistingDirectory);
  add_common(plot, plot_c, "");

  Common cmp_c;
  std::string cmp_a, cmp_b;
  auto* cmp = app.add_subcommand("compare", "compare two runs: a table of summary differences and overlaid traces");
  cmp->add_option("run_a", cmp_a, "directory of the first run")->required()->check(CLI::ExistingDirectory);
  cmp->add_option("run_b", cmp_b, "directory of the second run")->required()->check(CLI::ExistingDirectory);
  add_common(cmp, cmp_c, "out/compare");

  // One clear line for an unknown command (CLI11 would say only that a subcommand is required).
  if (argc > 1 && argv[1][0] != '-' &&
      std::find(kCommands.begin(), kCommands.end(), std::string(argv[1])) == kCommands.end()) {
    fmt::print(stderr, "error: unknown command '{}' (commands: {}; pgaccs --help)\n", argv[1], fmt::join(kCommands, ", "));
    return kExitBadInput;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // The command's help when one was named (and is one), else the program's.
    const bool named_command = argc > 1 && std::find(kCommands.begin(), kCommands.end(), argv[1]) != kCommands.end();
    fmt::print(stderr, "error: {} (pgaccs {}--help)\n", e.what(), named_command ? std::string(argv[1]) + " " : "");
    return kExitBadInput;
  }

  try {
    BatchSimulator::check_environment();
    if (*run) {
      InputRecord record;
      const LoadedScenario loaded = load_scenario_file(scenario_path);
      return run_and_write(loaded.scenario, &loaded, record.files(), run_c, run_t, cmdline);
    }
    if (*cyc) {
      InputRecord record;
      Scenario s;
      std::vector<std::string> warnings;
      if (!vehicle_name.empty()) s.vehicle = load_vehicle_file(pgaccs::vehicle_file(vehicle_name), &warnings);
      for (const auto& w : warnings) fmt::print(stderr, "warning: {}\n", w);
      if (brakes == "hydraulic_only") s.vehicle.brakes.strategy = BrakeStrategy::HydraulicOnly;
      if (brakes == "regen_first") s.vehicle.brakes.strategy = BrakeStrategy::RegenFirst;
      s.cycle = fs::exists(cycle_name) ? load_cycle_csv(cycle_name) : builtin_cycle(cycle_name);
      s.name = s.cycle->name;
      s.road.x_m = s.cycle->grade_x_m;  // a cycle file's grade column, if it has one
      s.road.grade = s.cycle->grade;
      s.dt_s = dt_s;
      s.initial_soc = soc;
      s.controller.set_speed_mps = 200.0 / 3.6;
      s.controller.cycle_driver = driver;
      return run_and_write(s, nullptr, record.files(), cyc_c, cyc_t, cmdline);
    }
    if (*opt) return optimize(optimize_config, opt_c, opt_trace_every, cmdline);
    if (*tsc) return timestep(ts_files, ts, ts_c, cmdline);
    if (*plc) {
      if (!platoon_followers.empty() && plc->count("--followers") > 0) {
        throw InputError("platoon: give --followers N (copies of the first car) or --follower FILE, not both");
      }
      return platoon(platoon_path, platoon_copies, platoon_followers, platoon_threads, pl_c, pl_t, cmdline);
    }
    if (*base) return baselines(base_config, base_c, base_seeds, cmdline);
    if (*repro) {
      // A smoke run needs every optimiser to run, not twenty seeds of each.
      if (repro_quick && repro->count("--seeds") == 0) repro_seeds = 3;
      return reproduce(repro_c, repro_seeds, repro_pagmo_seeds, repro_no_report, repro_quick);
    }
    if (*man && man_random.count > 0) return random_maneuvers(man_random, man_c, cmdline);
    if (*man && (!man_random.classes.empty())) throw InputError("--class needs --random N");
    if (*man) return maneuvers(man_dir, man_c, cmdline);
    if (*valc) return validate(val_reference, val, val_c, cmdline, val_check);
    if (*vehicles_cmd) return list_vehicles();
    if (*cycles_cmd) return list_cycles();
    if (*sw) return sweep(sweep_path, sw_c, sweep_threads, sw_scheduler->count() ? std::optional(scheduler) : std::nullopt, sweep_batch);
    if (*plot) {
      const std::string out_dir = plot_c.out_dir.empty() ? out_file(plot_dir, "figures") : plot_c.out_dir;
      std::vector<std::string> args{"plot", "--out=" + out_dir};
      if (plot_c.force) args.emplace_back("--force");
      args.insert(args.end(), {"--", plot_dir});
      return run_python_module("pgaccs.cli", args, plot_c.quiet);
    }
    if (*cmp) {
      std::vector<std::string> args{"compare", "--out=" + cmp_c.out_dir};
      if (cmp_c.force) args.emplace_back("--force");
      args.insert(args.end(), {"--", cmp_a, cmp_b});
      return run_python_module("pgaccs.cli", args, cmp_c.quiet);
    }
  } catch (const InputError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 1;
  }
  return 0;
}

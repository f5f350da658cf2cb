#include "pgaccs/experiments/validation.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include "pgaccs/io/csv_table.h"
#include "pgaccs/io/errors.h"
#include "pgaccs/io/scenario_file.h"
#include "pgaccs/opt/search_space.h"
#include "pgaccs/scenario/drive_cycle.h"
#include "pgaccs/sim/simulator.h"
#include "pgaccs/units.h"

namespace pgaccs {
namespace {

namespace fs = std::filesystem;

double wh_per_mi(double energy_J, double distance_m) {
  return distance_m > 0.0 ? joule_to_wh(energy_J) / (distance_m / kMetresPerMile) : 0.0;
}

}  // namespace

std::vector<ValidationReferencePoint> load_validation_reference(const std::string& path) {
  const CsvTextTable t = read_csv_text_table(path);
  const std::size_t vehicle = t.required_column("vehicle"), cycle = t.required_column("cycle");
  const std::size_t wall = t.required_column("wall_Wh_per_mi"), row = t.required_column("source_row");
  const int groups = t.column("groups");
  const std::vector<std::string> cycles = builtin_cycle_names();
  std::vector<ValidationReferencePoint> points;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    ValidationReferencePoint p;
    p.vehicle = t.rows[r][vehicle];
    p.cycle = t.rows[r][cycle];
    if (p.vehicle.empty()) throw InputError(fmt::format("{}: column 'vehicle' is empty", t.where(r)));
    if (std::find(cycles.begin(), cycles.end(), p.cycle) == cycles.end()) {
      throw InputError(fmt::format("{}: column 'cycle' = '{}' is not a built-in cycle ({})", t.where(r), p.cycle,
                                   fmt::join(cycles, ", ")));
    }
    p.wall_Wh_per_mi = csv_number(t, r, wall);
    if (!(p.wall_Wh_per_mi > 10.0 && p.wall_Wh_per_mi < 5000.0)) {
      throw InputError(fmt::format("{}: column 'wall_Wh_per_mi' = {} must be in (10, 5000) Wh/mi", t.where(r),
                                   p.wall_Wh_per_mi));
    }
    // One measured value a point: a second would be judged as another point (the repeats of a test
    // are averaged into one row, as tools/make_epa_fleet.py does).
    for (std::size_t q = 0; q < points.size(); ++q) {
      if (points[q].vehicle == p.vehicle && points[q].cycle == p.cycle) {
        throw InputError(fmt::format("{}: {} on {} is given twice (also at line {}); average repeat tests into one row",
                                     t.where(r), p.vehicle, p.cycle, t.line_numbers[q]));
      }
    }
    p.source = fmt::format("{} row {}", fs::path(path).filename().string(), t.rows[r][row]);
    if (groups >= 0 && !t.rows[r][static_cast<std::size_t>(groups)].empty()) {
      const std::string& text = t.rows[r][static_cast<std::size_t>(groups)];
      for (std::size_t a = 0; a <= text.size();) {
        const std::size_t b = std::min(text.find('+', a), text.size());
        const std::string g = text.substr(a, b - a);
        if (g.empty() || g.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") != std::string::npos) {
          throw InputError(fmt::format("{}: column 'groups' = '{}' must be names of a-z, 0-9 and _ joined by '+'",
                                       t.where(r), text));
        }
        p.groups.push_back(g);
        a = b + 1;
      }
    }
    points.push_back(std::move(p));
  }
  return points;
}

bool ValidationResult::passed() const noexcept {
  if (rows.empty()) return false;
  return mean_abs_error_percent <= max_mean_abs_error_percent &&
         std::all_of(rows.begin(), rows.end(), [](const ValidationRow& r) { return r.within_bound; });
}

ValidationResult run_validation(const std::vector<ValidationReferencePoint>& reference, const ValidationOptions& o) {
  std::vector<ValidationReferencePoint> points;
  for (const std::string& v : o.vehicles) {
    if (std::none_of(reference.begin(), reference.end(), [&](const auto& p) { return p.vehicle == v; })) {
      throw InputError(fmt::format("vehicle '{}' has no reference result (the reference lists the vehicles it has)", v));
    }
  }
  for (const ValidationReferencePoint& p : reference) {
    if (o.vehicles.empty() || std::find(o.vehicles.begin(), o.vehicles.end(), p.vehicle) != o.vehicles.end()) {
      points.push_back(p);
    }
  }
  // Load every car first: a bad file is an input error before any run starts. Each file once,
  // for all its cycles (a car with two drive units builds its combined loss map as it loads).
  std::vector<Scenario> scenarios;
  std::map<std::string, VehicleParams> cars;
  for (const ValidationReferencePoint& p : points) {
    const fs::path file = fs::path(o.vehicles_dir) / (p.vehicle + ".toml");
    if (!fs::exists(file)) {
      throw InputError(fmt::format("{}: no vehicle file for '{}' ({})", file.string(), p.vehicle, p.source));
    }
    auto car = cars.find(p.vehicle);
    if (car == cars.end()) car = cars.emplace(p.vehicle, load_vehicle_file(file.string(), nullptr)).first;
    Scenario s;
    s.vehicle = car->second;
    s.cycle = builtin_cycle(p.cycle);
    s.name = p.vehicle + " " + p.cycle;
    s.dt_s = o.dt_s;
    s.initial_soc = o.initial_soc;
    s.controller.set_speed_mps = kmh_to_mps(200.0);
    scenarios.push_back(std::move(s));
  }
  ValidationResult result;
  if (o.dry_run) return result;
  result.max_error_percent = o.max_error_percent;
  result.max_mean_abs_error_percent = o.max_mean_abs_error_percent;
  result.rows.resize(points.size());
  parallel_for(points.size(), o.threads, [&](std::size_t i) {
    RunOptions ro;
    ro.record_trace = false;
    const Summary s = simulate(scenarios[i], ro).summary;
    ValidationRow& row = result.rows[i];
    row.vehicle = points[i].vehicle;
    row.cycle = points[i].cycle;
    row.source = points[i].source;
    row.groups = points[i].groups;
    row.model_battery_Wh_per_mi = wh_per_mi(s.energy.battery_chemical_J, s.distance_m);
    row.model_wall_Wh_per_mi = wh_per_mi(s.wall_energy_J(), s.distance_m);
    row.epa_wall_Wh_per_mi = points[i].wall_Wh_per_mi;
    row.epa_battery_Wh_per_mi = points[i].wall_Wh_per_mi * s.charger_efficiency;
    row.error_percent = 100.0 * (row.model_wall_Wh_per_mi / row.epa_wall_Wh_per_mi - 1.0);
    row.accessory_Wh_per_mi = wh_per_mi(s.energy.accessory_J, s.distance_m);
    row.cycle_tolerance_violation_s = s.cycle_tolerance_violation_s;
    row.within_bound = std::abs(row.error_percent) <= o.max_error_percent && s.cycle_tolerance_violation_s == 0.0;
  }, o.progress);
  // The whole set, each cycle and each group: the same statistics over their own rows.
  auto add = [](std::vector<SubsetError>& subsets, const std::string& name, double error_percent) {
    auto it = std::find_if(subsets.begin(), subsets.end(), [&](const SubsetError& b) { return b.name == name; });
    if (it == subsets.end()) it = subsets.insert(it, SubsetError{name});
    ++it->points;
    it->mean_error_percent += error_percent;
    it->mean_abs_error_percent += std::abs(error_percent);
    it->max_abs_error_percent = std::max(it->max_abs_error_percent, std::abs(error_percent));
  };
  std::vector<SubsetError> all;
  for (const ValidationRow& r : result.rows) {
    add(all, "all", r.error_percent);
    add(result.by_cycle, r.cycle, r.error_percent);
    for (const std::string& g : r.groups) add(result.by_group, g, r.error_percent);
  }
  for (std::vector<SubsetError>* subsets : {&all, &result.by_cycle, &result.by_group}) {
    for (SubsetError& b : *subsets) {
      b.mean_error_percent /= b.points;
      b.mean_abs_error_percent /= b.points;
    }
  }
  if (!all.empty()) {
    result.mean_error_percent = all.front().mean_error_percent;
    result.mean_abs_error_percent = all.front().mean_abs_error_percent;
    result.max_abs_error_percent = all.front().max_abs_error_percent;
  }
  return result;
}

std::string validation_csv(const ValidationResult& r) {
  std::string out =
      "vehicle,cycle,model_battery_Wh_per_mi,epa_battery_Wh_per_mi,model_wall_Wh_per_mi,epa_wall_Wh_per_mi,"
      "error_percent,cycle_tolerance_violation_s,within_bound,source,groups\n";
  for (const ValidationRow& row : r.rows) {
    out += fmt::format("{},{},{:.2f},{:.2f},{:.2f},{:.2f},{:.2f},{:.2f},{},{},{}\n", row.vehicle, row.cycle,
                       row.model_battery_Wh_per_mi, row.epa_battery_Wh_per_mi, row.model_wall_Wh_per_mi,
                       row.epa_wall_Wh_per_mi, row.error_percent, row.cycle_tolerance_violation_s,
                       row.within_bound ? "yes" : "no", row.source, fmt::join(row.groups, "+"));
  }
  return out;
}

nlohmann::json validation_json(const ValidationResult& r) {
  nlohmann::json rows = nlohmann::json::array();
  for (const ValidationRow& row : r.rows) {
    rows.push_back({{"vehicle", row.vehicle},
                    {"cycle", row.cycle},
                    {"model_battery_Wh_per_mi", row.model_battery_Wh_per_mi},
                    {"epa_battery_Wh_per_mi", row.epa_battery_Wh_per_mi},
                    {"model_wall_Wh_per_mi", row.model_wall_Wh_per_mi},
                    {"epa_wall_Wh_per_mi", row.epa_wall_Wh_per_mi},
                    {"error_percent", row.error_percent},
                    {"accessory_Wh_per_mi", row.accessory_Wh_per_mi},
                    {"cycle_tolerance_violation_s", row.cycle_tolerance_violation_s},
                    {"within_bound", row.within_bound},
                    {"source", row.source},
                    {"groups", row.groups}});
  }
  auto subsets = [](const std::vector<SubsetError>& list) {
    nlohmann::json out = nlohmann::json::array();
    for (const SubsetError& b : list) {
      out.push_back({{"name", b.name},
                     {"points", b.points},
                     {"mean_error_percent", b.mean_error_percent},
                     {"mean_abs_error_percent", b.mean_abs_error_percent},
                     {"max_abs_error_percent", b.max_abs_error_percent}});
    }
    return out;
  };
  return {{"rows", rows},
          {"by_cycle", subsets(r.by_cycle)},
          {"by_group", subsets(r.by_group)},
          {"mean_error_percent", r.mean_error_percent},
          {"mean_abs_error_percent", r.mean_abs_error_percent},
          {"max_abs_error_percent", r.max_abs_error_percent},
          {"bound_error_percent", r.max_error_percent},
          {"bound_mean_abs_error_percent", r.max_mean_abs_error_percent},
          {"points_within_bound", std::count_if(r.rows.begin(), r.rows.end(), [](const auto& x) { return x.within_bound; })},
          {"passed", r.passed()}};
}

}  // namespace pgaccs

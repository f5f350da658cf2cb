#include "pgaccs/scenario/drive_cycle.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <cctype>
#include <utility>
#include <vector>

#include "pgaccs/io/csv_table.h"
#include "pgaccs/io/errors.h"
#include "pgaccs/io/paths.h"
#include "pgaccs/units.h"

namespace pgaccs {
namespace {

struct Breakpoint {
  double t_s, v_kmh;
};

// UNECE R83 Annex 4a, Appendix 1, Table 1 (ECE-15), operations 1-26 as (t, v) corners.
// Operation 23 runs 32 -> 10 km/h at -0.86 m/s^2 after the 2 s gear change at 35 -> 32 km/h.
constexpr Breakpoint kEce15[] = {
    {0, 0},    {11, 0},   {15, 15},  {23, 15},  {25, 10},  {28, 0},   {49, 0},
    {54, 15},  {56, 15},  {61, 32},  {85, 32},  {93, 10},  {96, 0},   {117, 0},
    {122, 15}, {124, 15}, {133, 35}, {135, 35}, {143, 50}, {155, 50}, {163, 35},
    {176, 35}, {178, 32}, {185, 10}, {188, 0},  {195, 0}};

// Table 2 (EUDC).
constexpr Breakpoint kEudc[] = {
    {0, 0},     {20, 0},    {25, 15},   {27, 15},   {36, 35},   {38, 35},   {46, 50},  {48, 50},
    {61, 70},   {111, 70},  {119, 50},  {188, 50},  {201, 70},  {251, 70},  {286, 100},
    {316, 100}, {336, 120}, {346, 120}, {362, 80},  {370, 50},  {380, 0},   {400, 0}};

template <std::size_t N>
void append(const Breakpoint (&points)[N], double t_offset_s, std::vector<double>& t,
            std::vector<double>& v) {
  for (const auto& p : points) {
    const double ts = t_offset_s + p.t_s;
    if (!t.empty() && ts <= t.back()) continue;  // the shared corner of two joined cycles
    t.push_back(ts);
    v.push_back(kmh_to_mps(p.v_kmh));
  }
}

std::string upper(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::toupper(c); });
  return s;
}

}  // namespace

DriveCycle ece15() {
  std::vector<double> t, v;
  append(kEce15, 0.0, t, v);
  return {"ECE15", SpeedProfile(std::move(t), std::move(v)), {}, {}, {}};
}

DriveCycle eudc() {
  std::vector<double> t, v;
  append(kEudc, 0.0, t, v);
  return {"EUDC", SpeedProfile(std::move(t), std::move(v)), {}, {}, {}};
}

DriveCycle nedc() {
  std::vector<double> t, v;
  for (int k = 0; k < 4; ++k) append(kEce15, 195.0 * k, t, v);
  append(kEudc, 780.0, t, v);
  return {"NEDC", SpeedProfile(std::move(t), std::move(v)), {}, {}, {}};
}

namespace {

struct DataCycle {
  const char* name;
  const char* alias;
  const char* file;
  CycleTolerance tolerance;
};

constexpr double kMph_mps = 0.44704;
// EPA cycles: 40 CFR 1066.425(b), 2.0 mi/h within 1.0 s. UNECE: GTR 15 Annex 6, 2.0 km/h
// within 1.0 s (also used for the Artemis cycles, which have no regulation of their own).
const DataCycle kDataCycles[] = {
    {"UDDS", "FTP72", "udds.csv", {2.0 * kMph_mps, 1.0}},
    {"FTP75", "FTP-75", "ftp75.csv", {2.0 * kMph_mps, 1.0}},
    {"HWFET", "HWFE", "hwfet.csv", {2.0 * kMph_mps, 1.0}},
    {"US06", "US-06", "us06.csv", {2.0 * kMph_mps, 1.0}},
    {"WLTC3B", "WLTC", "wltc_3b.csv", {2.0 / 3.6, 1.0}},
    {"ARTEMIS_URBAN", "CADC_URBAN", "artemis_urban.csv", {2.0 / 3.6, 1.0}},
    {"ARTEMIS_RURAL", "CADC_RURAL", "artemis_rural.csv", {2.0 / 3.6, 1.0}},
    {"ARTEMIS_MOTORWAY_130", "CADC_MOTORWAY_130", "artemis_motorway_130.csv", {2.0 / 3.6, 1.0}},
};

}  // namespace

bool DriveCycle::within_tolerance(double t_s, double v_mps, std::size_t& cursor) const noexcept {
  double lo = 0.0, hi = 0.0;
  profile.range_mps(t_s - tolerance.time_s, t_s + tolerance.time_s, lo, hi, cursor);
  return v_mps >= lo - tolerance.speed_mps - 1e-9 && v_mps <= hi + tolerance.speed_mps + 1e-9;
}

std::vector<std::string> builtin_cycle_names() {
  std::vector<std::string> names{"NEDC", "ECE15", "EUDC"};
  for (const DataCycle& c : kDataCycles) names.emplace_back(c.name);
  return names;
}

std::vector<BuiltinCycleInfo> builtin_cycles() {
  const std::string unece = "UNECE R83 Annex 4a, Appendix 1 (built into pgaccs from the regulation's tables)";
  std::vector<BuiltinCycleInfo> out;
  for (const auto& [name, alias] : {std::pair{"NEDC", ""}, std::pair{"ECE15", "ECE-15"}, std::pair{"EUDC", ""}}) {
    const DriveCycle c = builtin_cycle(name);
    out.push_back({name, alias, c.duration_s(), c.distance_m(), unece});
  }
  for (const DataCycle& d : kDataCycles) {
    const std::string file = (std::filesystem::path(data_root()) / "data" / "cycles" / d.file).string();
    const DriveCycle c = builtin_cycle(d.name);
    // The file's own first two comment lines: the schedule's regulation and where it was taken from.
    std::string source;
    std::ifstream in(file);
    for (std::string line; std::getline(in, line) && line.rfind('#', 0) == 0;) {
      if (line.find("Source:") != std::string::npos || source.empty()) {
        source += (source.empty() ? "" : "; ") + line.substr(line.find_first_not_of("# "));
      }
    }
    out.push_back({d.name, d.alias, c.duration_s(), c.distance_m(), source});
  }
  return out;
}

DriveCycle builtin_cycle(const std::string& name) {
  const std::string n = upper(name);
  if (n == "NEDC") return nedc();
  if (n == "ECE15" || n == "ECE-15") return ece15();
  if (n == "EUDC") return eudc();
  for (const DataCycle& c : kDataCycles) {
    if (n == c.name || n == c.alias) {
      DriveCycle cycle = load_cycle_csv((std::filesystem::path(data_root()) / "data" / "cycles" / c.file).string());
      cycle.name = c.name;
      cycle.tolerance = c.tolerance;
      return cycle;
    }
  }
  throw InputError(fmt::format("unknown built-in drive cycle '{}' (known: {})", name, fmt::join(builtin_cycle_names(), ", ")));
}

SpeedProfile read_speed_columns(const CsvTable& table, const char* what) {
  const std::string& path = table.path;
  const int tc = table.column("time_s");
  int vc = table.column("speed_kmh");
  if (vc >= 0 && table.column("speed_mps") >= 0) {
    throw InputError(fmt::format("{}: give speed_kmh or speed_mps, not both", path));
  }
  const double scale = vc >= 0 ? 1.0 / kKmhPerMps : 1.0;
  if (vc < 0) vc = table.column("speed_mps");
  if (tc < 0 || vc < 0) {
    throw InputError(fmt::format(
        "{}: {} needs the columns 'time_s' and 'speed_kmh' (or 'speed_mps'); "
        "header has {}",
        path, what, fmt::join(table.header, ", ")));
  }
  std::vector<double> t, v;
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    const double ts = table.rows[r][tc], vs = table.rows[r][vc];
    if (r == 0 && ts < 0.0) {
      throw InputError(fmt::format("{}: time_s = {} must be >= 0", table.where(r), ts));
    }
    if (r > 0 && ts <= t.back()) {
      throw InputError(fmt::format("{}: time_s = {} goes backwards or repeats (previous row {})",
                                   table.where(r), ts, t.back()));
    }
    if (vs < 0.0 || vs * scale > kmh_to_mps(400.0) + 1e-12) {
      throw InputError(fmt::format("{}: {} = {} must be in [0, {}] (400 km/h)", table.where(r), table.header[vc], vs,
                                   vc == table.column("speed_kmh") ? 400.0 : kmh_to_mps(400.0)));
    }
    t.push_back(ts);
    v.push_back(vs * scale);
  }
  if (t.size() < 2) throw InputError(fmt::format("{}: {} needs at least two rows", path, what));
  return SpeedProfile(std::move(t), std::move(v));
}

DriveCycle load_cycle_csv(const std::string& path) {
  const CsvTable table = read_csv_table(path);
  for (const std::string& h : table.header) {
    // FASTSim's cycle files carry road_type (its own auxiliary-load class): read and not used.
    if (h != "time_s" && h != "speed_kmh" && h != "speed_mps" && h != "grade" && h != "road_type") {
      throw InputError(fmt::format("{}: unknown column '{}' (a drive cycle has time_s, speed_kmh or speed_mps, and "
                                   "optionally grade as rise over run; road_type is read and not used)",
                                   path, h));
    }
  }
  const int gc = table.column("grade");
  for (std::size_t r = 0; gc >= 0 && r < table.rows.size(); ++r) {
    if (!(std::abs(table.rows[r][gc]) <= 0.5)) {
      throw InputError(fmt::format("{}: grade = {} must be in [-0.5, 0.5] (rise over run: 0.05 is 5 %)", table.where(r),
                                   table.rows[r][gc]));
    }
  }
  DriveCycle cycle{path, read_speed_columns(table, "a drive cycle"), {}, {}, {}};
  const std::vector<double>& t = cycle.profile.times_s();
  if (gc >= 0) {
    // The grade of each row where the schedule stands then: the road under a car that follows it.
    // (The rows' times rise: one odometer reads them all, where distance_m(0, t) walks every row.)
    SpeedProfile::Odometer odometer(cycle.profile, 0.0);
    for (std::size_t r = 0; r < t.size(); ++r) {
      const double x = odometer.distance_m(t[r]);
      if (!cycle.grade_x_m.empty() && x <= cycle.grade_x_m.back()) {
        cycle.grade.back() = table.rows[r][gc];  // standing: the last grade given at this place
        continue;
      }
      cycle.grade_x_m.push_back(x);
      cycle.grade.push_back(table.rows[r][gc]);
    }
  }
  return cycle;
}

}  // namespace pgaccs

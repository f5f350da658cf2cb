#include "pgaccs/io/output.h"

#include <fmt/format.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <system_error>
#include <utility>
#include <vector>

#include "pgaccs/io/errors.h"
#include "pgaccs/units.h"

namespace pgaccs {

namespace {

// ".name.tmp.PID", the temporary name write_file_atomically uses (and the Python package).
bool is_stale_temporary(const std::filesystem::path& p) {
  const std::string name = p.filename().string();
  const auto at = name.rfind(".tmp.");
  if (name.empty() || name.front() != '.' || at == std::string::npos) return false;
  const std::string pid_text = name.substr(at + 5);
  if (pid_text.empty() || pid_text.size() > 10 || !std::all_of(pid_text.begin(), pid_text.end(), ::isdigit)) return false;
  const long pid = std::stol(pid_text);
  return pid != ::getpid() && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
}

}  // namespace

namespace {

constexpr const char* kManifest = ".pgaccs-outputs";
// What a run of each command writes, for directories written before manifests existed.
const char* const kKnownResults[] = {"summary.json",   "trace.csv",       "result.json",    "history.csv",
                                     "population.csv", "png_trace.csv",   "cc_trace.csv",   "imposed_trace.csv",
                                     "baselines.json", "convergence.csv", "maneuvers.json", "maneuvers.csv",
                                     "validation.json", "validation.csv", "results.csv",    "sweep.json",
                                     "report.md",      "comparison.csv"};

std::vector<std::filesystem::path> earlier_results(const std::filesystem::path& d) {
  namespace fs = std::filesystem;
  std::vector<fs::path> found;
  std::error_code ec;
  if (fs::exists(d / kManifest, ec)) {
    std::ifstream in(d / kManifest);
    std::string line;
    while (std::getline(in, line)) {
      if (line.empty() || line.find("..") != std::string::npos || line.front() == '/') continue;  // only inside
      if (fs::exists(d / line, ec)) found.push_back(d / line);
    }
    found.push_back(d / kManifest);
    return found;
  }
  for (const char* name : kKnownResults) {
    if (fs::exists(d / name, ec)) found.push_back(d / name);
  }
  return found;
}

}  // namespace

OutputDirectory prepare_output_directory(const std::string& dir, bool force) {
  namespace fs = std::filesystem;
  if (dir.empty() || dir == "-") {
    throw InputError(fmt::format("--out '{}': give a directory (outputs are files; there is no stdout form)", dir));
  }
  const fs::path d(dir);
  std::error_code ec;
  if (fs::exists(d, ec) && !fs::is_directory(d, ec)) {
    throw InputError(fmt::format("output directory {}: exists and is not a directory", d.string()));
  }
  if (fs::is_directory(d, ec)) {
    const std::vector<fs::path> earlier = earlier_results(d);
    if (!earlier.empty() && !force) {
      // The results by name (the list of them is not one).
      const std::size_t files = earlier.size() - (earlier.back().filename() == kManifest ? 1 : 0);
      throw InputError(fmt::format("output directory {}: holds the results of an earlier run ({}{}); add --force to "
                                   "replace them, or choose another --out",
                                   d.string(), fs::relative(earlier.front(), d).string(),
                                   files > 1 ? fmt::format(" and {} more", files - 1) : ""));
    }
    for (const fs::path& p : earlier) fs::remove(p, ec);
  }
  fs::create_directories(d, ec);
  if (ec) throw InputError(fmt::format("output directory {}: cannot be created ({})", d.string(), ec.message()));
  const fs::path probe = d / fmt::format(".pgaccs-write-test.tmp.{}", ::getpid());
  {
    std::ofstream out(probe, std::ios::binary | std::ios::trunc);
    out << "ok";
    out.flush();
    if (!out) {
      fs::remove(probe, ec);
      throw InputError(fmt::format("output directory {}: cannot be written (permissions? a read-only or full disk?)",
                                   d.string()));
    }
  }
  const auto started = fs::last_write_time(probe, ec);
  fs::remove(probe, ec);
  // What a killed run left behind: only our own temporary names, only of dead processes.
  for (auto it = fs::recursive_directory_iterator(d, fs::directory_options::skip_permission_denied, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    if (it.depth() > 3) it.disable_recursion_pending();
    if (it->is_regular_file(ec) && is_stale_temporary(it->path())) fs::remove(it->path(), ec);
  }
  return {d.string(), started};
}

void finish_output_directory(const OutputDirectory& out) {
  namespace fs = std::filesystem;
  std::error_code ec;
  std::vector<std::string> files;
  for (auto it = fs::recursive_directory_iterator(out.dir, fs::directory_options::skip_permission_denied, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    if (!it->is_regular_file(ec)) continue;
    const std::string name = it->path().filename().string();
    if (name.empty() || name.front() == '.') continue;
    if (fs::last_write_time(it->path(), ec) >= out.started) files.push_back(fs::relative(it->path(), out.dir).string());
  }
  std::sort(files.begin(), files.end());
  std::string text;
  for (const std::string& f : files) text += f + "\n";
  write_file_atomically((fs::path(out.dir) / kManifest).string(), text);
}

namespace {

// Where a file is written before it is renamed into place (the name is_stale_temporary knows).
std::filesystem::path temporary_for(const std::filesystem::path& target) {
  if (target.has_parent_path()) std::filesystem::create_directories(target.parent_path());
  return target.parent_path() / fmt::format(".{}.tmp.{}", target.filename().string(), ::getpid());
}

}  // namespace

void write_file_atomically(const std::string& path, const std::string& content) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path tmp = temporary_for(target);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(fmt::format("{}: cannot open for writing", tmp.string()));
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw std::runtime_error(fmt::format("{}: write failed (disk full?)", tmp.string()));
    }
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw std::runtime_error(fmt::format("{}: cannot rename into place: {}", path, ec.message()));
  }
}

std::string csv_cell(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + '"';
}

void append_fixed(std::string& out, double v, int decimals) {
  // std::to_chars is correctly rounded, as fmt's "{:.Nf}" is: the same characters (the test
  // holds this over a population of values) at half the cost, which a trace of a long run
  // (hundreds of thousands of rows of 36 columns) spends most of its writing time on.
  if (!std::isfinite(v)) {
    out += std::isnan(v) ? "nan" : (v > 0.0 ? "inf" : "-inf");
    return;
  }
  char buf[352];  // the widest fixed double: 309 integer digits, a sign, a point and up to 40 decimals
  const std::to_chars_result r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals);
  if (r.ec != std::errc{}) {
    out += fmt::format("{:.{}f}", v, decimals);  // more decimals than the buffer holds
    return;
  }
  out.append(buf, r.ptr);
}

namespace {

void append_int(std::string& out, int v) {
  char buf[16];
  const std::to_chars_result r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

constexpr const char* kTraceHeader =
    "t_s,x_m,v_kmh,accel_mps2,jerk_mps3,v_ref_kmh,accel_cmd_mps2,mode,action,png_state,gear,"
    "motor_torque_Nm,motor_speed_rpm,motor_power_W,battery_power_W,battery_current_A,ocv_V,soc,"
    "regen_force_N,hydraulic_force_N,brake_pressure_MPa,lead_detected,lead_x_m,lead_v_kmh,gap_m,"
    "desired_gap_m,needed_decel_mps2,accel_min_mps2,accel_max_mps2,warning,driver_state,aeb_stage,"
    "accel_saturated,torque_limited,battery_limited,hydraulic_saturated\n";

// One row, the columns in the header's order.
void append_trace_row(std::string& out, const TraceRow& r) {
  auto num = [&out](double v, int decimals) {
    append_fixed(out, v, decimals);
    out += ',';
  };
  auto integer = [&out](int v) {
    append_int(out, v);
    out += ',';
  };
  auto text = [&out](const char* v) {
    out += v;
    out += ',';
  };
  num(r.t_s, 6);
  num(r.x_m, 6);
  num(mps_to_kmh(r.v_mps), 6);
  num(r.accel_mps2, 6);
  num(r.jerk_mps3, 6);
  num(mps_to_kmh(r.v_ref_mps), 6);
  num(r.accel_cmd_mps2, 6);
  text(to_string(r.mode));
  text(to_string(r.action));
  integer(r.png_phase);
  integer(r.gear);
  num(r.motor_torque_Nm, 6);
  num(radps_to_rpm(r.motor_speed_radps), 3);
  num(r.motor_power_W, 3);
  num(r.battery_power_W, 3);
  num(r.battery_current_A, 6);
  num(r.ocv_V, 6);
  num(r.soc, 9);
  num(r.regen_force_N, 3);
  num(r.hydraulic_force_N, 3);
  num(r.brake_pressure_MPa, 6);
  integer(r.lead_detected);
  num(r.lead_x_m, 6);
  num(mps_to_kmh(r.lead_v_mps), 6);
  num(r.gap_m, 6);
  num(r.desired_gap_m, 6);
  num(r.needed_decel_mps2, 6);
  num(r.accel_min_mps2, 3);
  num(r.accel_max_mps2, 3);
  integer(r.warning);
  integer(r.driver_state);
  integer(r.aeb_stage);
  integer(r.accel_saturated);
  integer(r.torque_limited);
  integer(r.battery_limited);
  append_int(out, r.hydraulic_saturated);
  out += '\n';
}

}  // namespace

std::string trace_csv(const std::vector<TraceRow>& trace) {
  std::string out;
  out.reserve(64 + trace.size() * 380);
  out += kTraceHeader;
  for (const TraceRow& row : trace) append_trace_row(out, row);
  return out;
}

TraceCsvFile::TraceCsvFile(std::string path) : path_(std::move(path)), tmp_(temporary_for(path_).string()) {
  out_.open(tmp_, std::ios::binary | std::ios::trunc);
  if (!out_) throw std::runtime_error(fmt::format("{}: cannot open for writing", tmp_));
  buffer_.reserve(kFlushBytes + 1024);
  buffer_ += kTraceHeader;
}

TraceCsvFile::~TraceCsvFile() {
  if (committed_) return;
  out_.close();
  std::error_code ec;
  std::filesystem::remove(tmp_, ec);  // an abandoned trace leaves nothing behind
}

void TraceCsvFile::add(const TraceRow& row) {
  if (!out_.is_open()) throw std::logic_error(fmt::format("{}: a row after close()", tmp_));
  append_trace_row(buffer_, row);
  if (buffer_.size() >= kFlushBytes) flush();
}

void TraceCsvFile::flush() {
  out_.write(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
  buffer_.clear();
  if (!out_) throw std::runtime_error(fmt::format("{}: write failed (disk full?)", tmp_));
}

void TraceCsvFile::close() {
  if (!out_.is_open()) return;
  flush();
  out_.close();
  if (!out_) throw std::runtime_error(fmt::format("{}: write failed (disk full?)", tmp_));
  std::string().swap(buffer_);
}

void TraceCsvFile::commit() {
  close();
  std::error_code ec;
  std::filesystem::rename(tmp_, path_, ec);
  if (ec) throw std::runtime_error(fmt::format("{}: cannot rename into place: {}", path_, ec.message()));
  committed_ = true;
}

namespace {

nlohmann::json finite_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace

nlohmann::json summary_json(const Summary& s) {
  const EnergyLedger& e = s.energy;
  nlohmann::json j;
  j["duration_s"] = s.duration_s;
  j["distance_m"] = s.distance_m;
  j["mean_speed_kmh"] = mps_to_kmh(s.mean_speed_mps);
  j["end_speed_kmh"] = mps_to_kmh(s.end_speed_mps);
  j["soc_start"] = s.soc_start;
  j["soc_end"] = s.soc_end;
  j["soc_cost"] = s.soc_cost();
  j["soc_min"] = s.soc_min;
  j["soc_max"] = s.soc_max;
  j["battery_energy_out_Wh"] = joule_to_wh(e.battery_out_J);
  j["battery_energy_in_Wh"] = joule_to_wh(e.battery_in_J);
  j["battery_energy_net_Wh"] = joule_to_wh(e.battery_net_J());
  j["regen_recovered_Wh"] = joule_to_wh(e.battery_in_J);
  j["consumption_Wh_per_km"] = s.wh_per_km();
  // Chemical energy (what the cells gave, their own losses included) and what the wall would give
  // back through the charger; MPGe with the EPA's 33.705 kWh per gallon of gasoline.
  const double km = s.distance_m / 1e3, mi = s.distance_m / kMetresPerMile;
  const double wall_Wh = joule_to_wh(s.wall_energy_J()), cells_Wh = joule_to_wh(e.battery_chemical_J);
  j["battery_energy_Wh"] = cells_Wh;
  j["battery_Wh_per_km"] = km > 0.0 ? finite_or_null(cells_Wh / km) : nlohmann::json(nullptr);
  j["battery_Wh_per_mi"] = mi > 0.0 ? finite_or_null(cells_Wh / mi) : nlohmann::json(nullptr);
  j["charger_efficiency"] = s.charger_efficiency;
  j["wall_energy_Wh"] = wall_Wh;
  j["wall_Wh_per_km"] = km > 0.0 ? finite_or_null(wall_Wh / km) : nlohmann::json(nullptr);
  j["wall_Wh_per_mi"] = mi > 0.0 ? finite_or_null(wall_Wh / mi) : nlohmann::json(nullptr);
  j["wall_mpge"] = mi > 0.0 && wall_Wh > 0.0 ? finite_or_null(kWhPerGallonGasolineEquivalent / (wall_Wh / mi)) : nlohmann::json(nullptr);
  j["energy_J"] = {{"battery_chemical", e.battery_chemical_J}, {"battery_loss", e.battery_loss_J},
                   {"battery_out", e.battery_out_J},           {"battery_in", e.battery_in_J},
                   {"motor_loss", e.motor_loss_J},             {"shaft_work", e.shaft_work_J},
                   {"gear_loss", e.gear_loss_J},               {"wheel_work", e.wheel_work_J},
                   {"rolling_resistance", e.roll_J},           {"aerodynamic_drag", e.aero_J},
                   {"grade", e.grade_J},                       {"hydraulic_brake", e.hydraulic_J},
                   {"accessory", e.accessory_J},               {"impact", e.impact_J},
                   {"kinetic_start", e.kinetic_start_J},       {"kinetic_end", e.kinetic_end_J}};
  j["energy_balance_residual"] = s.energy_balance_residual();
  j["rms_jerk_mps3"] = s.rms_jerk_mps3;
  j["max_abs_jerk_mps3"] = s.max_abs_jerk_mps3;
  j["rms_accel_mps2"] = s.rms_accel_mps2;
  j["rms_speed_error_kmh"] = mps_to_kmh(s.rms_speed_error_mps);
  j["max_abs_speed_error_kmh"] = mps_to_kmh(s.max_abs_speed_error_mps);
  j["min_gap_m"] = finite_or_null(s.min_gap_m);
  j["min_time_to_collision_s"] = finite_or_null(s.min_ttc_s);
  j["collision"] = s.collision;
  j["safety"] = {{"collision", s.collision},
                 {"collision_time_s", finite_or_null(s.collision_time_s)},
                 {"impact_speed_kmh", mps_to_kmh(s.impact_speed_mps)},
                 {"first_warning_time_s", finite_or_null(s.first_warning_time_s)},
                 {"warning_lead_time_s", finite_or_null(s.warning_lead_time_s)},
                 {"closest_approach_time_s", finite_or_null(s.closest_approach_time_s)},
                 {"takeover_requests", s.takeover_requests},
                 {"aeb_activations", s.aeb_activations},
                 {"peak_needed_decel_mps2", s.peak_needed_decel_mps2},
                 {"peak_decel_mps2", s.peak_decel_mps2},
                 {"min_gap_m", finite_or_null(s.min_gap_m)},
                 {"min_time_to_collision_s", finite_or_null(s.min_ttc_s)}};
  j["stop_reason"] = to_string(s.stop_reason);
  j["cycle_tolerance_violation_s"] = s.cycle_tolerance_violation_s;
  j["time_in_mode_s"] = {{"ACC", s.time_acc_s}, {"CC", s.time_cc_s},       {"PnG", s.time_png_s},
                         {"cycle", s.time_cycle_s}, {"off", s.time_off_s}};
  j["time_in_action_s"] = {{"drive", s.time_drive_s}, {"brake", s.time_brake_s},
                           {"slide", s.time_slide_s}, {"hold", s.time_hold_s}};
  j["glide_action_s"] = {{"drive", s.glide_drive_s}, {"slide", s.glide_slide_s}, {"brake", s.glide_brake_s}};
  j["pulses"] = s.pulses;
  j["gear_shifts"] = s.gear_shifts;
  j["steps"] = s.steps;
  j["limited_steps"] = {{"battery_power", s.battery_limited_steps},
                        {"motor_torque", s.torque_limited_steps},
                        {"hydraulic_pressure", s.hydraulic_saturated_steps}};
  return j;
}

nlohmann::json scenario_json(const Scenario& s) {
  const auto& v = s.vehicle;
  const char* shift = v.shift.strategy == ShiftStrategy::EfficiencyOptimal ? "efficiency_optimal"
                      : v.shift.strategy == ShiftStrategy::SpeedSchedule   ? "speed_schedule"
                                                                           : "fixed";
  nlohmann::json j;
  j["name"] = s.name;
  j["vehicle"] = v.name;
  j["dt_s"] = s.dt_s;
  j["brakes"] = v.brakes.strategy == BrakeStrategy::RegenFirst ? "regen_first" : "hydraulic_only";
  j["shift"] = shift;
  j["cruise"] = s.controller.cruise == CruiseMode::PulseAndGlide ? "png" : "cc";
  j["set_speed_kmh"] = mps_to_kmh(s.controller.set_speed_mps);
  j["drive_cycle"] = s.cycle ? nlohmann::json(s.cycle->name) : nlohmann::json(nullptr);
  j["inverter_on_at_zero_torque"] = v.motor.inverter_on_at_zero_torque;
  j["motor_drag_with_inverter_off"] = v.motor.drag_with_inverter_off == ZeroTorqueDrag::SpinLosses ? "spin_losses" : "none";
  j["road_load"] = v.body.road_load.model == RoadLoadModel::Coastdown ? "coastdown" : "physical";
  j["mode_switch"] = s.controller.mode_switch.strategy == ModeSwitchStrategy::SafeHandover ? "safe_handover" : "paper_table_ii";
  j["acc_law"] = s.controller.acc.law == AccLaw::Approach ? "approach" : "paper_cth";
  return j;
}

}  // namespace pgaccs

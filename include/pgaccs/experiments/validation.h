#pragma once
/// @file
/// `pgaccs validate`: the vehicle library (vehicles/) driven on UDDS and HWFET and compared with
/// the EPA's unadjusted dynamometer results (data/validation/), per vehicle and cycle, at the
/// wall and at the battery. No per-vehicle correction: every parameter of a car file comes from
/// public data or a physical model, never from the result it is compared with (docs/validation.md).

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace pgaccs {

/// One measured result: a vehicle file's name, a built-in cycle and the EPA's wall energy.
struct ValidationReferencePoint {
  std::string vehicle;  ///< vehicles/<vehicle>.toml
  std::string cycle;    ///< a built-in cycle name (UDDS, HWFET)
  double wall_Wh_per_mi = 0.0;
  std::string source;  ///< where the number comes from (the data file's row)
};

/// Reads a reference CSV: comment lines (#), then a header with vehicle, cycle, wall_Wh_per_mi and
/// source_row (extra columns are kept out). @throws InputError naming file, line, column and value
[[nodiscard]] std::vector<ValidationReferencePoint> load_validation_reference(const std::string& path);

struct ValidationOptions {
  std::string vehicles_dir;            ///< where <vehicle>.toml files are
  std::vector<std::string> vehicles;   ///< only these (empty: every vehicle of the reference)
  double initial_soc = 0.9;            ///< a charge-depleting test starts full
  double dt_s = 0.01;
  double max_error_percent = 5.0;      ///< bound on each point's wall-energy error
  double max_mean_abs_error_percent = 3.0;
  int threads = 0;                     ///< 0: all cores; results do not depend on it
  bool dry_run = false;                ///< load and check every input, run nothing
};

struct ValidationRow {
  std::string vehicle, cycle, source;
  double model_battery_Wh_per_mi = 0.0;  ///< net energy out of the pack
  double model_wall_Wh_per_mi = 0.0;     ///< battery / charger efficiency
  double epa_wall_Wh_per_mi = 0.0;
  double epa_battery_Wh_per_mi = 0.0;    ///< EPA wall x the car's charger efficiency
  double error_percent = 0.0;            ///< model wall against EPA wall
  double accessory_Wh_per_mi = 0.0;      ///< the accessory load's share of the model's battery energy
  double cycle_tolerance_violation_s = 0.0;
  bool within_bound = false;
};

/// The bias of one cycle over every vehicle: a cycle-dependent miss (town against highway) is a
/// model's signature that a mean over both cycles hides.
struct CycleBias {
  std::string cycle;
  int points = 0;
  double mean_error_percent = 0.0;
  double mean_abs_error_percent = 0.0;
};

struct ValidationResult {
  std::vector<ValidationRow> rows;
  std::vector<CycleBias> by_cycle;  ///< in the order the cycles first appear in the reference
  double mean_error_percent = 0.0;
  double mean_abs_error_percent = 0.0;
  double max_abs_error_percent = 0.0;
  double max_error_percent = 0.0, max_mean_abs_error_percent = 0.0;  ///< the bounds used
  [[nodiscard]] bool passed() const noexcept;
};

/// Runs every selected point (in parallel, same numbers on any thread count).
/// @throws InputError for a vehicle of `options.vehicles` without a reference or a file
[[nodiscard]] ValidationResult run_validation(const std::vector<ValidationReferencePoint>& reference,
                                              const ValidationOptions& options);

[[nodiscard]] std::string validation_csv(const ValidationResult& r);
[[nodiscard]] nlohmann::json validation_json(const ValidationResult& r);

}  // namespace pgaccs

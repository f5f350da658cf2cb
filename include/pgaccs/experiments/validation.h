#pragma once
/// @file
/// `pgaccs validate`: the vehicle library (vehicles/) driven on UDDS and HWFET and compared with
/// the EPA's unadjusted dynamometer results (data/validation/), per vehicle and cycle, at the
/// wall and at the battery. No per-vehicle correction: every parameter of a car file comes from
/// public data or a physical model, never from the result it is compared with (docs/validation.md).

#include <nlohmann/json.hpp>
#include <functional>
#include <string>
#include <vector>

namespace pgaccs {

/// One measured result: a vehicle file's name, a built-in cycle and the EPA's wall energy.
struct ValidationReferencePoint {
  std::string vehicle;  ///< vehicles/<vehicle>.toml
  std::string cycle;    ///< a built-in cycle name (UDDS, HWFET)
  double wall_Wh_per_mi = 0.0;
  std::string source;  ///< where the number comes from (the data file's row)
  std::vector<std::string> groups;  ///< subsets it belongs to (optional column `groups`, names joined by '+')
};

/// Reads a reference CSV: comment lines (#), then a header with vehicle, cycle, wall_Wh_per_mi and
/// source_row, and optionally groups (names of [a-z0-9_] joined by '+'; other columns are kept out). @throws InputError naming file, line, column and value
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
  /// Called as runs finish with the runs done and all of them (one per vehicle and cycle); null for none.
  std::function<void(std::size_t done, std::size_t all)> progress;
};

struct ValidationRow {
  std::string vehicle, cycle, source;
  double model_battery_Wh_per_mi = 0.0;  ///< net energy out of the pack
  double model_wall_Wh_per_mi = 0.0;     ///< battery / charger efficiency
  double epa_wall_Wh_per_mi = 0.0;
  double epa_battery_Wh_per_mi = 0.0;    ///< EPA wall x the car's charger efficiency
  std::vector<std::string> groups;
  double error_percent = 0.0;            ///< model wall against EPA wall
  double accessory_Wh_per_mi = 0.0;      ///< the accessory load's share of the model's battery energy
  double cycle_tolerance_violation_s = 0.0;
  bool within_bound = false;
};

/// The errors over a subset of the points: one cycle over every vehicle (a town/highway split is a
/// model's signature that a mean over both hides), or one group of the reference (the library's
/// cars within the whole EPA list, the two-unit cars).
struct SubsetError {
  std::string name;
  int points = 0;
  double mean_error_percent = 0.0;
  double mean_abs_error_percent = 0.0;
  double max_abs_error_percent = 0.0;
};

struct ValidationResult {
  std::vector<ValidationRow> rows;
  std::vector<SubsetError> by_cycle;  ///< in the order the cycles first appear in the reference
  std::vector<SubsetError> by_group;  ///< in the order the groups first appear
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

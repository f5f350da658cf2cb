#pragma once
/// @file
/// The shipped library, by name: vehicles (DATA/vehicles/NAME.toml) and built-in drive cycles,
/// so that a user can say `--vehicle nissan_leaf_40kwh_2022` or `preset = "bmw_i4_edrive40_2022"`
/// wherever a vehicle file is accepted, and list what there is (`pgaccs vehicles`, `pgaccs cycles`).

#include <string>
#include <vector>

namespace pgaccs {

struct LibraryVehicle {
  std::string name;         ///< the file's stem, as a preset or --vehicle takes it
  std::string path;         ///< DATA/vehicles/NAME.toml
  std::string description;  ///< the file's `description` (or its first comment line)
  std::string source;       ///< its first comment line: where the numbers come from
};

/// Every vehicle file of the library, by name (base files that only other files extend are left out).
[[nodiscard]] std::vector<LibraryVehicle> library_vehicles();

/// `name_or_path` as a vehicle file: an existing file as it is, else the library vehicle of that name.
/// @throws InputError naming the value and listing the library's names
[[nodiscard]] std::string vehicle_file(const std::string& name_or_path);

/// Built-in drive cycles: builtin_cycles() in pgaccs/scenario/drive_cycle.h.

}  // namespace pgaccs

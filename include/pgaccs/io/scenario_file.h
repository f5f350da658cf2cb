#pragma once
/// @file
/// Scenario and vehicle files (TOML, documented key by key in docs/scenario-format.md). Every
/// value is checked once, here: a wrong type, an unknown key or a value out of its range throws
/// InputError naming file, line, key and value and the allowed range.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pgaccs/io/paths.h"
#include "pgaccs/scenario/scenario.h"

namespace pgaccs {

struct LoadedScenario {
  Scenario scenario;
  std::vector<std::string> warnings;  ///< suspicious but legal input (shown by the CLI)
};

/// @throws InputError
[[nodiscard]] LoadedScenario load_scenario_file(const std::string& path);
/// The same from text; relative data-file paths resolve against base_dir.
/// @throws InputError
/// Every key the loader reads for this scenario text, with the value it uses: the text's own, or
/// the default (or the vehicle file's). {"vehicle.mass_kg": 1458.0, ...}; how Python reads defaults.
/// @throws InputError as load_scenario_text
[[nodiscard]] nlohmann::json scenario_key_values(const std::string& text, const std::string& source_name,
                                                 const std::string& base_dir);

[[nodiscard]] LoadedScenario load_scenario_text(const std::string& text, const std::string& source_name,
                                                const std::string& base_dir = ".");

/// A vehicle file alone (the [vehicle] table's keys at top level).
/// @throws InputError
/// The scenario `text` that stands at `path`, with dotted-key overrides set (one parse; sweeps).
[[nodiscard]] LoadedScenario load_scenario_with_overrides(const std::string& text, const std::string& path,
                                                          const nlohmann::json& overrides);

[[nodiscard]] VehicleParams load_vehicle_file(const std::string& path,
                                              std::vector<std::string>* warnings = nullptr);

/// Motor loss map from a long-format CSV: columns torque_Nm, speed_rpm (or speed_radps), and
/// loss_W, or efficiency (converted to loss). The points must fill a torque x speed grid.
/// @throws InputError
[[nodiscard]] LossMap load_motor_map_csv(const std::string& path);


}  // namespace pgaccs

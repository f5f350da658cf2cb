#pragma once
/// @file
/// The maneuver suite (scenarios/maneuvers/): car-following maneuvers built from public protocols
/// (Euro NCAP car-to-car rear, UN R157 Annex 5, ISO 15622, openpilot's longitudinal tests), each
/// with its expected outcome. Every maneuver is run with the bare ACC (no warning, driver or AEB)
/// and with the safety layers on, and classified from kinematics as inside or beyond the ACC's
/// authority (docs/safety.md).

#include <array>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "pgaccs/io/maneuver_file.h"
#include "pgaccs/scenario/scenario.h"
#include "pgaccs/sim/simulator.h"

namespace pgaccs {

/// The threat of a maneuver from kinematics: the least constant deceleration (reached at the
/// ACC's jerk limit) that avoids contact when applied from the moment the threat begins (the
/// vehicle first seen by the sensor, or a seen vehicle starting to brake), from the ego's state
/// then, with the vehicle moving as scripted. Inside the authority when it is no more than the
/// ACC's deceleration limit at that speed. The classification: inside the authority when braking
/// with the ACC's whole authority (jerk-limited, its deceleration limit growing as the speed
/// falls) from that moment avoids contact.
struct KinematicThreat {
  bool any = false;           ///< some vehicle was ever seen ahead
  std::string vehicle;
  double start_time_s = 0.0;
  double ego_speed_mps = 0.0;
  double gap_m = 0.0;
  double needed_decel_mps2 = 0.0;   ///< +infinity when no deceleration avoids contact
  double authority_decel_mps2 = 0.0;  ///< at the ego's speed then
  bool inside_authority = true;
  [[nodiscard]] bool inside() const noexcept { return !any || inside_authority; }
};

/// Classifies a scenario by replaying it with the bare ACC.
[[nodiscard]] KinematicThreat classify_threat(const Scenario& s);

/// The scenario with the safety layers set: warning, driver model, AEB on or off.
[[nodiscard]] Scenario with_safety_layers(const Scenario& s, bool warning, bool driver, bool aeb);

struct VariantOutcome {
  bool contact = false;
  double impact_speed_mps = 0.0;
  double min_gap_m = 0.0;
  double min_ttc_s = 0.0;
  bool warned = false;
  double warning_lead_time_s = 0.0;  ///< NaN without a warning
  double rest_gap_m = 0.0;           ///< gap at the end when the ego is at rest, else NaN
  double peak_decel_mps2 = 0.0;
};

/// The car's own per-step jerk (docs/safety.md, "Jerk"): its largest, and its largest excess over the
/// ISO 15622 jerk at that speed outside the documented allowances (the standstill instant, a step
/// into or out of the slide band of eq. 20, a cut of the drive for braking, the motor at a limit,
/// a pulse-and-glide phase switch), until any contact.
struct CarJerk {
  double max_mps3 = 0.0;
  double excess_mps3 = 0.0;
};

/// Runs a scenario with the given layers; `jerk`, if given, gets the car's own jerk.
[[nodiscard]] VariantOutcome run_variant(const Scenario& s, bool warning, bool driver, bool aeb,
                                         CarJerk* jerk = nullptr);

/// run_variant(s, false, false, false, jerk) and classify_threat(s) from one run of the bare ACC
/// (the classification replays that same run): the same outcome and the same threat.
[[nodiscard]] VariantOutcome run_bare_classified(const Scenario& s, KinematicThreat& threat, CarJerk* jerk = nullptr);

struct ManeuverResult {
  ManeuverFile file;
  std::string name;
  KinematicThreat threat;
  VariantOutcome acc;       ///< bare ACC
  VariantOutcome warning;   ///< take-over request on (nobody acts on it)
  VariantOutcome driver;    ///< warning and driver model
  VariantOutcome aeb;       ///< AEB alone
  VariantOutcome all;       ///< warning, driver and AEB
  bool pass = false;
  std::string verdict;      ///< why it passed or failed
};

/// Runs every maneuver file (in parallel over the files; the order of the results is the order of
/// the files).
[[nodiscard]] std::vector<ManeuverResult> run_maneuvers(const std::vector<std::string>& files,
                                                        const std::function<void(const std::string&)>& progress = {});

/// The maneuver files of a directory, sorted by name.
[[nodiscard]] std::vector<std::string> maneuver_files(const std::string& dir);

/// One row per maneuver (docs/outputs.md).
[[nodiscard]] std::string maneuvers_csv(const std::vector<ManeuverResult>& results);
[[nodiscard]] nlohmann::json maneuvers_json(const std::vector<ManeuverResult>& results);

}  // namespace pgaccs

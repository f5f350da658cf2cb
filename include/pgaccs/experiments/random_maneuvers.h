#pragma once
/// @file
/// Random maneuvers (`pgaccs maneuvers --random N --seed S`, docs/safety.md): seeded random
/// car-following scenarios across documented classes, each classified from kinematics as inside or
/// beyond the ACC's authority (classify_threat), run with the bare ACC and with every safety layer,
/// and judged: inside the authority the bare ACC must not touch; beyond it a warning must come and
/// the layers must lower the impact (or avoid it). A failing scenario is written out as a maneuver
/// file, so that `pgaccs maneuvers --dir DIR/failures` replays it.

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pgaccs/experiments/maneuvers.h"

namespace pgaccs {

/// The classes, in the order they are drawn in: gentle, hard_brake, cut_in, cut_out, stop_and_go,
/// dropout, grade, low_mu, latency_noise.
[[nodiscard]] const std::vector<std::string>& random_maneuver_classes();

/// Scenario number `index` of the run with `seed`, as the text of a maneuver file. Its class is
/// classes[index % classes.size()] (of `classes`, all when empty); the same (seed, index, classes)
/// give the same text on any machine.
[[nodiscard]] std::string random_maneuver_toml(std::uint64_t seed, std::uint64_t index,
                                               const std::vector<std::string>& classes = {});

struct RandomManeuverResult {
  std::uint64_t index = 0;
  std::string maneuver_class;
  std::string toml;       ///< the maneuver file (its [expect] says what the judgement expected)
  KinematicThreat threat;
  VariantOutcome acc;     ///< the bare ACC
  VariantOutcome all;     ///< warning, driver model and AEB
  CarJerk car_jerk;       ///< the bare ACC's car: its per-step jerk and excess over the allowances
  bool pass = false;
  std::string verdict;
};

struct RandomManeuverOptions {
  std::uint64_t count = 1000;
  std::uint64_t seed = 1;
  std::vector<std::string> classes;  ///< empty: all
  int threads = 0;
  std::function<void(std::uint64_t done, std::uint64_t all)> progress;
};

/// Generates, classifies, runs and judges `count` scenarios (in parallel; results in index order,
/// the same on any number of threads). @throws InputError for an unknown class
[[nodiscard]] std::vector<RandomManeuverResult> run_random_maneuvers(const RandomManeuverOptions& o);

/// Counts per class: scenarios, inside, contacts inside, beyond, warned, contacts, failures.
[[nodiscard]] nlohmann::json random_maneuvers_json(const std::vector<RandomManeuverResult>& results);

/// random.csv: one row per scenario (docs/outputs.md).
[[nodiscard]] std::string random_maneuvers_csv(const std::vector<RandomManeuverResult>& results);

}  // namespace pgaccs

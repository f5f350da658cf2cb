#pragma once
/// @file
/// `pgaccs reproduce`: every experiment of the paper (model spec §4: A1, A2, B, C, D), the baseline study
/// and a sensitivity study, with their traces and one summary.json from which the report is drawn.

#include <functional>
#include <nlohmann/json.hpp>
#include <string>

namespace pgaccs {

struct ReproduceOptions {
  std::string out_dir = "out/paper";
  std::string data_root;  ///< where scenarios/ and experiments/ are
  int seeds = 20;         ///< IGPSO seeds in the baseline study
  int pagmo_seeds = 3;    ///< seeds for each pagmo algorithm
  /// Same pipeline on coarser numbers (search at dt = 0.05 s, grid steps doubled, a 2 x 2
  /// sensitivity): for smoke tests, not for reading.
  bool quick = false;
  std::function<void(const std::string&)> progress;  ///< a stage begins (kReproduceStages of them)
  /// Within the long stages: done of all, in the unit named: trips for the baselines (the grid's
  /// and each run's budget), optimisations for the sensitivity, points (car, speed, glide state)
  /// for the real cars, runs for validation.
  std::function<void(std::size_t done, std::size_t all, const char* unit)> count;
};

/// The stages reproduce_paper announces through ReproduceOptions::progress (A1 to the strings of cars).
inline constexpr int kReproduceStages = 12;

/// Runs everything, writes the traces under out_dir and returns (and writes) summary.json.
/// Deterministic: two runs give identical summary.json.
nlohmann::json reproduce_paper(const ReproduceOptions& o);

}  // namespace pgaccs

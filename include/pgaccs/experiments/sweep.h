#pragma once
/// @file
/// Sweeps (`pgaccs sweep SWEEP.toml --out DIR`, docs/sweep-format.md): a base scenario or PnG
/// optimisation plus axes, each any key of the base by its dotted path, as lists or ranges; the
/// points as a full factorial, or seeded random or Latin-hypercube samples. Each point is the
/// base with its values set, validated by the same loader as a file. Points run in parallel; each
/// finished point is kept in DIR/points/, so a killed sweep rerun with the same command skips the
/// points already done and ends with the same table, byte for byte. The table is results.csv:
/// one row per point, every axis value and every figure of the point's summary.

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pgaccs/io/output.h"
#include "pgaccs/io/sweep_file.h"

namespace pgaccs {

/// One point: its index and its value on each axis (in axis order).
struct SweepPoint {
  int index = 0;
  std::vector<nlohmann::json> values;
  [[nodiscard]] nlohmann::json overrides(const SweepSpec& s) const;  ///< {"dotted.key": value}
};

/// Every point of the design, in order; deterministic in the seed.
[[nodiscard]] std::vector<SweepPoint> sweep_points(const SweepSpec& s);

/// Runs one point: its row (index, axis values, figures) as JSON, or with "error" set when the
/// point's input is refused (the others still run). Optional per-point outputs go into `dir`.
[[nodiscard]] nlohmann::json run_sweep_point(const SweepSpec& s, const SweepPoint& p, const std::string& dir = {});

/// Runs several points: the rows run_sweep_point gives, one per point, in order. Scenario points
/// that want only their summary run together in the batch engine's SIMD lanes (those that share
/// a car, step and controller; docs/batch-engine.md), the others one by one.
[[nodiscard]] std::vector<nlohmann::json> run_sweep_points(const SweepSpec& s, const std::vector<const SweepPoint*>& points,
                                                           const std::string& dir = {});

struct SweepOptions {
  std::string out_dir;
  int threads = 0;
  /// (points done, points in all, points skipped because done before)
  std::function<void(std::size_t, std::size_t, std::size_t)> progress;
};

struct SweepOutcome {
  std::size_t points = 0, run = 0, resumed = 0, failed = 0;
};

/// Runs every point not already in out_dir/points (from an earlier, interrupted run of the same
/// spec), then writes results.csv and sweep.json. @throws InputError when out_dir holds points
/// of another spec
SweepOutcome run_sweep(const SweepSpec& s, const SweepOptions& o);

/// Makes `dir` ready for the sweep `s` before any point runs. The same sweep again (finished or
/// interrupted) keeps its points and rebuilds its table; `force` starts over; a directory of
/// another run is refused as prepare_output_directory refuses it.
/// @throws InputError naming the directory, or a kept file (sweep.json, a point) that is corrupt
OutputDirectory prepare_sweep_directory(const SweepSpec& s, const std::string& dir, bool force);

/// Keeps a finished point's row in out_dir/points (atomically), where run_sweep finds it.
void write_sweep_point(const SweepSpec& s, const std::string& out_dir, const nlohmann::json& row);

/// Indices of the points not yet kept in out_dir/points.
/// @throws InputError when out_dir holds points of another spec
[[nodiscard]] std::vector<int> pending_sweep_points(const SweepSpec& s, const std::string& out_dir);

/// The table from the rows (in point order): point, axis values, then every figure, sorted.
[[nodiscard]] std::string sweep_results_csv(const SweepSpec& s, const std::vector<nlohmann::json>& rows);

}  // namespace pgaccs

#pragma once
/// @file
/// PnG optimisation configs (experiments C and D): a trip scenario, the search box, the time step
/// used while searching, IGPSO's settings and the grid baseline. Documented in
/// docs/optimize-format.md; validated like scenario files.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "pgaccs/opt/igpso.h"
#include "pgaccs/opt/pulse_glide_problem.h"

namespace pgaccs {

struct OptimizeConfig {
  std::string name;
  std::string description;
  PulseGlideProblem problem;  ///< the trip at the search time step
  Scenario report_trip;       ///< the trip at its own time step: final comparison and traces
  IgpsoParams igpso;
  /// Experiment D: also run the optimum's pulse with this glide (paper: -0.5 m/s^2, regen).
  std::optional<double> imposed_glide_accel_mps2;
  std::vector<double> grid_coarse_step{0.1, 0.02};  ///< m/s^2 per dimension [a_x1, a_x2]
  std::vector<double> grid_fine_step{0.01, 0.002};  ///< m/s^2 per dimension
  std::vector<std::string> warnings;
};

/// What the file is loaded for: `baselines` also runs the grid and pagmo2's algorithms on it, which
/// ask more of `[igpso] swarm_size` (each algorithm's population) and of `[grid]` (its size).
enum class OptimizeUse { Optimize, Baselines };

/// The smallest population pagmo2's DE and CMA-ES accept (their own checks); SGA's SBX crossover
/// also wants an even one.
inline constexpr int kPagmoMinPopulation = 5;
/// The most points the baselines' grid may have (coarse and fine together), as for a sweep.
inline constexpr double kMaxGridPoints = 1e7;

/// @throws InputError naming file, line, key and value
[[nodiscard]] OptimizeConfig load_optimize_file(const std::string& path, OptimizeUse use = OptimizeUse::Optimize);

/// The same from text that stands at `path` (relative paths resolve against its directory), with
/// dotted-key overrides applied to the trip scenario it names (for sweeps).
[[nodiscard]] OptimizeConfig load_optimize_text(const std::string& text, const std::string& path,
                                                const nlohmann::json& scenario_overrides);

}  // namespace pgaccs

#pragma once
/// @file
/// `pgaccs timestep`: accuracy against cost of the integration step. Each scenario is run at each
/// time step; the result at the finest step is the reference, and each coarser step gets its
/// error against it and the wall time a run takes, so that a user can choose the step a study
/// needs (docs/timestep.md).

#include <functional>
#include <string>
#include <vector>

#include "pgaccs/scenario/scenario.h"

namespace pgaccs {

struct TimestepStudyOptions {
  std::vector<double> dts_s{0.001, 0.002, 0.005, 0.01, 0.02, 0.05, 0.1};  ///< the finest is the reference
  int repeats = 3;  ///< timed runs per point; the median is reported (the results are identical)
  std::function<void(std::size_t done, std::size_t all)> progress;
};

struct TimestepRow {
  std::string scenario;
  double dt_s = 0.0;
  long long steps = 0;
  double distance_m = 0.0;
  double end_speed_kmh = 0.0;
  long long gear_shifts = 0;       ///< discrete decisions a step can move across their threshold
  double battery_net_Wh = 0.0;     ///< out of the pack less back in
  double wh_per_km = 0.0;
  double soc_cost = 0.0;
  double energy_error_percent = 0.0;  ///< battery_net_Wh against the finest step's
  double soc_cost_error_percent = 0.0;
  double distance_error_percent = 0.0;  ///< how far the car went (a cycle's driver follows its trace)
  double cycle_tolerance_violation_s = 0.0;
  double seconds_per_run = 0.0;     ///< median wall time of one run (summary only, one thread)
  double steps_per_second = 0.0;
};

/// Checks every point of the study (each scenario at each step) before any runs.
/// @throws InputError when a step is outside (0, 1] s, the list is empty, or a point is invalid
void check_timestep_study(const std::vector<Scenario>& scenarios, const TimestepStudyOptions& o);

/// Every scenario at every step, one after the other on one thread (so that the times compare).
/// @throws InputError as check_timestep_study
[[nodiscard]] std::vector<TimestepRow> run_timestep_study(const std::vector<Scenario>& scenarios,
                                                          const TimestepStudyOptions& o);

/// timestep.csv: one row per scenario and step (columns as TimestepRow, documented in docs/timestep.md).
[[nodiscard]] std::string timestep_csv(const std::vector<TimestepRow>& rows);

}  // namespace pgaccs

#pragma once
/// @file
/// Experiments C and D (model spec §4): IGPSO tunes pulse-and-glide, the optimum is compared with CC over
/// the same trip, and (D) the optimum's pulse with an imposed regenerative glide. Also the
/// baseline study: grid, pagmo's algorithms and IGPSO over many seeds on one budget.

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "pgaccs/io/optimize_file.h"
#include "pgaccs/opt/baselines.h"
#include "pgaccs/opt/igpso.h"
#include "pgaccs/opt/pulse_glide_problem.h"

namespace pgaccs {

struct PngExperimentResult {
  IgpsoResult igpso;
  PulseGlideComparison optimum;                  ///< C: optimum against CC
  std::optional<PulseGlideComparison> imposed;   ///< D: the optimum's pulse, imposed glide
  RunResult png_trace, cc_trace, imposed_trace;  ///< at the trip's own time step, every trace_every-th step
};

/// @param trace_every the traces keep every n-th step and the last: kept as they are written,
///        not thinned from a whole trace afterwards (60,000 rows of 0.3 kB for a 5 km trip)
[[nodiscard]] PngExperimentResult run_png_experiment(const OptimizeConfig& c,
                                                     const std::function<void(const IgpsoIteration&)>& on_iteration = {},
                                                     int trace_every = 1);

/// A PnG-against-CC table as result.json and summary.json write it.
[[nodiscard]] nlohmann::json comparison_json(const PulseGlideComparison& c);

/// result.json: settings, optimum, the C (and D) comparison tables.
[[nodiscard]] nlohmann::json png_experiment_json(const OptimizeConfig& c, const PngExperimentResult& r);
/// history.csv: one row per IGPSO iteration.
[[nodiscard]] std::string igpso_history_csv(const IgpsoResult& r);
/// population.csv: every particle of every iteration.
[[nodiscard]] std::string igpso_population_csv(const IgpsoResult& r);

struct BaselineStudy {
  GridResult grid;
  std::vector<OptimizerRun> runs;  ///< IGPSO and each pagmo algorithm, for every seed
  int seeds = 0;        ///< IGPSO's
  int pagmo_seeds = 0;  ///< each pagmo algorithm's
  long long budget = 0;            ///< evaluations each algorithm may use
};

/// Grid, then IGPSO and pagmo's PSO, SGA, DE, CMA-ES for seeds 1..n, all with
/// swarm_size x iterations evaluations.
/// @param progress called with (trips done, trips in all), the unit of work: (0, planned) before
///        the grid, (grid's, all) after it, then after each optimiser run (its budget) from the
///        worker that finished it (serialised); the total is exact from the grid's end
/// @param pagmo_seeds seeds for each pagmo algorithm (< 0: as many as IGPSO's, 0: none)
[[nodiscard]] BaselineStudy run_baseline_study(const OptimizeConfig& c, int seeds,
                                               const std::function<void(std::size_t done, std::size_t all)>& progress = {},
                                               int pagmo_seeds = -1);
[[nodiscard]] nlohmann::json baseline_study_json(const BaselineStudy& s, double tolerance = 0.005);
/// convergence.csv: algorithm, seed, evaluation, best fitness so far.
[[nodiscard]] std::string baseline_convergence_csv(const BaselineStudy& s);

}  // namespace pgaccs

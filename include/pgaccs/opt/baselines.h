#pragma once
/// @file
/// Baselines for IGPSO on the same fitness and budget: an exhaustive grid, and pagmo2's PSO, SGA,
/// DE and CMA-ES (population = swarm size, generations = iterations - 1, so the budget matches).

#include <cstdint>
#include <string>
#include <vector>

#include "pgaccs/opt/search_space.h"

namespace pgaccs {

struct GridResult {
  Point best_point;
  double best_fitness = 0.0;
  long long evaluations = 0;
  std::vector<double> coarse_step, fine_step;
};

/// Coarse grid over the whole box at `coarse_step` (one step per dimension, in box units), then a
/// fine grid at `fine_step` over +-2 coarse steps around the coarse best. Evaluated in parallel.
[[nodiscard]] GridResult grid_search(const Fitness& f, const Box& box, const std::vector<double>& coarse_step,
                                     const std::vector<double>& fine_step, int threads);

/// Points of grid_search's coarse grid, and of its fine grid around an interior best (smaller
/// where the best lies at the box's edge); counted, not built, so that a step too fine to run
/// can be refused before anything is allocated.
[[nodiscard]] double coarse_grid_points(const Box& box, const std::vector<double>& coarse_step);
[[nodiscard]] double fine_grid_points(const Box& box, const std::vector<double>& coarse_step,
                                      const std::vector<double>& fine_step);

/// Evaluations grid_search makes at most: the two counts above (for progress).
[[nodiscard]] std::size_t planned_grid_evaluations(const Box& box, const std::vector<double>& coarse_step,
                                                   const std::vector<double>& fine_step);

/// One optimizer run with the best fitness after each evaluation.
struct OptimizerRun {
  std::string algorithm;
  std::uint64_t seed = 0;
  Point best_point;
  double best_fitness = 0.0;
  long long evaluations = 0;
  std::vector<double> best_so_far;  ///< after evaluation 1, 2, ...
};

/// Names of the pagmo algorithms offered: "pso", "sga", "de", "cmaes".
[[nodiscard]] const std::vector<std::string>& pagmo_algorithms();

/// @throws InputError for an unknown algorithm name
[[nodiscard]] OptimizerRun run_pagmo(const std::string& algorithm, const Fitness& f, const Box& box,
                                     int population, int generations, std::uint64_t seed);

}  // namespace pgaccs

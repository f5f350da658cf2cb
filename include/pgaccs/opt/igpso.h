#pragma once
/// @file
/// IGPSO, the intelligent genetic algorithm and particle swarm optimization of the paper
/// (Sec. V.C, Fig. 5, steps 1-8, eq. 21-26), for any fitness over a box.
///
/// Iteration 0 evaluates the initial swarm. Then, on iteration j = 1 .. iterations - 1: a GA step
/// on even j (elitist keep of the best keep_probability share, arithmetic crossover eq. 21 for the
/// next cross_probability share, Gaussian mutation for the rest), a PSO step on odd j (eq. 22-23);
/// then, if the swarm's aggregation variance (eq. 24-25) has fallen below the threshold, eq. 26
/// mutation around personal bests; then evaluation and the update of personal and global bests.
/// The budget is therefore at most swarm_size x iterations evaluations (kept elites are not
/// re-evaluated). Every random draw happens on the calling thread in a fixed order: a seed gives
/// the same result bit for bit on any number of threads.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "pgaccs/io/errors.h"
#include "pgaccs/opt/search_space.h"

namespace pgaccs {

struct IgpsoParams {
  int swarm_size = 20;              ///< paper Table III
  int iterations = 20;              ///< paper Table III (iteration 0 is the initial swarm)
  double keep_probability = 0.2;    ///< share of the best kept unchanged in a GA step
  double cross_probability = 0.4;   ///< share replaced by crossover children
  double mutation_probability = 0.4;  ///< share replaced by mutants; also eq. 26's per-particle rate
  /// PSO (eq. 22): Clerc & Kennedy's constriction values, the common stable choice (ours).
  double inertia_w = 0.7298;
  double cognitive_c1 = 1.49618;
  double social_c2 = 1.49618;
  double velocity_max_fraction = 0.2;   ///< |v_d| <= this x box width (ours)
  double ga_mutation_sigma_fraction = 0.1;  ///< GA mutant: sigma = this x box width (ours)
  /// Eq. 24-25: mutate when sigma^2 falls below this (fitness units^2; ours). Set it to a few
  /// times swarm_size x (the fitness differences you consider equal)^2.
  double aggregation_threshold = 1e-6;
  double eq26_scale = 0.5;  ///< z = p_b (1 + scale mu), mu ~ N(0, 1) (paper: 0.5)
  std::uint64_t seed = 1;
  int threads = 0;  ///< 0: all cores
};

/// A setting outside its range (docs/optimize-format.md): which one and what is wrong, so that a
/// file loader can name the key's line. what() is "igpso.KEY PROBLEM".
class IgpsoSettingError : public InputError {
 public:
  IgpsoSettingError(std::string key, std::string problem);
  [[nodiscard]] const std::string& key() const noexcept { return key_; }
  [[nodiscard]] const std::string& problem() const noexcept { return problem_; }

 private:
  std::string key_, problem_;
};

/// The check validate() makes of one numeric setting, by its key (a loader checks a value before
/// it is cast into its field: a negative seed before it becomes unsigned).
/// @throws IgpsoSettingError
void check_igpso_setting(const std::string& key, double value);

/// Checks each setting's range and that keep + cross + mutation = 1.
/// @throws IgpsoSettingError naming the setting
void validate(const IgpsoParams& p);

struct IgpsoIteration {
  int iteration = 0;
  std::string step;            ///< "init", "GA" or "PSO"
  long long evaluations = 0;   ///< cumulative
  double best_fitness = 0.0;   ///< global best so far
  Point best_point;
  double mean_fitness = 0.0;   ///< of the swarm evaluated this iteration
  double aggregation_sigma2 = 0.0;  ///< eq. 25 before this iteration's evaluation
  int eq26_mutations = 0;
  std::vector<Point> positions;  ///< the swarm evaluated this iteration
  std::vector<double> fitness;
};

struct IgpsoResult {
  Point best_point;
  double best_fitness = 0.0;
  long long evaluations = 0;
  std::vector<IgpsoIteration> history;
};

/// Minimises f over the box.
/// @param on_iteration optional, called after each iteration (progress display)
[[nodiscard]] IgpsoResult igpso_minimize(const Fitness& f, const Box& box, const IgpsoParams& p,
                                         const std::function<void(const IgpsoIteration&)>& on_iteration = {});

/// Eq. 24-25: sigma^2 = sum((F_i - F_avg) / F)^2, F = max |F_i - F_avg| when that exceeds 1, else 1.
[[nodiscard]] double aggregation_variance(const std::vector<double>& fitness) noexcept;

}  // namespace pgaccs

// pagmo2's algorithms as a module that pgaccs loads only when a baseline runs (dlopen): loading
// libpagmo runs its static initialisation (about 28 MB of copies), which every start of the CLI
// would otherwise pay. The module sees pgaccs's types through the headers only.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <mutex>
#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/de.hpp>
#include <pagmo/algorithms/pso.hpp>
#include <pagmo/algorithms/sga.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <string>

#include "pgaccs/opt/baselines.h"
#include "pgaccs/opt/pagmo_module.h"

namespace pgaccs {
namespace {

// pagmo calls fitness() on copies of this; the log is shared.
struct Log {
  std::mutex m;
  std::vector<double> best_so_far;
  Point best_point;
};

// One generation's points asked for ahead, so that they are evaluated together (Fitness::many). A
// probe (a copy of the algorithm and population) records the points with dummy values; the run
// proper then takes each value from the batch, in the order asked. A point that is not the next
// one recorded (bit for bit) is evaluated alone, so the values are f's own either way.
struct Lookahead {
  bool recording = false;
  std::vector<Point> asked;
  std::vector<double> values;
  std::size_t next = 0;

  [[nodiscard]] bool is_next(const Point& x) const noexcept {
    return next < asked.size() && asked[next].size() == x.size() &&
           std::memcmp(asked[next].data(), x.data(), x.size() * sizeof(double)) == 0;
  }
  // The recorded points, evaluated: the run proper reads them from here.
  void evaluate(const Fitness& f) {
    values.assign(asked.size(), 0.0);
    for (std::size_t k = 0; k < asked.size(); k += kFitnessBatch) {
      f.many()(asked.data() + k, std::min(kFitnessBatch, asked.size() - k), values.data() + k);
    }
    recording = false;
    next = 0;
  }
  void record() {
    recording = true;
    asked.clear();
  }
};

struct PagmoProblem {
  Fitness f;
  Box box;
  std::shared_ptr<Log> log;
  std::shared_ptr<Lookahead> ahead;  // null: every point evaluated when asked
  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    if (ahead && ahead->recording) {
      ahead->asked.push_back(x);
      return {0.0};  // a probe's value, never logged nor used
    }
    const double v = ahead && ahead->is_next(x) ? ahead->values[ahead->next++] : f(x);
    std::lock_guard<std::mutex> lock(log->m);
    if (log->best_so_far.empty() || v < log->best_so_far.back()) {
      log->best_so_far.push_back(v);
      log->best_point = x;
    } else {
      log->best_so_far.push_back(log->best_so_far.back());
    }
    return {v};
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const { return {box.lower, box.upper}; }
};

pagmo::algorithm make_algorithm(const std::string& name, int generations, unsigned seed, bool memory = false) {
  const auto gen = static_cast<unsigned>(generations);
  if (name == "pso") return pagmo::algorithm(pagmo::pso(gen, 0.7298, 2.05, 2.05, 0.5, 5u, 2u, 4u, false, seed));
  if (name == "sga") {
    return pagmo::algorithm(pagmo::sga(gen, 0.9, 10.0, 0.5, 20.0, 2u, "sbx", "polynomial", "tournament", seed));
  }
  if (name == "de") return pagmo::algorithm(pagmo::de(gen, 0.8, 0.9, 2u, 0.0, 0.0, seed));
  if (name == "cmaes") return pagmo::algorithm(pagmo::cmaes(gen, -1, -1, -1, -1, 0.5, 0.0, 0.0, memory, true, seed));
  return pagmo::algorithm(pagmo::cmaes(gen, -1, -1, -1, -1, 0.5, 0.0, 0.0, false, true, seed));  // checked by the caller
}

// CMA-ES one generation at a time, each generation's points evaluated together. pagmo's CMA-ES
// draws all of a generation's points before it evaluates any, and with `memory` it keeps its
// state (mean, step size, covariance, random engine) from one evolve() to the next, so the
// generations are those of one evolve(generations). One condition: the generation must draw an
// even count of normal deviates (dim x population), since std::normal_distribution, made anew
// in each evolve(), keeps the second of each pair it draws.
bool cmaes_by_generation(const std::string& name, const Fitness& f, const Box& box, int population) {
  return name == "cmaes" && f.many() && (box.dim() * static_cast<std::size_t>(population)) % 2 == 0;
}

pagmo::population evolve_cmaes_by_generation(const pagmo::problem& prob, Lookahead& ahead, const Fitness& f,
                                             int population, int generations, unsigned seed) {
  const auto size = static_cast<pagmo::population::size_type>(population);
  ahead.record();
  { const pagmo::population probe{prob, size, seed}; }  // the initial points, drawn from the seed
  ahead.evaluate(f);
  pagmo::population pop{prob, size, seed};
  pagmo::algorithm algo = make_algorithm("cmaes", 1, seed, true);
  for (int g = 0; g < generations; ++g) {
    pagmo::algorithm probe_algo = algo;
    pagmo::population probe_pop = pop;
    ahead.record();
    probe_algo.evolve(probe_pop);
    if (ahead.asked.empty()) break;  // an exit condition met before evaluating: so would the run proper
    ahead.evaluate(f);
    pop = algo.evolve(pop);
  }
  return pop;
}

}  // namespace
}  // namespace pgaccs

extern "C" void pgaccs_pagmo_run(const char* algorithm, const pgaccs::Fitness* f, const pgaccs::Box* box, int population,
                                 int generations, std::uint64_t seed, pgaccs::OptimizerRun* out) {
  using namespace pgaccs;
  auto log = std::make_shared<Log>();
  const auto s = static_cast<unsigned>(seed & 0xffffffffu);
  if (cmaes_by_generation(algorithm, *f, *box, population)) {
    auto ahead = std::make_shared<Lookahead>();
    const pagmo::problem prob{PagmoProblem{*f, *box, log, ahead}};
    evolve_cmaes_by_generation(prob, *ahead, *f, population, generations, s);
  } else {
    pagmo::problem prob{PagmoProblem{*f, *box, log, nullptr}};
    pagmo::algorithm algo = make_algorithm(algorithm, generations, s);
    pagmo::population pop{prob, static_cast<pagmo::population::size_type>(population), s};
    pop = algo.evolve(pop);
  }
  out->algorithm = algorithm;
  out->seed = seed;
  out->best_so_far = log->best_so_far;
  out->evaluations = static_cast<long long>(log->best_so_far.size());
  out->best_fitness = log->best_so_far.empty() ? std::numeric_limits<double>::infinity() : log->best_so_far.back();
  out->best_point = log->best_point;
}

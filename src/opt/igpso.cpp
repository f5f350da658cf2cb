#include "pgaccs/opt/igpso.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "pgaccs/io/errors.h"

namespace pgaccs {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Particle {
  Point x, v, best_x;
  double f = 0.0, best_f = 0.0;
  bool evaluated = false;  // f is the fitness of x as it is now
};

std::size_t tournament(const std::vector<Particle>& swarm, Random& rng) {
  const std::size_t a = rng.index(swarm.size()), b = rng.index(swarm.size());
  return swarm[a].f <= swarm[b].f ? a : b;
}

void limit_velocity(const Box& box, double fraction, Point& v) {
  for (std::size_t d = 0; d < v.size(); ++d) {
    const double vmax = fraction * box.width(d);
    v[d] = std::clamp(v[d], -vmax, vmax);
  }
}

// Absorbing walls: a coordinate that leaves the box is put on the wall and stops there.
void keep_in_box(const Box& box, Particle& p) {
  for (std::size_t d = 0; d < p.x.size(); ++d) {
    if (p.x[d] < box.lower[d] || p.x[d] > box.upper[d]) {
      p.x[d] = std::clamp(p.x[d], box.lower[d], box.upper[d]);
      p.v[d] = 0.0;
    }
  }
}

void ga_step(const IgpsoParams& p, const Box& box, std::vector<Particle>& swarm, Random& rng) {
  const std::size_t n = swarm.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return swarm[a].f < swarm[b].f; });
  const auto keep = static_cast<std::size_t>(std::lround(p.keep_probability * static_cast<double>(n)));
  const auto cross = static_cast<std::size_t>(std::lround(p.cross_probability * static_cast<double>(n)));
  const std::vector<Particle> parents = swarm;  // selection reads the swarm as it was
  for (std::size_t rank = keep; rank < n; ++rank) {
    Particle& child = swarm[order[rank]];
    if (rank < keep + cross) {
      // Eq. 21: child = p parent1 + (1 - p) parent2, p ~ U(0, 1); velocities blend alike.
      const Particle& a = parents[tournament(parents, rng)];
      const Particle& b = parents[tournament(parents, rng)];
      const double w = rng.uniform();
      for (std::size_t d = 0; d < box.dim(); ++d) {
        child.x[d] = w * a.x[d] + (1.0 - w) * b.x[d];
        child.v[d] = w * a.v[d] + (1.0 - w) * b.v[d];
      }
    } else {
      const Particle& a = parents[tournament(parents, rng)];
      for (std::size_t d = 0; d < box.dim(); ++d) {
        child.x[d] = a.x[d] + p.ga_mutation_sigma_fraction * box.width(d) * rng.normal();
      }
      child.v = a.v;
    }
    box.clamp(child.x);
    child.evaluated = false;
  }
}

void pso_step(const IgpsoParams& p, const Box& box, const Point& global_best, std::vector<Particle>& swarm,
              Random& rng) {
  for (Particle& q : swarm) {
    for (std::size_t d = 0; d < box.dim(); ++d) {
      const double r1 = rng.uniform(), r2 = rng.uniform();
      q.v[d] = p.inertia_w * q.v[d] + p.cognitive_c1 * r1 * (q.best_x[d] - q.x[d]) +
               p.social_c2 * r2 * (global_best[d] - q.x[d]);  // eq. 22
    }
    limit_velocity(box, p.velocity_max_fraction, q.v);
    for (std::size_t d = 0; d < box.dim(); ++d) q.x[d] += q.v[d];  // eq. 23
    keep_in_box(box, q);
    q.evaluated = false;
  }
}

}  // namespace

IgpsoSettingError::IgpsoSettingError(std::string key, std::string problem)
    : InputError(fmt::format("igpso.{} {}", key, problem)), key_(std::move(key)), problem_(std::move(problem)) {}

namespace {

// Each numeric setting's range, as docs/optimize-format.md gives it: the one list, for the file
// loader and for callers that set the fields themselves (Python's igpso()).
struct SettingRange {
  const char* key;
  double (*value)(const IgpsoParams&);
  double lo, hi;
  bool lo_open = false;
};
constexpr SettingRange kSettingRanges[] = {
    {"swarm_size", [](const IgpsoParams& p) { return static_cast<double>(p.swarm_size); }, 2, 100000},
    {"iterations", [](const IgpsoParams& p) { return static_cast<double>(p.iterations); }, 1, 1000000},
    {"keep_probability", [](const IgpsoParams& p) { return p.keep_probability; }, 0, 1},
    {"cross_probability", [](const IgpsoParams& p) { return p.cross_probability; }, 0, 1},
    {"mutation_probability", [](const IgpsoParams& p) { return p.mutation_probability; }, 0, 1},
    {"inertia_w", [](const IgpsoParams& p) { return p.inertia_w; }, 0, 2},
    {"cognitive_c1", [](const IgpsoParams& p) { return p.cognitive_c1; }, 0, 4},
    {"social_c2", [](const IgpsoParams& p) { return p.social_c2; }, 0, 4},
    {"velocity_max_fraction", [](const IgpsoParams& p) { return p.velocity_max_fraction; }, 0, 1, true},
    {"ga_mutation_sigma_fraction", [](const IgpsoParams& p) { return p.ga_mutation_sigma_fraction; }, 0, kInf},
    {"aggregation_threshold", [](const IgpsoParams& p) { return p.aggregation_threshold; }, 0, kInf},
    {"eq26_scale", [](const IgpsoParams& p) { return p.eq26_scale; }, 0, kInf},
    {"seed", [](const IgpsoParams& p) { return static_cast<double>(p.seed); }, 0, 2147483647},
    {"threads", [](const IgpsoParams& p) { return static_cast<double>(p.threads); }, 0, 1024}};

void check_setting(const SettingRange& r, double v) {
  if (std::isfinite(v) && (r.lo_open ? v > r.lo : v >= r.lo) && v <= r.hi) return;
  throw IgpsoSettingError(r.key, r.hi == kInf ? fmt::format("= {} must be {} {}", v, r.lo_open ? ">" : ">=", r.lo)
                                              : fmt::format("= {} must be in {}{}, {}]", v, r.lo_open ? "(" : "[", r.lo, r.hi));
}

}  // namespace

void check_igpso_setting(const std::string& key, double v) {
  const auto* r = std::find_if(std::begin(kSettingRanges), std::end(kSettingRanges),
                               [&](const SettingRange& s) { return key == s.key; });
  if (r == std::end(kSettingRanges)) throw std::logic_error("check_igpso_setting: no setting " + key);
  check_setting(*r, v);
}

void validate(const IgpsoParams& p) {
  for (const SettingRange& r : kSettingRanges) check_setting(r, r.value(p));
  const double shares = p.keep_probability + p.cross_probability + p.mutation_probability;
  if (std::abs(shares - 1.0) > 1e-9) {  // they share out the swarm in a GA step
    throw IgpsoSettingError("mutation_probability", fmt::format("makes keep + cross + mutation = {}, which must be 1", shares));
  }
}

double aggregation_variance(const std::vector<double>& fitness) noexcept {
  const double avg = std::accumulate(fitness.begin(), fitness.end(), 0.0) / static_cast<double>(fitness.size());
  double max_dev = 0.0;
  for (double f : fitness) max_dev = std::max(max_dev, std::abs(f - avg));
  const double scale = max_dev > 1.0 ? max_dev : 1.0;  // eq. 24
  double s2 = 0.0;
  for (double f : fitness) s2 += ((f - avg) / scale) * ((f - avg) / scale);  // eq. 25
  return s2;
}

IgpsoResult igpso_minimize(const Fitness& f, const Box& box, const IgpsoParams& p,
                           const std::function<void(const IgpsoIteration&)>& on_iteration) {
  validate(p);
  if (box.upper.size() != box.dim()) {
    throw InputError(fmt::format("igpso: the search box's lower bound has {} values and its upper bound {}: give one of each "
                                 "per dimension",
                                 box.dim(), box.upper.size()));
  }
  if (box.dim() == 0) throw InputError("igpso: the search box has no dimensions");
  for (std::size_t d = 0; d < box.dim(); ++d) {
    if (!(box.upper[d] > box.lower[d])) {
      throw InputError(fmt::format("igpso: search box dimension {}: upper {} must be above lower {}", d,
                                   box.upper[d], box.lower[d]));
    }
  }
  Random rng(p.seed);
  std::vector<Particle> swarm(static_cast<std::size_t>(p.swarm_size));
  // Steps 1-2: uniform positions and velocities in the box.
  for (Particle& q : swarm) {
    q.x.resize(box.dim());
    q.v.resize(box.dim());
    for (std::size_t d = 0; d < box.dim(); ++d) {
      q.x[d] = rng.uniform(box.lower[d], box.upper[d]);
      const double vmax = p.velocity_max_fraction * box.width(d);
      q.v[d] = rng.uniform(-vmax, vmax);
    }
  }
  IgpsoResult result;
  Point global_best;
  double global_f = 0.0;
  bool have_best = false;
  for (int j = 0; j < p.iterations; ++j) {
    IgpsoIteration it;
    it.iteration = j;
    if (j == 0) {
      it.step = "init";
    } else if (j % 2 == 0) {
      it.step = "GA";
      ga_step(p, box, swarm, rng);
    } else {
      it.step = "PSO";
      pso_step(p, box, global_best, swarm, rng);
    }
    if (j > 0) {
      // Step 5: an aggregated swarm is shaken by eq. 26 around the personal bests.
      std::vector<double> last(swarm.size());
      for (std::size_t i = 0; i < swarm.size(); ++i) last[i] = swarm[i].f;
      it.aggregation_sigma2 = aggregation_variance(last);
      if (it.aggregation_sigma2 < p.aggregation_threshold) {
        for (Particle& q : swarm) {
          if (q.best_x == global_best || rng.uniform() >= p.mutation_probability) continue;
          for (std::size_t d = 0; d < box.dim(); ++d) q.x[d] = q.best_x[d] * (1.0 + p.eq26_scale * rng.normal());
          box.clamp(q.x);
          q.evaluated = false;
          ++it.eq26_mutations;
        }
      }
    }
    // Steps 3 and 6: evaluate what moved, in parallel; update personal and global bests.
    std::vector<Point> todo;
    std::vector<std::size_t> where;
    for (std::size_t i = 0; i < swarm.size(); ++i) {
      if (!swarm[i].evaluated) {
        todo.push_back(swarm[i].x);
        where.push_back(i);
      }
    }
    const std::vector<double> values = evaluate_batch(f, todo, p.threads);
    result.evaluations += static_cast<long long>(todo.size());
    for (std::size_t k = 0; k < where.size(); ++k) {
      Particle& q = swarm[where[k]];
      q.f = values[k];
      q.evaluated = true;
      if (j == 0 || q.f < q.best_f) {
        q.best_f = q.f;
        q.best_x = q.x;
      }
    }
    for (const Particle& q : swarm) {
      if (!have_best || q.best_f < global_f) {
        global_f = q.best_f;
        global_best = q.best_x;
        have_best = true;
      }
    }
    it.evaluations = result.evaluations;
    it.best_fitness = global_f;
    it.best_point = global_best;
    double sum = 0.0;
    for (const Particle& q : swarm) {
      it.positions.push_back(q.x);
      it.fitness.push_back(q.f);
      sum += q.f;
    }
    it.mean_fitness = sum / static_cast<double>(swarm.size());
    if (on_iteration) on_iteration(it);
    result.history.push_back(std::move(it));
  }
  result.best_point = global_best;
  result.best_fitness = global_f;
  return result;
}

}  // namespace pgaccs

#include "pgaccs/opt/baselines.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "pgaccs/io/errors.h"
#include "pgaccs/opt/pagmo_module.h"

namespace pgaccs {
namespace {

std::vector<double> axis(double lo, double hi, double step) {
  std::vector<double> v;
  const auto n = static_cast<long>(std::floor((hi - lo) / step + 1e-9));
  for (long k = 0; k <= n; ++k) v.push_back(lo + static_cast<double>(k) * step);
  if (hi - v.back() > 1e-9 * step) v.push_back(hi);
  return v;
}

// All points of the grid spanned by the axes (row-major), evaluated in parallel.
void scan(const Fitness& f, const std::vector<std::vector<double>>& axes, int threads, GridResult& r) {
  std::vector<Point> pts(1, Point{});
  for (const auto& a : axes) {
    std::vector<Point> next;
    for (const Point& p : pts) {
      for (double v : a) {
        Point q = p;
        q.push_back(v);
        next.push_back(std::move(q));
      }
    }
    pts = std::move(next);
  }
  const std::vector<double> values = evaluate_batch(f, pts, threads);
  r.evaluations += static_cast<long long>(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (r.best_point.empty() || values[i] < r.best_fitness) {
      r.best_fitness = values[i];
      r.best_point = pts[i];
    }
  }
}

}  // namespace

std::size_t planned_grid_evaluations(const Box& box, const std::vector<double>& coarse_step,
                                     const std::vector<double>& fine_step) {
  std::size_t coarse = 1, fine = 1;
  for (std::size_t d = 0; d < box.dim(); ++d) {
    coarse *= axis(box.lower[d], box.upper[d], coarse_step[d]).size();
    // +-2 coarse steps around an interior best; at the box's edge the fine grid is smaller.
    const double half = std::min(2.0 * coarse_step[d], 0.5 * (box.upper[d] - box.lower[d]));
    fine *= axis(0.0, 2.0 * half, fine_step[d]).size();
  }
  return coarse + fine;
}

GridResult grid_search(const Fitness& f, const Box& box, const std::vector<double>& coarse_step,
                       const std::vector<double>& fine_step, int threads) {
  GridResult r;
  r.coarse_step = coarse_step;
  r.fine_step = fine_step;
  std::vector<std::vector<double>> coarse, fine;
  for (std::size_t d = 0; d < box.dim(); ++d) coarse.push_back(axis(box.lower[d], box.upper[d], coarse_step[d]));
  scan(f, coarse, threads, r);
  const Point centre = r.best_point;
  for (std::size_t d = 0; d < box.dim(); ++d) {
    const double lo = std::max(box.lower[d], centre[d] - 2.0 * coarse_step[d]);
    const double hi = std::min(box.upper[d], centre[d] + 2.0 * coarse_step[d]);
    fine.push_back(axis(lo, hi, fine_step[d]));
  }
  scan(f, fine, threads, r);
  return r;
}

const std::vector<std::string>& pagmo_algorithms() {
  static const std::vector<std::string> names{"pso", "sga", "de", "cmaes"};
  return names;
}

OptimizerRun run_pagmo(const std::string& algorithm, const Fitness& f, const Box& box, int population,
                       int generations, std::uint64_t seed) {
  const auto& names = pagmo_algorithms();
  if (std::find(names.begin(), names.end(), algorithm) == names.end()) {
    throw InputError(fmt::format("unknown baseline algorithm '{}' (known: pso, sga, de, cmaes)", algorithm));
  }
  OptimizerRun r;
  pagmo_module().run(algorithm.c_str(), &f, &box, population, generations, seed, &r);
  return r;
}

}  // namespace pgaccs

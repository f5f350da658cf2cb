#include "pgaccs/opt/baselines.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "pgaccs/io/errors.h"
#include "pgaccs/opt/pagmo_module.h"

namespace pgaccs {
namespace {

// An axis over [lo, hi]: lo, lo + step, ..., lo + steps x step, and hi itself where the steps fall
// short of it. Counted without being built, so that a step too fine to run can be refused.
struct AxisLayout {
  double steps = 0.0;
  bool ends_at_hi = false;
  [[nodiscard]] double points() const noexcept { return steps + 1.0 + (ends_at_hi ? 1.0 : 0.0); }
};

AxisLayout axis_layout(double lo, double hi, double step) {
  const double steps = std::floor((hi - lo) / step + 1e-9);
  if (!(steps < 1e15)) return {steps, false};  // beyond any grid that could run; the tail no longer counts
  const double last = lo + static_cast<double>(static_cast<long>(steps)) * step;
  return {steps, hi - last > 1e-9 * step};
}

std::vector<double> axis(double lo, double hi, double step) {
  const AxisLayout a = axis_layout(lo, hi, step);
  std::vector<double> v;
  for (long k = 0; k <= static_cast<long>(a.steps); ++k) v.push_back(lo + static_cast<double>(k) * step);
  if (a.ends_at_hi) v.push_back(hi);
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

// The coarse grid's axes: the whole box.
std::vector<std::vector<double>> coarse_axes(const Box& box, const std::vector<double>& coarse_step) {
  std::vector<std::vector<double>> axes;
  for (std::size_t d = 0; d < box.dim(); ++d) axes.push_back(axis(box.lower[d], box.upper[d], coarse_step[d]));
  return axes;
}

// The fine grid's span in dimension d: +-2 coarse steps around `centre`, within the box.
std::pair<double, double> fine_span(const Box& box, const Point& centre, const std::vector<double>& coarse_step,
                                    std::size_t d) {
  return {std::max(box.lower[d], centre[d] - 2.0 * coarse_step[d]), std::min(box.upper[d], centre[d] + 2.0 * coarse_step[d])};
}

std::vector<std::vector<double>> fine_axes(const Box& box, const Point& centre, const std::vector<double>& coarse_step,
                                           const std::vector<double>& fine_step) {
  std::vector<std::vector<double>> axes;
  for (std::size_t d = 0; d < box.dim(); ++d) {
    const auto [lo, hi] = fine_span(box, centre, coarse_step, d);
    axes.push_back(axis(lo, hi, fine_step[d]));
  }
  return axes;
}

}  // namespace

double coarse_grid_points(const Box& box, const std::vector<double>& coarse_step) {
  double n = 1.0;
  for (std::size_t d = 0; d < box.dim(); ++d) n *= axis_layout(box.lower[d], box.upper[d], coarse_step[d]).points();
  return n;
}

double fine_grid_points(const Box& box, const std::vector<double>& coarse_step, const std::vector<double>& fine_step) {
  // Around the box's middle: the whole span, unless the best lies nearer an edge.
  Point middle(box.dim());
  for (std::size_t d = 0; d < box.dim(); ++d) middle[d] = 0.5 * (box.lower[d] + box.upper[d]);
  double n = 1.0;
  for (std::size_t d = 0; d < box.dim(); ++d) {
    const auto [lo, hi] = fine_span(box, middle, coarse_step, d);
    n *= axis_layout(lo, hi, fine_step[d]).points();
  }
  return n;
}

std::size_t planned_grid_evaluations(const Box& box, const std::vector<double>& coarse_step,
                                     const std::vector<double>& fine_step) {
  return static_cast<std::size_t>(coarse_grid_points(box, coarse_step) + fine_grid_points(box, coarse_step, fine_step));
}

GridResult grid_search(const Fitness& f, const Box& box, const std::vector<double>& coarse_step,
                       const std::vector<double>& fine_step, int threads) {
  GridResult r;
  r.coarse_step = coarse_step;
  r.fine_step = fine_step;
  scan(f, coarse_axes(box, coarse_step), threads, r);
  scan(f, fine_axes(box, r.best_point, coarse_step, fine_step), threads, r);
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

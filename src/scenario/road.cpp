#include "pgaccs/scenario/road.h"

#include <algorithm>

#include "pgaccs/interpolate.h"

namespace pgaccs {

double RoadParams::grade_at(double x) const noexcept {
  return x_m.empty() ? 0.0 : interpolate_clamped(x_m, grade, x);
}

double RoadParams::least_grade_from(double x) const noexcept {
  double least = grade_at(x);
  // Linear between breakpoints and held beyond the last: the extremes are at the points.
  for (std::size_t i = 0; i < x_m.size(); ++i) {
    if (x_m[i] > x) least = std::min(least, grade[i]);
  }
  return least;
}

}  // namespace pgaccs

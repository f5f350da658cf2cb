#pragma once
/// @file
/// The road: grade (rise over run) as a function of position, linear between breakpoints, and
/// its surface's friction with the tyres. The paper's roads are flat and dry.

#include <vector>

#include "pgaccs/plant/tyre.h"

namespace pgaccs {

struct RoadParams {
  std::vector<double> x_m;    ///< ascending positions; empty = flat road
  std::vector<double> grade;  ///< rise / run at each position (0.05 = 5 %)
  TyreRoadParams tyre;

  [[nodiscard]] double grade_at(double x_m) const noexcept;
  /// The least grade (the steepest downhill) anywhere from x_m on.
  [[nodiscard]] double least_grade_from(double x_m) const noexcept;
};

}  // namespace pgaccs

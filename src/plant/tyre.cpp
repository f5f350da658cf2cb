#include "pgaccs/plant/tyre.h"

#include <cmath>

namespace pgaccs {

double tyre_force_limit_N(const TyreRoadParams& p, double mass_kg, double gravity_mps2, double grade) noexcept {
  const double normal_N = mass_kg * gravity_mps2;
  return p.friction_coefficient * (grade == 0.0 ? normal_N : normal_N * std::cos(std::atan(grade)));
}

double grip_decel_mps2(const TyreRoadParams& p, double gravity_mps2, double grade) noexcept {
  if (grade == 0.0) return p.friction_coefficient * gravity_mps2;
  const double theta = std::atan(grade);
  return gravity_mps2 * (p.friction_coefficient * std::cos(theta) + std::sin(theta));
}

}  // namespace pgaccs

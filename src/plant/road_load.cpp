#include "pgaccs/plant/road_load.h"

namespace pgaccs {

RoadLoad road_load(const RoadLoadParams& p, double mass_kg, double gravity_mps2, double v_mps,
                   double grade) noexcept {
  return road_load_of<double>(p, mass_kg, gravity_mps2, v_mps, grade);
}

}  // namespace pgaccs

// The lanes' step built for avx2 (compile options in CMakeLists.txt).
#include "batch_kernel.h"

namespace pgaccs {

void step_lanes_avx2(const LaneModel& m, BatchLanes& lanes) noexcept { step_lanes<xsimd::avx2>(m, lanes); }

}  // namespace pgaccs

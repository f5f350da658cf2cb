// The lanes' step built for sse2 (compile options in CMakeLists.txt).
#include "batch_kernel.h"

namespace pgaccs {

void step_lanes_sse2(const LaneModel& m, BatchLanes& lanes) noexcept { step_lanes<xsimd::sse2>(m, lanes); }

}  // namespace pgaccs

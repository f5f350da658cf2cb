// The lanes' step built for avx512 (compile options in CMakeLists.txt).
#include "batch_kernel.h"

namespace pgaccs {

void step_lanes_avx512(const LaneModel& m, BatchLanes& lanes) noexcept { step_lanes<xsimd::avx512bw>(m, lanes); }

}  // namespace pgaccs

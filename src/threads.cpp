#include "pgaccs/threads.h"

#include <oneapi/tbb/info.h>

#include <algorithm>

namespace pgaccs {

int worker_count(int threads) noexcept { return threads > 0 ? threads : std::max(1, tbb::info::default_concurrency()); }

}  // namespace pgaccs

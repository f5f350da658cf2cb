#pragma once
/// @file
/// What a `threads` setting means, for every part that runs work on the cores (the optimiser's
/// batches, sweeps, strings of cars).

namespace pgaccs {

/// The threads a `threads` setting means: itself if > 0, else all cores (as oneTBB counts them,
/// within this process's CPU affinity).
[[nodiscard]] int worker_count(int threads) noexcept;

}  // namespace pgaccs

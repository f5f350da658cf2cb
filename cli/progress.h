#pragma once
// Progress of long commands, on stderr: on a terminal one line rewritten in place; otherwise
// (CI, nohup, a pipe) a plain line at most every few seconds, so that logs show a run is alive
// without filling up. Silenced by --quiet.

#include <chrono>
#include <cstddef>
#include <functional>
#include <string>

namespace pgaccs::cli {

class Progress {
 public:
  Progress(bool quiet, double log_interval_s = 5.0);
  /// Reports `what`; on a terminal always, otherwise when the interval has passed (or `force`).
  void update(const std::string& what, bool force = false);
  /// Ends the in-place line on a terminal.
  void done();
  [[nodiscard]] bool enabled() const noexcept { return !quiet_; }

 private:
  bool quiet_, tty_;
  double interval_s_;
  bool pending_newline_ = false;
  std::chrono::steady_clock::time_point last_{};
  bool first_ = true;
};

/// "(12 s, about 30 s to go)": the time since `start` and the rest at the pace so far; `done` and
/// `all` count the work of this run (what an interrupted run left is not in either).
[[nodiscard]] std::string elapsed_and_eta(std::chrono::steady_clock::time_point start, std::size_t done,
                                          std::size_t all);

/// A (done, all) callback for long work: reports "<what>: <done> of <all> <unit> (time so far, to
/// go)" through `p`, the pace counted from the call; the last count is always shown.
[[nodiscard]] std::function<void(std::size_t done, std::size_t all)> counter(Progress& p, std::string what,
                                                                            std::string unit);

}  // namespace pgaccs::cli

#include "progress.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>
#include <utility>

namespace pgaccs::cli {

Progress::Progress(bool quiet, double log_interval_s)
    : quiet_(quiet), tty_(::isatty(STDERR_FILENO) != 0), interval_s_(log_interval_s) {}

void Progress::update(const std::string& what, bool force) {
  if (quiet_) return;
  if (tty_) {
    fmt::print(stderr, "\r{}\x1b[K", what);
    pending_newline_ = true;
    return;
  }
  const auto now = std::chrono::steady_clock::now();
  if (!force && !first_ && std::chrono::duration<double>(now - last_).count() < interval_s_) return;
  first_ = false;
  last_ = now;
  fmt::print(stderr, "{}\n", what);
  std::fflush(stderr);
}

void Progress::done() {
  if (pending_newline_) fmt::print(stderr, "\n");
  pending_newline_ = false;
}

std::string elapsed_and_eta(std::chrono::steady_clock::time_point start, std::size_t done, std::size_t all) {
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (done == 0) return fmt::format("({:.0f} s)", s);
  return fmt::format("({:.0f} s, about {:.0f} s to go)", s,
                     s / static_cast<double>(done) * static_cast<double>(all > done ? all - done : 0));
}

std::function<void(std::size_t, std::size_t)> counter(Progress& p, std::string what, std::string unit) {
  const auto start = std::chrono::steady_clock::now();
  return [&p, what = std::move(what), unit = std::move(unit), start](std::size_t done, std::size_t all) {
    p.update(fmt::format("{}: {} of {}{}{} {}", what, done, all, unit.empty() ? "" : " ", unit, elapsed_and_eta(start, done, all)),
             done == all);
  };
}

}  // namespace pgaccs::cli

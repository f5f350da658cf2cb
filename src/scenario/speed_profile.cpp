#include "pgaccs/scenario/speed_profile.h"

#include <algorithm>
#include <utility>

#include "pgaccs/interpolate.h"

namespace pgaccs {

SpeedProfile::SpeedProfile(std::vector<double> t_s, std::vector<double> v_mps)
    : t_(std::move(t_s)), v_(std::move(v_mps)) {}

double SpeedProfile::speed_mps(double t_s) const noexcept {
  return t_.empty() ? 0.0 : interpolate_clamped(t_, v_, t_s);
}

SpeedSample SpeedProfile::at(double t_s, double dt_s) const noexcept {
  const double v0 = speed_mps(t_s);
  return {v0, (speed_mps(t_s + dt_s) - v0) / dt_s};
}

void SpeedProfile::range_mps(double t0_s, double t1_s, double& lo_mps, double& hi_mps) const noexcept {
  lo_mps = hi_mps = speed_mps(t0_s);
  const double end = speed_mps(t1_s);
  lo_mps = std::min(lo_mps, end);
  hi_mps = std::max(hi_mps, end);
  // Linear between breakpoints: the extremes are at the ends or at breakpoints inside.
  auto k = static_cast<std::size_t>(std::upper_bound(t_.begin(), t_.end(), t0_s) - t_.begin());
  for (; k < t_.size() && t_[k] < t1_s; ++k) {
    lo_mps = std::min(lo_mps, v_[k]);
    hi_mps = std::max(hi_mps, v_[k]);
  }
}

std::size_t SpeedProfile::after(double t_s, std::size_t& cursor) const noexcept {
  std::size_t k = std::min(cursor, t_.size());
  while (k > 0 && t_[k - 1] > t_s) --k;
  while (k < t_.size() && t_[k] <= t_s) ++k;
  cursor = k;
  return k;
}

double SpeedProfile::speed_at_index(double t_s, std::size_t k) const noexcept {
  if (k == 0) return v_.front();
  if (k == t_.size()) return v_.back();
  const double f = (t_s - t_[k - 1]) / (t_[k] - t_[k - 1]);
  return v_[k - 1] + f * (v_[k] - v_[k - 1]);
}

double SpeedProfile::speed_mps(double t_s, std::size_t& cursor) const noexcept {
  return t_.empty() ? 0.0 : speed_at_index(t_s, after(t_s, cursor));
}

SpeedSample SpeedProfile::at(double t_s, double dt_s, std::size_t& cursor) const noexcept {
  if (t_.empty()) return {0.0, 0.0};
  const double v0 = speed_at_index(t_s, after(t_s, cursor));
  std::size_t ahead = cursor;
  const double v1 = speed_at_index(t_s + dt_s, after(t_s + dt_s, ahead));
  return {v0, (v1 - v0) / dt_s};
}

void SpeedProfile::range_mps(double t0_s, double t1_s, double& lo_mps, double& hi_mps, std::size_t& cursor) const noexcept {
  if (t_.empty()) {
    lo_mps = hi_mps = 0.0;
    return;
  }
  std::size_t k = after(t0_s, cursor);
  lo_mps = hi_mps = speed_at_index(t0_s, k);
  for (; k < t_.size() && t_[k] < t1_s; ++k) {
    lo_mps = std::min(lo_mps, v_[k]);
    hi_mps = std::max(hi_mps, v_[k]);
  }
  const double end = speed_at_index(t1_s, k);
  lo_mps = std::min(lo_mps, end);
  hi_mps = std::max(hi_mps, end);
}

double SpeedProfile::distance_m(double t0_s, double t1_s, std::size_t& cursor) const noexcept {
  if (t_.empty() || t1_s <= t0_s) return 0.0;
  std::size_t k = after(t0_s, cursor);
  double total = 0.0, t = t0_s, v = speed_at_index(t0_s, k);
  for (; k < t_.size() && t_[k] < t1_s; ++k) {
    total += 0.5 * (v + v_[k]) * (t_[k] - t);
    t = t_[k];
    v = v_[k];
  }
  total += 0.5 * (v + speed_at_index(t1_s, k)) * (t1_s - t);
  cursor = k;
  return total;
}

double SpeedProfile::distance_m(double t0_s, double t1_s) const noexcept { return Odometer(*this, t0_s).distance_m(t1_s); }

SpeedProfile::Odometer::Odometer(const SpeedProfile& profile, double t0_s) noexcept
    : profile_(&profile),
      t0_s_(t0_s),
      t_s_(t0_s),
      v_mps_(profile.empty() ? 0.0 : profile.speed_mps(t0_s)),
      k_(static_cast<std::size_t>(std::upper_bound(profile.t_.begin(), profile.t_.end(), t0_s) - profile.t_.begin())) {}

double SpeedProfile::Odometer::distance_m(double t1_s) noexcept {
  // distance_m(t0, t1), with the loop over the points resumed where the last reading left it.
  const SpeedProfile& p = *profile_;
  if (p.t_.empty() || t1_s <= t0_s_) return 0.0;
  for (; k_ < p.t_.size() && p.t_[k_] < t1_s; ++k_) {
    whole_m_ += 0.5 * (v_mps_ + p.v_[k_]) * (p.t_[k_] - t_s_);
    t_s_ = p.t_[k_];
    v_mps_ = p.v_[k_];
  }
  // (The look-up from a cursor gives speed_mps(t1)'s value: at a point itself both give its speed.)
  return whole_m_ + 0.5 * (v_mps_ + p.speed_mps(t1_s, speed_cursor_)) * (t1_s - t_s_);
}

}  // namespace pgaccs

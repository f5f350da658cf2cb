#include "pgaccs/sense/radar.h"

#include <cmath>

namespace pgaccs {

RadarTarget detect_lead(const RadarParams& p, double t_s, double ego_x_m, double ego_v_mps,
                        const std::vector<OtherVehicle>& vehicles,
                        const std::vector<OtherVehicleState>& others) noexcept {
  RadarTarget best;
  for (std::size_t i = 0; i < others.size(); ++i) {
    const OtherVehicleState& o = others[i];
    if (!o.in_lane || !vehicles[i].visible_at(t_s)) continue;
    const double gap = o.x_m - ego_x_m;
    // A vehicle the ego has passed (gap < 0) is behind it: not a lead.
    if (gap < 0.0 || gap > p.range_max_m) continue;
    if (!best.detected || gap < best.gap_m) {
      best.detected = true;
      best.index = static_cast<int>(i);
      best.gap_m = gap;
      best.lead_x_m = o.x_m;
      best.lead_speed_mps = o.v_mps;
      best.range_rate_mps = o.v_mps - ego_v_mps;
    }
  }
  return best;
}

void Radar::reset(const RadarParams& p, double dt_s) {
  delay_steps_ = static_cast<std::size_t>(std::llround(p.latency_s / dt_s));
  line_.assign(delay_steps_ + 1, Detection{});
  age_s_ = static_cast<double>(delay_steps_) * dt_s;
  measured_at_ego_x_m_ = 0.0;
  head_ = filled_ = 0;
  rng_.seed(p.seed);
  have_spare_ = false;
}

double Radar::gaussian() noexcept {
  // Box-Muller on our own uniform draws: the same numbers on every standard library.
  if (have_spare_) {
    have_spare_ = false;
    return spare_;
  }
  const double u1 = (static_cast<double>(rng_() >> 11) + 0.5) * 0x1.0p-53;
  const double u2 = static_cast<double>(rng_() >> 11) * 0x1.0p-53;
  const double r = std::sqrt(-2.0 * std::log(u1));
  spare_ = r * std::sin(2.0 * 3.14159265358979323846 * u2);
  have_spare_ = true;
  return r * std::cos(2.0 * 3.14159265358979323846 * u2);
}

RadarTarget Radar::measure(const RadarParams& p, double t_s, double ego_x_m, double ego_v_mps,
                           const std::vector<OtherVehicle>& vehicles,
                           const std::vector<OtherVehicleState>& others, int nearest) noexcept {
  RadarTarget m;
  if (nearest >= 0 && vehicles[static_cast<std::size_t>(nearest)].visible_at(t_s)) {
    // The nearest vehicle ahead, visible: it is what the sensor sees (if in range).
    const OtherVehicleState& o = others[static_cast<std::size_t>(nearest)];
    const double gap = o.x_m - ego_x_m;
    if (gap <= p.range_max_m) m = {true, nearest, gap, o.x_m, o.v_mps, o.v_mps - ego_v_mps, 0.0};
  } else {
    m = detect_lead(p, t_s, ego_x_m, ego_v_mps, vehicles, others);
  }
  measured_at_ego_x_m_ = ego_x_m;
  if (delay_steps_ > 0) {
    // The controller gets the detection of delay_steps_ steps ago (none until the line fills).
    line_[head_] = {m, ego_x_m};
    head_ = (head_ + 1) % line_.size();
    if (filled_ < line_.size()) ++filled_;
    if (filled_ == line_.size()) {
      m = line_[head_].target;
      measured_at_ego_x_m_ = line_[head_].ego_x_m;
    } else {
      m = RadarTarget{};
    }
  }
  if (m.detected) {
    // The lead speed is the ego's speed when the measurement was made plus the measured range rate:
    // the noise of the range rate is the noise of the lead speed.
    if (p.range_noise_m > 0.0) m.gap_m = std::max(0.0, m.gap_m + p.range_noise_m * gaussian());
    if (p.range_rate_noise_mps > 0.0) {
      const double noise = p.range_rate_noise_mps * gaussian();
      m.range_rate_mps += noise;
      m.lead_speed_mps = std::max(0.0, m.lead_speed_mps + noise);
    }
  }
  return m;
}

}  // namespace pgaccs

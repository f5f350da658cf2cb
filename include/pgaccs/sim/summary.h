#pragma once
/// @file
/// What a run adds up to: the energy ledger (every joule from the battery to where it went) and
/// the driving statistics a fair comparison needs.

#include <cstdint>
#include <limits>

namespace pgaccs {

/// Energy flows over a run, J. With W the work of each force over the distance it acted:
/// chemical = battery loss + terminal net; terminal net = motor loss + shaft work + accessory;
/// shaft work = gear loss + wheel work; wheel work = roll + aero + grade + hydraulic + dKE.
struct EnergyLedger {
  double battery_chemical_J = 0.0;   ///< integral of V_oc I dt
  double battery_loss_J = 0.0;       ///< integral of I^2 R dt
  double battery_out_J = 0.0;        ///< terminal energy delivered (discharge)
  double battery_in_J = 0.0;         ///< terminal energy accepted (charge), >= 0
  double motor_loss_J = 0.0;
  double shaft_work_J = 0.0;         ///< integral of T omega dt (< 0 part is regen)
  double gear_loss_J = 0.0;
  double wheel_work_J = 0.0;         ///< motor force at the wheels times distance
  double roll_J = 0.0;
  double aero_J = 0.0;
  double grade_J = 0.0;
  double hydraulic_J = 0.0;          ///< friction-brake heat
  double accessory_J = 0.0;          ///< constant accessory load, from the battery terminals
  double impact_J = 0.0;             ///< kinetic energy lost at a collision that stops the ego
  double kinetic_start_J = 0.0;      ///< 0.5 M_e v^2
  double kinetic_end_J = 0.0;

  [[nodiscard]] double battery_net_J() const noexcept { return battery_out_J - battery_in_J; }
  /// Sum of all sinks; equals battery_chemical_J when the books close.
  [[nodiscard]] double sinks_J() const noexcept {
    return battery_loss_J + motor_loss_J + gear_loss_J + roll_J + aero_J + grade_J + hydraulic_J + accessory_J +
           impact_J + (kinetic_end_J - kinetic_start_J);
  }
};

/// Why a run ended.
enum class StopReason : std::uint8_t { Time, Distance, CycleEnd, Collision, StepLimit };

[[nodiscard]] const char* to_string(StopReason r) noexcept;

struct Summary {
  StopReason stop_reason = StopReason::Time;
  double duration_s = 0.0;
  double distance_m = 0.0;
  double mean_speed_mps = 0.0;
  double soc_start = 0.0;
  double soc_end = 0.0;
  double soc_min = 1.0;
  double soc_max = 0.0;
  EnergyLedger energy;
  double rms_jerk_mps3 = 0.0;
  double max_abs_jerk_mps3 = 0.0;
  double rms_accel_mps2 = 0.0;
  double rms_speed_error_mps = 0.0;  ///< v_ref - v, over the run
  double max_abs_speed_error_mps = 0.0;
  double min_gap_m = std::numeric_limits<double>::infinity();
  double min_ttc_s = std::numeric_limits<double>::infinity();  ///< closing only
  bool collision = false;
  double collision_time_s = std::numeric_limits<double>::quiet_NaN();
  double impact_speed_mps = 0.0;  ///< closing speed at contact
  double first_warning_time_s = std::numeric_limits<double>::quiet_NaN();
  /// From the first warning to the impact, or to the closest approach when there was none.
  double warning_lead_time_s = std::numeric_limits<double>::quiet_NaN();
  double closest_approach_time_s = std::numeric_limits<double>::quiet_NaN();
  int takeover_requests = 0;
  int aeb_activations = 0;
  double peak_needed_decel_mps2 = 0.0;  ///< to avoid contact, from the measured lead
  double peak_decel_mps2 = 0.0;         ///< deceleration actually used, >= 0
  double cycle_tolerance_violation_s = 0.0;  ///< time outside the cycle's speed tolerance band
  double charger_efficiency = 1.0;  ///< wall to battery, for wall energy
  double time_acc_s = 0.0, time_cc_s = 0.0, time_png_s = 0.0, time_cycle_s = 0.0, time_off_s = 0.0;
  double time_drive_s = 0.0, time_brake_s = 0.0, time_slide_s = 0.0, time_hold_s = 0.0;
  /// How the PnG glide phases were executed (model spec §4, experiment C: regen, slide or drive).
  double glide_drive_s = 0.0, glide_slide_s = 0.0, glide_brake_s = 0.0;
  int pulses = 0;  ///< PnG pulse phases begun
  int gear_shifts = 0;
  long long steps = 0;
  long long battery_limited_steps = 0;
  long long torque_limited_steps = 0;
  long long hydraulic_saturated_steps = 0;
  double end_speed_mps = 0.0;

  [[nodiscard]] double soc_cost() const noexcept { return soc_start - soc_end; }
  /// Energy from the wall that recharges what the run took from the cells (chemical energy,
  /// which includes the battery's own losses), through the charger.
  [[nodiscard]] double wall_energy_J() const noexcept { return energy.battery_chemical_J / charger_efficiency; }
  [[nodiscard]] double wh_per_km() const noexcept {
    return distance_m > 0.0 ? energy.battery_net_J() / 3.6 / distance_m : 0.0;
  }
  /// What the cells gave (their own losses included) per km: the battery energy of comparisons.
  [[nodiscard]] double battery_Wh_per_km() const noexcept {
    return distance_m > 0.0 ? energy.battery_chemical_J / 3.6 / distance_m : 0.0;
  }
  /// Closure of the energy books: (chemical - sinks) over the largest term of the ledger (at least 1 J).
  [[nodiscard]] double energy_balance_residual() const noexcept;
};

}  // namespace pgaccs

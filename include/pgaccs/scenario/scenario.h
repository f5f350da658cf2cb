#pragma once
/// @file
/// Everything a run needs: the vehicle, the controller settings, the situation (traffic, cycle,
/// road), the start and the stop. Built by the scenario-file loader or in code.

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "pgaccs/ctrl/acc.h"
#include "pgaccs/ctrl/acc_authority.h"
#include "pgaccs/ctrl/car_following.h"
#include "pgaccs/ctrl/cycle_driver.h"
#include "pgaccs/ctrl/drive_brake_split.h"
#include "pgaccs/ctrl/driver_override.h"
#include "pgaccs/ctrl/follow_pulse_glide.h"
#include "pgaccs/ctrl/mode_switch.h"
#include "pgaccs/ctrl/pulse_glide.h"
#include "pgaccs/ctrl/safety_supervisor.h"
#include "pgaccs/ctrl/speed_pi.h"
#include "pgaccs/ctrl/target_hold.h"
#include "pgaccs/energy/battery.h"
#include "pgaccs/energy/electrical_loads.h"
#include "pgaccs/plant/brake.h"
#include "pgaccs/plant/drive_unit_pair.h"
#include "pgaccs/plant/gearbox.h"
#include "pgaccs/plant/motor.h"
#include "pgaccs/plant/shift_strategy.h"
#include "pgaccs/plant/tyre.h"
#include "pgaccs/plant/vehicle.h"
#include "pgaccs/scenario/drive_cycle.h"
#include "pgaccs/scenario/road.h"
#include "pgaccs/scenario/set_speed_schedule.h"
#include "pgaccs/scenario/traffic.h"
#include "pgaccs/sense/radar.h"

namespace pgaccs {

/// The paper's D-class sedan (Table I) with our documented motor and battery defaults.
struct VehicleParams {
  std::string name = "dclass_sedan";
  VehicleBodyParams body;
  GearboxParams gearbox;
  ShiftParams shift;
  MotorParams motor;  ///< with a second drive unit: the two as one equivalent unit (plant/drive_unit_pair.h)
  std::optional<SecondDriveUnitParams> second_drive_unit;  ///< the second axle's unit as given, if any
  BatteryParams battery = BatteryParams::default_pack();
  BrakeParams brakes;
  AccessoryParams accessory;
  ChargerParams charger;
};

/// The driver's cruise function, parallel in PGACCS (paper Fig. 2).
enum class CruiseMode : std::uint8_t { ConstantSpeed, PulseAndGlide };

/// What the car does while the system is not engaged (before engagement, with no set speed, or
/// after the driver or the AEB took over).
enum class OffBehaviour : std::uint8_t {
  Coast,   ///< no torque, no brake (held at standstill)
  Driver,  ///< a driver holds the set speed and brakes on what he perceives (driver model)
};

struct ControllerParams {
  double set_speed_mps = 100.0 / 3.6;  ///< V_set; also V_c, the PnG base speed
  /// Set speed steps over time; when given it replaces set_speed_mps.
  SetSpeedSchedule set_speed_schedule;
  CruiseMode cruise = CruiseMode::ConstantSpeed;
  double engage_time_s = 0.0;  ///< when the driver engages the system (infinity: never)
  OffBehaviour off_behaviour = OffBehaviour::Coast;
  RadarParams radar;
  TargetHoldParams target_hold;  ///< a lost lead predicted forward for a while
  DriverOverrideParams driver_override;  ///< the driver's accelerator and a throttle inhibit
  AccParams acc;
  AccAuthorityParams acc_authority;
  /// Who drives while engaged: pgaccs's ACC and cruise (the default), or another car-following law
  /// (a human driver, a production ACC) for strings of cars.
  CarFollowingParams car_following;
  ModeSwitchParams mode_switch;
  SpeedPiParams pi;  ///< cruise and PnG: the paper's +-2 m/s^2
  PulseGlideParams pulse_glide;
  FollowPulseGlideParams follow_pulse_glide;
  DriveBrakeParams drive_brake;
  CycleDriverParams cycle_driver;
  SafetySupervisorParams supervisor;
  /// Below this speed with no drive demand the car is held by the brakes, motor off (model spec §3.7).
  double standstill_speed_mps = 0.01;
};

/// What a collision does to the run.
enum class CollisionResponse : std::uint8_t {
  EndRun,  ///< the run ends at the contact, with the impact recorded
  Stop,    ///< the ego stops dead at the point of contact and stays there to the end
};

struct StopCondition {
  double time_s = std::numeric_limits<double>::infinity();
  double distance_m = std::numeric_limits<double>::infinity();
};

/// Whether a run has met its stop: its stop time (or its cycle's end), its stop distance, each
/// within 1e-9 of round-off, or its step budget. The one rule for one car (Simulator::done) and
/// for the batch engine's lanes (T a SIMD batch there).
template <class T, class Count>
[[nodiscard]] inline auto stop_reached(const T& t_s, const T& stop_time_s, const T& x_m, const T& stop_distance_m,
                                       const Count& steps, const Count& max_steps) noexcept {
  constexpr double kRoundOff = 1e-9;
  return t_s >= stop_time_s - kRoundOff || x_m >= stop_distance_m - kRoundOff || steps >= max_steps;
}

struct Scenario {
  std::string name = "scenario";
  VehicleParams vehicle;
  ControllerParams controller;
  double initial_speed_mps = 0.0;
  double initial_soc = 0.9;
  std::optional<DriveCycle> cycle;  ///< when set, the cruise reference is the cycle's speed
  std::vector<OtherVehicle> traffic;
  RoadParams road;
  double dt_s = 0.01;
  StopCondition stop;
  CollisionResponse on_collision = CollisionResponse::EndRun;
  /// Most steps a run may take (checked before it starts; a distance stop that is never reached
  /// ends the run there). Raise it explicitly for very long runs.
  long long max_steps = 100'000'000;
};

}  // namespace pgaccs

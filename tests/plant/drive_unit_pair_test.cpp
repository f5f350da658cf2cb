// Two drive units as one equivalent unit: the split strategies, the envelope, what an idle unit
// drags, and a whole two-motor car whose energy books close (plant/drive_unit_pair.h).
#include <gtest/gtest.h>

#include <cmath>

#include "pgaccs/io/scenario_file.h"
#include "pgaccs/plant/drive_unit_pair.h"
#include "pgaccs/sim/simulator.h"
#include "pgaccs/units.h"
#include "test_util.h"

using namespace pgaccs;

namespace {

MotorParams unit(double torque_Nm, double power_W, PhysicalLossCoefficients c, MachineType machine = MachineType::PermanentMagnet) {
  MotorParams m;
  m.machine = machine;
  m.torque_max_Nm = torque_Nm;
  m.power_max_W = power_W;
  m.speed_max_radps = rpm_to_radps(16000.0);
  m.loss_kind = LossModelKind::Physical;
  m.physical = c;
  m.drag_with_inverter_off = ZeroTorqueDrag::SpinLosses;
  rebuild_loss_map(m);
  build_spin_losses(m);
  return m;
}

PhysicalLossCoefficients copper_only() {
  PhysicalLossCoefficients c;
  c.standing = c.conduction = c.hysteresis = c.eddy = c.field_weakening = 0.0;
  c.copper = 0.1;
  return c;
}

}  // namespace

TEST(DriveUnitPair, TwoEqualUnitsWithOnlyCopperLossShareTheTorqueHalfAndHalf) {
  // Loss c T^2 per unit: the least total for T is T/2 each, c T^2 / 2, half what one unit alone loses.
  const MotorParams a = unit(300.0, 150e3, copper_only());
  SecondDriveUnitParams b{unit(300.0, 150e3, copper_only()), 9.0, TorqueSplit::LeastLoss, false};
  const double w = 300.0;
  for (double t : {60.0, 150.0, 300.0}) {
    const TorqueShare s = split_torque(a, 9.0, b, t, w);
    EXPECT_NEAR(s.primary_Nm, t / 2, 1e-9);
    EXPECT_NEAR(s.secondary_Nm, t / 2, 1e-9);
    EXPECT_NEAR(s.loss_W, 2.0 * a.losses.loss_W(t / 2, w), 1e-9);
    EXPECT_LT(s.loss_W, 0.51 * a.losses.loss_W(t, w) + 1e-9);
  }
}

TEST(DriveUnitPair, LeastLossNeverLosesMoreThanPrimaryFirstAndPrimaryFirstUsesOneAxleAtLightLoad) {
  const PhysicalLossCoefficients pm;  // the measured permanent-magnet class
  const MotorParams rear = unit(420.0, 200e3, pm);
  SecondDriveUnitParams front{unit(220.0, 150e3, pm, MachineType::Induction), 9.0, TorqueSplit::LeastLoss, false};
  SecondDriveUnitParams first = front;
  first.split = TorqueSplit::PrimaryFirst;
  for (double w = 0.0; w < 1500.0; w += 97.0) {
    for (double t = -600.0; t <= 600.0; t += 37.0) {
      const TorqueShare best = split_torque(rear, 9.0, front, t, w);
      const TorqueShare pf = split_torque(rear, 9.0, first, t, w);
      EXPECT_LE(best.loss_W, pf.loss_W + 1e-9);
      EXPECT_NEAR(best.primary_Nm + best.secondary_Nm, std::clamp(t, -(torque_limit_Nm(rear, w) + torque_limit_Nm(front.motor, w)),
                                                                   torque_limit_Nm(rear, w) + torque_limit_Nm(front.motor, w)), 1e-9);
      if (std::abs(t) <= torque_limit_Nm(rear, w)) {
        EXPECT_EQ(pf.secondary_Nm, 0.0);
      }
    }
  }
}

TEST(DriveUnitPair, AnIdleMagnetUnitDragsItsSpinLossesAndAnInductionUnitOrADecoupledOneNothing) {
  const PhysicalLossCoefficients pm;
  const MotorParams rear = unit(420.0, 200e3, pm);
  const double w = 800.0, t = 50.0;  // light load: the rear alone
  for (auto [machine, decoupler, drags] : {std::tuple{MachineType::PermanentMagnet, false, true},
                                           std::tuple{MachineType::PermanentMagnet, true, false},
                                           std::tuple{MachineType::Induction, false, false}}) {
    SecondDriveUnitParams front{unit(220.0, 150e3, pm, machine), 9.0, TorqueSplit::PrimaryFirst, decoupler};
    const TorqueShare s = split_torque(rear, 9.0, front, t, w);
    EXPECT_EQ(s.secondary_Nm, 0.0);
    EXPECT_NEAR(s.loss_W, rear.losses.loss_W(t, w) + (drags ? front.motor.spin_losses.loss_W(w) : 0.0), 1e-9);
    const MotorParams eq = pair_drive_units(rear, 9.0, front);
    EXPECT_NEAR(eq.spin_losses.loss_W(w), rear.spin_losses.loss_W(w) + (drags ? front.motor.spin_losses.loss_W(w) : 0.0),
                1e-6 * rear.power_max_W);
  }
}

TEST(DriveUnitPair, TheEquivalentUnitsEnvelopeIsTheSumAtTheWheels) {
  const PhysicalLossCoefficients pm;
  const MotorParams rear = unit(400.0, 200e3, pm);
  SecondDriveUnitParams front{unit(200.0, 100e3, pm), 4.5, TorqueSplit::LeastLoss, false};  // half the ratio: k = 0.5
  const MotorParams eq = pair_drive_units(rear, 9.0, front);
  EXPECT_DOUBLE_EQ(eq.torque_max_Nm, 400.0 + 0.5 * 200.0);
  EXPECT_DOUBLE_EQ(eq.power_max_W, 300e3);
  EXPECT_DOUBLE_EQ(eq.speed_max_radps, rpm_to_radps(16000.0));  // min(16000, 16000 / 0.5)
}

TEST(DriveUnitPair, ATwoMotorCarFollowsUddsWithItsBooksClosedAndTheLeastLossSplitUsesLessEnergy) {
  auto run = [](const std::string& split) {
    Scenario s = load_scenario_text(
        "[vehicle]\npreset = \"tesla_model3_rwd_2022\"\n"
        "[vehicle.second_drive_unit]\nmachine = \"induction\"\npower_max_kW = 150\ntorque_max_Nm = 220\nsplit = \"" + split + "\"\n"
        "[simulation]\ndt_s = 0.01\n[start]\nsoc = 0.9\n[drive_cycle]\nbuiltin = \"UDDS\"\n",
        "two_motor.toml").scenario;
    Simulator sim(s);
    return sim.run().summary;
  };
  const Summary least = run("least_loss"), first = run("primary_first");
  for (const Summary* r : {&least, &first}) {
    EXPECT_LT(std::abs(r->energy_balance_residual()), 1e-9);
    EXPECT_EQ(r->cycle_tolerance_violation_s, 0.0);
  }
  EXPECT_LE(least.energy.battery_chemical_J, first.energy.battery_chemical_J);
}

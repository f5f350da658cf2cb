// The physical drive-unit loss model: its closed form, its spin losses, and each fit against the
// measured map it was fitted to (data/motor_maps/advisor, docs/drive-unit-losses.md).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "pgaccs/plant/motor.h"
#include "pgaccs/units.h"
#include "test_util.h"

using namespace pgaccs;
using pgaccs::test::repo_path;

namespace {

MotorParams physical_motor(const PhysicalLossCoefficients& c, double torque_max_Nm, double power_max_W,
                           double speed_max_radps, MachineType machine = MachineType::PermanentMagnet) {
  MotorParams p;
  p.machine = machine;
  p.torque_max_Nm = torque_max_Nm;
  p.power_max_W = power_max_W;
  p.speed_max_radps = speed_max_radps;
  p.loss_kind = LossModelKind::Physical;
  p.physical = c;
  rebuild_loss_map(p);
  build_spin_losses(p);
  return p;
}

// Rows of a CSV file with a header (comment lines start with '#'), by column name.
std::vector<std::map<std::string, std::string>> read_csv(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    if (header.empty()) {
      header = cells;
      continue;
    }
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < header.size() && i < cells.size(); ++i) row[header[i]] = cells[i];
    rows.push_back(row);
  }
  return rows;
}

const PhysicalLossCoefficients kExample{0.002, 0.03, 0.11, 1.2, 0.009, 0.0025};

}  // namespace

TEST(PhysicalLosses, EachTermIsItsShareOfRatedPowerAtTheRatedPoint) {
  // At tau = 1, sigma = 1 (the base point) every term is its coefficient: the loss is their sum.
  const double T = 300.0, P = 150e3, w_base = P / T;
  const MotorParams m = physical_motor(kExample, T, P, 4.0 * w_base);
  const double sum = kExample.standing + kExample.conduction + kExample.copper + kExample.hysteresis + kExample.eddy;
  EXPECT_NEAR(m.losses.loss_W(T, w_base), P * sum, 1e-6 * P);
  // At standstill and zero torque only the standing loss is left.
  EXPECT_NEAR(m.losses.loss_W(0.0, 0.0), P * kExample.standing, 1e-9 * P);
  // Twice base speed at half torque: field weakening adds copper tau^2 fw (sigma - 1).
  const double tau = 0.5, sigma = 2.0;
  const double expected = kExample.standing + kExample.conduction * tau + kExample.copper * tau * tau * (1 + kExample.field_weakening) +
                          kExample.hysteresis * sigma + kExample.eddy * sigma * sigma;
  EXPECT_NEAR(m.losses.loss_W(tau * T, sigma * w_base), P * expected, 2e-4 * P);  // a grid point of the table
}

TEST(PhysicalLosses, LossesAreEvenInTorqueAndGrowWithTorqueAndSpeed) {
  const MotorParams m = physical_motor(kExample, 400.0, 200e3, rpm_to_radps(16000.0));
  for (double w = 0.0; w <= m.speed_max_radps; w += m.speed_max_radps / 37) {
    double last = -1.0;
    for (double t = 0.0; t <= m.torque_max_Nm; t += m.torque_max_Nm / 23) {
      const double l = m.losses.loss_W(t, w);
      EXPECT_NEAR(l, m.losses.loss_W(-t, w), 1e-9 * (1 + l));
      EXPECT_GE(l, last);
      EXPECT_TRUE(std::isfinite(l));
      last = l;
    }
  }
}

TEST(PhysicalLosses, AMagnetMachineDragsItsIronLossesWithTheInverterOffAndAnInductionMachineNothing) {
  const double T = 300.0, P = 150e3, w_base = P / T;
  const MotorParams pm = physical_motor(kExample, T, P, 4.0 * w_base);
  const MotorParams im = physical_motor(kExample, T, P, 4.0 * w_base, MachineType::Induction);
  for (double sigma : {0.0, 0.5, 1.0, 2.0, 4.0}) {
    EXPECT_NEAR(pm.spin_losses.loss_W(sigma * w_base), P * kExample.open_circuit_share(sigma), 1e-3 * P * kExample.eddy);
    EXPECT_EQ(im.spin_losses.loss_W(sigma * w_base), 0.0);
  }
}

// Each fit of fits.csv, evaluated by the simulator's own motor (the tabulated map, as a run uses it),
// against the measured map it was fitted to. The bound is the fit's own rms error (the tool's closed
// form) plus what tabulation may add, and 2.5 efficiency points at most for every map.
TEST(PhysicalLosses, EachFitReproducesItsMeasuredMap) {
  const std::string dir = repo_path("data/motor_maps/advisor/");
  const auto fits = read_csv(dir + "fits.csv");
  ASSERT_EQ(fits.size(), 7u);
  for (const auto& f : fits) {
    SCOPED_TRACE(f.at("map"));
    PhysicalLossCoefficients c;
    c.standing = std::stod(f.at("standing"));
    c.conduction = std::stod(f.at("conduction"));
    c.copper = std::stod(f.at("copper"));
    c.field_weakening = std::stod(f.at("field_weakening"));
    c.hysteresis = std::stod(f.at("hysteresis"));
    c.eddy = std::stod(f.at("eddy"));
    const auto envelope = read_csv(dir + f.at("map") + "_envelope.csv");
    const double speed_max = rpm_to_radps(std::stod(envelope.back().at("speed_rpm")));
    const MotorParams m = physical_motor(c, std::stod(f.at("torque_max_Nm")), 1e3 * std::stod(f.at("power_max_kW")), speed_max);
    double sum_sq = 0.0;
    int n = 0;
    for (const auto& pt : read_csv(dir + f.at("map") + ".csv")) {
      const double w = rpm_to_radps(std::stod(pt.at("speed_rpm"))), t = std::stod(pt.at("torque_Nm"));
      const double err_pt = 100.0 * (efficiency(m, t, w) - std::stod(pt.at("efficiency")));
      sum_sq += err_pt * err_pt;
      ++n;
    }
    ASSERT_EQ(n, std::stoi(f.at("points")));
    const double rms = std::sqrt(sum_sq / n);
    EXPECT_NEAR(rms, std::stod(f.at("rms_error_pt")), 0.15);
    EXPECT_LT(rms, 2.5);
  }
}

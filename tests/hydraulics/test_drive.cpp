// The hydraulic drive alone (no Simbody), against the closed forms of its
// linearization (calibration.hpp): the load pressure P_L = P_A - P_B obeys
//   (C_l/2) P_L' = K_q i - (k_e/2 + C_L) P_L - V w,
// and the mean pressure is a first-order mode at -k_e/C_l about (P_S + P_R)/2.
#include <gtest/gtest.h>

#include "support/measured.hpp"
#include "hydraulics/drive.hpp"
#include "model/model_loader.hpp"

using namespace antservo::hydraulics;

namespace {
PhysicalDrive calibrated() {
  const auto m = antservo::model::load_model("dsn70m-elevation");
  return calibrate(m.J_m, m.omega_m, m.D_over_C, DriveDesign::report());
}
}  // namespace

TEST(HydraulicDrive, LinearizedValveObeysTheLoadPressureEquation) {
  const PhysicalDrive d = calibrated();
  const double w0 = DriveDesign{}.operating_motor_rate;
  const HydraulicDrive drive(d, w0, {true, true, 0.0});
  const LinearizedDrive lin = linearize(d, w0);
  const double C_l = d.line.volume / d.line.bulk_modulus, Pm = drive.mid_pressure();
  for (double i : {0.0, 1e-4, -3e-3}) {
    for (double w : {0.0, 2.0, -50.0}) {
      const double PA = Pm + 2e5, PB = Pm - 5e5, PL = PA - PB;
      const PressureRates r = drive.pressure_rates(i, w, PA, PB);
      const double expected = (lin.K_q * i - (lin.valve_slope + d.line.leakage) * PL - d.displacement * w) / (C_l / 2.0);
      EXPECT_NEAR(r.dP_A - r.dP_B, expected, 1e-9 * (std::abs(expected) + 1e3)) << i << " " << w;
      // mean pressure: (P_A + P_B)/2 relaxes at -k_e / C_l towards P_mid (k_e = 2 valve_slope)
      const double mean_rate = 0.5 * (r.dP_A + r.dP_B), mean_dev = 0.5 * (PA + PB) - Pm;
      EXPECT_NEAR(mean_rate, -2.0 * lin.valve_slope / C_l * mean_dev, 1e-9 * std::abs(mean_rate) + 1e-6);
    }
  }
  // The current is clamped at the limit before the valve.
  EXPECT_EQ(drive.valve_flows(10.0, Pm, Pm).Q_A, drive.valve_flows(d.valve.current_limit, Pm, Pm).Q_A);
}

TEST(HydraulicDrive, SwitchesSelectTheValveLeakageAndSpool) {
  const PhysicalDrive d = calibrated();
  const HydraulicDrive sq(d, 2.0, {false, false, 50.0});
  const double PA = 9e6, PB = 7e6, i = 2e-3;
  const PortFlows f = sq.valve_flows(i, PA, PB), g = servovalve_flows(d.valve, i, PA, PB);
  EXPECT_EQ(f.Q_A, g.Q_A);
  EXPECT_EQ(f.Q_B, g.Q_B);
  EXPECT_EQ(sq.line().leakage, 0.0);
  EXPECT_GT(d.line.leakage, 0.0);
  EXPECT_DOUBLE_EQ(sq.spool_rate(1e-3, 0.0), 2.0 * M_PI * 50.0 * 1e-3);
  EXPECT_TRUE(sq.has_spool());
  const HydraulicDrive ideal(d, 2.0, {true, true, 0.0});
  EXPECT_EQ(ideal.spool_rate(1e-3, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(ideal.motor_torque(PA, PB), d.displacement * (PA - PB));
}

namespace {
// The drive's line equations at a closed (sqrt-orifice) valve with the motor turned
// at a constant rate, integrated by RK4 to their plateau.
std::pair<double, double> plateau(const HydraulicDrive& drive, double w, double PA, double PB) {
  const double dt = 2e-5;
  for (int k = 0; k < 200000; ++k) {
    auto f = [&](double a, double b) { return drive.pressure_rates(0.0, w, a, b); };
    const PressureRates k1 = f(PA, PB), k2 = f(PA + 0.5 * dt * k1.dP_A, PB + 0.5 * dt * k1.dP_B),
                        k3 = f(PA + 0.5 * dt * k2.dP_A, PB + 0.5 * dt * k2.dP_B), k4 = f(PA + dt * k3.dP_A, PB + dt * k3.dP_B);
    PA += dt / 6 * (k1.dP_A + 2 * k2.dP_A + 2 * k3.dP_A + k4.dP_A);
    PB += dt / 6 * (k1.dP_B + 2 * k2.dP_B + 2 * k3.dP_B + k4.dP_B);
  }
  return {PA, PB};
}
}  // namespace

TEST(HydraulicDrive, ReliefAndMakeUpHoldTheLinesAtTheirClosedFormPlateaus) {
  // A load driving the motor against a closed valve: line B is compressed, line A
  // emptied. With a relief to return and make-up check valves, B settles where the
  // relief passes the motor flow, P_relief + V w / K_rel, and A where the make-up
  // valve feeds it, P_R - P_crack - V w / K_mk (leakage off: the plateaus are exact).
  const double psi = 6894.757293168361, w = 5.0;
  DriveDesign d = DriveDesign::report();
  d.relief_pressure = 2500 * psi;
  d.relief_conductance = 1e-9;
  d.makeup_cracking_pressure = 5 * psi;
  const auto m = antservo::model::load_model("dsn70m-elevation");
  const PhysicalDrive p = calibrate(m.J_m, m.omega_m, m.D_over_C, d);
  const HydraulicDrive drive(p, p.calibration_rate, {false, false, 0.0});
  const double Pm = drive.mid_pressure(), Vw = p.displacement * w;
  const auto [PA, PB] = plateau(drive, w, Pm, Pm);
  // off the closed forms after 4 s, in psi (bound, measured)
  const double atm = 101325.0;  // the lines are absolute, the design's settings gauge
  EXPECT_NEAR_MEASURED(PB / psi, (d.relief_pressure + atm + Vw / d.relief_conductance) / psi, 2.9e-9, 2.9e-10);
  EXPECT_NEAR_MEASURED(PA / psi, (d.P_R + atm - d.makeup_cracking_pressure - Vw / d.makeup_conductance) / psi, 2.3e-12, 2.3e-13);
  // Cross-port relief alone: the difference settles at its setting plus V w / K_x.
  DriveDesign x = DriveDesign::report();
  x.cross_relief_pressure = 3000 * psi;
  const PhysicalDrive px = calibrate(m.J_m, m.omega_m, m.D_over_C, x);
  const HydraulicDrive cross(px, px.calibration_rate, {false, false, 0.0});
  const auto [QA, QB] = plateau(cross, w, Pm, Pm);
  // in psi (bound, measured)
  EXPECT_NEAR_MEASURED((QB - QA) / psi, (x.cross_relief_pressure + Vw / x.cross_relief_conductance) / psi, 3.7e-10, 3.7e-11);
  EXPECT_NEAR_MEASURED(0.5 * (QA + QB) / psi, Pm / psi, 1.5e-8, 1.7e-9);  // a closed circuit: the mean level stays
}

TEST(EntrainedAir, MixtureModulusClosedForms) {
  EntrainedAir air;
  air.fraction = 0.01;
  air.polytropic_index = 1.4;
  air.liquid_bulk_modulus = 1.6e9;
  const double p0 = air.p_atm - air.vapour_pressure;
  // At atmospheric pressure the air fraction is alpha_0 itself (pressures absolute).
  EXPECT_NEAR(effective_bulk_modulus(air, air.p_atm), 1.0 / (0.99 / 1.6e9 + 0.01 / (1.4 * p0)), 1e-9 * 1.6e9);
  // High pressure: the air is compressed away, beta_e -> beta_L (1 % air, 1e8 Pa: within 0.1 %).
  EXPECT_GT(effective_bulk_modulus(air, 1e8) / 1.6e9, 0.999);
  // Near vapour pressure the mixture is all gas: beta_e -> n (P - P_v), no singularity.
  // (1 - alpha) falls like (P - P_v)^(1/n): at 1e-6 Pa above P_v it is 1.4e-6.
  const double eps = 1e-6;  // Pa above vapour pressure
  EXPECT_NEAR(effective_bulk_modulus(air, air.vapour_pressure + eps) / (1.4 * eps), 1.0, 1e-5);
  EXPECT_EQ(effective_bulk_modulus(air, 0.0), 0.0);  // at absolute zero: no stiffness at all
  // Rising with pressure, and air-free oil is the liquid's modulus.
  double prev = 0.0;
  for (double p = 1.5e3; p < 3e7; p *= 3.0) {
    const double b = effective_bulk_modulus(air, p);
    EXPECT_GT(b, prev) << p;
    prev = b;
  }
  air.fraction = 0.0;
  EXPECT_EQ(effective_bulk_modulus(air, 123.0), 1.6e9);
}

TEST(EntrainedAir, CalibratedAtTheMeanPressureAndALineDrainedApproachesVapourPressure) {
  const auto m = antservo::model::load_model("dsn70m-elevation");
  DriveDesign d = DriveDesign::report();
  d.air_fraction = 0.005;
  const PhysicalDrive p = calibrate(m.J_m, m.omega_m, m.D_over_C, d);
  const double Pm = 0.5 * (d.P_S + d.P_R) + 101325.0;  // absolute
  EXPECT_NEAR(effective_bulk_modulus(p.line.air, Pm), d.bulk_modulus, 1e-9 * d.bulk_modulus);  // the design value holds there
  EXPECT_GT(p.line.air.liquid_bulk_modulus, d.bulk_modulus);
  EXPECT_NEAR(linearize(p, p.calibration_rate).omega_m, m.omega_m, 1e-12);
  // A motor turned against the closed valve empties line A: its pressure falls
  // towards vapour pressure as the air expands, and never below it.
  const HydraulicDrive drive(p, p.calibration_rate, {false, false, 0.0});
  const double floor = p.line.air.vapour_pressure;  // absolute
  double PA = Pm, PB = Pm, lowest = PA;
  const double dt = 1e-3, w = 100.0;
  for (int k = 0; k < 200000; ++k) {  // 200 s, RK4
    auto f = [&](double a, double b) { return drive.pressure_rates(0.0, w, a, b); };
    const PressureRates k1 = f(PA, PB), k2 = f(PA + 0.5 * dt * k1.dP_A, PB + 0.5 * dt * k1.dP_B),
                        k3 = f(PA + 0.5 * dt * k2.dP_A, PB + 0.5 * dt * k2.dP_B), k4 = f(PA + dt * k3.dP_A, PB + dt * k3.dP_B);
    PA += dt / 6 * (k1.dP_A + 2 * k2.dP_A + 2 * k3.dP_A + k4.dP_A);
    PB += dt / 6 * (k1.dP_B + 2 * k2.dP_B + 2 * k3.dP_B + k4.dP_B);
    lowest = std::min(lowest, PA);
    ASSERT_GT(PA, floor) << "t = " << k * dt;
  }
  EXPECT_LT(lowest - floor, 1e3);  // it did get there (within 1 kPa)
}

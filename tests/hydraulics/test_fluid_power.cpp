// Fluid-power physics alone: orifice law, valve, lines, and the calibration
// round trip checked by an independent finite-difference linearization.
#include <gtest/gtest.h>

#include <cmath>

#include "hydraulics/calibration.hpp"
#include "hydraulics/fluid_power.hpp"
#include "model/model_loader.hpp"

using namespace antservo::hydraulics;

TEST(Orifice, SquareRootLawWithC1LaminarRegion) {
  const double pt = 1e5;
  EXPECT_DOUBLE_EQ(orifice_flow(2.0, 4e6, pt), 2.0 * 2000.0);
  EXPECT_DOUBLE_EQ(orifice_flow(2.0, -4e6, pt), -2.0 * 2000.0);  // reverses with the drop
  EXPECT_EQ(orifice_flow(2.0, 0.0, pt), 0.0);
  // value and slope continuous at the laminar edge
  const double inside = std::nextafter(pt, 0.0);  // the laminar branch, one ulp inside
  EXPECT_NEAR(signed_sqrt_laminar(inside, pt), std::sqrt(pt), 1e-12 * std::sqrt(pt));
  EXPECT_NEAR(signed_sqrt_laminar_slope(inside, pt), 0.5 / std::sqrt(pt), 1e-12 / std::sqrt(pt));
  EXPECT_NEAR(signed_sqrt_laminar(-inside, pt), -std::sqrt(pt), 1e-12 * std::sqrt(pt));
  EXPECT_NEAR(signed_sqrt_laminar_slope(pt, pt), 0.5 / std::sqrt(pt), 1e-15);
  // finite slope at zero drop: 5/(4 sqrt(p_t))
  EXPECT_DOUBLE_EQ(signed_sqrt_laminar_slope(0.0, pt), 1.25 / std::sqrt(pt));
  // slope matches a central difference inside the laminar region
  const double p = 0.3 * pt, h = 1e-3;
  EXPECT_NEAR(signed_sqrt_laminar_slope(p, pt), (signed_sqrt_laminar(p + h, pt) - signed_sqrt_laminar(p - h, pt)) / (2 * h), 1e-9);
}

TEST(Servovalve, CriticalCenterFlowsAndCurrentLimit) {
  ServovalveParameters v{1e-3, 0.01, 20e6, 0.5e6, 1e4};
  const PortFlows zero = servovalve_flows(v, 0.0, 10e6, 10e6);
  EXPECT_EQ(zero.Q_A, 0.0);
  EXPECT_EQ(zero.Q_B, 0.0);
  const PortFlows q = servovalve_flows(v, 0.005, 12e6, 8e6);
  EXPECT_DOUBLE_EQ(q.Q_A, 1e-3 * 0.005 * std::sqrt(8e6));
  EXPECT_DOUBLE_EQ(q.Q_B, -1e-3 * 0.005 * std::sqrt(7.5e6));
  const PortFlows r = servovalve_flows(v, -0.005, 12e6, 8e6);
  EXPECT_DOUBLE_EQ(r.Q_A, -1e-3 * 0.005 * std::sqrt(11.5e6));
  EXPECT_DOUBLE_EQ(r.Q_B, 1e-3 * 0.005 * std::sqrt(12e6));
  // saturation: twice the limit gives the flow of the limit
  EXPECT_DOUBLE_EQ(servovalve_flows(v, 0.05, 12e6, 8e6).Q_A, servovalve_flows(v, 0.01, 12e6, 8e6).Q_A);
  // line pressure above supply: the supply edge flow reverses (back into the supply)
  EXPECT_LT(servovalve_flows(v, 0.005, 21e6, 8e6).Q_A, 0.0);
}

TEST(Lines, ContinuityLeakageAndRelief) {
  LineParameters l;
  l.volume = 0.01;
  l.bulk_modulus = 1e9;
  l.leakage = 1e-12;
  l.relief_pressure = 25e6;
  l.relief_conductance = 1e-9;
  const PortFlows q{1e-4, -1e-4};
  const double V = 3e-5, w = 2.0;
  const PressureRates r = line_pressure_rates(l, V, q, w, 12e6, 8e6);
  const double Cl = 0.01 / 1e9;
  EXPECT_DOUBLE_EQ(r.dP_A, (1e-4 - V * w - 1e-12 * 4e6) / Cl);
  EXPECT_DOUBLE_EQ(r.dP_B, (-1e-4 + V * w + 1e-12 * 4e6) / Cl);
  EXPECT_DOUBLE_EQ(relief_flow(l, 26e6), 1e-9 * 1e6);
  EXPECT_EQ(relief_flow(l, 24e6), 0.0);
}

TEST(Calibration, ReproducesTheReportsOmegaMAndDOverC) {
  const auto m = antservo::model::load_model("dsn64m-elevation");
  const DriveDesign d;
  const PhysicalDrive p = calibrate(m.J_m, m.omega_m, m.D_over_C, d);
  const LinearizedDrive L = linearize(p, d.operating_motor_rate);
  EXPECT_NEAR(L.omega_m, 9.594, 1e-12);
  EXPECT_NEAR(L.D_over_C, 1.2, 1e-12);
  // Independent check: finite-difference linearization of the nonlinear valve and
  // line equations at the operating point. The load-pressure mode obeys
  // dP_L/dt = a P_L + b w + ..., with a = -D/C and b = -V/C.
  const double w0 = d.operating_motor_rate, V = p.displacement;
  const double Pm = 0.5 * (p.valve.P_S + p.valve.P_R);
  // steady current: Q_A = V w0 at P_A = P_B = Pm
  const double i0 = V * w0 / (p.valve.K_v * std::sqrt(p.valve.P_S - Pm));
  auto dPL = [&](double PL, double w) {
    const double PA = Pm + PL / 2, PB = Pm - PL / 2;
    const PressureRates r = line_pressure_rates(p.line, V, servovalve_flows(p.valve, i0, PA, PB), w, PA, PB);
    return r.dP_A - r.dP_B;
  };
  const double h = 10.0;  // Pa
  const double a = (dPL(h, w0) - dPL(-h, w0)) / (2 * h);
  const double b = (dPL(0, w0 + 1e-4) - dPL(0, w0 - 1e-4)) / 2e-4;
  const double C = -V / b;
  EXPECT_NEAR(-a, 1.2, 1e-6);
  EXPECT_NEAR(std::sqrt(V * V / (m.J_m * C)), 9.594, 1e-6);
  // The valve's part of D/C grows with rate: at the maximum slew rate it dominates.
  EXPECT_GT(d_over_c_at_rate(p, d.max_motor_rate), 5.0 * 1.2);
  EXPECT_NEAR(d_over_c_at_rate(p, 0.0), p.line.leakage / L.C, 1e-12);
}

TEST(Calibration, RefusesAnOperatingRateWhoseValveSlopeExceedsD) {
  const auto m = antservo::model::load_model("dsn64m-elevation");
  DriveDesign d;
  d.operating_motor_rate = 100.0;
  EXPECT_THROW(calibrate(m.J_m, m.omega_m, m.D_over_C, d), CalibrationError);
  EXPECT_THROW(calibrate(-1.0, m.omega_m, m.D_over_C, DriveDesign{}), CalibrationError);
}

TEST(Calibration, TheValvesShareOfDIsADriveKey) {
  // k_e/2 = V w0 / (2 (P_S - P_R)) = s D sets the calibration rate w0 = 2 s D (P_S - P_R) / V.
  const auto m = antservo::model::load_model("dsn70m-elevation");
  const double C = 3.0e-5 * 3.0e-5 / (m.J_m * m.omega_m * m.omega_m), D = 1.2 * C;
  for (double s : {0.05, 0.5, 1.0}) {
    DriveDesign d;
    d.valve_damping_share = s;
    const PhysicalDrive p = calibrate(m.J_m, m.omega_m, m.D_over_C, d);
    EXPECT_NEAR(p.calibration_rate, 2.0 * s * D * (d.P_S - d.P_R) / d.displacement, 1e-12 * p.calibration_rate);
    const LinearizedDrive L = linearize(p, p.calibration_rate);
    EXPECT_NEAR(L.valve_slope / L.D, s, 1e-9) << s;  // the laminar region is far below the edge drop
    EXPECT_NEAR(L.D_over_C, 1.2, 1e-9) << s;
    EXPECT_NEAR(p.line.leakage, (1.0 - s) * D, 1e-9 * D) << s;
  }
  // The report read literally (s = 1): the valve alone at 13.5 motor rad/s, 0.027 deg/s at the axis.
  DriveDesign lit;
  lit.valve_damping_share = 1.0;
  EXPECT_NEAR(calibrate(m.J_m, m.omega_m, m.D_over_C, lit).calibration_rate / 28700.0 * 180.0 / M_PI, 0.0269, 1e-4);
  // The default split: 15 % valve at the sidereal rate of 2 motor rad/s (docs/nonlinear-machine.md).
  const PhysicalDrive def = calibrate(m.J_m, m.omega_m, m.D_over_C, DriveDesign{});
  EXPECT_EQ(def.calibration_rate, 2.0);
  EXPECT_NEAR(linearize(def, 2.0).valve_slope / linearize(def, 2.0).D, 0.148, 1e-3);
  DriveDesign too_much;
  too_much.valve_damping_share = 1.0;
  too_much.max_motor_rate = 5.0;  // the share would need a rate above the valve's maximum
  EXPECT_THROW(calibrate(m.J_m, m.omega_m, m.D_over_C, too_much), CalibrationError);
}

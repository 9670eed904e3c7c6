// The hydraulic energy ledger (fluid_power.hpp: line_powers, line_stored_energy;
// countertorque_circuit.hpp) against closed forms, an independent quadrature, a
// published bulk-modulus chart, and a continuity equation with one sign mutated.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>

#include "support/measured.hpp"
#include "hydraulics/countertorque_circuit.hpp"
#include "hydraulics/drive.hpp"
#include "model/model_loader.hpp"

using namespace antservo::hydraulics;

namespace {
constexpr double kPsi = 6894.757293168361, kAtm = 101325.0;

PhysicalDrive default_drive() {
  const auto m = antservo::model::load_model("dsn70m-elevation");
  return calibrate(m.J_m, m.omega_m, m.D_over_C, DriveDesign{});
}
}  // namespace

TEST(LineStoredEnergy, ClosedFormWithoutAirAndQuadratureWithIt) {
  LineParameters l;
  l.volume = 0.02;
  l.bulk_modulus = 7e8;
  const double p0 = 8e6, p = 1.2e7;
  EXPECT_DOUBLE_EQ(line_stored_energy(l, p, p0), 0.5 * l.volume / l.bulk_modulus * (p * p - p0 * p0));
  // With 1 % air: against composite Simpson on s C(s) in s itself (an independent
  // rule and variable), 2e6 intervals, from near the vapour pressure to 2500 psia.
  l.air.fraction = 0.01;
  l.air.liquid_bulk_modulus = 1.6e9;
  auto simpson = [&](double a, double b) {
    const int n = 2000000;
    const double h = (b - a) / n;
    double sum = 0.0;
    for (int k = 0; k <= n; ++k) {
      const double s = a + k * h;
      sum += (k == 0 || k == n ? 1.0 : (k % 2 ? 4.0 : 2.0)) * s * line_compliance(l, s);
    }
    return sum * h / 3.0;
  };
  for (const auto& [a, b] : {std::pair{8e6, 1.7e7}, std::pair{8e6, 2e5}, std::pair{3e5, 5e3}}) {
    const double ref = simpson(a, b), got = line_stored_energy(l, b, a);
    // measured: 4e-13, 2e-12 and 3e-11 relative (the last down to 5 kPa, where the
    // gas dominates and Simpson in s is the less accurate of the two)
    EXPECT_NEAR(got, ref, 3e-10 * std::abs(ref)) << a << " -> " << b;
  }
  EXPECT_TRUE(std::isnan(line_stored_energy(l, 500.0, 8e6)));  // below the vapour pressure: no oil state
}

TEST(EntrainedAir, BulkModulusAgainstPublishedValuesAtThreePoints) {
  // Isothermal compression (n = 1), as in a static chart.
  EntrainedAir air;
  air.polytropic_index = 1.0;
  air.vapour_pressure = 0.0;  // the charts ignore it (1 kPa moves these figures by < 1e-4)
  air.p_atm = 14.7 * kPsi;
  // The Lee Company's Technical Hydraulic Handbook, "Bulk Modulus (Actual)": the
  // entrained-air factor E_A of its worked examples for 2 % air, MIL-H-83282 (B_ref =
  // 300 000 psi times its pressure and temperature factors), read from its chart:
  // 0.80 at 500 psi (liquid 0.91 x 1.10 x B_ref) and 0.98 at 2000 psi (0.98 x 0.86 x B_ref).
  air.fraction = 0.02;
  struct Point {
    double psig, liquid_psi, chart;
  };
  for (const Point& pt : {Point{500.0, 0.91 * 1.10 * 300000.0, 0.80}, Point{2000.0, 0.98 * 0.86 * 300000.0, 0.98}}) {
    air.liquid_bulk_modulus = pt.liquid_psi * kPsi;
    const double E_A = effective_bulk_modulus(air, (pt.psig + 14.7) * kPsi) / air.liquid_bulk_modulus;
    // measured: 0.747 against 0.80 (the chart read to two digits; the lumped mixture
    // without air dissolving is the softer) and 0.982 against 0.98
    EXPECT_NEAR(E_A, pt.chart, 0.06) << pt.psig << " psi";
  }
  // E. O. Doebelin, System Dynamics (Marcel Dekker 1998), ch. 4, the worked example of
  // fluid compliance: 1 % air bubbles by volume at a 500 psia operating point, liquid
  // 250 000 psi, isothermal gas modulus B_g = p = 500 psi, so (rigid container)
  // 1/B_e = 0.99/250 000 + 0.01/500 psi^-1: 41 736 psi. The air fraction at 500 psia
  // is 1 % for alpha_0 solving alpha_0 (14.7/500) / (alpha_0 (14.7/500) + 1 - alpha_0) = 0.01.
  const double r = 14.7 / 500.0, alpha_0 = 0.01 / (r - 0.01 * r + 0.01);
  air.fraction = alpha_0;
  air.liquid_bulk_modulus = 250000.0 * kPsi;
  EXPECT_NEAR_MEASURED(effective_bulk_modulus(air, 500.0 * kPsi) / kPsi, 1.0 / (0.99 / 250000.0 + 0.01 / 500.0), 1e-9, 1e-10);  // psi
}

namespace {
/// A drive turning an inertia J (motor shaft) with a viscous load c, the valve
/// current i(t), integrated by RK4 with the ledger's accumulators in the state:
/// y = (P_A, P_B, w, supply, losses, shaft, |supply|). `mutate` may change the
/// pressure rates (a sign error in continuity).
struct LedgerRun {
  double residual_relative = 0.0;
  double P_min = 1e300, P_max = -1e300;
};
LedgerRun run_ledger(const HydraulicDrive& drive, double J, double c, const std::function<double(double)>& current, double w0,
                     double duration, const std::function<void(const LineFlows&, PressureRates&, double, double)>& mutate = {}) {
  using Y = std::array<double, 7>;
  const double Pm = drive.mid_pressure();
  auto f = [&](double t, const Y& y) {
    const HydraulicDrive::Evaluation e = drive.evaluate(current(t), y[2], y[0], y[1]);
    PressureRates r = e.rates;
    if (mutate) mutate(e.flows, r, y[0], y[1]);
    const double T = drive.motor_torque(y[0], y[1]);
    Y d{};
    d[0] = r.dP_A;
    d[1] = r.dP_B;
    d[2] = (T - c * y[2]) / J;
    d[3] = e.powers.supply;
    d[4] = e.powers.losses();
    d[5] = T * y[2];  // shaft work from the mechanical side: torque times rate
    d[6] = std::abs(e.powers.supply) + std::abs(T * y[2]) + e.powers.losses();
    return d;
  };
  Y y{Pm, Pm, w0, 0, 0, 0, 0};
  const double dt = 2e-5;
  const int n = static_cast<int>(duration / dt);
  LedgerRun out;
  double worst = 0.0;
  for (int k = 0; k < n; ++k) {
    const double t = k * dt;
    auto add = [](const Y& a, const Y& b, double h) {
      Y r;
      for (std::size_t i = 0; i < a.size(); ++i) r[i] = a[i] + h * b[i];
      return r;
    };
    const Y k1 = f(t, y), k2 = f(t + dt / 2, add(y, k1, dt / 2)), k3 = f(t + dt / 2, add(y, k2, dt / 2)), k4 = f(t + dt, add(y, k3, dt));
    for (std::size_t i = 0; i < y.size(); ++i) y[i] += dt / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    const double stored = drive.stored_energy(y[0], y[1]);
    worst = std::max(worst, std::abs(y[3] - y[5] - y[4] - stored));
    out.P_min = std::min({out.P_min, y[0], y[1]});
    out.P_max = std::max({out.P_max, y[0], y[1]});
  }
  out.residual_relative = worst / y[6];
  return out;
}
}  // namespace

TEST(HydraulicLedger, SupplyEqualsShaftWorkPlusLossesPlusStoredEnergyAndCatchesASignError) {
  // The default drive (sqrt valve, air, make-up, cross-port and supply check valves),
  // a reversing valve current that saturates and drives the lines to both limits.
  const PhysicalDrive p = default_drive();
  const HydraulicDrive drive(p, p.calibration_rate, {false, true, 0.0});
  const double J = 5.0, c = 0.05, i_max = p.valve.current_limit;
  // reversals of a saturated valve against a heavy inertia: braking pressure
  auto current = [i_max](double t) { return 1.5 * i_max * std::tanh(5.0 * std::sin(2.0 * t)); };
  const LedgerRun ok = run_ledger(drive, J, c, current, 0.0, 3.0);
  // measured 5.3e-15 of the gross power throughput (RK4 at 20 us); the lines went
  // from 45.8 to 2905 psia
  EXPECT_LT(ok.residual_relative, 5e-14);
  EXPECT_GT(ok.P_max, p.valve.P_S);  // the cross-port relief and the check valves were exercised
  EXPECT_LT(ok.P_min, p.line.makeup_pressure);
  // One sign mutated in line continuity: the motor's flow into B taken out instead.
  const LedgerRun motor = run_ledger(drive, J, c, current, 0.0, 3.0, [&](const LineFlows& fl, PressureRates& r, double, double PB) {
    r.dP_B -= 2.0 * fl.motor / line_compliance(p.line, PB);
  });
  EXPECT_GT(motor.residual_relative, 1e-3);  // measured 0.31
  // ... or the leakage into B of the wrong sign.
  const LedgerRun leak = run_ledger(drive, J, c, current, 0.0, 3.0, [&](const LineFlows& fl, PressureRates& r, double, double PB) {
    r.dP_B -= 2.0 * fl.leakage / line_compliance(p.line, PB);
  });
  EXPECT_GT(leak.residual_relative, 1e-3);  // measured 0.060
}

TEST(HydraulicLedger, BrakedInertiaAgainstAClosedValveRidesTheCrossPortRelief) {
  // An inertia spinning at w0 with the valve closed pumps line A into line B. The
  // make-up valves hold A at their opening pressure P_R - P_crack while B rises until
  // the cross-port relief passes the motor's flow: P_B - P_A = P_x + V w / K_x (closed
  // form, quasi-steady), the braking torque V (P_B - P_A). The kinetic energy lost goes
  // into the relief and check valves and the lines' compression.
  const PhysicalDrive p = default_drive();
  const HydraulicDrive drive(p, p.calibration_rate, {false, false, 0.0});  // leakage off: the plateau exact
  const double V = p.displacement, J = 2000.0, w0 = 100.0;  // a large inertia: w changes slowly
  using Y = std::array<double, 6>;  // P_A, P_B, w, relief-and-check loss, leakage loss, supply
  auto f = [&](const Y& y) {
    const HydraulicDrive::Evaluation e = drive.evaluate(0.0, y[2], y[0], y[1]);
    return Y{e.rates.dP_A, e.rates.dP_B, drive.motor_torque(y[0], y[1]) / J, e.powers.relief_and_check, e.powers.leakage, e.powers.supply};
  };
  const double Pm = drive.mid_pressure();
  Y y{Pm, Pm, w0, 0, 0, 0};
  const double dt = 1e-5;
  for (int k = 0; k < 100000; ++k) {  // 1 s
    auto add = [](const Y& a, const Y& b, double h) {
      Y r;
      for (std::size_t i = 0; i < a.size(); ++i) r[i] = a[i] + h * b[i];
      return r;
    };
    const Y k1 = f(y), k2 = f(add(y, k1, dt / 2)), k3 = f(add(y, k2, dt / 2)), k4 = f(add(y, k3, dt));
    for (std::size_t i = 0; i < y.size(); ++i) y[i] += dt / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  }
  const double w = y[2];
  ASSERT_GT(w, 0.5 * w0);  // still turning: on the plateau
  // measured: 0.022 psi off the quasi-steady plateau (w falls at 0.3 rad/s^2 and the
  // lines lag it), and A 0.22 psi above P_mk
  EXPECT_NEAR(y[1] - y[0], p.line.cross_relief_pressure + V * w / p.line.cross_relief_conductance, 0.2 * kPsi);
  EXPECT_NEAR(y[0], p.line.makeup_pressure, 2.0 * kPsi);
  EXPECT_GT(y[1] - y[0], p.line.cross_relief_pressure);
  // Energy: the kinetic energy lost plus what the return line pushes in through the
  // make-up valves (P_R times their flow: the ledger's supply) goes into the valves'
  // losses and the lines' compression.
  const double dKE = 0.5 * J * (w0 * w0 - w * w), dE = drive.stored_energy(y[0], y[1]) - drive.stored_energy(Pm, Pm);
  EXPECT_GT(y[5], 0.0);
  EXPECT_NEAR(dKE + y[5], y[3] + y[4] + dE, 1e-9 * dKE);
}

TEST(CountertorqueCircuit, RegulatorFlowsAtConstantRateAndRestPressure) {
  const PhysicalDrive d = default_drive();
  CountertorqueCircuitParameters c;
  c.displacement = d.displacement / 4.0;
  c.pressure = 1000.0 * kPsi;
  c.P_S = d.valve.P_S;
  c.P_R = d.valve.P_R;
  c.line = d.line;
  c.motor_leakage = d.line.leakage / 4.0;
  c.regulator_time_constant = 0.02;
  c.regulator_max_flow = 4.0 * c.displacement * 125.0;
  {
    const CountertorqueCircuit ct(c);
    // At rest the regulator passes exactly the two motors' leakage.
    const double Pr = ct.rest_pressure();
    EXPECT_NEAR(ct.regulator_flow(Pr), 2.0 * c.motor_leakage * (Pr - c.P_R), 1e-15);
    EXPECT_LT(Pr, ct.setting());
  }
  // At a constant axis rate each pair settles where its regulator passes its motors'
  // flow and leakage: the pushing pair draws 2 V_ct w + 2 l_+, the backdriven pair
  // relieves 2 V_ct w - 2 l_-, so the regulators pass 4 V_ct |w| + 2 (l_+ - l_-) between
  // them (closed form; without leakage exactly 4 V_ct |w|).
  CountertorqueCircuitParameters tight = c;
  tight.motor_leakage = 0.0;
  for (const auto& [w, leaky] : {std::pair{5.0, true}, std::pair{60.0, true}, std::pair{-30.0, true}, std::pair{60.0, false}, std::pair{-5.0, false}}) {
    const CountertorqueCircuit circuit(leaky ? c : tight);
    const CountertorqueCircuit& ct = circuit;
    const double Pr = ct.rest_pressure();
    std::array<double, 2> P{Pr, Pr};
    const double dt = 1e-4;
    for (int k = 0; k < 20000; ++k)  // 2 s = 100 tau, RK4
      for (int g = 0; g < 2; ++g) {
        auto f = [&](double x) { return ct.evaluate(g, x, w, w).dP; };
        const double k1 = f(P[g]), k2 = f(P[g] + dt / 2 * k1), k3 = f(P[g] + dt / 2 * k2), k4 = f(P[g] + dt * k3);
        P[g] += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      }
    const double Q0 = ct.regulator_flow(P[0]), Q1 = ct.regulator_flow(P[1]);
    const double l = ct.parameters().motor_leakage, l_push = l * ((w > 0 ? P[0] : P[1]) - c.P_R), l_back = l * ((w > 0 ? P[1] : P[0]) - c.P_R);
    // measured 1.3e-12 of the flow
    EXPECT_NEAR(std::abs(Q0) + std::abs(Q1), 4.0 * c.displacement * std::abs(w) + 2.0 * (l_push - l_back), 1e-11 * 4.0 * c.displacement * std::abs(w))
        << w << (leaky ? " with leakage" : "");
    // the pushing pair sags below the setting, the backdriven one rises above it
    EXPECT_LT(w > 0 ? P[0] : P[1], Pr);
    EXPECT_GT(w > 0 ? P[1] : P[0], Pr);
    // the heat: supply - shaft = losses + 0 stored (steady)
    for (int g = 0; g < 2; ++g) {
      const auto e = ct.evaluate(g, P[g], w, w);
      EXPECT_NEAR(e.supply - e.shaft, e.regulator_loss + e.leakage_loss, 1e-9 * std::abs(e.supply) + 1e-9) << w << " pair " << g;
    }
  }
}

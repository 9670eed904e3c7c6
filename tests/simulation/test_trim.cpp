// A run starts in equilibrium (issue 20): the trim at t = 0 against the static closed
// form, and a friction joint that must slip at t = 0 slips.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "simulation/run_summary.hpp"
#include "simulation/scenario.hpp"
#include "simulation/simulate.hpp"

using namespace antservo;

namespace {
// The 70-m azimuth axis held by a P loop in a constant 3 MN-m wind from t = 0, with
// friction (the axis bearing's breakaway 3e4 N-m, a hundredth of the wind).
std::string write_scenario(const std::string& initial) {
  const std::string path = std::string(ANTSERVO_BINARY_DIR) + "/trim-" + initial + ".yaml";
  std::ofstream(path) << "name: trim\nmodel: dsn70m-azimuth\n"
                         "units: {angle: deg, rate: deg/s, torque: N-m, pressure: psi, time: s}\n"
                         "machine: {orifice: sqrt, backlash: true, clearance_motor_rad: 0.02, countertorque_pressure: 1000,"
                         " position_loop: {kp: 1.0}}\n"
                         "command: {kind: slew, time: 0.0, distance: 0.0, max_rate: 0.25, max_accel: 0.2}\n"
                         "wind: {kind: constant, value: 3.0e6}\n"
                         "initial: "
                      << initial << "\nduration: 10\noutput_interval: 0.05\n";
  return path;
}
struct TrimRun {
  simulation::SimulationResult res;
  std::vector<multibody::MachineSample> samples;
};
TrimRun run(const std::string& path) {
  const simulation::Scenario sc = simulation::load_scenario(path);
  const auto params = simulation::machine_parameters(sc);
  const multibody::AxisMachine machine(params, sc.inputs());
  TrimRun r;
  r.res = simulation::simulate(machine, sc.simulation, [&](const multibody::MachineSample& s) { r.samples.push_back(s); });
  EXPECT_TRUE(r.res.completed) << r.res.stop_reason;
  return r;
}
}  // namespace

TEST(Trim, ConstantWindAtTheStartAgainstTheStaticClosedForm) {
  const TrimRun r = run(write_scenario("trim"));
  EXPECT_EQ(r.res.initial_mode, "trim");
  EXPECT_TRUE(r.res.trim_converged) << r.res.trim_problem;
  EXPECT_LT(r.res.trim_residual_relative, 1e-9);  // measured 8e-13
  ASSERT_GT(r.samples.size(), 100u);
  const multibody::MachineSample& s0 = r.samples.front();
  // Each mesh carries its countertorque less a quarter of the gear's load, the whole
  // wind at the motor shaft: T_gear = T_wind / N (motor shaft, N = 28 700).
  const double N = 28700.0, quarter = 3.0e6 / N / 4.0;  // 26.13 N-m
  for (int k = 0; k < 4; ++k)  // measured: 25.3159 and -77.5807 N-m, 1e-12 from 51.4483 -+ 26.1324
    EXPECT_NEAR(s0.mesh_torque[k], s0.countertorque[k] - quarter, 1e-11) << k;
  // The structure stands deflected under the wind spread by inertia over the bullgear and
  // the five modes: mode i, on a spring J_i w_i^2 to the bullgear, carries T J_i / J with
  // J = J_B (1 + sum r_i), so it deflects T / (J w_i^2), and the RF axis, weighted by a_i,
  // leads the encoder by T / J sum a_i / w_i^2 (the physics review's hand formula).
  const double J = 0.1813 * 1.35581795 * (1.0 + 0.2356 + 0.4368 + 0.2494 + 0.0436 + 0.0132);  // kg m^2 at the motor shaft
  const double w[5] = {7.9670, 8.3120, 9.8900, 13.7470, 16.9020}, a[5] = {0.1331, 0.2767, 0.1169, 0.0099, 0.0376};
  double sum = 0.0;
  for (int i = 0; i < 5; ++i) sum += a[i] / (w[i] * w[i]);
  const double deflection_mdeg = 3.0e6 / N / J * sum * (180.0 / M_PI) * 1e3 / N;  // 3.2099 mdeg
  const double rf_minus_encoder = (s0.autocollimator_angle - s0.encoder_angle) * (180.0 / M_PI) * 1e3 / N;
  // measured: 3.20986 mdeg, 1.2e-9 relative from the hand formula
  EXPECT_NEAR(std::abs(rf_minus_encoder) / deflection_mdeg, 1.0, 1e-8);
  // ydot ~ 0: the run stays where it started (the integrator confirms the equilibrium)
  double drift_enc = 0.0, drift_mesh = 0.0, drift_p = 0.0;
  for (const auto& s : r.samples) {
    drift_enc = std::max(drift_enc, std::abs(s.encoder_angle - s0.encoder_angle) * (180.0 / M_PI) * 1e3 / N);
    drift_mesh = std::max(drift_mesh, std::abs(s.mesh_torque[0] - s0.mesh_torque[0]));
    drift_p = std::max(drift_p, std::abs(s.P_A - s0.P_A));
  }
  // measured over 10 s: 0 mdeg, 0 N-m (to the last bit) and 0.13 Pa of 6.5e6 on P_A
  EXPECT_LT(drift_enc, 1e-12);
  EXPECT_LT(drift_mesh, 1e-12);
  EXPECT_LT(drift_p, 1.3);
  EXPECT_EQ(r.res.breakaways_at_start, 0);  // a stuck joint carries no torque in the equilibrium
}

TEST(Trim, AtRestAJointThatMustSlipSlipsAtTheStart) {
  // initial: rest puts the wind on a structure held only by the stuck bearing, whose
  // breakaway (3e4 N-m) is a hundredth of it: the bearing slips at t = 0 (its root
  // |lambda| - T_s starts positive and never crossed zero before: 10 s stuck, encoder
  // error 6e-15 mdeg), and the axis moves until the loop holds it.
  const TrimRun r = run(write_scenario("rest"));
  EXPECT_EQ(r.res.initial_mode, "rest");
  EXPECT_GE(r.res.breakaways_at_start, 1);
  double peak = 0.0;
  for (const auto& s : r.samples)
    peak = std::max(peak, std::abs(s.position_command - s.encoder_angle) * (180.0 / M_PI) * 1e3 / 28700.0);
  EXPECT_GT(peak, 0.1);  // measured 1.79 mdeg (the start-up transient the trim avoids)
}

// The mesh metrics of the summary (issue 20): time open, the smallest preload margin
// and the openings after the settling time, against the quasi-static closed form of a
// slow wind ramp on the 70-m azimuth axis.
#include <gtest/gtest.h>

#include <string>

#include "simulation/drive_figures.hpp"
#include "simulation/run_summary.hpp"
#include "simulation/scenario.hpp"
#include "simulation/simulate.hpp"

using namespace antservo;

namespace {
simulation::RunSummary run(const std::string& path, const std::vector<input::Override>& set) {
  const simulation::Scenario sc = simulation::load_scenario(path, set);
  const auto params = simulation::machine_parameters(sc);
  const multibody::AxisMachine machine(params, sc.inputs());
  simulation::RunSummarizer summary(sc, params);
  const auto res = simulation::simulate(machine, sc.simulation, [&](const multibody::MachineSample& s) { summary.add(s); });
  EXPECT_TRUE(res.completed) << res.stop_reason;
  return summary.finish(res);
}
}  // namespace

TEST(MeshMetrics, SlowWindRampAgainstTheQuasiStaticClosedForm) {
  // wind-ramp-70m-azimuth-ct250psi: the wind ramps at 1.5e5 N-m/s from t = 1 s to
  // 3.6 MN-m at the axis while a P loop holds the axis; friction off and the ideal
  // countertorque, so that the gear carries the whole wind. Each reducer's mesh
  // carries T_ct -+ T_gear/4 (motor shaft), T_ct = P_ct V_ct = 250 psi x 7.5e-6 m^3/rad
  // (the scenario's and the drive's figures), T_gear = T_wind / N, N = 28 700.
  const std::string path = std::string(ANTSERVO_SOURCE_DIR) + "/config/scenarios/wind-ramp-70m-azimuth-ct250psi.yaml";
  const simulation::RunSummary r =
      run(path, {{"machine.friction", "false"}, {"machine.countertorque_model", "ideal"}, {"metrics.settle_time_s", "5"}});
  const double T_ct = 250.0 * 6894.757293168361 * 7.5e-6, N = 28700.0;
  const double margin = T_ct - 3.6e6 / (4.0 * N);           // -18.43 N-m: min over t of T_ct - |T_gear|/4
  const double t_open = 1.0 + 4.0 * N * T_ct / 1.5e5;        // 10.894 s: T_wind / (4 N) reaches T_ct
  ASSERT_TRUE(r.meshes_min_load_margin_Nm.has_value());
  // measured: -18.536 N-m (0.105 from the closed form: the ringing after the flank crossing),
  // the first opening at 10.917 s (0.023 s after the quasi-static instant)
  EXPECT_NEAR(*r.meshes_min_load_margin_Nm, margin, 0.5);
  ASSERT_TRUE(r.first_backlash_opening_s.has_value());
  EXPECT_NEAR(*r.first_backlash_opening_s, t_open, 0.2);
  EXPECT_EQ(r.meshes_openings_after_settle, 2);  // the two meshes whose preload the wind undoes, once each
  // the time open is the crossing of the 0.02 rad clearance (measured 0.234 s), not the rest of the run
  EXPECT_GT(r.meshes_time_open_s, 0.0);
  EXPECT_LT(r.meshes_time_open_s, 1.0);
  // after a settling time past the opening nothing opens, and the margin is the
  // crossed-over one alone
  const simulation::RunSummary late =
      run(path, {{"machine.friction", "false"}, {"machine.countertorque_model", "ideal"}, {"metrics.settle_time_s", "20"}});
  EXPECT_EQ(late.meshes_openings_after_settle, 0);
  EXPECT_DOUBLE_EQ(late.meshes_time_open_s, 0.0);
  EXPECT_LT(*late.meshes_min_load_margin_Nm, 0.0);
  // with a preload above the peak load share no mesh opens and the margin is positive:
  // T_ct(1200 psi) - 3.6e6 / (4 N) = 62.05 - 31.36 = 30.69 N-m (measured 30.60)
  const simulation::RunSummary held = run(path, {{"machine.friction", "false"}, {"machine.countertorque_model", "ideal"},
                                                 {"machine.countertorque_pressure", "1200"}});
  EXPECT_EQ(held.backlash_openings, 0);
  EXPECT_NEAR(*held.meshes_min_load_margin_Nm, 1200.0 * 6894.757293168361 * 7.5e-6 - 3.6e6 / (4.0 * N), 0.5);
}

// Issue 20: a case that cannot follow its command says so (summary warnings).
TEST(CommandWarnings, TrajectoriesBeyondTheLoopsLimitsAndRatesBeyondTheDrive) {
  const std::string pi = std::string(ANTSERVO_SOURCE_DIR) + "/config/scenarios/slew-70m-elevation-10deg-pi.yaml";
  auto warnings = [](const std::string& path, const std::vector<input::Override>& set) {
    const simulation::Scenario sc = simulation::load_scenario(path, set);
    return simulation::command_warnings(sc, simulation::machine_parameters(sc));
  };
  // the shipped slew keeps within its loop's limits and the drive (0.25 deg/s): none
  EXPECT_TRUE(warnings(pi, {}).empty());
  // the slew study's off-DSN case: a 0.15 deg/s^2 trajectory into a 0.1 deg/s^2 limiter
  auto w = warnings(pi, {{"command.max_accel", "0.15"}, {"machine.position_loop.accel_limit", "0.1"}});
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("accelerates at 0.15 deg/s^2"), std::string::npos) << w[0];
  EXPECT_NE(w[0].find("(0.1 deg/s^2, machine.position_loop.accel_limit)"), std::string::npos) << w[0];
  // a trajectory at 0.23 deg/s into a 0.15 deg/s rate limit
  w = warnings(pi, {{"command.max_rate", "0.23"}, {"machine.position_loop.rate_limit", "0.15"}});
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("up to 0.23 deg/s, more than the position loop's rate limit (0.15 deg/s"), std::string::npos) << w[0];
  // a 2 deg/s rate step on a drive that passes 0.25 deg/s at rated current
  const std::string step = std::string(ANTSERVO_SOURCE_DIR) + "/config/scenarios/linear-rate-step-70m-elevation.yaml";
  w = warnings(step, {{"command.value", "2"}});
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("asks up to 2 deg/s, more than the drive passes at rated current with no load (0.25 deg/s"), std::string::npos) << w[0];
  EXPECT_TRUE(warnings(step, {}).empty());
}

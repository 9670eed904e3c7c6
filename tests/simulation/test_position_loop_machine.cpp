// The PI position loop on the machine (control/position_loop.hpp in
// multibody/axis_machine.cpp): type 2 under constant wind and at constant rate,
// anti-windup on the saturating 10 deg slew against the linear loop's prediction,
// and the bumpless slew/track switch.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "support/measured.hpp"
#include "simulation/run_summary.hpp"
#include "simulation/scenario.hpp"
#include "studies/linearize.hpp"

using namespace antservo;

namespace {

struct LoopRun {
  simulation::RunSummary summary;
  std::vector<multibody::MachineSample> samples;
  double to_mdeg = 0.0;  // motor rad -> axis mdeg
};

LoopRun run_text(const std::string& name, const std::string& text) {
  const std::string path = std::string(ANTSERVO_BINARY_DIR) + "/" + name + ".yaml";
  std::ofstream(path) << text;
  const simulation::Scenario sc = simulation::load_scenario(path);
  const auto params = simulation::machine_parameters(sc);
  const multibody::AxisMachine machine(params, sc.inputs());
  simulation::RunSummarizer summary(sc, params);
  LoopRun r;
  const auto res = simulation::simulate(machine, sc.simulation, [&](const multibody::MachineSample& s) {
    summary.add(s);
    r.samples.push_back(s);
  });
  EXPECT_TRUE(res.completed) << name << ": " << res.stop_reason;
  r.summary = summary.finish(res);
  r.to_mdeg = 180.0 / M_PI * 1e3 / params.gear_ratio;
  return r;
}

// Structural damping 0.02 (the model's own is 0.2 % to 0.5 %, whose rings take a
// minute to die) so that the steady state is reached within the run.
const char* kHeader =
    "model: dsn70m-azimuth\ndamping: 0.02\n"
    "units: {angle: deg, rate: deg/s, torque: N-m, pressure: psi, time: s}\n";

std::string loop(const std::string& type_and_gains) {
  return "machine: {orifice: sqrt, friction: false, countertorque_pressure: 1000, position_loop: {" + type_and_gains + "}}\n";
}

double encoder_error_mdeg(const LoopRun& r, const multibody::MachineSample& s) {
  return (s.position_command - s.encoder_angle) * r.to_mdeg;
}

}  // namespace

TEST(PiPositionLoop, TypeTwoUnderConstantWind) {
  // The 70-m azimuth axis held at zero under 1 MN-m of constant wind from t = 1 s
  // (spread by inertia). The P loop needs a steady error to hold the torque (the
  // rate loop is type 0: a steady load pressure takes a steady rate command); the
  // PI loop's integrator supplies that command, and its error decays with the
  // loop's slowest pole (-0.28 1/s) to the integrator's tolerance.
  auto held = [&](const std::string& gains) {
    return run_text("pi-wind", std::string("name: pi-wind\n") + kHeader + loop(gains) +
                                   "command: {kind: slew, time: 0, distance: 0, max_rate: 0.25, max_accel: 0.2}\n"
                                   "wind: {kind: step, time: 1.0, value: 1.0e6}\n"
                                   "duration: 80\noutput_interval: 0.1\n");
  };
  const LoopRun p = held("type: p, kp: 1.0");
  const LoopRun pi = held("type: pi, kp: 1.0, ki: 0.2");
  const double e_p = encoder_error_mdeg(p, p.samples.back()), e_pi = encoder_error_mdeg(pi, pi.samples.back());
  // measured: P holds -0.022311 mdeg, steady (10 s earlier it read 1e-6 of that
  // more); PI -9.7e-9 mdeg at 80 s (79 s after the step: the integrator's tolerance)
  EXPECT_GT(std::abs(e_p), 0.01);
  EXPECT_MEASURED(e_pi, 9.7e-8, 9.7e-9);
  EXPECT_NEAR(encoder_error_mdeg(p, p.samples[p.samples.size() - 100]), e_p, 1e-5 * std::abs(e_p));
}

TEST(PiPositionLoop, TypeTwoAtConstantRate) {
  // A slow slew (0.01 deg/s, well inside the drive's linear range) through the loop
  // with feed-forward of the command rate: the type-0 rate loop delivers 0.976 of
  // the rate it is asked, so the P loop lags by (1 - 0.976) x 0.01 deg/s / kp =
  // 0.24 mdeg (a hand figure from the DC gain of docs/linear-model.md); the PI loop's error goes to
  // zero at constant rate.
  auto slew = [&](const std::string& gains) {
    return run_text("pi-rate", std::string("name: pi-rate\n") + kHeader + loop(gains) +
                                   "command: {kind: slew, time: 1, distance: 1.0, max_rate: 0.01, max_accel: 0.01}\n"
                                   "duration: 80\noutput_interval: 0.1\n");
  };
  const LoopRun p = slew("type: p, kp: 1.0");
  const LoopRun pi = slew("type: pi, kp: 1.0, ki: 0.2");
  const double e_p = encoder_error_mdeg(p, p.samples.back()), e_pi = encoder_error_mdeg(pi, pi.samples.back());
  // measured: P 0.25063 mdeg (4.4 % above the hand figure, whose 0.976 has three
  // digits), PI -1.1e-9 mdeg (78 s into the cruise)
  EXPECT_NEAR(e_p, 0.024 * 0.01 * 1e3, 0.1 * 0.24);
  EXPECT_LT(std::abs(e_pi), 1e-8);
}

namespace {
/// The overshoot (mdeg at the axis) the linear loop predicts after a rate-limited
/// approach: the analytic rate loop closed by the PI controller
/// (studies::analytic_reference), entered where the limit lets go. The axis
/// arrives at the saturated rate R (the rate loop in its steady state for R), the
/// integrator clean (x_I = 0, as anti-windup keeps it), so the loop output kp e + x_I
/// equals the rate command r that holds R: e1 = r/kp. Propagated exactly (matrix
/// exponential) with the command at rest; the overshoot is the largest excursion of
/// the sensor angle past the command.
double predicted_overshoot_mdeg(const multibody::MachineParameters& params, double R) {
  const linear::StateSpace rate = studies::analytic_reference(params, false);
  const linear::StateSpace pi = studies::analytic_reference(params, true);
  const Eigen::Index n = rate.states();
  const Eigen::VectorXd x_unit = -rate.F.fullPivLu().solve(rate.G);  // steady state per unit rate command
  const double per_unit = rate.h(linear::Output::Encoder).dot(x_unit);
  const double r = R / per_unit, e1 = r / params.options.position_loop.kp;
  Eigen::VectorXd z = Eigen::VectorXd::Zero(pi.states());
  z.head(n) = x_unit * r;
  z(n) = -e1;  // the sensor angle, the command at 0
  const double dt = 0.01;
  const Eigen::MatrixXd Phi = (pi.F * dt).exp();
  double over = 0.0;
  for (int k = 0; k < 6000; ++k) {
    z = Phi * z;
    over = std::max(over, z(n));
  }
  return over * 180.0 / M_PI * 1e3 / params.gear_ratio;
}
}  // namespace

TEST(PiPositionLoop, AntiWindupBoundsTheSaturatedSlewsOvershootToTheLinearPrediction) {
  // The shipped saturating slew (10 deg asking 0.5 deg/s of a drive that passes 0.25)
  // with the PI loop: the valve saturates for tens of seconds. Without anti-windup
  // the integrator winds up and the axis overshoots by degrees; with clamping or
  // back-calculation the overshoot is bounded by the linear loop's prediction from
  // the limit's edge (predicted_overshoot_mdeg at the measured saturated rate).
  auto slew = [&](const char* aw) {
    return run_text(std::string("pi-slew-") + aw,
                    std::string("name: pi-slew\nmodel: dsn70m-elevation\n"
                                "units: {angle: deg, rate: deg/s, torque: N-m, pressure: psi, time: s}\n"
                                "machine: {orifice: sqrt, backlash: true, clearance_motor_rad: 0.02, countertorque_pressure: 1000,\n"
                                "  position_loop: {type: pi, kp: 1.0, ki: 0.2, rate_limit: 0.5, anti_windup: ") +
                        aw +
                        "}}\n"
                        "command: {kind: slew, time: 1.0, distance: 10.0, max_rate: 0.5, max_accel: 0.2}\n"
                        "duration: 60\noutput_interval: 0.02\n");
  };
  const LoopRun none = slew("none"), clamp = slew("clamping"), back = slew("back_calculation");
  // the saturated rate: the encoder's mean over 10 to 20 s (the valve at its limit)
  double R = 0.0;
  int count = 0;
  for (const auto& s : clamp.samples)
    if (s.time >= 10.0 && s.time <= 20.0) {
      R += s.encoder_rate;
      ++count;
    }
  R /= count;
  const auto params = simulation::machine_parameters(simulation::load_scenario(std::string(ANTSERVO_BINARY_DIR) + "/pi-slew-clamping.yaml"));
  const double predicted = predicted_overshoot_mdeg(params, R);
  const double over_none = *none.summary.slew_overshoot_mdeg, over_clamp = *clamp.summary.slew_overshoot_mdeg,
               over_back = *back.summary.slew_overshoot_mdeg;
  // measured: R = 0.2324 deg/s; predicted 35.33 mdeg (a rigid axis behind an ideal
  // rate loop gives 0.11625 e1 = 27.7 mdeg, tests/control/test_position_loop.cpp: the
  // rate loop's own lag adds the rest); back-calculation 0, clamping 42.15 (1.19x: the
  // clamped lag network keeps the drive it had entering the limit, and that decays
  // at the network's 0.12 1/s pole after the exit), none 3536.
  EXPECT_NEAR(predicted, 35.33, 0.5);
  EXPECT_LE(over_back, predicted);
  EXPECT_LE(over_clamp, 1.25 * predicted);
  EXPECT_GT(over_none, 50.0 * predicted);
  // the slew metrics, by hand from the samples: clamping's overshoot is the encoder's
  // largest excursion past the final command (10 deg)
  double worst = 0.0;
  for (const auto& s : clamp.samples) worst = std::max(worst, (s.encoder_angle - s.position_command) * clamp.to_mdeg);
  EXPECT_NEAR(over_clamp, worst, 1e-9 * worst);
}

TEST(PiPositionLoop, SlewTrackSwitchIsBumpless) {
  // A 2 deg move asked at 0.5 deg/s of the 70-m elevation drive (0.25 deg/s): the
  // error rises through the slew threshold (50 mdeg: slew mode, the integrator held)
  // and, near the target, falls through the track threshold (20 mdeg: track mode);
  // in slew mode the integrator discharges, so the loop tracks with a clean one.
  // The loop's output is the same function of continuous states in both modes, so
  // the valve current is continuous across each switch: its change over the sample
  // step that contains a switch is no larger than over the steps around it.
  const LoopRun r = run_text("pi-switch", "name: pi-switch\nmodel: dsn70m-elevation\n"
                                          "units: {angle: deg, rate: deg/s, torque: N-m, pressure: psi, time: s}\n"
                                          "machine: {orifice: sqrt, backlash: true, clearance_motor_rad: 0.02, countertorque_pressure: 1000,\n"
                                          "  position_loop: {type: pi, kp: 1.0, ki: 0.2, rate_limit: 0.24, accel_limit: 0.2,\n"
                                          "                  anti_windup: back_calculation, slew_threshold: 0.05, track_threshold: 0.02}}\n"
                                          "command: {kind: slew, time: 1.0, distance: 2.0, max_rate: 0.5, max_accel: 0.5}\n"
                                          "duration: 40\noutput_interval: 0.005\n");
  int switches = 0;
  for (std::size_t i = 3; i + 3 < r.samples.size(); ++i) {
    if (r.samples[i].loop_tracking == r.samples[i - 1].loop_tracking) continue;
    ++switches;
    const double jump = std::abs(r.samples[i].valve_current - r.samples[i - 1].valve_current);
    double around = 0.0;
    for (std::size_t k : {i - 1, i + 1})  // the steps before and after
      around = std::max(around, std::abs(r.samples[k].valve_current - r.samples[k - 1].valve_current));
    // measured: 0.98x (into slew at 1.495 s, x_I = -0.036 deg/s: a transfer that reset
    // the integrator would step the current by about 1.4 mA against the 0.027 mA
    // the step shows) and 0.995x (back to track at 11.09 s)
    EXPECT_LE(jump, 1.5 * around + 1e-9) << "switch at " << r.samples[i].time << " s";
  }
  EXPECT_EQ(switches, 2);  // into slew, back to track
  EXPECT_NEAR(*r.summary.slew_mode_time_s, 11.09 - 1.495, 0.01);  // measured 9.595 s
  EXPECT_TRUE(r.samples.back().loop_tracking);
}

TEST(RunSummary, SettlingTimeOnlyWhenTheRunSettled) {
  // A rate step settles (a time is reported); a sine rate command never enters the
  // +-2 % band of its final mean for good (no time: before, the last crossing was
  // reported as if it had settled).
  const std::string head = std::string("model: dsn70m-azimuth\n") +
                           "units: {angle: deg, rate: deg/s, torque: N-m, pressure: psi, time: s}\n"
                           "machine: {orifice: sqrt, friction: false}\nduration: 6\noutput_interval: 0.01\n";
  const LoopRun step = run_text("settle-step", "name: settle-step\n" + head + "command: {kind: step, time: 0.5, value: 0.01}\n");
  const LoopRun sine = run_text("settle-sine", "name: settle-sine\n" + head + "command: {kind: sine, amplitude: 0.01, frequency: 0.5}\n");
  ASSERT_TRUE(step.summary.rate_settling_time_s.has_value());
  EXPECT_GT(*step.summary.rate_settling_time_s, 0.5);
  EXPECT_LT(*step.summary.rate_settling_time_s, 6.0);
  EXPECT_FALSE(sine.summary.rate_settling_time_s.has_value());
}

// Scenario loader: the shipped scenarios load, every rejection names file, line, key.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "simulation/scenario.hpp"

using antservo::input::InputError;
using namespace antservo::simulation;

namespace {

std::string dir() { return std::string(ANTSERVO_SOURCE_DIR) + "/config/scenarios/"; }

std::string write(const std::string& text) {
  // One file per test (ctest runs the tests as parallel processes), named after it.
  const std::string path = std::string(ANTSERVO_BINARY_DIR) + "/scenario-" +
                           ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".yaml";
  std::ofstream(path) << text;
  return path;
}

const std::string kGood =
    "name: t\n"
    "model: dsn70m-azimuth\n"
    "units: {angle: deg, rate: deg/s, torque: N-m, pressure: psi, time: s}\n"
    "machine:\n"
    "  orifice: sqrt\n"
    "  backlash: true\n"
    "  clearance_motor_rad: 0.02\n"
    "command: {kind: step, time: 0.5, value: 0.002}\n"
    "duration: 2\n";

InputError error_of(const std::string& text) {
  try {
    load_scenario(write(text));
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "expected an InputError for:\n" << text;
  return InputError("", 0, "", "");
}

std::string replace(std::string t, const std::string& a, const std::string& b) {
  t.replace(t.find(a), a.size(), b);
  return t;
}

}  // namespace

TEST(Scenario, ShippedScenariosLoad) {
  for (const char* f : {"linear-rate-step-70m-elevation.yaml", "slew-70m-elevation-saturating.yaml",
                        "wind-ramp-70m-azimuth-ct1000psi.yaml", "wind-ramp-70m-azimuth-ct500psi.yaml", "wind-ramp-70m-azimuth-ct250psi.yaml",
                        "linearize-70m-elevation-slow-slew.yaml"}) {
    const Scenario s = load_scenario(dir() + f);
    EXPECT_FALSE(s.name.empty()) << f;
    EXPECT_GT(s.simulation.duration, 0.0);
  }
  const Scenario lo = load_scenario(dir() + "wind-ramp-70m-azimuth-ct500psi.yaml");
  const Scenario hi = load_scenario(dir() + "wind-ramp-70m-azimuth-ct1000psi.yaml");
  EXPECT_NEAR(hi.machine.countertorque_pressure, 2.0 * lo.machine.countertorque_pressure, 1e-6);
  EXPECT_NEAR(lo.machine.countertorque_pressure, 500.0 * 6894.757293168361, 1e-6);  // psi in, Pa inside
  EXPECT_EQ(lo.machine.countertorque_displacement, 0.0);  // not set: a drive motor's V/4
  EXPECT_EQ(lo.machine.countertorque_model, antservo::multibody::MachineOptions::CountertorqueModel::Hydraulic);
}

TEST(Scenario, AxisUnitsAreConvertedToTheMotorShaft) {
  const Scenario s = load_scenario(write(kGood + "wind: {kind: constant, value: 28700}\n"));
  const auto in = s.inputs();
  const double deg = 3.14159265358979323846 / 180.0;
  EXPECT_NEAR(in.rate_command(1.0), 0.002 * deg * 28700.0, 1e-12);
  EXPECT_EQ(in.rate_command(0.1), 0.0);
  EXPECT_NEAR(in.wind_torque(0.0), 1.0, 1e-12);  // 28 700 N-m at the axis = 1 N-m at the motor shaft
}

TEST(Scenario, SlewProfileIsTrapezoidal) {
  Profile p;
  p.kind = Profile::Kind::Slew;
  p.distance = 10.0;
  p.max_rate = 0.25;
  p.max_accel = 0.05;
  EXPECT_NEAR(p(5.0), 0.5 * 0.05 * 25.0, 1e-12);  // accelerating
  EXPECT_NEAR(p.derivative(20.0), 0.25, 1e-6);    // cruising
  EXPECT_NEAR(p(1000.0), 10.0, 1e-12);
  EXPECT_NEAR(p(45.0), 10.0, 1e-12);  // 5 s up, 35 s cruise, 5 s down
}

TEST(Scenario, ProfileDerivativesMatchCentralDifferencesAwayFromKinks) {
  std::vector<Profile> ps(6);
  ps[0].kind = Profile::Kind::Ramp;
  ps[0].time = 1.0;
  ps[0].rate = 0.3;
  ps[0].max = 2.0;  // flat after t = 1 + 2/0.3
  ps[1].kind = Profile::Kind::Sine;
  ps[1].amplitude = 0.7;
  ps[1].frequency = 0.4;
  ps[1].mean = 0.1;
  ps[1].time = 0.5;
  ps[2].kind = Profile::Kind::Table;
  ps[2].t = {0.0, 2.0, 5.0, 9.0};
  ps[2].v = {0.0, 1.0, -2.0, -2.5};
  ps[3].kind = Profile::Kind::Slew;  // trapezoid
  ps[3].distance = -10.0;
  ps[3].max_rate = 0.25;
  ps[3].max_accel = 0.05;
  ps[3].time = 1.0;
  ps[4] = ps[3];  // triangle: max_rate never reached
  ps[4].distance = 1.0;
  ps[5].kind = Profile::Kind::Step;
  ps[5].time = 3.0;
  ps[5].value = 4.0;
  const std::vector<double> kinks = {0.0, 0.5, 1.0, 1.0 + 2.0 / 0.3, 2.0, 3.0, 5.0, 9.0, 6.0, 41.0, 46.0,
                                     1.0 + std::sqrt(1.0 / 0.05), 1.0 + 2.0 * std::sqrt(1.0 / 0.05)};
  for (std::size_t i = 0; i < ps.size(); ++i) {
    for (double x = -1.0; x < 50.0; x += 0.173) {
      bool near_kink = false;
      for (double k : kinks) near_kink = near_kink || std::abs(x - k) < 1e-3;
      if (near_kink) continue;
      const double h = 1e-5, fd = (ps[i](x + h) - ps[i](x - h)) / (2 * h);
      EXPECT_NEAR(ps[i].derivative(x), fd, 1e-6 * std::max(1.0, std::abs(fd))) << "profile " << i << " at " << x;
    }
  }
  EXPECT_NEAR(ps[3].derivative(20.0), -0.25, 1e-15);  // cruising, negative move
  EXPECT_NEAR(ps[4].derivative(1.0 + std::sqrt(1.0 / 0.05)), std::sqrt(0.05), 1e-12);  // triangle's peak rate sqrt(a d)
}

TEST(Scenario, RejectionsNameFileLineKey) {
  struct Case { std::string text, key, part; int line; };
  const std::vector<Case> cases = {
      {kGood + "bogus: 1\n", "bogus", "unknown key", 10},
      {replace(kGood, "duration: 2\n", ""), "duration", "missing key", 1},
      {replace(kGood, "duration: 2", "duration: -2"), "duration", "positive", 9},
      {replace(kGood, "pressure: psi", "pressure: bar"), "units.pressure", "expected psi", 3},
      {replace(kGood, "orifice: sqrt", "orifice: round"), "machine.orifice", "linearized or sqrt", 5},
      {replace(kGood, "backlash: true", "backlash: maybe"), "machine.backlash", "true or false", 6},
      {replace(kGood, "  backlash: true\n", "  backlash: true\n  position_loop: {sensor: tachometer}\n"), "machine.position_loop.sensor",
       "encoder or autocollimator", 7},
      // the flat keys of before issue 10, each named with its new place
      {replace(kGood, "  backlash: true\n", "  backlash: true\n  position_gain: 1.0\n"), "machine.position_gain",
       "is now machine.position_loop.kp", 7},
      {replace(kGood, "  backlash: true\n", "  backlash: true\n  rate_limit: 0.2\n"), "machine.rate_limit",
       "is now machine.position_loop.rate_limit", 7},
      {replace(kGood, "  backlash: true\n", "  backlash: true\n  position_sensor: encoder\n"), "machine.position_sensor",
       "is now machine.position_loop.sensor", 7},
      {replace(kGood, "  backlash: true\n", "  backlash: true\n  position_loop: {type: pi, kp: 1.0}\n"), "machine.position_loop.ki",
       "integral gain", 7},
      {replace(kGood, "  backlash: true\n", "  backlash: true\n  position_loop: {type: pi, kp: 1, ki: 0.2, tracking_gain: 2}\n"),
       "machine.position_loop.tracking_gain", "needs anti_windup: back_calculation", 7},
      {replace(kGood, "  backlash: true\n", "  backlash: true\n  position_loop: {type: pi, kp: 1, ki: 0.2, anti_windup: yes}\n"),
       "machine.position_loop.anti_windup", "none, clamping or back_calculation", 7},
      {replace(kGood, "  backlash: true\n", "  backlash: true\n  position_loop: {type: pi, kp: 1, ki: 0.2, slew_threshold: 0.05}\n"),
       "machine.position_loop.track_threshold", "(0, slew_threshold)", 7},
      {replace(kGood, "  backlash: true\n", "  backlash: true\n  position_loop: {type: p, kp: 1, ki: 0.2}\n"),
       "machine.position_loop.ki", "no integral gain on a P loop", 7},
      {replace(kGood, "  backlash: true\n", "  backlash: true\n  position_loop: {type: p, kp: 1, slew_threshold: 0.05, track_threshold: 0.01}\n"),
       "machine.position_loop.slew_threshold", "on a PI loop only", 7},
      {replace(kGood, "  clearance_motor_rad: 0.02\n", ""), "machine.clearance_motor_rad", "positive clearance", 5},
      {replace(kGood, "kind: step", "kind: staircase"), "command.kind", "expected one of", 8},
      {replace(kGood, "kind: step, time: 0.5, value: 0.002", "kind: step, time: 0.5"), "command.value", "missing key", 8},
      {replace(kGood, "kind: step, time: 0.5, value: 0.002", "kind: slew, time: 0, distance: 1, max_rate: 0.2, max_accel: 0.1"),
       "machine.position_loop.kp", "needs a position loop", 5},
      {kGood + "wind: {kind: sine, amplitude: 1, frequency: 0}\n", "wind.frequency", "positive", 10},
      {kGood + "integrator: euler\n", "integrator", "unknown integrator", 10},
      {kGood + "derivative: fast\n", "derivative", "unknown derivative path", 10},
      {replace(kGood, "  backlash: true\n", "  backlash: true\n  position_loop: {accel_limit: 0.1, accel_tracking_rate: 0}\n"),
       "machine.position_loop.accel_tracking_rate", "positive rate", 7},
      {replace(kGood, "  clearance_motor_rad: 0.02\n", "  clearance_motor_rad: 0.02\n  countertorque_pressure: 3000\n"),
       "machine.countertorque_pressure", "exceeds the supply over return 2250 psi", 8},
      {kGood + "modes: 9\n", "mode_frequencies", "more modes than the file lists", 0},
      {kGood + "wind: {kind: constant, value: 1.0e6, distribution: mass}\n", "wind.distribution", "expected bullgear, inertia or a list", 10},
      {kGood + "wind: {kind: constant, value: 1.0e6, distribution: [0.5, 0.5]}\n", "wind.distribution", "shares [residual, mode 1", 10},
      {kGood + "wind: {kind: constant, value: 1.0e6, distribution: [0.5, 0.1, 0.1, 0.1, 0.1, 0.05]}\n", "wind.distribution", "sum to 1", 10},
      {kGood + "machine2: {friction: false}\n", "machine2", "unknown key", 10},
      {kGood + "wind: {kind: gust, mean: 1.0e6, turbulence_intensity: 0.15, mean_speed: 13.4, spectrum: vonkarman}\n", "wind.spectrum",
       "davenport or kaimal", 10},
      {kGood + "wind: {kind: gust, mean: 1.0e6, turbulence_intensity: 1.5, mean_speed: 13.4}\n", "wind.turbulence_intensity", "[0, 1]", 10},
      {replace(kGood, "duration: 2\n", "duration: 900000\noutput_interval: 10\n") +
           "wind: {kind: gust, mean: 1.0e6, turbulence_intensity: 0.1, mean_speed: 10, max_frequency_hz: 100}\n",
       "wind.max_frequency_hz", "samples, more than", 11},
      {replace(kGood, "command: {kind: step, time: 0.5, value: 0.002}\n", "command: {kind: gust, mean: 1, turbulence_intensity: 0.1, mean_speed: 10}\n"),
       "command.kind", "expected one of", 8},
      {replace(kGood, "  backlash: true\n", "  backlash: true\n  motor_friction: {coulomb_Nm: 2, breakaway_Nm: 1}\n"),
       "machine.motor_friction.breakaway_Nm", "at least the Coulomb torque", 7},
      {replace(kGood, "  backlash: true\n", "  backlash: true\n  countertorque_model: magic\n"), "machine.countertorque_model", "ideal or hydraulic", 7},
      {kGood + "command2: {}\n", "command2", "unknown key", 10},
      {replace(kGood, "  backlash: true\n", "  backlash: true\n  control_motor_mesh: {inertia_fraction: 1.5, stiffness: 500, clearance_motor_rad: 0.05}\n"),
       "machine.control_motor_mesh.inertia_fraction", "in (0, 1)", 7},
  };
  for (const auto& c : cases) {
    const InputError e = error_of(c.text);
    EXPECT_EQ(e.key(), c.key) << e.what();
    EXPECT_NE(std::string(e.what()).find(c.part), std::string::npos) << e.what();
    if (c.line > 0) {
      EXPECT_EQ(e.line(), c.line) << e.what();
    }
  }
  const InputError missing = error_of(replace(kGood, "model: dsn70m-azimuth", "model: nowhere.yaml"));
  EXPECT_NE(std::string(missing.what()).find("nowhere.yaml"), std::string::npos);
  const InputError table = error_of(replace(kGood, "kind: step, time: 0.5, value: 0.002", "kind: table, file: /nonexistent.csv"));
  EXPECT_EQ(table.key(), "command.file");
}

TEST(Scenario, CsvTablesForCommandAndWind) {
  const std::string csv = std::string(ANTSERVO_BINARY_DIR) + "/wind-table.csv";
  std::ofstream(csv) << "time_s,torque_axis_Nm\n0,0\n1,28700\n3,-28700\n";
  // Tables are named relative to the scenario's folder (the scenario is written beside the CSV).
  const Scenario s = load_scenario(write(kGood + "wind: {kind: table, file: wind-table.csv}\n"));
  const auto in = s.inputs();
  EXPECT_NEAR(in.wind_torque(0.5), 0.5, 1e-12);   // axis N-m / 28 700, linear between rows
  EXPECT_NEAR(in.wind_torque(2.0), 0.0, 1e-12);
  EXPECT_NEAR(in.wind_torque(9.0), -1.0, 1e-12);  // held after the last row
  std::ofstream(csv) << "time_s,value\n0,0\n2,1\n1,3\n";
  const InputError e = error_of(kGood + "wind: {kind: table, file: wind-table.csv}\n");
  EXPECT_EQ(e.file(), csv);
  EXPECT_EQ(e.line(), 4);
  EXPECT_NE(std::string(e.what()).find("times must increase"), std::string::npos) << e.what();
}

// Issue 20: one seed is one wind, whatever the run's length. The shipped azimuth
// gust scenario at 120 s and at 300 s gives the machine the same wind torque over
// the first 120 s (bit for bit), so a 300 s run meets no peak that a 120 s run of
// the same seed lacks in its window.
TEST(Scenario, GustWindDoesNotDependOnTheRunLength) {
  const std::string path = std::string(ANTSERVO_SOURCE_DIR) + "/config/scenarios/tracking-70m-azimuth-gust.yaml";
  const Scenario a = load_scenario(path, {{"duration", "120"}, {"pointing.settle_time_s", "10"}});
  const Scenario b = load_scenario(path, {{"duration", "300"}, {"pointing.settle_time_s", "10"}});
  const auto ia = a.inputs(), ib = b.inputs();
  int compared = 0;
  for (double t = 0.0; t <= 120.0; t += 0.0137, ++compared) ASSERT_EQ(ia.wind_torque(t), ib.wind_torque(t)) << t;
  EXPECT_GT(compared, 8000);
}

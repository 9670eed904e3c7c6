// The validity envelope (studies/envelope.hpp): the exact discretization of the
// linear model against a machine that is linear (the report's assumptions), and
// the envelope of the 70-m elevation axis without friction against the hand
// figures measured for the issue (tachometer 1 % near 0.03 deg/s, 5 % near 0.12).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "studies/envelope.hpp"

using namespace antservo;

namespace {
std::string write(const std::string& name, const std::string& scenario, const std::string& envelope) {
  const std::string d = std::string(ANTSERVO_BINARY_DIR) + "/envelope-" + name;
  std::filesystem::create_directories(d);
  std::ofstream(d + "/scenario.yaml") << scenario;
  std::ofstream(d + "/study.yaml") << "scenario: scenario.yaml\nkind: envelope\nenvelope:\n" << envelope;
  return d;
}
}  // namespace

TEST(Envelope, AMachineWithTheReportsAssumptionsFollowsTheExactDiscretization) {
  // The report's machine (linearized valve, no backlash, no friction, the ideal
  // countertorque, none of the new drive physics): it is the analytic model, so the
  // deviation measures the discretization and the integrator alone.
  const std::string d = write("report",
                              "name: s\nmodel: dsn70m-elevation\ntolerance: 1e-10\n"
                              "units: {angle: deg, rate: deg/s, torque: N-m, pressure: psi, time: s}\n"
                              "machine: {orifice: linearized, backlash: false, friction: false, countertorque_model: ideal, "
                              "countertorque_pressure: 1000, contact_damping_ratio: 0.0}\n"
                              "drive: {air_fraction: 0, makeup_valves: false, cross_relief_pressure: 0, supply_check_valve: false}\n"
                              "wind: {kind: constant, value: 0, distribution: bullgear}\n"
                              "command: {kind: step, time: 0.5, value: 0.002}\nduration: 8\noutput_interval: 0.005\n",
                              "  input: rate_step\n  key: command.value\n  units: deg/s\n  from: 0.001\n  to: 0.1\n");
  const auto spec = studies::load_envelope(d + "/study.yaml");
  for (double a : {0.002, 0.05}) {
    const studies::EnvelopePoint p = studies::envelope_point(spec, a);
    ASSERT_TRUE(p.completed) << p.reason;
    // measured at rtol 1e-10: tachometer 4.5e-8 and 2.1e-8, encoder 2.5e-6 and
    // 1.2e-6, autocollimator 1.1e-7 and 5.4e-8 (at the default 1e-7 the encoder reads
    // 7e-4: the elevation alidade's springs have no damper, so their ring carries
    // the integrator's phase error for the whole run)
    const std::array<double, 3> bound = {4.5e-7, 2.5e-5, 1.1e-6};
    for (int j = 0; j < 3; ++j) EXPECT_LT(p.max_relative[static_cast<std::size_t>(j)], bound[static_cast<std::size_t>(j)]) << a << " output " << j;
  }
}

TEST(Envelope, SeventyMetreElevationWithoutFrictionMatchesTheHandFigures) {
  // config/studies/envelope-70m-elevation.yaml with friction off: the tachometer's
  // deviation crosses 1 % near 0.03 deg/s and 5 % near 0.12 deg/s (measured by hand
  // for the issue, two digits). measured: 0.0280 and 0.1189 deg/s.
  const std::string src = std::string(ANTSERVO_SOURCE_DIR);
  std::ifstream f(src + "/config/scenarios/linear-rate-step-70m-elevation.yaml");
  std::string scenario((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  scenario.replace(scenario.find("../../models/dsn70m-elevation.yaml"), 34, "dsn70m-elevation");
  const std::string d = write("70m-el", scenario,
                              "  input: rate_step\n  key: command.value\n  units: deg/s\n  from: 0.0005\n  to: 0.2\n"
                              "  thresholds: [0.01, 0.05]\n");
  auto spec = studies::load_envelope(d + "/study.yaml", {{"machine.friction", "false"}});
  const studies::EnvelopeResult r = studies::run_envelope(spec, d + "/out", 2);
  ASSERT_EQ(r.crossings.size(), 6u);
  EXPECT_EQ(r.axis, "elevation");
  const auto& t1 = r.crossings[0];
  const auto& t5 = r.crossings[1];
  ASSERT_EQ(t1.output, "tachometer");
  ASSERT_TRUE(t1.amplitude && t5.amplitude);
  EXPECT_NEAR(*t1.amplitude, 0.03, 0.1 * 0.03);
  EXPECT_NEAR(*t5.amplitude, 0.12, 0.05 * 0.12);
  EXPECT_FALSE(t1.lower_amplitude);  // no friction: the smallest steps are linear
  EXPECT_TRUE(std::filesystem::exists(d + "/out/envelope.json"));
  // The operating-point view: D/C rises with the rate as the hand figures of the issue
  // say, 1.2 -> 5.4 -> 9.7 1/s at 0.004, 0.1 and 0.2 deg/s (measured 1.200, 5.481,
  // 9.941: the sqrt valve's slope grows with the flow), and the machine's dominant
  // pole moves with it (measured -22.3+16.8j at 0.004 deg/s, -37.9+23.4j at 0.2).
  ASSERT_EQ(r.operating_points.size(), 5u);
  EXPECT_NEAR(r.operating_points[0].D_over_C, 1.2, 0.02 * 1.2);
  EXPECT_NEAR(r.operating_points[3].D_over_C, 5.4, 0.05 * 5.4);
  EXPECT_NEAR(r.operating_points[4].D_over_C, 9.7, 0.05 * 9.7);
  ASSERT_TRUE(r.operating_points[0].dominant_pole && r.operating_points[4].dominant_pole);
  EXPECT_LT(r.operating_points[4].dominant_pole->real(), 1.5 * r.operating_points[0].dominant_pole->real());
  // the deviation grows with amplitude above the crossings (the bisection's premise)
  double last = 0.0;
  for (const auto& p : r.points)
    if (p.amplitude > 0.03) {
      EXPECT_GE(p.max_relative[0], last * 0.98) << p.amplitude;
      last = p.max_relative[0];
    }
}

TEST(Envelope, TheSqrtValveAloneAgainstAnIndependentModelOfTheReportsEquations) {
  // The 70-m elevation machine with every model-form effect at the report's
  // assumption but the square-root orifice valve (critically lapped, no damper in the
  // meshes, the ideal countertorque, no air, friction or backlash). The reference is an
  // independent program written from the spec alone (validation/independent/
  // sqrt_valve_envelope.cpp: the report's lumped equations with
  // the four-edge sqrt valve, the 10 mA current limit and the drive's printed
  // calibration; RK4 at 0.25/0.125/0.0625 ms, exact matrix exponentials for the linear
  // responses; no code of this project), which gives for the tachometer:
  //   against its own linearization at rest (D/C = 1.022): d(0.0005) = 1.457e-4, 1 % at
  //     0.03208 deg/s, 5 % at 0.1225; small-signal (second-order perturbation)
  //     coefficient d/a = 0.2911 per deg/s;
  //   against the report's model (D/C = 1.2): d(0.0005) = 2.107e-3 (the floor of the
  //     valve's slope at null), 1 % at 0.03647, 5 % at 0.1245 (the 1 % point is also
  //     the physics review's independent figure, 0.0365).
  // measured here (bisected to 0.5 %): against the linearization 0.03206 / 0.1223
  // deg/s, d(0.0005) = 1.460e-4; against the report 0.03642 / 0.1243, d(0.0005) =
  // 2.1073e-3; the valve switch takes the report floor to 2.6e-5.
  const std::string d = write("sqrt-alone",
                              "name: s\nmodel: dsn70m-elevation\n"
                              "units: {angle: deg, rate: deg/s, torque: N-m, pressure: psi, time: s}\n"
                              "machine: {orifice: sqrt, backlash: false, friction: false, countertorque_model: ideal, "
                              "countertorque_pressure: 1000, contact_damping_ratio: 0.0}\n"
                              "drive: {air_fraction: 0, makeup_valves: false, cross_relief_pressure: 0, supply_check_valve: false}\n"
                              "command: {kind: step, time: 0.5, value: 0.002}\nduration: 8\noutput_interval: 0.005\n",
                              "  input: rate_step\n  key: command.value\n  units: deg/s\n  from: 0.0005\n  to: 0.2\n"
                              "  thresholds: [0.01, 0.05]\n  tolerance: 0.005\n");
  const auto spec = studies::load_envelope(d + "/study.yaml");
  const studies::EnvelopeResult r = studies::run_envelope(spec, d + "/out", 2);
  const auto& lin = r.by_reference[static_cast<std::size_t>(studies::Reference::Linearization)];
  const auto& rep = r.by_reference[static_cast<std::size_t>(studies::Reference::ReportModel)];
  ASSERT_EQ(lin.size(), 6u);
  ASSERT_EQ(rep.size(), 6u);
  ASSERT_EQ(lin[0].output, "tachometer");
  ASSERT_TRUE(lin[0].amplitude && lin[1].amplitude && rep[0].amplitude && rep[1].amplitude);
  // the 1 % points: the independent figure within 0.5 % (the bisection's width; the
  // measured differences are 0.06 % and 0.14 %)
  EXPECT_NEAR(*lin[0].amplitude, 0.03208, 0.005 * 0.03208);
  EXPECT_NEAR(*rep[0].amplitude, 0.03647, 0.005 * 0.03647);
  // the 5 % points, where the valve meets its current limit for about 11 ms: within
  // 1.5 % (measured 0.16 % both)
  EXPECT_NEAR(*lin[1].amplitude, 0.1225, 0.015 * 0.1225);
  EXPECT_NEAR(*rep[1].amplitude, 0.1245, 0.015 * 0.1245);
  // the floors at 0.0005 deg/s (measured 0.2 % and 0.01 % from the reference)
  const studies::EnvelopePoint& floor = r.points.front();
  ASSERT_EQ(floor.amplitude, 0.0005);
  ASSERT_TRUE(floor.completed);
  EXPECT_NEAR(floor.by_reference[1].max_relative[0], 1.457e-4, 0.02 * 1.457e-4);
  EXPECT_NEAR(floor.by_reference[0].max_relative[0], 2.107e-3, 0.001 * 2.107e-3);
  // against its own linearization the deviation is the amplitude nonlinearity: it
  // falls in proportion to the amplitude, d/a = 0.2911 per deg/s at small a (the
  // reference's perturbation coefficient; measured 0.2920 at 0.0005 deg/s)
  EXPECT_NEAR(floor.by_reference[1].max_relative[0] / 0.0005, 0.2911, 0.03 * 0.2911);
  // the attribution: only the valve switch moves the report floor, and it takes it to
  // the integrator's level (measured 2.6e-5 left of 2.1e-3)
  for (const auto& sw : r.floor.switches) {
    ASSERT_TRUE(sw.completed) << sw.name << ": " << sw.reason;
    if (sw.name == "valve_null_slope") EXPECT_LT(floor.by_reference[0].max_relative[0] + sw.change[0][0], 2.6e-4);
    else EXPECT_LT(std::abs(sw.change[0][0]), 1e-9) << sw.name;
  }
  // envelope.json carries both references' crossings and floors by name
  std::ifstream js(d + "/out/envelope.json");
  const std::string text((std::istreambuf_iterator<char>(js)), std::istreambuf_iterator<char>());
  for (const char* k : {"\"against_linearization\"", "\"against_report_model\"", "\"floor\"", "\"attribution\"", "\"valve_null_slope\"",
                        "\"contact_damping\""})
    EXPECT_NE(text.find(k), std::string::npos) << k;
}

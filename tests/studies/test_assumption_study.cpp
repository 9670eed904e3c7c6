// The assumption study on the shipped slow-slew scenario (report's assumptions, every
// mesh preloaded): as given the machine is the analytic model; each switch moves
// the poles by what its physics says.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <string>

#include "analysis/frequency_response.hpp"
#include "studies/assumption_study.hpp"
#include "studies/linearize.hpp"

#include <Eigen/Eigenvalues>
#include <tuple>

using namespace antservo;

TEST(AssumptionStudy, EachSwitchMovesThePolesByWhatItsPhysicsSays) {
  const simulation::Scenario sc =
      simulation::load_scenario(std::string(ANTSERVO_SOURCE_DIR) + "/config/scenarios/linearize-70m-elevation-slow-slew.yaml");
  const auto results = studies::assumption_study(sc, analysis::log_space(0.1, 300.0, 200));
  std::map<std::string, studies::AssumptionResult> by;
  for (const auto& r : results) {
    ASSERT_TRUE(r.completed) << r.assumption << ": " << r.stop_reason;
    by[r.assumption] = r;
  }
  ASSERT_EQ(by.size(), 10u);
  auto worst_response = [](const studies::AssumptionResult& r) {
    return std::max({r.response_difference[0], r.response_difference[1], r.response_difference[2]});
  };
  // As given: the report's model (poles to the finite-difference accuracy).
  EXPECT_LT(by["as given"].largest_pole_shift, 1e-6);
  EXPECT_LT(worst_response(by["as given"]), 2e-5);
  // Backlash under preload: while every mesh stays on its flank it is the same spring.
  EXPECT_LT(by["machine.backlash"].largest_pole_shift, 1e-6);
  EXPECT_LT(worst_response(by["machine.backlash"]), 2e-5);
  // Entrained air: the drive is calibrated so that the mixture's modulus at the mean
  // pressure is the design value, so at the operating point it moves nothing
  // (measured 2.1e-9, the as-given level).
  EXPECT_LT(by["drive.air_fraction"].largest_pole_shift, 2e-8);
  // The sqrt orifice linearized by the machine at the calibration rate (the scenario's
  // 0.004 deg/s is 2.0 motor rad/s): the report's linear valve to within a small
  // operating-point offset.
  EXPECT_LT(by["machine.orifice"].largest_pole_shift, 1e-2);
  EXPECT_GT(by["machine.orifice"].largest_pole_shift, 1e-6);
  // The housing term: of order J_m/(N_r J_A1) = 1.6e-3 or less.
  EXPECT_GT(by["machine.housing_acceleration"].largest_pole_shift, 1e-5);
  EXPECT_LT(by["machine.housing_acceleration"].largest_pole_shift, 1.6e-3);
  // Structural damping zeta = 0.003 moves a lightly damped modal pole's real part by
  // about zeta omega: a relative shift of order zeta, and the resonance peaks fall.
  EXPECT_GT(by["damping"].largest_pole_shift, 0.3 * 0.003);
  EXPECT_LT(by["damping"].largest_pole_shift, 3.0 * 0.003);
  EXPECT_NEAR(std::abs(by["damping"].most_shifted_to.imag()), std::abs(by["damping"].most_shifted_pole.imag()),
              0.01 * std::abs(by["damping"].most_shifted_pole.imag()));  // damped, not detuned
  EXPECT_GT(worst_response(by["damping"]), 0.1);
  // Leakage carries 85 % of D (docs/nonlinear-machine.md, calibration): without it the drive's damping
  // collapses and the dominant poles move by percents.
  EXPECT_GT(by["machine.leakage"].largest_pole_shift, 1e-2);
  // A 50 Hz valve (314 rad/s) beside the loop's fast real pole at -37.7: a large move.
  EXPECT_GT(by["machine.valve_bandwidth_hz"].largest_pole_shift, 1e-2);
  // Mesh contact damping damps the alidade-gear mode: its real part grows, its
  // frequency stays.
  const auto& cd = by["machine.contact_damping_ratio"];
  EXPECT_LT(cd.most_shifted_to.real(), 10.0 * cd.most_shifted_pole.real());
  EXPECT_NEAR(std::abs(cd.most_shifted_to.imag()), std::abs(cd.most_shifted_pole.imag()), 0.05 * std::abs(cd.most_shifted_pole.imag()));
}

TEST(AssumptionStudy, APositionScenarioIsSetAgainstTheClosedPositionLoop) {
  // A slow slew through the position loop (report's assumptions): as given, the
  // machine is the analytic rate loop closed by K_p on the encoder.
  const std::string path = std::string(ANTSERVO_BINARY_DIR) + "/assumption-position.yaml";
  std::ofstream(path) << "name: position-slow-slew\nmodel: dsn70m-elevation\n"
                         "units: {angle: deg, rate: deg/s, torque: N-m, pressure: psi, time: s}\n"
                         "machine: {orifice: linearized, contact_damping_ratio: 0.0, position_loop: {kp: 1.0}, friction: false}\n"
                         "command: {kind: slew, time: 0.0, distance: 1.0, max_rate: 0.004, max_accel: 0.002}\n"
                         "duration: 20\noutput_interval: 0.1\n";
  const simulation::Scenario sc = simulation::load_scenario(path);
  ASSERT_TRUE(sc.position_command);
  const auto results = studies::assumption_study(sc, analysis::log_space(0.1, 300.0, 200));
  ASSERT_FALSE(results.empty());
  EXPECT_EQ(results.front().assumption, "as given");
  EXPECT_LT(results.front().largest_pole_shift, 1e-6);
  EXPECT_LT(std::max({results.front().response_difference[0], results.front().response_difference[1],
                      results.front().response_difference[2]}),
            2e-5);
}

TEST(AssumptionStudy, AtALadderOfRatesTheOrificeDepartsAndTheValveLagDestabilizesTheGearMode) {
  // The slow-slew scenario at 0.004 and 0.2 deg/s. The sqrt orifice linearized at the
  // operating point departs from the report's valve (calibrated at 0.004 deg/s) as
  // the rate rises: measured largest structural natural-frequency shift 1.5e-5 at
  // 0.004 deg/s, 4.2e-2 at 0.2 deg/s. The 50 Hz valve's lag (the report's figure)
  // drives the undamped gear mode at 184 rad/s unstable: measured real part
  // +0.0127 1/s against the analytic -0.034 (the mode the report's model damps by
  // the valve alone; contact damping 0.02 gives it back, -0.0091).
  const auto rows = studies::assumption_ladder(std::string(ANTSERVO_SOURCE_DIR) + "/config/scenarios/linearize-70m-elevation-slow-slew.yaml",
                                                  {}, "command.value", {0.004, 0.2}, analysis::log_space(0.1, 300.0, 100));
  std::map<std::pair<double, std::string>, studies::AssumptionResult> by;
  for (const auto& r : rows) {
    ASSERT_TRUE(r.completed) << r.assumption;
    EXPECT_EQ(r.operating_key, "command.value");
    by[std::make_pair(r.operating_value, r.assumption)] = r;
  }
  auto at = [&](double v, const char* a) { return by[std::make_pair(v, std::string(a))]; };
  ASSERT_EQ(rows.size(), 20u);
  const double lo = std::abs(at(0.004, "machine.orifice").structural_wn_shift), hi = std::abs(at(0.2, "machine.orifice").structural_wn_shift);
  EXPECT_LT(lo, 1.5e-4);
  EXPECT_GT(hi, 1e-2);
  for (double v : {0.004, 0.2}) {
    EXPECT_TRUE(at(v, "as given").stable) << v;
    EXPECT_FALSE(at(v, "machine.valve_bandwidth_hz").stable) << v;
    EXPECT_NEAR(at(v, "machine.valve_bandwidth_hz").max_real_part, 0.0127, 0.1 * 0.0127) << v;
    EXPECT_TRUE(at(v, "machine.contact_damping_ratio").stable) << v;
  }
}

TEST(AssumptionStudy, TheResponseMetricIsDefinedAtAnUndampedResonance) {
  // A machine with an undamped mode (x'' + w0^2 x = w0^2 u, w0 = 10 rad/s) against a
  // damped reference (zeta = 0.01 at 10.5 rad/s), on two grids. The undamped peak has
  // no height: it is reported by its frequency (the pole's, 10 rad/s) and flagged;
  // the damped one by the closed form, peak at w sqrt(1 - 2 zeta^2) of height
  // 1 / (2 zeta sqrt(1 - zeta^2)). The response difference stays bounded (by 2).
  auto oscillator = [](double w, double zeta) {
    Eigen::MatrixXd A(2, 2);
    A << 0.0, 1.0, -w * w, -2.0 * zeta * w;
    Eigen::VectorXd B(2);
    B << 0.0, w * w;
    return std::make_pair(A, B);
  };
  studies::MachineLinearization lin;
  std::tie(lin.A, lin.B) = oscillator(10.0, 0.0);
  lin.C = Eigen::MatrixXd(3, 2);
  lin.C << 1.0, 0.0, 1.0, 0.0, 0.0, 1.0;
  const Eigen::EigenSolver<Eigen::MatrixXd> es(lin.A);
  for (int i = 0; i < 2; ++i) lin.eigenvalues.push_back(es.eigenvalues()[i]);
  linear::StateSpace ref;
  ref.loop = linear::Loop::Closed;
  std::tie(ref.F, ref.G) = oscillator(10.5, 0.01);
  ref.H[0] = ref.H[1] = Eigen::RowVector2d(1.0, 0.0);
  ref.H[2] = Eigen::RowVector2d(0.0, 1.0);
  // Measured: the difference 1.0199 (200 points) and 1.0167 (2000): the undamped
  // response dominates near 10 rad/s, on either grid; the damped peak to 1e-10.
  std::vector<double> diff;
  for (int n : {200, 2000}) {
    const auto c = studies::compare_frequency_response(lin, ref, analysis::log_space(0.1, 300.0, n));
    for (int k = 0; k < 3; ++k) {
      EXPECT_TRUE(c.machine_peak[k].undamped) << n << " " << k;
      EXPECT_NEAR(c.machine_peak[k].frequency_rad_s, 10.0, 1e-12);
      EXPECT_FALSE(c.analytic_peak[k].undamped);
      EXPECT_TRUE(std::isfinite(c.worst_relative_difference[k]));
      EXPECT_GT(c.worst_relative_difference[k], 0.5) << n << " " << k;
      EXPECT_LE(c.worst_relative_difference[k], 2.0) << n << " " << k;
    }
    // position output: the peak of |1/(1 - r^2 + 2 j zeta r)|
    const double z = 0.01;
    EXPECT_NEAR(c.analytic_peak[0].frequency_rad_s, 10.5 * std::sqrt(1.0 - 2.0 * z * z), 1e-8);
    EXPECT_NEAR(c.analytic_peak[0].height, 1.0 / (2.0 * z * std::sqrt(1.0 - z * z)), 1e-8);
    diff.push_back(c.worst_relative_difference[0]);
  }
  EXPECT_NEAR(diff[0], diff[1], 0.01);  // measured 0.0032 apart
}

// The nonlinear machine against the linear model, conservation of energy, and
// the two integrators (CVODE and Simbody's) in one process.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <atomic>
#include <cmath>
#include <complex>
#include <map>
#include <cstdio>
#include <tuple>

#include "analysis/frequency_response.hpp"
#include "analysis/poles_zeros.hpp"
#include "linear/rate_loop_model.hpp"
#include "model/model_loader.hpp"
#include "multibody/axis_machine.hpp"
#include "studies/linearize.hpp"
#include "support/measured.hpp"
#include "simulation/simulate.hpp"

using namespace antservo;

namespace {

multibody::MachineParameters report_machine(const std::string& name, multibody::MachineOptions o = multibody::MachineOptions::report()) {
  o.contact_damping_ratio = 0.0;  // the linear model's gear spring carries no damping
  return multibody::machine_parameters(model::load_model(name), {}, hydraulics::DriveDesign::report(), o);
}

// Step response of the closed-loop linear model by the matrix exponential of the
// augmented system [[F, G r], [0, 0]] (exact for a constant input).
std::vector<Eigen::VectorXd> linear_step(const linear::StateSpace& ss, double r, double dt, int steps) {
  const Eigen::Index n = ss.states();
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n + 1, n + 1);
  A.topLeftCorner(n, n) = ss.F * dt;
  A.topRightCorner(n, 1) = ss.G * r * dt;
  // exp by scaling and squaring with a Taylor series (small norm after scaling)
  int sq = 0;
  double nrm = A.lpNorm<Eigen::Infinity>();
  while (nrm > 0.1) { nrm /= 2; ++sq; }
  A /= std::pow(2.0, sq);
  Eigen::MatrixXd E = Eigen::MatrixXd::Identity(n + 1, n + 1), term = E;
  for (int k = 1; k < 20; ++k) { term = term * A / k; E += term; }
  for (int k = 0; k < sq; ++k) E = E * E;
  std::vector<Eigen::VectorXd> out;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n + 1);
  x(n) = 1.0;
  out.push_back(x.head(n));
  for (int i = 0; i < steps; ++i) {
    x = E * x;
    out.push_back(x.head(n));
  }
  return out;
}

}  // namespace

TEST(AxisMachine, SmallRateStepMatchesTheLinearModel) {
  for (const char* name : {"dsn70m-elevation", "dsn64m-azimuth"}) {
    const auto params = report_machine(name);
    const double r = 0.5;  // motor rad/s, far from saturation
    multibody::MachineInputs in;
    in.rate_command = [r](double) { return r; };
    const multibody::AxisMachine machine(params, in);
    simulation::SimulationOptions so;
    so.duration = 3.0;
    so.output_interval = 0.01;
    so.tolerance = 1e-8;
    so.initial = simulation::SimulationOptions::Initial::Rest;  // the step from rest, as the linear model's
    std::vector<multibody::MachineSample> samples;
    const auto res = simulation::simulate(machine, so, [&](const multibody::MachineSample& s) { samples.push_back(s); });
    ASSERT_TRUE(res.completed) << res.stop_reason;
    const auto ss = linear::build_closed_loop(params.axis);
    // the machine's loop input is the commanded rate times B(0) = 7.1/81
    const double B0 = params.axis.rate_loop.feedback_zero / params.axis.rate_loop.feedback_pole;
    const auto lin = linear_step(ss, r * B0, so.output_interval, static_cast<int>(samples.size()) - 1);
    double peak_t = 0, peak_e = 0, err_t = 0, err_e = 0;
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const double yt = ss.h(linear::Output::Tachometer).dot(lin[i]);
      const double ye = ss.h(linear::Output::Encoder).dot(lin[i]);
      peak_t = std::max(peak_t, std::abs(yt));
      peak_e = std::max(peak_e, std::abs(ye));
      err_t = std::max(err_t, std::abs(samples[i].tachometer - yt));
      err_e = std::max(err_e, std::abs(samples[i].encoder_rate - ye));
      EXPECT_FALSE(samples[i].saturated);
    }
    // Measured: tachometer 1.2e-6 (70-m EL) and 4.9e-7 (64-m AZ) of the peak, encoder
    // 6.4e-5 and 1.8e-6; bounds under 10x the worst.
    EXPECT_LT(err_t, 1e-5 * peak_t) << name << " tachometer";
    EXPECT_LT(err_e, 5e-4 * peak_e) << name << " encoder";
  }
}

namespace {

struct SimRun {
  simulation::SimulationResult result;
  std::vector<multibody::MachineSample> samples;
};

SimRun run(const multibody::MachineParameters& p, multibody::MachineInputs in, double duration,
        simulation::Integrator integ = simulation::Integrator::Cvode, double tol = 1e-7) {
  const multibody::AxisMachine machine(p, std::move(in));
  simulation::SimulationOptions so;
  so.duration = duration;
  so.output_interval = 0.01;
  so.tolerance = tol;
  so.integrator = integ;
  SimRun r;
  r.result = simulation::simulate(machine, so, [&](const multibody::MachineSample& s) { r.samples.push_back(s); });
  return r;
}

multibody::MachineOptions backlash_options(double P_ct_psi) {
  multibody::MachineOptions o = multibody::MachineOptions::report();
  o.linearized_orifice = false;
  o.backlash = true;
  o.clearance = 0.02;
  o.countertorque_pressure = P_ct_psi * 6894.757293168361;
  o.countertorque_displacement = 1.7e-6;  // a small preload, 11.7 N m per reducer at 1000 psi
  o.countertorque_model = multibody::MachineOptions::CountertorqueModel::Ideal;  // T_ct = P_ct V_ct exactly
  return o;
}

/// The energy test's run: sqrt orifice, backlash, a wind step that opens meshes and
/// a rate step that saturates, on the 70-m elevation axis.
SimRun energy_run(const multibody::MachineOptions& o) {
  const auto params = multibody::machine_parameters(model::load_model("dsn70m-elevation"), {}, hydraulics::DriveDesign::report(), o);
  multibody::MachineInputs in;
  in.rate_command = [](double t) { return t < 0.5 ? 0.0 : 200.0; };
  in.wind_torque = [](double t) { return t < 1.0 ? 0.0 : 60.0; };
  return run(params, in, 3.0);
}

}  // namespace

TEST(AxisMachine, EnergyBalanceWithBacklashAndSaturation) {
  // Sqrt orifice, backlash, a wind step that opens meshes, and a rate step that
  // saturates; with and without the housing-acceleration term.
  for (bool housing : {false, true}) {
    auto o = backlash_options(1000);
    o.housing_acceleration = housing;
    const SimRun r = energy_run(o);
    ASSERT_TRUE(r.result.completed) << r.result.stop_reason;
    const auto& first = r.samples.front();
    const auto& last = r.samples.back();
    ASSERT_GT(last.energy_throughput, 0.0);
    double worst = 0.0;
    for (const auto& s : r.samples) worst = std::max(worst, std::abs(s.energy_residual(first)));
    // Measured: 7.2e-10 (without the housing term) and 1.5e-9 (with it) of the throughput.
    EXPECT_LT(worst, 1e-8 * last.energy_throughput) << "housing " << housing << ", throughput " << last.energy_throughput << " J";
    EXPECT_GT(r.result.stats.saturation_entries, 0) << "housing " << housing;
    EXPECT_GT(r.result.stats.backlash_openings, 0) << "housing " << housing;
  }
}

TEST(AxisMachine, CvodeAndSimbodyIntegratorAgreeInOneProcess) {
  // Both integrators in the same process: the SUNDIALS isolation trap.
  const auto params = report_machine("dsn64m-elevation");
  multibody::MachineInputs in;
  in.rate_command = [](double t) { return 0.3 * std::sin(2.0 * t); };
  const SimRun a = run(params, in, 2.0, simulation::Integrator::Cvode, 1e-9);
  const SimRun b = run(params, in, 2.0, simulation::Integrator::SimbodyRKM, 1e-9);
  ASSERT_TRUE(a.result.completed && b.result.completed) << a.result.stop_reason << b.result.stop_reason;
  ASSERT_EQ(a.samples.size(), b.samples.size());
  double peak = 0, err = 0;
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    peak = std::max(peak, std::abs(a.samples[i].tachometer));
    err = std::max(err, std::abs(a.samples[i].tachometer - b.samples[i].tachometer));
  }
  EXPECT_LT(err, 1e-6 * peak);  // measured 1.3e-7 of the peak
}

TEST(AxisMachine, HalvingTheToleranceConverges) {
  const auto params = multibody::machine_parameters(model::load_model("dsn70m-azimuth"), {}, hydraulics::DriveDesign::report(),
                                                    backlash_options(1000));
  multibody::MachineInputs in;
  in.rate_command = [](double t) { return t < 0.2 ? 0.0 : 20.0; };
  std::vector<double> errs;
  const SimRun ref = run(params, in, 1.5, simulation::Integrator::Cvode, 1e-11);
  for (double tol : {1e-5, 5e-6, 2.5e-6, 1.25e-6}) {
    const SimRun r = run(params, in, 1.5, simulation::Integrator::Cvode, tol);
    ASSERT_TRUE(r.result.completed) << r.result.stop_reason;
    double e = 0;
    for (std::size_t i = 0; i < r.samples.size(); ++i) e = std::max(e, std::abs(r.samples[i].encoder_angle - ref.samples[i].encoder_angle));
    errs.push_back(e);
    std::printf("tolerance %.3g: worst encoder-angle error %.3e rad\n", tol, e);
  }
  for (std::size_t i = 1; i < errs.size(); ++i) EXPECT_LT(errs[i], errs[i - 1]);
}

TEST(AxisMachine, SaturatedSlewIsLimitedAtTheValveFlow) {
  auto o = backlash_options(1000);
  const auto params = multibody::machine_parameters(model::load_model("dsn70m-elevation"), {}, hydraulics::DriveDesign::report(), o);
  multibody::MachineInputs in;
  const double w_max = hydraulics::DriveDesign::report().max_motor_rate;  // the calibration's no-load flow / V
  in.rate_command = [w_max](double) { return 3.0 * w_max; };
  const SimRun r = run(params, in, 6.0);
  ASSERT_TRUE(r.result.completed) << r.result.stop_reason;
  const auto& last = r.samples.back();
  EXPECT_TRUE(last.saturated);
  // No load at constant speed: P_A ~ P_B, so the flow is K_v i_max sqrt((P_S - P_R)/2) = V w_max.
  EXPECT_NEAR(last.tachometer, w_max, 0.02 * w_max);
}

TEST(AxisMachine, PreloadedRestIsAnEquilibrium) {
  // Countertorque +T_ct on reducers 1, 2 and -T_ct on 3, 4 (T_ct = P_ct V_ct, closed
  // form): each mesh carries its own preload and the four cancel on the bullgear, so
  // at the preloaded rest every acceleration is zero.
  for (const char* name : {"dsn70m-azimuth", "dsn70m-elevation"}) {
    const auto o = backlash_options(1000);
    const auto params = multibody::machine_parameters(model::load_model(name), {}, hydraulics::DriveDesign::report(), o);
    const multibody::AxisMachine machine(params, {});
    const SimTK::State s = machine.initial_state();
    const multibody::MachineSample smp = machine.sample(s);
    const double T_ct = 1000 * 6894.757293168361 * 1.7e-6;
    for (int k = 0; k < 4; ++k) {
      EXPECT_NEAR(smp.countertorque[static_cast<std::size_t>(k)], k < 2 ? T_ct : -T_ct, 1e-12 * T_ct) << name << k;
      EXPECT_NEAR(smp.mesh_torque[static_cast<std::size_t>(k)], k < 2 ? T_ct : -T_ct, 1e-9 * T_ct) << name << k;
    }
    std::vector<double> ydot(static_cast<std::size_t>(machine.state_size()));
    machine.derivative(0.0, &s.getY()[0], ydot.data());
    const int n_u = s.getNU();
    for (int i = 0; i < n_u; ++i)  // u' = M^-1 f: T_ct / J_m/4 is about 30 rad/s^2; measured 0
      EXPECT_NEAR(ydot[static_cast<std::size_t>(s.getNQ() + i)], 0.0, 1e-9) << name << " " << machine.state_table()[static_cast<std::size_t>(s.getNQ() + i)].name;
  }
}

TEST(AxisMachine, WindBelowCountertorqueOpensNoMeshAboveItOpens) {
  const auto o = backlash_options(1000);
  const auto params = multibody::machine_parameters(model::load_model("dsn70m-azimuth"), {}, hydraulics::DriveDesign::report(), o);
  const double T_ct = o.countertorque_pressure * o.countertorque_displacement;
  auto openings = [&](double wind) {
    multibody::MachineInputs in;
    in.rate_command = [](double) { return 0.0; };
    in.wind_torque = [wind](double t) { return wind * std::min(1.0, t); };
    const SimRun r = run(params, in, 3.0);
    EXPECT_TRUE(r.result.completed) << r.result.stop_reason;
    return std::make_pair(r.result.stats.backlash_openings, r.samples.back().mesh_contact);
  };
  // Each reducer carries a quarter of the wind. A positive wind torque on the bullgear
  // is held by negative mesh torque, so the two positive-preload meshes unload when
  // the wind exceeds 4 T_ct, open, cross their backlash and take the load on the
  // other flank; below 4 T_ct every mesh stays on its preloaded flank.
  const auto below = openings(2.0 * T_ct);
  EXPECT_EQ(below.first, 0);
  EXPECT_EQ(below.second, (std::array<int, 4>{1, 1, -1, -1}));
  const auto above = openings(6.0 * T_ct);
  EXPECT_GE(above.first, 2);
  EXPECT_EQ(above.second, (std::array<int, 4>{-1, -1, -1, -1}));
}

TEST(AxisMachine, SimbodyIntegratorsCountEventsFromTheSamples) {
  // Without event location the openings are counted between output samples: the
  // same openings and the first one within an output interval of CVODE's located time.
  const auto o = backlash_options(1000);
  const auto params = multibody::machine_parameters(model::load_model("dsn70m-azimuth"), {}, hydraulics::DriveDesign::report(), o);
  const double T_ct = o.countertorque_pressure * o.countertorque_displacement;
  multibody::MachineInputs in;
  in.rate_command = [](double) { return 0.0; };
  in.wind_torque = [T_ct](double t) { return 6.0 * T_ct * std::min(1.0, t); };
  const SimRun cv = run(params, in, 2.0), rkm = run(params, in, 2.0, simulation::Integrator::SimbodyRKM);
  ASSERT_TRUE(cv.result.completed && rkm.result.completed) << cv.result.stop_reason << rkm.result.stop_reason;
  EXPECT_TRUE(cv.result.stats.events_located);
  EXPECT_FALSE(rkm.result.stats.events_located);
  ASSERT_GE(cv.result.stats.backlash_openings, 2);
  EXPECT_EQ(rkm.result.stats.backlash_openings, cv.result.stats.backlash_openings);
  EXPECT_EQ(rkm.result.stats.backlash_closings, cv.result.stats.backlash_closings);
  EXPECT_GE(rkm.result.stats.first_backlash_opening, cv.result.stats.first_backlash_opening);
  EXPECT_LE(rkm.result.stats.first_backlash_opening, cv.result.stats.first_backlash_opening + 0.01 + 1e-9);
}

TEST(AxisMachine, ControlMotorMeshOpeningsAreCountedLikeTheOutputMeshes) {
  // The control-motor meshes (unpreloaded) cross their dead zone whenever the drive
  // torque reverses: CVODE locates each crossing (root table kind ControlMeshContact),
  // Simbody RKM counts them between samples; the two counts agree.
  auto o = backlash_options(1000);
  o.control_motor_mesh = true;
  o.control_motor_inertia_fraction = 0.5;
  o.control_motor_stiffness = 500.0;
  o.control_motor_clearance = 0.05;
  const auto params = multibody::machine_parameters(model::load_model("dsn70m-azimuth"), {}, hydraulics::DriveDesign::report(), o);
  multibody::MachineInputs in;
  in.rate_command = [](double t) { return 2.0 * std::sin(2.0 * M_PI * 0.5 * t); };
  const SimRun cv = run(params, in, 4.0), rkm = run(params, in, 4.0, simulation::Integrator::SimbodyRKM);
  ASSERT_TRUE(cv.result.completed && rkm.result.completed) << cv.result.stop_reason << rkm.result.stop_reason;
  // Two periods of the sine reverse the drive torque 4 times, and each reversal opens
  // each of the 4 meshes once: 16 (measured 16 on either integrator).
  EXPECT_EQ(cv.result.stats.control_mesh_openings, 16);
  EXPECT_EQ(rkm.result.stats.control_mesh_openings, cv.result.stats.control_mesh_openings);
  EXPECT_EQ(rkm.result.stats.control_mesh_closings, cv.result.stats.control_mesh_closings);
}

TEST(AxisMachine, AFailedRunKeepsItsSamplesAndSaysWhereAndWhy) {
  const auto params = report_machine("dsn64m-azimuth");
  multibody::MachineInputs in;
  in.rate_command = [](double t) { return t < 0.5 ? 0.1 : std::nan(""); };  // a broken command table
  const SimRun r = run(params, in, 2.0);
  EXPECT_FALSE(r.result.completed);
  EXPECT_EQ(r.result.stop_reason.rfind("CVODE failed at t = 0.", 0), 0u) << r.result.stop_reason;
  EXPECT_NE(r.result.stop_reason.find("is not finite at t = 0.5"), std::string::npos) << r.result.stop_reason;
  EXPECT_NEAR(r.result.end_time, 0.5, 0.011);
  ASSERT_GE(r.samples.size(), 50u);  // what it computed before the failure
  EXPECT_NEAR(r.samples.back().time, 0.5, 0.011);
}

TEST(AxisMachine, AStopRequestEndsTheRunAfterTheRowInProgressOnEveryIntegrator) {
  const auto params = report_machine("dsn70m-azimuth");
  multibody::MachineInputs in;
  in.rate_command = [](double t) { return t < 0.1 ? 0.0 : 2.0; };
  const multibody::AxisMachine machine(params, in);
  for (auto integ : {simulation::Integrator::Cvode, simulation::Integrator::SimbodyRKM}) {
    std::atomic<bool> stop{false};
    simulation::SimulationOptions so;
    so.duration = 5.0;
    so.output_interval = 0.01;
    so.integrator = integ;
    so.stop_request = &stop;
    std::vector<multibody::MachineSample> samples;
    const auto res = simulation::simulate(machine, so, [&](const multibody::MachineSample& s) {
      samples.push_back(s);
      if (samples.size() == 51) stop = true;  // asked while the row at 0.5 s is handed out
    });
    EXPECT_FALSE(res.completed) << simulation::to_string(integ);
    EXPECT_EQ(samples.size(), 51u) << simulation::to_string(integ);
    EXPECT_NEAR(res.end_time, 0.5, 1e-9) << simulation::to_string(integ);
    EXPECT_NE(res.stop_reason.find("interrupted at t = 0.5"), std::string::npos) << res.stop_reason;
    EXPECT_EQ(res.final_y.size(), static_cast<std::size_t>(machine.state_size()));
  }
}

TEST(AxisMachine, AccelerationLimitRampsTheRateCommandAtExactlyTheLimit) {
  // A position step of 1 deg asks for the rate limit at once; with an acceleration
  // limit the loop's rate command rises at exactly that limit (the limiter's clamped
  // branch, r_l' = a), and nowhere faster.
  const double deg = M_PI / 180.0;
  auto run_with = [&](double accel_deg_s2) {
    multibody::MachineOptions o = multibody::MachineOptions::report();
    o.position_loop.kp = 1.0;
    const double N = model::load_model("dsn70m-azimuth").gear_ratio;
    o.position_loop.rate_limit = 0.1 * deg * N;          // 0.1 deg/s at the axis
    o.position_loop.accel_limit = accel_deg_s2 * deg * N;
    const auto params = report_machine("dsn70m-azimuth", o);
    multibody::MachineInputs in;
    in.position_command = [N, deg](double t) { return t < 0.5 ? 0.0 : 1.0 * deg * N; };
    in.position_rate = [](double) { return 0.0; };
    const multibody::AxisMachine machine(params, in);
    simulation::SimulationOptions so;
    so.duration = 8.0;
    so.output_interval = 0.01;
    std::vector<multibody::MachineSample> samples;
    const auto res = simulation::simulate(machine, so, [&](const multibody::MachineSample& s) { samples.push_back(s); });
    EXPECT_TRUE(res.completed) << res.stop_reason;
    return std::make_tuple(samples, res, o.position_loop.accel_limit, o.position_loop.rate_limit);
  };
  const auto [limited, res, a, r_max] = run_with(0.02);
  double fastest = 0.0;
  int on_the_ramp = 0;
  for (std::size_t i = 1; i < limited.size(); ++i) {
    const double slope = (limited[i].rate_command - limited[i - 1].rate_command) / (limited[i].time - limited[i - 1].time);
    fastest = std::max(fastest, std::abs(slope));
    if (limited[i - 1].time > 0.6 && limited[i].rate_command < 0.95 * r_max && limited[i].time < 5.0) {
      EXPECT_NEAR(slope, a, 1e-6 * a) << "t = " << limited[i].time;  // clamped: r_l' = a exactly
      ++on_the_ramp;
    }
  }
  EXPECT_GT(on_the_ramp, 300);                  // 0.1 deg/s at 0.02 deg/s^2: a 5 s ramp
  // A difference of two samples 0.01 s apart, each good to rtol |r| (rtol 1e-7):
  // the slope can read high by 2 rtol r_max / 0.01 s where the clamp lets go.
  EXPECT_LE(fastest, a + 2.0 * 1e-7 * r_max / 0.01);
  EXPECT_GT(res.stats.root_stops, 0);           // the clamp engaging and letting go are located
  const auto unlimited = std::get<0>(run_with(0.0));
  double jump = 0.0;
  for (std::size_t i = 1; i < unlimited.size(); ++i)
    jump = std::max(jump, std::abs(unlimited[i].rate_command - unlimited[i - 1].rate_command) / 0.01);
  EXPECT_GT(jump, 50.0 * a);                    // without it the command steps
}

TEST(AxisMachine, ValveBandwidthOptionApproachesTheIdealValve) {
  auto run_with = [](double hz) {
    multibody::MachineOptions o = multibody::MachineOptions::report();
    o.valve_bandwidth_hz = hz;
    const auto params = report_machine("dsn70m-elevation", o);
    multibody::MachineInputs in;
    in.rate_command = [](double t) { return t < 0.1 ? 0.0 : 0.5; };
    return run(params, in, 2.0, simulation::Integrator::Cvode, 1e-9);
  };
  const SimRun ideal = run_with(0.0), fast = run_with(5000.0), report = run_with(50.0);
  ASSERT_TRUE(ideal.result.completed && fast.result.completed && report.result.completed);
  double peak = 0, d_fast = 0, d_50 = 0;
  for (std::size_t i = 0; i < ideal.samples.size(); ++i) {
    peak = std::max(peak, std::abs(ideal.samples[i].tachometer));
    d_fast = std::max(d_fast, std::abs(fast.samples[i].tachometer - ideal.samples[i].tachometer));
    d_50 = std::max(d_50, std::abs(report.samples[i].tachometer - ideal.samples[i].tachometer));
  }
  // a first-order lag of time constant tau shifts the response by about tau: 1/(2 pi 5000) s is negligible
  EXPECT_LT(d_fast, 2e-3 * peak);
  EXPECT_GT(d_50, 10.0 * d_fast);  // the report's 50 Hz valve is visible, and measurable
  EXPECT_LT(d_50, 0.2 * peak);
}

TEST(AxisMachine, TorqueBiasProfileKeepsTheMeshesPreloadedUnderLoad) {
  auto o = backlash_options(1000);
  const double T_ct = o.countertorque_pressure * o.countertorque_displacement;
  const auto fixed = multibody::machine_parameters(model::load_model("dsn70m-azimuth"), {}, hydraulics::DriveDesign::report(), o);
  o.torque_bias = true;
  o.torque_bias_profile = {T_ct, 1.5, 20.0 * T_ct};  // bias 1.5 times each reducer's load share
  const auto biased = multibody::machine_parameters(model::load_model("dsn70m-azimuth"), {}, hydraulics::DriveDesign::report(), o);
  multibody::MachineInputs in;
  in.rate_command = [](double) { return 0.0; };
  in.wind_torque = [T_ct](double t) { return 6.0 * T_ct * std::min(1.0, t); };
  const SimRun a = run(fixed, in, 3.0), b = run(biased, in, 3.0);
  ASSERT_TRUE(a.result.completed && b.result.completed) << a.result.stop_reason << b.result.stop_reason;
  EXPECT_GE(a.result.stats.backlash_openings, 2);
  EXPECT_EQ(b.result.stats.backlash_openings, 0);
  EXPECT_EQ(b.samples.back().mesh_contact, (std::array<int, 4>{1, 1, -1, -1}));
  // energy still balances with a load-dependent countertorque
  // measured 3.3e-8 of the throughput
  EXPECT_LT(std::abs(b.samples.back().energy_residual(b.samples.front())), 3e-7 * b.samples.back().energy_throughput);
}


namespace {
/// 2 max over the analytic poles of |p_machine - p| / |Re p| (first-order change of a
/// resonance peak under a pole error; factor 2 for the second order), plus rounding.
double resonance_bound(const studies::ModeIdentification& id, const std::vector<std::complex<double>>& analytic) {
  double b = 0.0;
  for (std::size_t i = 0; i < analytic.size(); ++i)
    if (std::abs(analytic[i].real()) > 1e-9)
      b = std::max(b, std::abs(id.matched_machine[i] - analytic[i]) / std::abs(analytic[i].real()));
  return 2.0 * b + 1e-9;
}

/// The machine linearized after 20 s of the given inputs.
studies::MachineLinearization linearized_after(const multibody::MachineParameters& params, multibody::MachineInputs in) {
  const multibody::AxisMachine machine(params, std::move(in));
  simulation::SimulationOptions so;
  so.duration = 20.0;
  so.output_interval = 0.1;
  const auto res = simulation::simulate(machine, so, [](const multibody::MachineSample&) {});
  EXPECT_TRUE(res.completed) << res.stop_reason;
  return studies::linearize_machine(machine, res.end_time, res.final_y);
}
/// ... of a steady slow slew (0.5 motor rad/s), computed once per test binary for
/// each axis and option set (several tests read the same linearization).
studies::MachineLinearization linearized_in_slow_slew(const multibody::MachineParameters& params) {
  static std::map<std::string, studies::MachineLinearization> cache;
  const auto& o = params.options;
  const std::string key = params.axis.name + "/" + std::to_string(o.linearized_orifice) + std::to_string(o.backlash) +
                          std::to_string(o.leakage) + std::to_string(o.housing_acceleration) + std::to_string(o.contact_damping_ratio);
  if (const auto it = cache.find(key); it != cache.end()) return it->second;
  multibody::MachineInputs in;
  in.rate_command = [](double) { return 0.5; };
  return cache[key] = linearized_after(params, in);
}
}  // namespace

TEST(AxisMachine, LinearizationReproducesTheAnalyticPolesAndNamesTheExtraModes) {
  for (const char* name : {"dsn70m-elevation", "dsn64m-azimuth"}) {
    multibody::MachineOptions o = multibody::MachineOptions::report();  // the report's assumptions: linearized orifice, no backlash
    const auto params = report_machine(name, o);
    const auto lin = linearized_in_slow_slew(params);
    const auto analytic = analysis::poles(linear::build_closed_loop(params.axis).F);
    const auto id = studies::identify_modes(lin.eigenvalues, analytic);
    ASSERT_EQ(id.matched_machine.size(), analytic.size());
    // The wind input (offset on one machine, multibody::InputOffsets): a torque on the
    // bullgear alone, whose pin has inertia J_B (M is diagonal: pins to ground), so
    // df/dw is 1/J_B on its rate and zero elsewhere, but for the external-work
    // accumulator, whose rate w u_B grows by u_B: in the steady slew of 0.5 motor rad/s
    // the type-0 loop runs at 0.976 of that (docs/linear-model.md, "Input scaling"), to the 3 digits of that figure.
    // (The input is linear: the other entries agree to rounding, below 1e-12 of 1/J_B.)
    const multibody::AxisMachine probe(params, {});
    const auto& st = probe.state_table();
    for (std::size_t i = 0; i < st.size(); ++i) {
      const double b = lin.B_wind(static_cast<Eigen::Index>(i));
      if (st[i].name == "external work") EXPECT_NEAR(b, 0.976 * 0.5, 1e-3) << name;
      else EXPECT_NEAR(b, st[i].name == "u bullgear" ? 1.0 / params.axis.J_B : 0.0, 1e-12 / params.axis.J_B) << name << " " << st[i].name;
    }
    for (std::size_t i = 0; i < analytic.size(); ++i)
      // measured: worst 1.1e-9 (70-m EL), 4.3e-9 (64-m AZ); the issue asks 1e-8 with every new effect off
      EXPECT_LT(id.relative_error[i], 1e-8) << name << " analytic pole " << analytic[i] << " machine " << id.matched_machine[i];
    // The extra modes: zero eigenvalues of the bookkeeping states (command angle, eleven
    // energy accumulators, the countertorque pressures of the ideal countertorque, the
    // friction modes, the unused valve, acceleration-limiter and position-loop states), the reducers moving against one
    // another (three pairs at +-j sqrt(K_G/J_m), no net flow, no bullgear torque), and
    // the mean line pressure at -k_e/C_l.
    const double w_diff = std::sqrt(params.axis.K_G / params.axis.J_m);
    const auto lind = hydraulics::linearize(params.drive, params.calibration_rate);
    const double mean_rate = -2.0 * lind.valve_slope / (params.drive.line.volume / params.drive.line.bulk_modulus);
    int zeros = 0, diff = 0, mean = 0;
    for (const auto& e : id.extra) {
      if (std::abs(e) < 1e-6) ++zeros;
      else if (std::abs(std::abs(e.imag()) - w_diff) < 1e-6 * w_diff && std::abs(e.real()) < 1e-6 * w_diff) ++diff;
      else if (std::abs(e - mean_rate) < 1e-6 * std::abs(mean_rate)) ++mean;
      else ADD_FAILURE() << name << ": unidentified machine mode " << e;
    }
    EXPECT_EQ(zeros, 23) << name;  // with the hydraulic ledger's six accumulators, the two unused countertorque pressures, the friction loss, five friction modes, and the position loop's unused integrator and mode
    EXPECT_EQ(diff, 6) << name;
    EXPECT_EQ(mean, 1) << name;
    // Frequency responses from the rate command (B by a command offset, C by the
    // sample's outputs) against the analytic closed loop times B(0): the extra modes
    // are neither excited from the command nor seen at the outputs.
    // At a lightly damped resonance p a pole error dp changes the response by about
    // |dp| / |Re p| of its peak: the bound the responses must meet, from the poles.
    const double bound = resonance_bound(id, analytic);
    const auto fr = studies::compare_frequency_response(lin, params.axis, analysis::log_space(0.1, 300.0, 300));
    for (int k = 0; k < 3; ++k)
      EXPECT_LT(fr.worst_relative_difference[static_cast<std::size_t>(k)], bound)
          << name << " " << linear::to_string(static_cast<linear::Output>(k));
    EXPECT_LT(bound, 1e-4) << name;
    // Near DC: the rate loop is type 0, so the steady rate falls short of the command
    // by 1/(1 + L0), the same in the machine as in the analytic loop.
    const auto dc = studies::compare_frequency_response(lin, params.axis, {1e-4});
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(std::abs(dc.machine[static_cast<std::size_t>(k)][0]), std::abs(dc.analytic[static_cast<std::size_t>(k)][0]), 1e-6)
          << name << " output " << k;
  }
}

TEST(AxisMachine, PositionLoopLinearizationIsTheRateLoopClosedOnItsSensor) {
  // A slow position slew (0.004 deg/s cruise): the machine linearized against the
  // analytic closed rate loop closed by K_p on the encoder or the autocollimator.
  for (auto sensor : {multibody::MachineOptions::PositionSensor::Encoder, multibody::MachineOptions::PositionSensor::Autocollimator}) {
    multibody::MachineOptions o = multibody::MachineOptions::report();
    o.position_loop.kp = 1.0;
    o.position_loop.sensor = sensor;
    const auto params = report_machine("dsn70m-elevation", o);
    const double N = params.gear_ratio, deg = M_PI / 180.0, w = 0.004 * deg * N;  // motor rad/s
    multibody::MachineInputs in;
    in.position_command = [w](double t) { return w * t; };
    in.position_rate = [w](double) { return w; };
    const auto lin = linearized_after(params, in);
    ASSERT_TRUE(lin.position_input);
    const linear::StateSpace ref = studies::analytic_reference(params, true);
    EXPECT_EQ(ref.states(), linear::build_closed_loop(params.axis).states() + 1);
    const auto analytic = analysis::poles(ref.F);
    const auto id = studies::identify_modes(lin.eigenvalues, analytic);
    // worst relative pole error: measured 3.9e-10 (encoder) and 9.7e-10 (autocollimator)
    double worst = 0.0;
    for (std::size_t i = 0; i < analytic.size(); ++i) worst = std::max(worst, id.relative_error[i]);
    EXPECT_MEASURED(worst, 9.7e-9, 9.7e-10);
    const auto fr = studies::compare_frequency_response(lin, ref, analysis::log_space(0.1, 300.0, 300));
    const double bound = resonance_bound(id, analytic);
    for (int k = 0; k < 3; ++k) EXPECT_LT(fr.worst_relative_difference[static_cast<std::size_t>(k)], bound) << k;
    // at low frequency the loop follows the position command: the encoder rate is s times it
    const auto dc = studies::compare_frequency_response(lin, ref, {1e-3});
    EXPECT_NEAR(std::abs(dc.machine[1][0]) / 1e-3, 1.0, 1e-2);
  }
}

TEST(AxisMachine, PiPositionLoopLinearizationIsTheRateLoopClosedByThePiController) {
  // The PI loop in track mode (control::PositionLoop) on a slow slew: the machine
  // linearized against the analytic closed rate loop closed by the same PI, with the
  // sensor angle and the integrator as its two extra states (analytic_reference).
  for (auto sensor : {multibody::MachineOptions::PositionSensor::Encoder, multibody::MachineOptions::PositionSensor::Autocollimator}) {
    multibody::MachineOptions o = multibody::MachineOptions::report();
    o.position_loop.type = control::PositionLoopSettings::Type::PI;
    o.position_loop.kp = 1.0;
    o.position_loop.ki = 0.2;
    o.position_loop.anti_windup = control::PositionLoopSettings::AntiWindup::BackCalculation;
    o.position_loop.sensor = sensor;
    const auto params = report_machine("dsn70m-elevation", o);
    const double w = params.calibration_rate;  // motor rad/s: where the linearized valve was calibrated
    multibody::MachineInputs in;
    in.position_command = [w](double t) { return w * t; };
    in.position_rate = [w](double) { return w; };
    const auto lin = linearized_after(params, in);
    ASSERT_TRUE(lin.position_input);
    const linear::StateSpace ref = studies::analytic_reference(params, true);
    EXPECT_EQ(ref.states(), linear::build_closed_loop(params.axis).states() + 2);
    const auto analytic = analysis::poles(ref.F);
    const auto id = studies::identify_modes(lin.eigenvalues, analytic);
    // measured worst 3.9e-10 (encoder) and 9.7e-10 (autocollimator); the issue asks 1e-8
    for (std::size_t i = 0; i < analytic.size(); ++i) EXPECT_LT(id.relative_error[i], 1e-8) << analytic[i];
    const auto fr = studies::compare_frequency_response(lin, ref, analysis::log_space(0.1, 300.0, 300));
    const double bound = resonance_bound(id, analytic);
    for (int k = 0; k < 3; ++k) EXPECT_LT(fr.worst_relative_difference[static_cast<std::size_t>(k)], bound) << k;
  }
}

TEST(AxisMachine, FrequencyResponseComparisonSeesAnAssumptionSwitchedOff) {
  // Leakage off (D from the valve alone) changes the drive's damping: the machine's
  // responses must then differ from the report's analytic ones by far more than the
  // agreement found with the assumptions on; and a position-loop linearization is
  // refused (the analytic model has no position loop).
  auto worst_with = [](bool leakage) {
    multibody::MachineOptions o = multibody::MachineOptions::report();
    o.leakage = leakage;
    const auto params = report_machine("dsn70m-elevation", o);
    const auto lin = linearized_in_slow_slew(params);
    const auto fr = studies::compare_frequency_response(lin, params.axis, analysis::log_space(0.1, 300.0, 300));
    const auto analytic = analysis::poles(linear::build_closed_loop(params.axis).F);
    return std::make_pair(fr.worst_relative_difference[0], resonance_bound(studies::identify_modes(lin.eigenvalues, analytic), analytic));
  };
  const auto [on, on_bound] = worst_with(true);
  const double off = worst_with(false).first;
  EXPECT_LT(on, on_bound);
  EXPECT_GT(off, 100.0 * on_bound);
  multibody::MachineOptions o = multibody::MachineOptions::report();
  o.position_loop.kp = 1.0;
  const auto params = report_machine("dsn70m-elevation", o);
  multibody::MachineInputs in;
  in.position_command = [](double) { return 0.0; };
  const multibody::AxisMachine machine(params, in);
  const auto lin = studies::linearize_machine(machine, 0.0);
  EXPECT_TRUE(lin.position_input);
  EXPECT_THROW(studies::compare_frequency_response(lin, params.axis, {1.0}), std::invalid_argument);
}

TEST(AxisMachine, ControlMotorMeshOpensWhenTheDriveReversesAndEnergyBalances) {
  auto o = backlash_options(1000);
  o.control_motor_mesh = true;
  o.control_motor_inertia_fraction = 0.6;
  const auto base = multibody::machine_parameters(model::load_model("dsn70m-azimuth"), {}, hydraulics::DriveDesign::report(), o);
  auto with = [&](double clearance) {
    auto p = base;
    p.options.control_motor_stiffness = p.axis.K_G;  // four times an output mesh
    p.options.control_motor_clearance = clearance;
    multibody::MachineInputs in;
    in.rate_command = [](double t) { return 5.0 * std::sin(2.0 * t); };  // reversing drive torque
    return run(p, in, 4.0);
  };
  const SimRun r = with(0.05);
  ASSERT_TRUE(r.result.completed) << r.result.stop_reason;
  bool pos = false, neg = false, open = false;
  for (const auto& s : r.samples) {
    pos = pos || s.control_mesh_contact[0] > 0;
    neg = neg || s.control_mesh_contact[0] < 0;
    open = open || s.control_mesh_contact[0] == 0;
  }
  // the countertorque cannot preload this mesh: it starts centred, then takes the
  // drive torque on one flank and, when the drive reverses, crosses to the other
  EXPECT_TRUE(pos && neg && open);
  const auto& last = r.samples.back();
  EXPECT_LT(std::abs(last.energy_residual(r.samples.front())), 5e-8 * last.energy_throughput);  // measured 6.4e-9
  // with no clearance the extra rotor only adds a stiff spring: no flank changes at all
  const SimRun tight = with(0.0);
  ASSERT_TRUE(tight.result.completed);
  for (const auto& s : tight.samples) EXPECT_NE(s.control_mesh_contact[0], 0);
}

TEST(AxisMachine, HousingMotionTermMovesThePolesByOrderJmOverNrJHousing) {
  for (const char* name : {"dsn70m-elevation", "dsn70m-azimuth"}) {
    auto poles_with = [name](bool housing) {
      multibody::MachineOptions o = multibody::MachineOptions::report();
      o.housing_acceleration = housing;
      const auto params = report_machine(name, o);
      const multibody::AxisMachine machine(params, {});
      const auto lin = studies::linearize_machine(machine, 0.0);
      const auto analytic = analysis::poles(linear::build_closed_loop(params.axis).F);
      return std::make_pair(studies::identify_modes(lin.eigenvalues, analytic), params);
    };
    const auto [off, params] = poles_with(false);
    const auto on = poles_with(true).first;
    double shift = 0.0;
    for (std::size_t i = 0; i < off.matched_machine.size(); ++i)
      shift = std::max(shift, std::abs(on.matched_machine[i] - off.matched_machine[i]) / std::max(std::abs(off.matched_machine[i]), 1.0));
    // The motor inertia seen by the housing through the term is of order J_m/N_r
    // beside the housing's own inertia (J_A1 in elevation, J_B in azimuth).
    const double J_h = params.axis.has_alidade ? params.axis.J_A1 : params.axis.J_B;
    const double scale = params.axis.J_m / (params.gear_ratio * J_h);
    std::printf("%s, housing motion term: largest pole shift %.3e (J_m/(N_r J_housing) = %.3e)\n", name, shift, scale);
    EXPECT_GT(shift, 0.05 * scale) << name;
    EXPECT_LT(shift, 5.0 * scale) << name;
    // off: the report's model exactly; measured worst 8.6e-10 (70-m EL), 7.8e-10 (70-m AZ)
    for (double e : off.relative_error) EXPECT_LT(e, 8e-9) << name;
  }
}

TEST(AxisMachine, PositionLoopOnTheAutocollimatorHoldsTheRfAxisUnderWind) {
  // 70-m elevation, report options, holding position 0 while a wind torque on the
  // bullgear ramps up slowly (quasi-static). At rest the loop needs the same valve
  // current, hence the same sensor error, whichever angle it closes on; the encoder
  // (bullgear relative to the alidade) and the autocollimator (the RF axis in
  // inertial space) then differ by the alidade's static wind-up, the reaction
  // through K_A1 and K_A2 in series: T_w (1/K_A1 + 1/K_A2).
  const double T_w = 40.0;  // N m at the motor shaft
  auto run_loop = [&](multibody::MachineOptions::PositionSensor sensor) {
    multibody::MachineOptions o = multibody::MachineOptions::report();
    o.position_loop.kp = 1.0;
    o.position_loop.sensor = sensor;
    const auto params = report_machine("dsn70m-elevation", o);
    multibody::MachineInputs in;
    in.position_command = [](double) { return 0.0; };
    in.position_rate = [](double) { return 0.0; };
    in.wind_torque = [T_w](double t) {
      const double x = std::min(1.0, t / 10.0);
      return T_w * x * x * (3.0 - 2.0 * x);
    };
    const SimRun r = run(params, in, 22.0);
    EXPECT_TRUE(r.result.completed) << r.result.stop_reason;
    return std::make_pair(r, params);
  };
  const auto [enc, p] = run_loop(multibody::MachineOptions::PositionSensor::Encoder);
  const auto [ac, p2] = run_loop(multibody::MachineOptions::PositionSensor::Autocollimator);
  // averages over the last second (lightly damped modes still ring a little)
  auto mean = [](const SimRun& r, auto field) {
    double s = 0.0;
    int n = 0;
    for (const auto& x : r.samples)
      if (x.time >= 21.0) { s += field(x); ++n; }
    return s / n;
  };
  auto encoder = [](const multibody::MachineSample& x) { return x.encoder_angle; };
  auto autocollimator = [](const multibody::MachineSample& x) { return x.autocollimator_angle; };
  const double e_enc = mean(enc, encoder), e_ac = mean(ac, autocollimator);
  ASSERT_GT(std::abs(e_enc), 0.0);
  EXPECT_NEAR(e_ac, e_enc, 0.01 * std::abs(e_enc));  // the same sensor error either way
  double a_sum = p.axis.a0;
  for (double a : p.axis.a) a_sum += a;
  const double windup = T_w * (1.0 / p.axis.K_A1 + 1.0 / p.axis.K_A2);
  // with the autocollimator held, the encoder reads the alidade wind-up on top
  const double split = mean(ac, encoder) - mean(ac, autocollimator) / a_sum;
  EXPECT_NEAR(std::abs(split), windup, 1e-3 * windup);
  // the encoder loop does the opposite: its autocollimator is off by the wind-up
  EXPECT_NEAR(std::abs(mean(enc, autocollimator) / a_sum - mean(enc, encoder)), windup, 1e-3 * windup);
}

TEST(AxisMachine, HousingMotionGivesEachMotorItsInertialRate) {
  // With housing_acceleration a motor's inertial rate is its rate relative to the
  // housing (what the tachometer reads) plus the housing's: +theta_A1'/N_r in
  // elevation, -theta_B'/N_r in azimuth (the N-1/N revolution difference). Checked
  // through the kinetic energy of a state where only the housing and the motors move:
  // KE = J_housing a^2/2 + J_m (w +- a/N_r)^2/2.
  for (const char* name : {"dsn70m-elevation", "dsn70m-azimuth"}) {
    multibody::MachineOptions o = multibody::MachineOptions::report();
    o.housing_acceleration = true;
    const auto params = report_machine(name, o);
    const multibody::AxisMachine machine(params, {});
    SimTK::State s = machine.initial_state();
    const auto& matter = machine.system().getMatterSubsystem();
    // the reducers are the bodies not mounted on ground; their parent is the housing
    std::vector<SimTK::MobilizedBodyIndex> reducers;
    SimTK::MobilizedBodyIndex housing;
    for (SimTK::MobilizedBodyIndex b(1); b < matter.getNumBodies(); ++b) {
      const auto& mb = matter.getMobilizedBody(b);
      if (mb.getParentMobilizedBody().getMobilizedBodyIndex() != SimTK::GroundIndex) {
        reducers.push_back(b);
        housing = mb.getParentMobilizedBody().getMobilizedBodyIndex();
      }
    }
    ASSERT_EQ(reducers.size(), 4u) << name;
    const bool elevation = params.axis.has_alidade;
    EXPECT_EQ(housing, elevation ? SimTK::MobilizedBodyIndex(1 + params.axis.modes + 1) : SimTK::MobilizedBodyIndex(1)) << name;
    const double a = 3.0, u_red = 2.0, N = params.gear_ratio;
    matter.getMobilizedBody(housing).setOneU(s, 0, a);
    for (auto r : reducers) matter.getMobilizedBody(r).setOneU(s, 0, u_red);
    const multibody::MachineSample smp = machine.sample(s);
    const double w = smp.tachometer;  // relative to the housing
    const double J_h = elevation ? params.axis.J_A1 : params.axis.J_B;
    const double inertial = w + (elevation ? a : -a) / N;
    const double expected = 0.5 * J_h * a * a + 0.5 * params.axis.J_m * inertial * inertial;
    EXPECT_NEAR(smp.kinetic, expected, 1e-12 * expected) << name;
    // and the pin coordinates really are relative: the reducers' own u differs from w
    EXPECT_GT(std::abs(w - u_red), 0.5 * a) << name;
  }
}

TEST(AxisMachine, HuntCrossleyContactClosesTheEnergyBalanceAndLinearizesLikeTheLinearLaw) {
  // The same backlash, saturation and wind run as the energy test, with the
  // Hunt-Crossley contact law; and about the preloaded slow slew the two laws give
  // the same linearization (c_hc matches the linear damping at the preload).
  auto o = backlash_options(1000);
  o.hunt_crossley_contact = true;
  const SimRun r = energy_run(o);
  ASSERT_TRUE(r.result.completed) << r.result.stop_reason;
  double worst = 0.0;
  for (const auto& s : r.samples) worst = std::max(worst, std::abs(s.energy_residual(r.samples.front())));
  EXPECT_LT(worst, 1e-8 * r.samples.back().energy_throughput);  // as the linear law's bound
  EXPECT_GT(r.result.stats.backlash_openings, 0);
  auto lin_o = backlash_options(1000);
  lin_o.linearized_orifice = true;
  auto hc_o = lin_o;
  hc_o.hunt_crossley_contact = true;
  const auto a = linearized_in_slow_slew(multibody::machine_parameters(model::load_model("dsn70m-elevation"), {}, hydraulics::DriveDesign::report(), lin_o));
  multibody::MachineInputs slow;
  slow.rate_command = [](double) { return 0.5; };
  const auto b = linearized_after(multibody::machine_parameters(model::load_model("dsn70m-elevation"), {}, hydraulics::DriveDesign::report(), hc_o), slow);
  auto eig_diff = [](const studies::MachineLinearization& x, const studies::MachineLinearization& y) {
    double w = 0.0;
    for (double e : studies::identify_modes(x.eigenvalues, y.eigenvalues).relative_error) w = std::max(w, e);
    return w;
  };
  // In the slow slew each mesh's load share moves its overtravel off the preload's,
  // where c_hc was matched: measured 4.4e-6 relative on the eigenvalues.
  EXPECT_LT(eig_diff(b, a), 3e-5);
  // At the preloaded rest the overtravel is the preload's: the same to rounding (measured below 1e-12).
  const multibody::AxisMachine rest_lin(multibody::machine_parameters(model::load_model("dsn70m-elevation"), {}, hydraulics::DriveDesign::report(), lin_o), {});
  const multibody::AxisMachine rest_hc(multibody::machine_parameters(model::load_model("dsn70m-elevation"), {}, hydraulics::DriveDesign::report(), hc_o), {});
  EXPECT_LT(eig_diff(studies::linearize_machine(rest_hc, 0.0), studies::linearize_machine(rest_lin, 0.0)), 1e-11);
}

TEST(AxisMachine, ContactDampingRatioIsTheDampingOfTheReducersDifferentialModes) {
  // Closed form (the review's missing check): the reducers moving against one another
  // carry no net flow and no bullgear torque, so each such mode is one reducer's
  // motor-side inertia J_m/4 on its mesh spring K_G/4 with the contact damper
  // c = zeta 2 sqrt(K_G/4 J_m/4): a second-order mode at
  //   p = w (-zeta +- j sqrt(1 - zeta^2)),  w = sqrt(K_G / J_m),
  // three pairs (the four reducers less their common motion). With the ideal
  // countertorque (the hydraulic circuit couples the two pairs through their lines).
  for (double zeta : {0.02, 0.1}) {
    multibody::MachineOptions o = multibody::MachineOptions::report();
    const auto base = report_machine("dsn70m-elevation", o);
    o.contact_damping_ratio = zeta;
    const auto params = multibody::machine_parameters(model::load_model("dsn70m-elevation"), {}, hydraulics::DriveDesign::report(), o);
    ASSERT_EQ(params.axis.K_G, base.axis.K_G);
    const auto lin = linearized_in_slow_slew(params);
    const double w = std::sqrt(params.axis.K_G / params.axis.J_m);
    const std::complex<double> p(-zeta * w, w * std::sqrt(1.0 - zeta * zeta));
    int found = 0;
    double worst = 0.0;
    for (const auto& e : lin.eigenvalues)
      if (std::abs(e - p) < 1e-3 * w || std::abs(e - std::conj(p)) < 1e-3 * w) {
        ++found;
        worst = std::max(worst, std::min(std::abs(e - p), std::abs(e - std::conj(p))) / w);
      }
    EXPECT_EQ(found, 6) << zeta;
    EXPECT_MEASURED(worst, 1e-12, 1.9e-13) << zeta;  // of w: the linearization's central differences
  }
}

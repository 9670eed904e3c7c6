// The nonlinear machine against the linear model, conservation of energy, and
// the two integrators (CVODE and Simbody's) in one process.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "linear/rate_loop_model.hpp"
#include "model/model_loader.hpp"
#include "multibody/axis_machine.hpp"
#include "simulation/simulate.hpp"

using namespace antservo;

namespace {

multibody::MachineParameters report_machine(const std::string& name, multibody::MachineOptions o = {}) {
  o.contact_damping_ratio = 0.0;  // the linear model's gear spring carries no damping
  return multibody::machine_parameters(model::load_model(name), {}, hydraulics::DriveDesign{}, o);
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
    std::vector<multibody::MachineSample> samples;
    const auto res = simulation::simulate(machine, so, [&](const multibody::MachineSample& s) { samples.push_back(s); });
    ASSERT_TRUE(res.completed) << res.stop_reason;
    const auto ss = linear::build_closed_loop(params.axis);
    const auto lin = linear_step(ss, r, so.output_interval, static_cast<int>(samples.size()) - 1);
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
    EXPECT_LT(err_t, 0.01 * peak_t) << name << " tachometer";
    EXPECT_LT(err_e, 0.01 * peak_e) << name << " encoder";
  }
}

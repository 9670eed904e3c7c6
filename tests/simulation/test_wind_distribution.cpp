// The wind torque spread over the structure (MachineOptions::wind_distribution):
// the static deflection under a constant wind, with the motors held, against the
// closed form from the structure's stiffness matrix, at the encoder and the
// autocollimator, for every distribution and both kinds of axis.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <string>
#include <vector>

#include "support/measured.hpp"
#include "model/model_loader.hpp"
#include "multibody/axis_machine.hpp"
#include "simulation/simulate.hpp"

using namespace antservo;

namespace {
using WD = multibody::MachineOptions::WindDistribution;

struct Static {
  double encoder = 0.0, autocollimator = 0.0;
  std::vector<double> x;  // theta_B, theta_1..N, (theta_A1, theta_A2)
};

/// K x = f over the bullgear, the modal bodies and the alidade, the motors held at
/// zero: the modal springs K_i to the bullgear, the gear K_G from the bullgear to the
/// alidade J_A1 (or the ground, in azimuth), K_A1 between J_A1 and J_A2, K_A2 to the
/// ground; the wind's shares s on the bullgear and the modes.
Static closed_form(const linear::LumpedAxis& ax, const std::vector<double>& s, double W) {
  const int n = ax.modes, na = ax.has_alidade ? 2 : 0, N = 1 + n + na;
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(N, N);
  Eigen::VectorXd f = Eigen::VectorXd::Zero(N);
  auto spring = [&](int i, int j, double k) {  // between unknowns i and j (j < 0: the ground)
    K(i, i) += k;
    if (j >= 0) {
      K(j, j) += k;
      K(i, j) -= k;
      K(j, i) -= k;
    }
  };
  for (int i = 0; i < n; ++i) spring(0, 1 + i, ax.K[static_cast<std::size_t>(i)]);
  spring(0, ax.has_alidade ? 1 + n : -1, ax.K_G);
  if (ax.has_alidade) {
    spring(1 + n, 2 + n, ax.K_A1);
    spring(2 + n, -1, ax.K_A2);
  }
  for (int i = 0; i <= n; ++i) f(i) = s[static_cast<std::size_t>(i)] * W;
  const Eigen::VectorXd x = K.fullPivLu().solve(f);
  Static out;
  out.x.assign(x.data(), x.data() + N);
  out.encoder = x(0) - (ax.has_alidade ? x(1 + n) : 0.0);
  out.autocollimator = ax.a0 * x(0);
  for (int i = 0; i < n; ++i) out.autocollimator += ax.a[static_cast<std::size_t>(i)] * x(1 + i);
  return out;
}

std::vector<double> shares(const linear::LumpedAxis& ax, WD d) {
  std::vector<double> s(1 + static_cast<std::size_t>(ax.modes), 0.0);
  if (d == WD::Bullgear) {
    s[0] = 1.0;
  } else if (d == WD::Inertia) {
    double J = ax.J_B;
    for (double Ji : ax.J) J += Ji;
    s[0] = ax.J_B / J;
    for (int i = 0; i < ax.modes; ++i) s[static_cast<std::size_t>(i) + 1] = ax.J[static_cast<std::size_t>(i)] / J;
  } else {  // a list: 40 % on the residual, the rest evenly on the modes
    s[0] = 0.4;
    for (int i = 0; i < ax.modes; ++i) s[static_cast<std::size_t>(i) + 1] = 0.6 / ax.modes;
  }
  return s;
}
}  // namespace

TEST(WindDistribution, StaticDeflectionMatchesTheStiffnessMatrixClosedForm) {
  for (const char* name : {"dsn70m-elevation", "dsn70m-azimuth"}) {
    for (WD d : {WD::Bullgear, WD::Inertia, WD::Shares}) {
      multibody::MachineOptions o = multibody::MachineOptions::report();
      o.friction = true;  // the motors held by a friction they never overcome; no bearing friction
      o.motor_friction = {1e7, 1e7, 1.0, 0.0};
      o.bearing_friction = {0.0, 0.0, 1.0, 0.0};
      o.contact_damping_ratio = 0.05;
      o.wind_distribution = d;
      linear::LumpedAxisOptions lump;
      lump.damping = 0.1;  // the transient dies out: the run ends at the static state
      const auto params0 = multibody::machine_parameters(model::load_model(name), lump, hydraulics::DriveDesign::report(), o);
      if (d == WD::Shares) o.wind_shares = shares(params0.axis, d);
      const auto params = multibody::machine_parameters(model::load_model(name), lump, hydraulics::DriveDesign::report(), o);
      const double W = 50.0;  // N m at the motor shaft: 1.4 MN-m at the axis
      multibody::MachineInputs in;
      in.wind_torque = [W](double) { return W; };
      const multibody::AxisMachine m(params, in);
      const Static cf = closed_form(params.axis, shares(params.axis, d), W);
      const std::string label = std::string(name) + (d == WD::Bullgear ? " bullgear" : d == WD::Inertia ? " inertia" : " shares");

      // 1. The closed-form state is an equilibrium of the machine's force code.
      SimTK::State s0 = m.initial_state();
      std::vector<double> y(&s0.getY()[0], &s0.getY()[0] + m.state_size()), yd(y.size());
      const auto& st = m.state_table();
      auto set_q = [&](const std::string& body, double v) {
        for (std::size_t i = 0; i < st.size(); ++i)
          if (st[i].name == "q " + body) y[i] = v;
      };
      set_q("bullgear", cf.x[0]);
      for (int i = 0; i < params.axis.modes; ++i) set_q("mode " + std::to_string(i + 1), cf.x[static_cast<std::size_t>(i) + 1]);
      if (params.axis.has_alidade) {
        set_q("alidade 1", cf.x[static_cast<std::size_t>(params.axis.modes) + 1]);
        set_q("alidade 2", cf.x[static_cast<std::size_t>(params.axis.modes) + 2]);
      }
      m.derivative(0.0, y.data(), yd.data());
      for (std::size_t i = 0; i < st.size(); ++i) {
        if (st[i].name.rfind("u ", 0) == 0) {  // accelerations: measured at most 1.6e-14 of W / J_m
          EXPECT_NEAR(yd[i], 0.0, 1e-13 * W / params.axis.J_m) << label << " " << st[i].name;
        }
      }
      const multibody::MachineSample smp = m.sample(0.0, y.data());
      EXPECT_NEAR(smp.encoder_angle, cf.encoder, 1e-12 * std::abs(cf.encoder)) << label;

      // 2. A run from rest under the constant wind settles there (azimuth: in
      // elevation the alidade's springs carry no damper, so its ring never dies out;
      // the equilibrium above is the check there).
      if (params.axis.has_alidade) continue;
      simulation::SimulationOptions so;
      so.duration = 60.0;
      so.output_interval = 0.05;
      so.tolerance = 1e-9;
      so.initial = simulation::SimulationOptions::Initial::Rest;  // the settling from rest is the check
      multibody::MachineSample last;
      const auto res = simulation::simulate(m, so, [&](const multibody::MachineSample& x) { last = x; });
      ASSERT_TRUE(res.completed) << label << ": " << res.stop_reason;
      // relative to the closed form: measured at most 1.2e-11 for either (the three
      // distributions at rtol 1e-9)
      EXPECT_MEASURED((last.encoder_angle - cf.encoder) / cf.encoder, 1.2e-10, 1.2e-11) << label;
      EXPECT_MEASURED((last.autocollimator_angle - cf.autocollimator) / cf.autocollimator, 1.2e-10, 1.2e-11) << label;
      // spread over the structure the wind loads the modal springs: the RF axis moves
      // more than the bullgear when the shares are not all on it
      if (d != WD::Bullgear) EXPECT_GT(std::abs(cf.autocollimator - cf.x[0]), 1e-6 * std::abs(cf.x[0])) << label;
      else EXPECT_NEAR(cf.autocollimator, cf.x[0], 1e-12 * std::abs(cf.x[0])) << label;
    }
  }
}

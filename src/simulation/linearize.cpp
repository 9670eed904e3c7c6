#include "simulation/linearize.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace antservo::simulation {

MachineLinearization linearize_machine(const multibody::AxisMachine& machine, double t, std::vector<double> y) {
  SimTK::State s = machine.initial_state();
  const int n = s.getNY();
  if (y.empty()) {
    const SimTK::Vector& Y = s.getY();
    y.assign(&Y[0], &Y[0] + n);
  }
  const std::vector<double> scale = machine.absolute_tolerances(1.0);
  auto f = [&](const std::vector<double>& yy, Eigen::VectorXd& out) {
    s.updTime() = t;
    SimTK::Vector& Y = s.updY();
    for (int i = 0; i < n; ++i) Y[i] = yy[static_cast<std::size_t>(i)];
    machine.system().realize(s, SimTK::Stage::Acceleration);
    const SimTK::Vector& yd = s.getYDot();
    out.resize(n);
    for (int i = 0; i < n; ++i) out(i) = yd[i];
  };
  MachineLinearization L;
  L.time = t;
  L.A.resize(n, n);
  Eigen::VectorXd fp, fm;
  for (int j = 0; j < n; ++j) {
    // step: 1e-6 of the state's size, not below 1e3 times its absolute tolerance
    const double h = 1e-6 * std::max(std::abs(y[static_cast<std::size_t>(j)]), 1e3 * scale[static_cast<std::size_t>(j)]);
    std::vector<double> yp = y, ym = y;
    yp[static_cast<std::size_t>(j)] += h;
    ym[static_cast<std::size_t>(j)] -= h;
    f(yp, fp);
    f(ym, fm);
    L.A.col(j) = (fp - fm) / (2.0 * h);
  }
  Eigen::EigenSolver<Eigen::MatrixXd> es(L.A, false);
  for (Eigen::Index i = 0; i < n; ++i) L.eigenvalues.push_back(es.eigenvalues()(i));
  return L;
}

ModeIdentification identify_modes(const std::vector<std::complex<double>>& machine,
                                  const std::vector<std::complex<double>>& analytic) {
  ModeIdentification id;
  std::vector<bool> used(machine.size(), false);
  for (const auto& p : analytic) {
    std::size_t best = machine.size();
    double bd = INFINITY;
    for (std::size_t i = 0; i < machine.size(); ++i)
      if (!used[i] && std::abs(machine[i] - p) < bd) {
        bd = std::abs(machine[i] - p);
        best = i;
      }
    if (best == machine.size()) break;
    used[best] = true;
    id.matched_machine.push_back(machine[best]);
    id.relative_error.push_back(bd / std::max(std::abs(p), 1.0));
  }
  for (std::size_t i = 0; i < machine.size(); ++i)
    if (!used[i]) id.extra.push_back(machine[i]);
  return id;
}

}  // namespace antservo::simulation

#include "simulation/trim.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>

namespace antservo::simulation {

namespace {
bool starts(const std::string& s, const char* p) { return s.rfind(p, 0) == 0; }

/// The free entries of y: they keep their values and have no equation.
bool is_free(const std::string& n) {
  static const char* const kFree[] = {"command angle", "hydraulic work", "dissipated energy", "external work", "energy throughput",
                                      "supply energy", "supply throughput", "position-loop mode"};
  for (const char* f : kFree)
    if (n == f) return true;
  return starts(n, "friction mode") || (n.size() > 5 && n.compare(n.size() - 5, 5, " loss") == 0);
}
}  // namespace

TrimResult trim(const multibody::AxisMachine& machine, const multibody::MachineInputs& inputs, const std::vector<double>& y0,
                bool with_friction) {
  TrimResult out;
  out.y = y0;
  const auto& table = machine.state_table();
  const int n = static_cast<int>(table.size());
  // the frictionless machine (the same state layout) for the solve
  std::unique_ptr<multibody::AxisMachine> frictionless;
  const multibody::AxisMachine* m = &machine;
  if (machine.parameters().options.friction && !with_friction) {
    multibody::MachineParameters p = machine.parameters();
    p.options.friction = false;
    frictionless = std::make_unique<multibody::AxisMachine>(p, inputs);
    m = frictionless.get();
  }
  const bool loop = machine.parameters().options.position_loop.position_loop() && static_cast<bool>(inputs.position_command);
  int bull = -1;
  std::vector<int> unknowns;
  // what each angle's equation is: 0 its rate is zero (the alidade, which the
  // elevation axis turns on), 1 its rate is the bullgear's (the modes), 2 a mesh
  // deflection's rate is zero (a reducer: the output mesh k; a rotor: the control mesh)
  enum Kind { kStill, kWithBullgear, kMesh, kControlMesh, kOther };
  std::vector<int> kind(static_cast<std::size_t>(n), kOther), mesh_of(static_cast<std::size_t>(n), -1);
  std::vector<int> velocity_of(static_cast<std::size_t>(n), -1);  // the u entry of a q entry
  int nq = 0;
  for (int i = 0; i < n; ++i) nq += starts(table[static_cast<std::size_t>(i)].name, "q ");
  for (int i = 0; i < n; ++i) {
    const std::string& name = table[static_cast<std::size_t>(i)].name;
    const std::size_t si = static_cast<std::size_t>(i);
    if (i < nq) velocity_of[si] = i + nq;
    if (name == "q bullgear") bull = i;
    if (starts(name, "q mode")) kind[si] = kWithBullgear;
    if (starts(name, "q alidade")) kind[si] = kStill;
    if (starts(name, "q reducer ")) {
      kind[si] = kMesh;
      mesh_of[si] = std::atoi(name.c_str() + 10) - 1;
    }
    if (starts(name, "q rotor ")) {
      kind[si] = kControlMesh;
      mesh_of[si] = std::atoi(name.c_str() + 8) - 1;
    }
    if (is_free(name)) continue;
    if (name == "q bullgear" && !loop) continue;
    unknowns.push_back(i);
  }
  if (bull < 0) {
    out.problem = "no bullgear angle in the state table";
    return out;
  }
  // the commanded axis rate at t = 0 (motor rad/s), which the structure moves at
  double rate_ref = 0.0;
  if (loop && inputs.position_rate) rate_ref = inputs.position_rate(0.0);
  const double rate_guess = loop ? rate_ref : (inputs.rate_command ? inputs.rate_command(0.0) : 0.0);
  const int k = static_cast<int>(unknowns.size());
  std::vector<double> ydot(static_cast<std::size_t>(n));
  auto residual = [&](const std::vector<double>& y, Eigen::VectorXd& r) -> bool {
    try {
      m->derivative(0.0, y.data(), ydot.data(), inputs);
    } catch (const std::exception&) {
      return false;
    }
    const double ub = ydot[static_cast<std::size_t>(bull)];
    // the meshes' deflection rates: the deflections along the velocity (q + h u)
    bool meshes_needed = false;
    for (int j = 0; j < k && !meshes_needed; ++j) meshes_needed = kind[static_cast<std::size_t>(unknowns[static_cast<std::size_t>(j)])] >= kMesh &&
                                                                  kind[static_cast<std::size_t>(unknowns[static_cast<std::size_t>(j)])] != kOther;
    std::array<double, 4> mesh_rate{}, control_rate{};
    if (meshes_needed) {
      const multibody::MachineSample a = m->sample(0.0, y.data(), inputs);
      double umax = 0.0;
      for (int i = 0; i < nq; ++i) umax = std::max(umax, std::abs(y[static_cast<std::size_t>(i + nq)]));
      const double h = umax > 0.0 ? 1e-6 / umax : 1.0;
      std::vector<double> yh = y;
      for (int i = 0; i < nq; ++i) yh[static_cast<std::size_t>(i)] += h * y[static_cast<std::size_t>(i + nq)];
      const multibody::MachineSample b = m->sample(0.0, yh.data(), inputs);
      for (int q = 0; q < 4; ++q) {
        mesh_rate[static_cast<std::size_t>(q)] = (b.mesh_deflection[q] - a.mesh_deflection[q]) / h;
        control_rate[static_cast<std::size_t>(q)] = (b.control_mesh_deflection[q] - a.control_mesh_deflection[q]) / h;
      }
    }
    for (int j = 0; j < k; ++j) {
      const int i = unknowns[static_cast<std::size_t>(j)];
      const std::size_t si = static_cast<std::size_t>(i);
      double v = ydot[si];
      if (i == bull) v -= rate_ref;
      else if (kind[si] == kWithBullgear) v -= ub;
      else if (kind[si] == kMesh && mesh_of[si] >= 0 && mesh_of[si] < 4) v = mesh_rate[static_cast<std::size_t>(mesh_of[si])];
      else if (kind[si] == kControlMesh && mesh_of[si] >= 0 && mesh_of[si] < 4) v = control_rate[static_cast<std::size_t>(mesh_of[si])];
      r[j] = v / table[static_cast<std::size_t>(i)].scale;
      if (!std::isfinite(r[j])) return false;
    }
    return true;
  };
  Eigen::VectorXd r(k), r_try(k);
  std::vector<double> y = y0;
  // the first guess moves the structure at the commanded rate (the bullgear, the modes and
  // the reducers together; the alidade still)
  if (rate_guess != 0.0 && !with_friction)
    for (int i = 0; i < nq; ++i) {
      const std::size_t si = static_cast<std::size_t>(i);
      if (kind[si] == kStill) continue;
      if (kind[si] == kOther && i != bull) continue;
      y[static_cast<std::size_t>(velocity_of[si])] = rate_guess;
    }
  if (!residual(y, r)) {
    out.problem = "the derivative is not a number at the rest state";
    return out;
  }
  out.residual_before = r.norm();
  double norm = out.residual_before;
  // converged: the scaled rates (each state's rate over its tolerance scale) down by
  // 1e-10 from the rest state's, or below 1e-6 per second (a state drifting a
  // millionth of its scale a second: the rest state of a run with no load is that)
  const double goal = std::max(1e-10 * out.residual_before, 1e-6);
  Eigen::MatrixXd J(k, k);
  // Newton goes on past the goal while it still gains (quadratic convergence costs a
  // step or two), down to 1e-15 of the start or 1e-9 per second
  const double tight = std::max(1e-15 * out.residual_before, 1e-9);
  for (int it = 0; it < 60 && norm > tight; ++it) {
    out.iterations = it + 1;
    for (int j = 0; j < k; ++j) {
      const int i = unknowns[static_cast<std::size_t>(j)];
      const double h = 1e-6 * std::max(table[static_cast<std::size_t>(i)].scale * 1e3, std::abs(y[static_cast<std::size_t>(i)]));
      std::vector<double> yp = y;
      yp[static_cast<std::size_t>(i)] += h;
      if (!residual(yp, r_try)) {
        out.problem = "the derivative is not a number near the trim";
        return out;
      }
      J.col(j) = (r_try - r) / h;
    }
    const Eigen::VectorXd dx = J.fullPivLu().solve(-r);
    if (!dx.allFinite()) {
      out.problem = "a singular Jacobian";
      break;
    }
    // damped: halve the step until the residual falls
    double step = 1.0;
    bool better = false;
    for (int half = 0; half < 30; ++half, step *= 0.5) {
      std::vector<double> yt = y;
      for (int j = 0; j < k; ++j) yt[static_cast<std::size_t>(unknowns[static_cast<std::size_t>(j)])] += step * dx[j];
      if (residual(yt, r_try) && r_try.norm() < norm) {
        y = std::move(yt);
        r = r_try;
        norm = r.norm();
        better = true;
        break;
      }
    }
    if (std::getenv("ANTSERVO_DEBUG_TRIM")) {
      Eigen::Index at = 0;
      r.cwiseAbs().maxCoeff(&at);
      std::fprintf(stderr, "trim %d: step %g norm %g (worst %s %g)\n", it, step, norm,
                   table[static_cast<std::size_t>(unknowns[static_cast<std::size_t>(at)])].name.c_str(), r[at]);
    }
    if (!better) {
      if (norm > goal)
        out.problem = "no step reduces the residual (" + std::to_string(norm) + " 1/s, scaled, from " + std::to_string(out.residual_before) + ")";
      break;
    }
  }
  out.residual_after = norm;
  out.residual_relative = norm / std::max(out.residual_before, 1.0);
  out.converged = norm <= goal;
  // a physical equilibrium: every line pressure above the oil's vapour pressure and
  // below twice the supply (Newton can find the nonphysical branch of the sqrt orifice)
  for (int i = 0; i < n && out.converged; ++i) {
    const std::string& name = table[static_cast<std::size_t>(i)].name;
    if (name != "P_A" && name != "P_B") continue;
    const double P = y[static_cast<std::size_t>(i)], Pv = machine.parameters().drive.line.air.vapour_pressure;
    const double PS = machine.parameters().drive.valve.P_S;
    if (!(P > Pv && P < 2.0 * PS)) {
      out.converged = false;
      out.problem = "the solve ended outside the physical range (" + name + " = " + std::to_string(P) + " Pa)";
    }
  }
  if (std::getenv("ANTSERVO_DEBUG_TRIM")) {
    std::vector<double> d1(static_cast<std::size_t>(n)), d2(static_cast<std::size_t>(n));
    m->derivative(0.0, y.data(), d1.data(), inputs);
    machine.derivative(0.0, y.data(), d2.data(), inputs);
    for (int i = 0; i < n; ++i)
      std::fprintf(stderr, "%-40s y %-14.6g free %-14.6g real %-14.6g scale %g\n", table[static_cast<std::size_t>(i)].name.c_str(),
                   y[static_cast<std::size_t>(i)], d1[static_cast<std::size_t>(i)], d2[static_cast<std::size_t>(i)],
                   table[static_cast<std::size_t>(i)].scale);
  }
  if (out.converged) {
    out.y = y;
    out.problem.clear();
  } else if (out.problem.empty()) {
    out.problem = "the residual fell only to " + std::to_string(out.residual_relative) + " of its start in 60 steps";
  }
  return out;
}

}  // namespace antservo::simulation

#include "simulation/trim.hpp"

#include <Eigen/Dense>

#include <algorithm>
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

TrimResult trim(const multibody::AxisMachine& machine, const multibody::MachineInputs& inputs, const std::vector<double>& y0) {
  TrimResult out;
  out.y = y0;
  const auto& table = machine.state_table();
  const int n = static_cast<int>(table.size());
  // the frictionless machine (the same state layout) for the solve
  std::unique_ptr<multibody::AxisMachine> frictionless;
  const multibody::AxisMachine* m = &machine;
  if (machine.parameters().options.friction) {
    multibody::MachineParameters p = machine.parameters();
    p.options.friction = false;
    frictionless = std::make_unique<multibody::AxisMachine>(p, inputs);
    m = frictionless.get();
  }
  const bool loop = machine.parameters().options.position_loop.position_loop() && static_cast<bool>(inputs.position_command);
  int bull = -1;
  std::vector<int> unknowns;
  std::vector<char> absolute(static_cast<std::size_t>(n), 0);
  for (int i = 0; i < n; ++i) {
    const std::string& name = table[static_cast<std::size_t>(i)].name;
    if (name == "q bullgear") bull = i;
    absolute[static_cast<std::size_t>(i)] = name == "q bullgear" || starts(name, "q mode") || starts(name, "q alidade");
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
  const int k = static_cast<int>(unknowns.size());
  std::vector<double> ydot(static_cast<std::size_t>(n));
  auto residual = [&](const std::vector<double>& y, Eigen::VectorXd& r) -> bool {
    try {
      m->derivative(0.0, y.data(), ydot.data(), inputs);
    } catch (const std::exception&) {
      return false;
    }
    const double ub = ydot[static_cast<std::size_t>(bull)];
    for (int j = 0; j < k; ++j) {
      const int i = unknowns[static_cast<std::size_t>(j)];
      double v = ydot[static_cast<std::size_t>(i)];
      if (i == bull) v -= rate_ref;
      else if (absolute[static_cast<std::size_t>(i)]) v -= ub;
      r[j] = v / table[static_cast<std::size_t>(i)].scale;
      if (!std::isfinite(r[j])) return false;
    }
    return true;
  };
  Eigen::VectorXd r(k), r_try(k);
  std::vector<double> y = y0;
  if (!residual(y, r)) {
    out.problem = "the derivative is not a number at the rest state";
    return out;
  }
  out.residual_before = r.norm();
  double norm = out.residual_before;
  const double goal = 1e-10 * std::max(1.0, out.residual_before);
  Eigen::MatrixXd J(k, k);
  for (int it = 0; it < 60 && norm > goal; ++it) {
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
      out.problem = "no step reduces the residual";
      break;
    }
  }
  out.residual_after = norm;
  out.residual_relative = out.residual_before > 0.0 ? norm / out.residual_before : 0.0;
  out.converged = norm <= goal || out.residual_relative < 1e-9;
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

#include "linear/rate_loop_model.hpp"

#include <stdexcept>

namespace antservo::linear {

const char* to_string(Output o) {
  switch (o) {
    case Output::Tachometer: return "tachometer";
    case Output::Encoder: return "encoder";
    case Output::Autocollimator: return "autocollimator";
  }
  return "?";
}

Output parse_output(const std::string& s) {
  for (Output o : kAllOutputs)
    if (s == to_string(o)) return o;
  throw std::invalid_argument("unknown output '" + s + "' (expected tachometer, encoder or autocollimator)");
}

const char* to_string(Loop l) { return l == Loop::Open ? "open" : "closed"; }

StateLayout layout(const LumpedAxis& ax) {
  StateLayout L;
  L.N = ax.modes;
  if (ax.has_alidade) {
    L.n = 2 * L.N + 9;
    L.alidade1 = 2 * L.N + 4;
    L.alidade2 = 2 * L.N + 6;
    L.gear = 2 * L.N + 8;
  } else {
    L.n = 2 * L.N + 5;
    L.gear = 2 * L.N + 4;
  }
  return L;
}

StateSpace build_open_loop(const LumpedAxis& ax) {
  const StateLayout L = layout(ax);
  const int n = L.n;
  StateSpace ss;
  ss.loop = Loop::Open;
  ss.F = Eigen::MatrixXd::Zero(n, n);
  ss.G = Eigen::VectorXd::Zero(n);
  Eigen::MatrixXd& F = ss.F;
  const double KG = ax.K_G, JB = ax.J_B, Jm = ax.J_m, wm2 = ax.omega_m * ax.omega_m;

  // Bullgear (rate formulation: x2' is the derivative of the acceleration).
  F(0, 1) = 1.0;
  double sumK = 0.0, sumD = 0.0;
  for (int i = 0; i < L.N; ++i) {
    sumK += ax.K[i];
    sumD += ax.D[i];
    const int r = L.mode_rate(i);
    F(1, r) = ax.K[i] / JB;
    F(1, r + 1) = ax.D[i] / JB;
    // Modal inertia J_i on spring K_i (damper D_i) to the bullgear.
    F(r, r + 1) = 1.0;
    F(r + 1, 0) = ax.K[i] / ax.J[i];
    F(r + 1, 1) = ax.D[i] / ax.J[i];
    F(r + 1, r) = -ax.K[i] / ax.J[i];
    F(r + 1, r + 1) = -ax.D[i] / ax.J[i];
  }
  F(1, 0) = -(KG + sumK) / JB;
  F(1, 1) = -sumD / JB;
  F(1, 2) = KG / JB;
  // Motor: rate relative to housing, driven by hydraulic torque, loaded by the gear spring.
  F(2, 3) = 1.0;
  F(2, L.gear) = -KG / Jm;
  F(3, 2) = -wm2;
  F(3, 3) = -ax.D_over_C;
  ss.G(3) = wm2;
  // Reducer extension theta_M - theta_B.
  F(L.gear, 0) = -1.0;
  F(L.gear, 2) = 1.0;
  if (ax.has_alidade) {
    const int a1 = L.alidade1, a2 = L.alidade2;
    F(1, a1) = KG / JB;
    F(a1, a1 + 1) = 1.0;
    F(a1 + 1, 0) = KG / ax.J_A1;
    F(a1 + 1, 2) = -KG / ax.J_A1;
    F(a1 + 1, a1) = -(KG + ax.K_A1) / ax.J_A1;
    F(a1 + 1, a2) = ax.K_A1 / ax.J_A1;
    F(a2, a2 + 1) = 1.0;
    F(a2 + 1, a1) = ax.K_A1 / ax.J_A2;
    F(a2 + 1, a2) = -(ax.K_A1 + ax.K_A2) / ax.J_A2;
    F(L.gear, a1) = 1.0;
  }

  // Outputs.
  for (auto& h : ss.H) h = Eigen::RowVectorXd::Zero(n);
  ss.H[static_cast<int>(Output::Tachometer)](2) = 1.0;
  ss.H[static_cast<int>(Output::Encoder)](0) = 1.0;
  if (ax.has_alidade) ss.H[static_cast<int>(Output::Encoder)](L.alidade1) = -1.0;
  Eigen::RowVectorXd& ac = ss.H[static_cast<int>(Output::Autocollimator)];
  ac(0) = ax.a0;
  for (int i = 0; i < L.N; ++i) ac(L.mode_rate(i)) = ax.a[i];

  // Names (1-based as in the report).
  ss.state_names.resize(n);
  auto nm = [&](int idx, const std::string& what) { ss.state_names[idx] = "x" + std::to_string(idx + 1) + " " + what; };
  nm(0, "bullgear rate");
  nm(1, "bullgear acceleration");
  nm(2, "motor rate (tachometer)");
  nm(3, "hydraulic torque/J_m");
  for (int i = 0; i < L.N; ++i) {
    nm(L.mode_rate(i), "mode " + std::to_string(i + 1) + " rate");
    nm(L.mode_rate(i) + 1, "mode " + std::to_string(i + 1) + " acceleration");
  }
  if (ax.has_alidade) {
    nm(L.alidade1, "alidade J_A1 rate");
    nm(L.alidade1 + 1, "alidade J_A1 acceleration");
    nm(L.alidade2, "alidade J_A2 rate");
    nm(L.alidade2 + 1, "alidade J_A2 acceleration");
  }
  nm(L.gear, "reducer extension theta_M - theta_B");
  ss.input_name = "u = Q/V, valve no-load flow over motor displacement (motor rad/s)";
  return ss;
}

StateSpace build_closed_loop(const LumpedAxis& ax) {
  const StateSpace open = build_open_loop(ax);
  const int n = static_cast<int>(open.states());
  StateSpace ss;
  ss.loop = Loop::Closed;
  ss.F = Eigen::MatrixXd::Zero(n + 2, n + 2);
  ss.F.topLeftCorner(n, n) = open.F;
  ss.G = Eigen::VectorXd::Zero(n + 2);
  const double Kr = ax.K_r, wm2 = ax.omega_m * ax.omega_m;
  const double Z1 = ax.rate_loop.feedback_zero, P1 = ax.rate_loop.feedback_pole;
  const double Z2 = ax.rate_loop.forward_zero, P2 = ax.rate_loop.forward_pole;
  const int M = n, M1 = n + 1;
  ss.F(3, 2) = -(wm2 + Kr);
  ss.F(3, M) = 1.0;
  ss.F(3, M1) = 1.0;
  ss.G(3) = Kr;
  ss.F(M, 2) = -Kr * (Z1 - P1);
  ss.F(M, M) = -P1;
  ss.F(M1, 2) = -Kr * (Z2 - P2);
  ss.F(M1, M) = Z2 - P2;
  ss.F(M1, M1) = -P2;
  ss.G(M1) = (Z2 - P2) * Kr;
  for (int k = 0; k < 3; ++k) {
    ss.H[k] = Eigen::RowVectorXd::Zero(n + 2);
    ss.H[k].head(n) = open.H[k];
  }
  ss.state_names = open.state_names;
  ss.state_names.push_back("x" + std::to_string(M + 1) + " feedback lead/lag state");
  ss.state_names.push_back("x" + std::to_string(M1 + 1) + " forward lag/lead state");
  ss.input_name = "r = rate command in tachometer units (motor rad/s), before the forward network";
  return ss;
}

StateSpace build(const LumpedAxis& axis, Loop loop) {
  return loop == Loop::Open ? build_open_loop(axis) : build_closed_loop(axis);
}

}  // namespace antservo::linear

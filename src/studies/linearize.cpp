#include "studies/linearize.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "analysis/frequency_response.hpp"
#include "analysis/poles_zeros.hpp"
#include "linear/rate_loop_model.hpp"

namespace antservo::studies {

MachineLinearization linearize_machine(const multibody::AxisMachine& machine, double t, std::vector<double> y) {
  SimTK::State s = machine.initial_state();
  const int n = s.getNY();
  if (y.empty()) {
    const SimTK::Vector& Y = s.getY();
    y.assign(&Y[0], &Y[0] + n);
  }
  const std::vector<double> scale = machine.absolute_tolerances(1.0);
  // The Simbody system's own derivative (a realization per evaluation): independent
  // of AxisMachine::derivative, which the integrations use.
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
  L.C.resize(3, n);
  Eigen::VectorXd fp, fm;
  auto outputs = [&](const std::vector<double>& yy) {
    const multibody::MachineSample smp = machine.sample(t, yy.data());
    return Eigen::Vector3d(smp.tachometer, smp.encoder_rate, smp.autocollimator_rate);
  };
  for (int j = 0; j < n; ++j) {
    // Step: 1e-4 of the state's size, or of its characteristic size when it is near
    // zero (the absolute tolerance at rtol 1e-7 over 1e-7: 0.01 rad, 0.1 rad/s,
    // 1e7 Pa, ...). The machine's nonlinearities act over the same sizes (the sqrt
    // orifice over the edge drops of 1e7 Pa, the dead zones over 0.01 to 0.1 rad), so
    // the truncation error is of order (1e-4)^2 while rounding stays near
    // 1e-16/1e-4; on the report-assumption machine, which is linear, steps of 1e-6
    // and 1e-5 left 3e-8 and 4e-9 on the poles, 1e-4 leaves 3e-9.
    const double h = 1e-4 * std::max(std::abs(y[static_cast<std::size_t>(j)]), 1e7 * scale[static_cast<std::size_t>(j)]);
    std::vector<double> yp = y, ym = y;
    yp[static_cast<std::size_t>(j)] += h;
    ym[static_cast<std::size_t>(j)] -= h;
    f(yp, fp);
    f(ym, fm);
    L.A.col(j) = (fp - fm) / (2.0 * h);
    L.C.col(j) = (outputs(yp) - outputs(ym)) / (2.0 * h);
  }
  // B: the inputs offset by +-h on this machine (multibody::InputOffsets, beside the
  // state); the inputs enter linearly short of a limit, so the step only needs to
  // be far above rounding.
  L.position_input = static_cast<bool>(machine.inputs().position_command);
  auto input_column = [&](double h, auto set) {
    multibody::InputOffsets plus, minus;
    set(plus, h);
    set(minus, -h);
    Eigen::VectorXd dp(n), dm(n);
    machine.derivative(t, y.data(), dp.data(), plus);
    machine.derivative(t, y.data(), dm.data(), minus);
    return Eigen::VectorXd((dp - dm) / (2.0 * h));
  };
  L.B = input_column(1e-4, [](multibody::InputOffsets& o, double d) { o.command = d; });   // motor rad/s or rad
  L.B_wind = input_column(1e-2, [](multibody::InputOffsets& o, double d) { o.wind_torque = d; });  // N m at the bullgear
  // The eigenvalues of S^-1 A S, S = diag(state sizes): the same eigenvalues, but
  // the states in Pa (1e7), rad (1e-2) and J side by side make A badly scaled, and
  // an unbalanced A loses digits in the Schur form.
  Eigen::VectorXd S(n);
  for (int j = 0; j < n; ++j) S(j) = scale[static_cast<std::size_t>(j)];
  const Eigen::MatrixXd balanced = S.cwiseInverse().asDiagonal() * L.A * S.asDiagonal();
  Eigen::EigenSolver<Eigen::MatrixXd> es(balanced, false);
  for (Eigen::Index i = 0; i < n; ++i) L.eigenvalues.push_back(es.eigenvalues()(i));
  return L;
}

linear::StateSpace analytic_reference(const multibody::MachineParameters& p, bool position_input) {
  linear::StateSpace ss = linear::build_closed_loop(p.axis);
  const double B0 = p.axis.rate_loop.input_scale_B0();
  ss.G *= B0;
  if (!position_input) return ss;
  // The position loop around the rate loop (control::PositionLoop, unsaturated, in
  // track mode, the command rate's feed-forward left out: B is the position
  // command's column): the sensor angle theta' = h x as one more state and, for a
  // PI loop, the integrator x_I' = ki (theta_c - theta) as another; the rate command
  // is kp (theta_c - theta) + x_I.
  const auto& loop = p.options.position_loop;
  const double Kp = loop.kp, Ki = loop.ki;
  const bool pi = loop.integrates();
  const bool ac = loop.sensor == multibody::MachineOptions::PositionSensor::Autocollimator;
  const Eigen::Index n = ss.states(), m = n + (pi ? 2 : 1);
  linear::StateSpace pl = ss;
  pl.F = Eigen::MatrixXd::Zero(m, m);
  pl.F.topLeftCorner(n, n) = ss.F;
  pl.F.block(0, n, n, 1) = -ss.G * Kp;
  pl.F.block(n, 0, 1, n) = ss.h(ac ? linear::Output::Autocollimator : linear::Output::Encoder);
  pl.G = Eigen::VectorXd::Zero(m);
  pl.G.head(n) = ss.G * Kp;
  if (pi) {
    pl.F.block(0, n + 1, n, 1) = ss.G;
    pl.F(n + 1, n) = -Ki;
    pl.G(n + 1) = Ki;
  }
  for (auto& h : pl.H) {
    Eigen::RowVectorXd r = Eigen::RowVectorXd::Zero(m);
    r.head(n) = h;
    h = r;
  }
  pl.state_names.push_back(ac ? "autocollimator angle" : "encoder angle");
  if (pi) pl.state_names.push_back("position-loop integrator");
  pl.input_name = "position command";
  return pl;
}

FrequencyResponseComparison compare_frequency_response(const MachineLinearization& lin, const linear::LumpedAxis& axis,
                                                       const std::vector<double>& omega) {
  if (lin.position_input)
    throw std::invalid_argument("compare_frequency_response: the linearization is for a position command; compare it with "
                                "analytic_reference(parameters, true)");
  multibody::MachineParameters p;
  p.axis = axis;
  return compare_frequency_response(lin, analytic_reference(p, false), omega);
}

namespace {

constexpr double kUndampedZeta = 1e-9;

double damping_ratio(std::complex<double> p) { return std::abs(p) > 0.0 ? -p.real() / std::abs(p) : 1.0; }

/// The largest resonance of output k over the grid w (responses y[i * 3 + k]),
/// refined by golden-section search in log omega between the neighbouring points.
FrequencyResponseComparison::Peak find_peak(const analysis::FrequencyResponse& fr, const std::vector<std::complex<double>>& poles,
                                            const std::vector<double>& w, const std::vector<std::complex<double>>& y, int k) {
  FrequencyResponseComparison::Peak peak;
  std::size_t best = w.size();
  for (std::size_t i = 0; i < w.size(); ++i)
    if (std::isfinite(std::abs(y[i * 3 + k])) && (best == w.size() || std::abs(y[i * 3 + k]) > std::abs(y[best * 3 + k]))) best = i;
  if (best == w.size()) return peak;
  double a = std::log(w[best > 0 ? best - 1 : best]), b = std::log(w[best + 1 < w.size() ? best + 1 : best]);
  auto height = [&](double lw) { return std::abs(fr.at(std::exp(lw), k)); };
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double c = b - g * (b - a), d = a + g * (b - a), hc = height(c), hd = height(d);
  for (int it = 0; it < 60 && b - a > 1e-12; ++it) {
    if (hc > hd) { b = d; d = c; hd = hc; c = b - g * (b - a); hc = height(c); }
    else { a = c; c = d; hc = hd; d = a + g * (b - a); hd = height(d); }
  }
  peak.frequency_rad_s = std::exp(0.5 * (a + b));
  peak.height = std::max({height(0.5 * (a + b)), std::abs(y[best * 3 + k])});
  if (!std::isfinite(peak.height)) peak.height = std::abs(y[best * 3 + k]);
  // the pole nearest the peak: undamped, the peak has no finite height
  const std::complex<double> s(0.0, peak.frequency_rad_s);
  const std::complex<double>* nearest = nullptr;
  for (const auto& p : poles)
    if (p.imag() > 0.0 && (!nearest || std::abs(p - s) < std::abs(*nearest - s))) nearest = &p;
  if (nearest && damping_ratio(*nearest) < kUndampedZeta && std::abs(nearest->imag() - peak.frequency_rad_s) < 0.05 * nearest->imag()) {
    peak.undamped = true;
    peak.frequency_rad_s = nearest->imag();
    peak.height = std::numeric_limits<double>::infinity();
  }
  return peak;
}

}  // namespace

FrequencyResponseComparison compare_frequency_response(const MachineLinearization& lin, const linear::StateSpace& ss,
                                                       const std::vector<double>& omega) {
  FrequencyResponseComparison c;
  // The grid, plus the analytic resonances inside it: a lightly damped peak falls
  // between grid points, and the peaks are where the differences are. An undamped
  // resonance is left out: its response is infinite.
  c.omega = omega;
  const auto analytic_poles = analysis::poles(ss.F);
  if (!omega.empty()) {
    const auto [lo, hi] = std::minmax_element(omega.begin(), omega.end());
    for (const auto& p : analytic_poles)
      if (p.imag() > 0.0 && p.imag() >= *lo && p.imag() <= *hi && damping_ratio(p) >= kUndampedZeta) c.omega.push_back(p.imag());
    std::sort(c.omega.begin(), c.omega.end());
  }
  const analysis::FrequencyResponse machine(lin.A, lin.B, lin.C);
  Eigen::MatrixXd H(3, ss.states());
  for (int k = 0; k < 3; ++k) H.row(k) = ss.h(static_cast<linear::Output>(k));
  const analysis::FrequencyResponse analytic(ss.F, ss.G, H);
  const std::vector<double>& w = c.omega;
  std::vector<std::complex<double>> ym(w.size() * 3), ya(w.size() * 3);
  machine.evaluate_many(w.data(), w.size(), ym.data());
  analytic.evaluate_many(w.data(), w.size(), ya.data());
  const std::vector<std::complex<double>> machine_poles(lin.eigenvalues.begin(), lin.eigenvalues.end());
  for (int k = 0; k < 3; ++k) {
    double peak = 0.0, worst = 0.0;
    for (std::size_t i = 0; i < w.size(); ++i) {
      c.machine[k].push_back(ym[i * 3 + k]);
      c.analytic[k].push_back(ya[i * 3 + k]);
      const double m = std::abs(ym[i * 3 + k]), a = std::abs(ya[i * 3 + k]);
      if (!std::isfinite(m) || !std::isfinite(a)) continue;
      peak = std::max({peak, a, m});
      worst = std::max(worst, std::abs(ym[i * 3 + k] - ya[i * 3 + k]));
    }
    c.worst_relative_difference[k] = peak > 0.0 ? worst / peak : worst;
    c.machine_peak[k] = find_peak(machine, machine_poles, w, ym, k);
    c.analytic_peak[k] = find_peak(analytic, analytic_poles, w, ya, k);
  }
  return c;
}

ExtraModeKinds extra_mode_kinds(const multibody::MachineParameters& p) {
  ExtraModeKinds k;
  k.reducer_frequency = std::sqrt(p.axis.K_G / p.axis.J_m);
  const hydraulics::LinearizedDrive ld = hydraulics::linearize(p.drive, p.calibration_rate);
  k.mean_pressure_rate = -2.0 * ld.valve_slope / (p.drive.line.volume / p.drive.line.bulk_modulus);
  const auto& o = p.options;
  if (o.countertorque_on_circuit()) {
    const hydraulics::CountertorqueCircuit ct(multibody::countertorque_circuit_parameters(p));
    const double C = hydraulics::line_compliance(ct.parameters().line, ct.rest_pressure());
    // the regulator's slope at rest: G / cosh^2 (its tanh argument), about G
    const double arg = ct.conductance() * (ct.setting() - ct.rest_pressure()) / ct.parameters().regulator_max_flow;
    k.countertorque_rate = -(ct.conductance() / (std::cosh(arg) * std::cosh(arg)) + 2.0 * ct.parameters().motor_leakage) / C;
  }
  return k;
}

const char* classify_extra_mode(const std::complex<double>& e, const ExtraModeKinds& k) {
  const double w = k.reducer_frequency, r = k.mean_pressure_rate;
  if (std::abs(e) < 1e-6) return "zero (bookkeeping state or rigid rotation)";
  if (std::abs(std::abs(e.imag()) - w) < 1e-4 * w && std::abs(e.real()) < 1e-2 * w) return "reducers against one another";
  if (std::abs(e.imag()) < 1e-9 && std::abs(e.real() - r) < 1e-3 * std::abs(r)) return "mean line pressure";
  if (k.countertorque_rate != 0.0 && std::abs(e.imag()) < 1e-2 * std::abs(k.countertorque_rate) &&
      std::abs(e.real() - k.countertorque_rate) < 1e-2 * std::abs(k.countertorque_rate))
    return "countertorque regulator";
  return "other";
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

}  // namespace antservo::studies

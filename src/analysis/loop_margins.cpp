#include "analysis/loop_margins.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "analysis/frequency_response.hpp"
#include "analysis/poles_zeros.hpp"
#include "linear/rate_loop_model.hpp"

namespace antservo::analysis {

const char* to_string(LoopBreak b) { return b == LoopBreak::Valve ? "valve" : "rate-command"; }

LoopBreak parse_loop_break(const std::string& s) {
  if (s == "valve") return LoopBreak::Valve;
  if (s == "rate-command") return LoopBreak::RateCommand;
  throw std::invalid_argument("unknown break point '" + s + "' (expected valve or rate-command)");
}

std::string PositionLoopGains::validate() const {
  if (!(std::isfinite(kp) && kp > 0.0 && kp < 1e4)) return "kp = " + std::to_string(kp) + ": expected a position gain in (0, 1e4) 1/s";
  if (!(std::isfinite(ki) && ki >= 0.0 && ki < 1e4)) return "ki = " + std::to_string(ki) + ": expected an integral gain in [0, 1e4) 1/s^2";
  if (sensor == linear::Output::Tachometer) return "sensor = tachometer: expected encoder or autocollimator (a position sensor)";
  return "";
}

std::complex<double> LoopTransfer::at_s(std::complex<double> s) const {
  const Eigen::Index n = A.rows();
  const Eigen::MatrixXcd M = s * Eigen::MatrixXcd::Identity(n, n) - A.cast<std::complex<double>>();
  const Eigen::VectorXcd x = M.partialPivLu().solve(B.cast<std::complex<double>>());
  return (C.cast<std::complex<double>>() * x)(0);
}

LoopTransfer loop_transfer(const linear::LumpedAxis& axis, LoopBreak at, const PositionLoopGains& position) {
  LoopTransfer L;
  L.at = at;
  const double Kr = axis.K_r, wm2 = axis.omega_m * axis.omega_m;
  const double Z1 = axis.rate_loop.feedback_zero, P1 = axis.rate_loop.feedback_pole;
  const double Z2 = axis.rate_loop.forward_zero, P2 = axis.rate_loop.forward_pole;
  if (at == LoopBreak::Valve) {
    // The plant (input u) and the two networks driven by the tachometer with r = 0;
    // the returned signal is the compensation's valve demand
    // w = (-K_r x3 + xM + xM1) / omega_m^2 (rate_loop_model.hpp), and L = -w / u.
    const linear::StateSpace open = linear::build_open_loop(axis);
    const Eigen::Index n = open.states(), M = n, M1 = n + 1;
    L.A = Eigen::MatrixXd::Zero(n + 2, n + 2);
    L.A.topLeftCorner(n, n) = open.F;
    L.A(M, 2) = -Kr * (Z1 - P1);
    L.A(M, M) = -P1;
    L.A(M1, 2) = -Kr * (Z2 - P2);
    L.A(M1, M) = Z2 - P2;
    L.A(M1, M1) = -P2;
    L.B = Eigen::VectorXd::Zero(n + 2);
    L.B.head(n) = open.G;
    L.C = Eigen::RowVectorXd::Zero(n + 2);
    L.C(2) = Kr / wm2;
    L.C(M) = -1.0 / wm2;
    L.C(M1) = -1.0 / wm2;
    L.state_names = open.state_names;
    L.state_names.push_back("x" + std::to_string(M + 1) + " feedback lead/lag state");
    L.state_names.push_back("x" + std::to_string(M1 + 1) + " forward lag/lead state");
    L.input_name = "u = Q/V injected at the valve input (motor rad/s)";
    L.output_name = "minus the rate-loop compensation's valve demand (motor rad/s)";
    return L;
  }
  if (const std::string problem = position.validate(); !problem.empty()) throw std::invalid_argument("position loop: " + problem);
  // The closed rate loop, the sensor angle theta' = h_sensor x and, for PI, the
  // integral of theta; the returned rate command is -B(0) (kp theta + ki int theta).
  const linear::StateSpace cl = linear::build_closed_loop(axis);
  const Eigen::Index n = cl.states();
  const bool pi = position.ki > 0.0;
  const Eigen::Index m = n + 1 + (pi ? 1 : 0);
  const double B0 = axis.rate_loop.input_scale_B0();
  L.A = Eigen::MatrixXd::Zero(m, m);
  L.A.topLeftCorner(n, n) = cl.F;
  L.A.block(n, 0, 1, n) = cl.h(position.sensor);
  if (pi) L.A(n + 1, n) = 1.0;
  L.B = Eigen::VectorXd::Zero(m);
  L.B.head(n) = cl.G;
  L.C = Eigen::RowVectorXd::Zero(m);
  L.C(n) = B0 * position.kp;
  if (pi) L.C(n + 1) = B0 * position.ki;
  L.state_names = cl.state_names;
  L.state_names.push_back("x" + std::to_string(n + 1) + " " + linear::to_string(position.sensor) + " angle (motor rad)");
  if (pi) L.state_names.push_back("x" + std::to_string(n + 2) + " integral of the sensor angle (motor rad s)");
  L.input_name = "r = rate command injected at the rate loop's input (tachometer units, motor rad/s)";
  L.output_name = "minus the position controller's rate command (tachometer units)";
  return L;
}

namespace {

double wrap180(double deg) {
  double d = std::fmod(deg, 360.0);
  if (d <= -180.0) d += 360.0;
  if (d > 180.0) d -= 360.0;
  return d;
}

/// Bisection of a sign change of f on [a, b] in log omega.
template <class F>
double bisect(F f, double a, double b) {
  double fa = f(a);
  for (int it = 0; it < 200 && (b - a) > 1e-12 * b; ++it) {
    const double c = std::sqrt(a * b);
    const double fc = f(c);
    if ((fc < 0.0) == (fa < 0.0)) {
      a = c;
      fa = fc;
    } else {
      b = c;
    }
  }
  return std::sqrt(a * b);
}

}  // namespace

std::vector<double> loop_grid(const LoopTransfer& L, double from, double to, int count) {
  const Eigen::EigenSolver<Eigen::MatrixXd> es(L.A, false);
  const Eigen::VectorXcd poles = es.eigenvalues();
  std::vector<double> w = log_space(from, to, count);
  for (Eigen::Index i = 0; i < poles.size(); ++i) {
    const double wi = poles[i].imag(), sigma = std::abs(poles[i].real());
    if (wi <= 0.0 || sigma > 0.2 * std::abs(poles[i])) continue;
    const double step = std::max(sigma / 4.0, 1e-9 * wi);
    for (int k = -40; k <= 40; ++k) {
      const double v = wi + k * step;
      if (v > from && v < to && k != 0) w.push_back(v);
    }
  }
  std::sort(w.begin(), w.end());
  w.erase(std::unique(w.begin(), w.end()), w.end());
  return w;
}

LoopMargins loop_margins(const LoopTransfer& L, double omega_min, double omega_max) {
  LoopMargins m;
  const Eigen::EigenSolver<Eigen::MatrixXd> open_es(L.A, false);
  const Eigen::VectorXcd poles = open_es.eigenvalues();
  double pmin = 0.0, pmax = 0.0;
  for (Eigen::Index i = 0; i < poles.size(); ++i) {
    const double a = std::abs(poles[i]);
    if (a < 1e-9) continue;
    pmin = pmin == 0.0 ? a : std::min(pmin, a);
    pmax = std::max(pmax, a);
  }
  if (pmax == 0.0) pmin = pmax = 1.0;
  m.omega_min = omega_min > 0.0 ? omega_min : 1e-3 * pmin;
  m.omega_max = omega_max > m.omega_min ? omega_max : 1e3 * pmax;
  const std::vector<double> w = loop_grid(L, m.omega_min, m.omega_max, 20000);
  Eigen::MatrixXd C(1, L.C.size());
  C.row(0) = L.C;
  const FrequencyResponse fr(L.A, L.B, C);
  std::vector<std::complex<double>> y(w.size());
  fr.evaluate_many(w.data(), w.size(), y.data());
  auto at = [&](double om) { return fr.at(om, 0); };
  auto logmag = [&](double om) { return std::log(std::abs(at(om))); };
  auto imag = [&](double om) { return at(om).imag(); };
  for (std::size_t i = 0; i + 1 < w.size(); ++i) {
    const double g0 = std::log(std::abs(y[i])), g1 = std::log(std::abs(y[i + 1]));
    if (std::isfinite(g0) && std::isfinite(g1) && (g0 < 0.0) != (g1 < 0.0)) m.gain_crossings.push_back(bisect(logmag, w[i], w[i + 1]));
    const double i0 = y[i].imag(), i1 = y[i + 1].imag();
    if ((i0 < 0.0) != (i1 < 0.0) && (y[i].real() < 0.0 || y[i + 1].real() < 0.0)) {
      const double wc = bisect(imag, w[i], w[i + 1]);
      const std::complex<double> v = at(wc);
      // a real crossing of the negative real axis, not Im L passing through infinity at a pole
      if (v.real() < 0.0 && std::abs(v.imag()) < 1e-6 * std::abs(v)) m.phase_crossings.push_back(wc);
    }
  }
  for (double wc : m.gain_crossings) {
    const double pm = wrap180(180.0 + std::arg(at(wc)) * 180.0 / M_PI);
    m.phase_margins_deg.push_back(pm);
    const double pm360 = pm < 0.0 ? pm + 360.0 : pm;
    m.delay_margins_s.push_back(pm360 * M_PI / 180.0 / wc);
  }
  for (double wc : m.phase_crossings) m.gain_margins_dB.push_back(-20.0 * std::log10(std::abs(at(wc))));
  for (std::size_t i = 0; i < m.phase_margins_deg.size(); ++i) {
    if (!m.phase_margin_deg || std::abs(m.phase_margins_deg[i]) < std::abs(*m.phase_margin_deg)) {
      m.phase_margin_deg = m.phase_margins_deg[i];
      m.phase_margin_frequency_rad_s = m.gain_crossings[i];
    }
    if (!m.delay_margin_s || m.delay_margins_s[i] < *m.delay_margin_s) m.delay_margin_s = m.delay_margins_s[i];
  }
  for (std::size_t i = 0; i < m.gain_margins_dB.size(); ++i)
    if (!m.gain_margin_dB || std::abs(m.gain_margins_dB[i]) < std::abs(*m.gain_margin_dB)) {
      m.gain_margin_dB = m.gain_margins_dB[i];
      m.gain_margin_frequency_rad_s = m.phase_crossings[i];
    }
  const Eigen::MatrixXd Acl = L.A - L.B * L.C;
  const Eigen::EigenSolver<Eigen::MatrixXd> es(Acl, false);
  m.closed_loop_max_real = -1e300;
  double scale = 0.0;
  for (Eigen::Index i = 0; i < es.eigenvalues().size(); ++i) {
    m.closed_loop_max_real = std::max(m.closed_loop_max_real, es.eigenvalues()[i].real());
    scale = std::max(scale, std::abs(es.eigenvalues()[i]));
  }
  // an undamped mode the loop does not reach keeps a real part of rounding size
  m.marginal = std::abs(m.closed_loop_max_real) <= 1e-10 * scale;
  m.stable = m.closed_loop_max_real <= 1e-10 * scale;
  return m;
}

std::vector<double> unwrapped_phase_deg(const LoopTransfer& L, const std::vector<double>& w, const std::vector<std::complex<double>>& y) {
  const Roots p = poles(L.A);
  Roots z;
  try {
    z = transmission_zeros(L.A, L.B, L.C).zeros;
  } catch (const std::domain_error&) {
  }
  // arg(j w - r), continuous in w: a left-half-plane root (or one on the axis) turns it
  // from -90 to +90 deg, a right-half-plane one from 270 down to 90
  auto term = [](double om, std::complex<double> r) {
    const double x = -r.real(), dy = om - r.imag();
    if (x >= -1e-12 * std::abs(r)) return std::atan2(dy, std::max(x, 0.0) + 1e-300);
    return M_PI - std::atan2(dy, -x);
  };
  std::vector<double> out(w.size());
  for (std::size_t i = 0; i < w.size(); ++i) {
    double a = 0.0;
    for (const auto& r : z) a += term(w[i], r);
    for (const auto& r : p) a -= term(w[i], r);
    const double branch = a * 180.0 / M_PI, exact = std::arg(y[i]) * 180.0 / M_PI;
    out[i] = exact + 360.0 * std::round((branch - exact) / 360.0);
  }
  return out;
}

std::vector<std::vector<std::complex<double>>> root_locus(const LoopTransfer& L, const std::vector<double>& gains) {
  std::vector<std::vector<std::complex<double>>> out;
  for (double g : gains) {
    const Eigen::EigenSolver<Eigen::MatrixXd> es(L.A - g * L.B * L.C, false);
    std::vector<std::complex<double>> p(es.eigenvalues().data(), es.eigenvalues().data() + es.eigenvalues().size());
    std::sort(p.begin(), p.end(), [](auto a, auto b) { return std::abs(a) < std::abs(b) || (std::abs(a) == std::abs(b) && a.imag() > b.imag()); });
    out.push_back(std::move(p));
  }
  return out;
}

namespace {
/// The largest real part of the closed loop at gain g, and the imaginary part of
/// that pole; a real part within 1e-10 of the largest |lambda| counts as zero.
std::pair<double, double> rightmost(const LoopTransfer& L, double g) {
  const Eigen::EigenSolver<Eigen::MatrixXd> es(L.A - g * L.B * L.C, false);
  double re = -1e300, im = 0.0, scale = 0.0;
  for (Eigen::Index i = 0; i < es.eigenvalues().size(); ++i) {
    const auto e = es.eigenvalues()[i];
    scale = std::max(scale, std::abs(e));
    if (e.real() > re) re = e.real(), im = std::abs(e.imag());
  }
  return {std::abs(re) <= 1e-10 * scale ? 0.0 : re, im};
}
}  // namespace

std::vector<StabilityBoundary> stability_boundaries(const LoopTransfer& L, double g_lo, double g_hi, int count) {
  std::vector<StabilityBoundary> out;
  const std::vector<double> g = log_space(g_lo, g_hi, std::max(count, 2));
  double prev = rightmost(L, g[0]).first;
  for (std::size_t i = 1; i < g.size(); ++i) {
    const double now = rightmost(L, g[i]).first;
    if ((prev > 0.0) != (now > 0.0)) {
      double a = g[i - 1], b = g[i];
      const bool up = now > 0.0;
      for (int it = 0; it < 200 && b - a > 1e-10 * b; ++it) {
        const double c = std::sqrt(a * b);
        ((rightmost(L, c).first > 0.0) == up ? b : a) = c;
      }
      out.push_back({std::sqrt(a * b), rightmost(L, b).second, up});
    }
    prev = now;
  }
  return out;
}

}  // namespace antservo::analysis

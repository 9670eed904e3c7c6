#include "analysis/time_response.hpp"

#include <unsupported/Eigen/MatrixFunctions>
#include <cmath>
#include <stdexcept>

namespace antservo::analysis {

HoldDiscretization discretize_hold(const Eigen::MatrixXd& A, const Eigen::VectorXd& B, double tau) {
  const Eigen::Index n = A.rows();
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + 2, n + 2);
  M.topLeftCorner(n, n) = A * tau;
  M.block(0, n, n, 1) = B * tau;
  M(n, n + 1) = 1.0;  // (1/tau) tau: u' = (u1 - u0) / tau
  const Eigen::MatrixXd E = M.exp();
  return {E.topLeftCorner(n, n), E.block(0, n, n, 1), E.block(0, n + 1, n, 1)};
}

Eigen::MatrixXd linear_simulation(const Eigen::MatrixXd& A, const Eigen::VectorXd& B, const Eigen::MatrixXd& C,
                                  const std::vector<double>& t, const std::vector<double>& u, Eigen::VectorXd x0) {
  if (t.size() != u.size()) throw std::invalid_argument("linear_simulation: as many inputs as times");
  const Eigen::Index n = A.rows();
  if (x0.size() == 0) x0 = Eigen::VectorXd::Zero(n);
  Eigen::MatrixXd Y(static_cast<Eigen::Index>(t.size()), C.rows());
  if (t.empty()) return Y;
  Eigen::VectorXd x = x0;
  Y.row(0) = (C * x).transpose();
  double tau_cached = -1.0;
  HoldDiscretization d;
  for (std::size_t k = 1; k < t.size(); ++k) {
    const double tau = t[k] - t[k - 1];
    if (!(tau > 0.0)) throw std::invalid_argument("linear_simulation: times must increase");
    if (std::abs(tau - tau_cached) > 1e-12 * tau) {
      d = discretize_hold(A, B, tau);
      tau_cached = tau;
    }
    x = d.Phi * x + d.Gamma0 * u[k - 1] + d.Gamma1 * (u[k] - u[k - 1]);
    Y.row(static_cast<Eigen::Index>(k)) = (C * x).transpose();
  }
  return Y;
}

StepInfo step_info(const std::vector<double>& t, const std::vector<double>& y, double final_value, double settling_threshold) {
  StepInfo s;
  s.final_value = final_value;
  if (t.empty() || t.size() != y.size()) return s;
  const double f = final_value, af = std::abs(f);
  // the first time y passes level*f (interpolated between samples), for rise
  auto first_reach = [&](double level) -> std::optional<double> {
    const double target = level * f;
    for (std::size_t k = 0; k < y.size(); ++k) {
      const bool past = f >= 0.0 ? y[k] >= target : y[k] <= target;
      if (!past) continue;
      if (k == 0) return t[0];
      const double a = y[k - 1], b = y[k];
      return t[k - 1] + (t[k] - t[k - 1]) * (b == a ? 1.0 : (target - a) / (b - a));
    }
    return std::nullopt;
  };
  const auto t10 = first_reach(0.1), t90 = first_reach(0.9);
  if (t10 && t90) s.rise_time_s = *t90 - *t10;
  // settling: after the last sample outside the band, interpolated onto the band's edge
  const double band = settling_threshold * af;
  std::size_t last_out = y.size();
  for (std::size_t k = y.size(); k-- > 0;)
    if (std::abs(y[k] - f) > band) {
      last_out = k;
      break;
    }
  if (last_out == y.size()) s.settling_time_s = t[0];
  else if (last_out + 1 < y.size()) {
    const double e0 = std::abs(y[last_out] - f), e1 = std::abs(y[last_out + 1] - f);
    s.settling_time_s = t[last_out] + (t[last_out + 1] - t[last_out]) * (e0 == e1 ? 1.0 : (e0 - band) / (e0 - e1));
  }
  double ymax = -INFINITY, ymin = INFINITY;
  for (std::size_t k = 0; k < y.size(); ++k) {
    if (std::abs(y[k]) > s.peak) {
      s.peak = std::abs(y[k]);
      s.peak_time_s = t[k];
    }
    ymax = std::max(ymax, y[k]);
    ymin = std::min(ymin, y[k]);
  }
  if (af > 0.0) {
    const double sgn = f > 0.0 ? 1.0 : -1.0;
    s.overshoot_percent = std::max(0.0, 100.0 * (sgn > 0 ? ymax - f : f - ymin) / af);
    s.undershoot_percent = std::max(0.0, 100.0 * (sgn > 0 ? -ymin : ymax) / af);
  }
  return s;
}

}  // namespace antservo::analysis

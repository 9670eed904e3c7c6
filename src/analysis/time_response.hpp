#pragma once
// Time responses of a linear model x' = A x + B u, y = C x by exact discretization
// (the matrix exponential, no ODE solver): the input is piecewise linear between
// its samples (first-order hold; a step is a piecewise-constant input), so the
// response at the samples is exact to rounding. With MATLAB-style step metrics
// (stepinfo: rise, settling, overshoot, peak).
#include <Eigen/Dense>
#include <optional>
#include <vector>

namespace antservo::analysis {

/// One step of length tau for x' = A x + B u with u(t) = u0 + (u1 - u0) t / tau:
/// x(tau) = Phi x(0) + Gamma0 u0 + Gamma1 (u1 - u0), from the exponential of
/// [[A, B, 0], [0, 0, 1/tau], [0, 0, 0]] tau.
struct HoldDiscretization {
  Eigen::MatrixXd Phi;
  Eigen::VectorXd Gamma0, Gamma1;
};
HoldDiscretization discretize_hold(const Eigen::MatrixXd& A, const Eigen::VectorXd& B, double tau);

/// y at each t[k] (rows) for each row of C (columns), from x(t[0]) = x0 (zero when
/// empty), input u[k] at t[k], linear in between. t strictly increasing. A uniform
/// grid costs one exponential; a step length is reused when it repeats to 1e-12.
Eigen::MatrixXd linear_simulation(const Eigen::MatrixXd& A, const Eigen::VectorXd& B, const Eigen::MatrixXd& C,
                                  const std::vector<double>& t, const std::vector<double>& u, Eigen::VectorXd x0 = {});

/// stepinfo's figures for a step response y(t) settling at `final_value` (the DC gain
/// times the step): rise time from 10 % to 90 % of the final value, settling time
/// (the last time |y - final| exceeds `settling_threshold` |final|, interpolated),
/// overshoot and undershoot (percent of |final|), peak |y| and its time. A figure the
/// run does not reach is empty (e.g. no settling within the record).
struct StepInfo {
  double final_value = 0.0;
  std::optional<double> rise_time_s, settling_time_s;
  double overshoot_percent = 0.0, undershoot_percent = 0.0;
  double peak = 0.0, peak_time_s = 0.0;
};
StepInfo step_info(const std::vector<double>& t, const std::vector<double>& y, double final_value, double settling_threshold = 0.02);

}  // namespace antservo::analysis

// Time responses by exact discretization (analysis/time_response.hpp) against
// closed forms: a first-order lag's step and ramp, a second-order system's overshoot.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/time_response.hpp"

using namespace antservo;

TEST(TimeResponse, AFirstOrderLagsStepAndRampAreExact) {
  // x' = -a x + a u, y = x: step 1 - exp(-a t); ramp u = t: t - (1 - exp(-a t))/a
  // (the input linear between samples is the ramp itself). Measured 1.04e-14 after 400 steps.
  const double a = 2.0;
  Eigen::MatrixXd A(1, 1), C(1, 1);
  A << -a;
  C << 1.0;
  Eigen::VectorXd B(1);
  B << a;
  std::vector<double> t, one, ramp;
  for (int k = 0; k <= 400; ++k) {
    t.push_back(0.01 * k);
    one.push_back(1.0);
    ramp.push_back(0.01 * k);
  }
  const Eigen::MatrixXd ys = analysis::linear_simulation(A, B, C, t, one), yr = analysis::linear_simulation(A, B, C, t, ramp);
  for (std::size_t k = 0; k < t.size(); ++k) {
    EXPECT_NEAR(ys(k, 0), 1.0 - std::exp(-a * t[k]), 1e-13);
    EXPECT_NEAR(yr(k, 0), t[k] - (1.0 - std::exp(-a * t[k])) / a, 1e-13);
  }
  // stepinfo: rise ln(9)/a, settling to 2 % ln(50)/a, no overshoot (interpolated between
  // samples 0.01 s apart: measured within 2e-5 s)
  std::vector<double> y(t.size());
  for (std::size_t k = 0; k < t.size(); ++k) y[k] = ys(k, 0);
  const auto s = analysis::step_info(t, y, 1.0);
  ASSERT_TRUE(s.rise_time_s && s.settling_time_s);
  EXPECT_NEAR(*s.rise_time_s, std::log(9.0) / a, 2e-4);
  EXPECT_NEAR(*s.settling_time_s, std::log(50.0) / a, 2e-4);
  EXPECT_EQ(s.overshoot_percent, 0.0);
}

TEST(TimeResponse, ASecondOrderSystemOvershootsByTheClosedForm) {
  // w^2 / (s^2 + 2 zeta w s + w^2): overshoot 100 exp(-pi zeta / sqrt(1 - zeta^2)) % at
  // t = pi / (w sqrt(1 - zeta^2)). On a 1 ms grid: measured 2e-6 % and 0.5 ms.
  const double w = 3.0, z = 0.3;
  Eigen::MatrixXd A(2, 2), C(1, 2);
  A << 0.0, 1.0, -w * w, -2.0 * z * w;
  C << 1.0, 0.0;
  Eigen::VectorXd B(2);
  B << 0.0, w * w;
  std::vector<double> t, u;
  for (int k = 0; k <= 10000; ++k) {
    t.push_back(0.001 * k);
    u.push_back(1.0);
  }
  const Eigen::MatrixXd Y = analysis::linear_simulation(A, B, C, t, u);
  std::vector<double> y(t.size());
  for (std::size_t k = 0; k < t.size(); ++k) y[k] = Y(k, 0);
  const auto s = analysis::step_info(t, y, 1.0);
  EXPECT_NEAR(s.overshoot_percent, 100.0 * std::exp(-M_PI * z / std::sqrt(1.0 - z * z)), 1e-4);
  EXPECT_NEAR(s.peak_time_s, M_PI / (w * std::sqrt(1.0 - z * z)), 1e-3);
  EXPECT_THROW(analysis::linear_simulation(A, B, C, {0.0, 0.0}, {1.0, 1.0}), std::invalid_argument);
}

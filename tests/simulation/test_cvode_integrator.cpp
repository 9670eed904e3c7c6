// The CVODE wrapper on problems with closed-form solutions, with either dense LU
// behind its Newton iteration: a lightly damped oscillator (accuracy against the
// exact solution, located zero crossings against their exact times) and a stiff
// linear pair (the Newton matrix must be right for BDF to take long steps).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "simulation/cvode_integrator.hpp"

using namespace antservo::simulation;

namespace {

/// x'' + 2 zeta w x' + w^2 x = 0, x(0) = 1, x'(0) = 0; root: x = 0.
class Oscillator : public OdeSystem {
 public:
  static constexpr double w = 50.0, zeta = 0.01;
  int size() const override { return 2; }
  int derivative(double, const double* y, double* yd) override {
    yd[0] = y[1];
    yd[1] = -2.0 * zeta * w * y[1] - w * w * y[0];
    return 0;
  }
  int root_count() const override { return 1; }
  int roots(double, const double* y, double* g) override {
    g[0] = y[0];
    return 0;
  }
  static double exact(double t) {
    const double wd = w * std::sqrt(1.0 - zeta * zeta), s = zeta * w;
    return std::exp(-s * t) * (std::cos(wd * t) + s / wd * std::sin(wd * t));
  }
};

/// y1' = -1000 y1 + y2, y2' = -y2: y2 = e^-t, y1 = (e^-t - e^-1000t)/999 + y1(0) e^-1000t.
class StiffPair : public OdeSystem {
 public:
  int size() const override { return 2; }
  int derivative(double, const double* y, double* yd) override {
    yd[0] = -1000.0 * y[0] + y[1];
    yd[1] = -y[1];
    return 0;
  }
};

CvodeOptions options(DenseSolver solver, double rtol) {
  CvodeOptions o;
  o.relative_tolerance = rtol;
  o.absolute_tolerance = {1e-12, 1e-12};
  o.dense_solver = solver;
  return o;
}

}  // namespace

TEST(CvodeIntegrator, OscillatorMatchesTheClosedFormAndLocatesEveryZeroCrossing) {
  for (DenseSolver solver : {DenseSolver::Eigen, DenseSolver::Sundials}) {
    Oscillator osc;
    const double y0[2] = {1.0, 0.0};
    CvodeIntegrator cv(osc, 0.0, y0, options(solver, 1e-9));
    double t = 0.0, y[2] = {1.0, 0.0}, worst = 0.0;
    std::vector<double> crossings;
    for (int k = 1; k <= 200; ++k) {
      const double target = 0.01 * k;
      while (true) {
        const auto st = cv.advance(target, t, y);
        ASSERT_NE(st, CvodeIntegrator::Status::Failed) << cv.last_error();
        if (st == CvodeIntegrator::Status::Reached) break;
        crossings.push_back(t);
      }
      worst = std::max(worst, std::abs(y[0] - Oscillator::exact(t)));
    }
    EXPECT_LT(worst, 1e-6) << to_string(solver);
    // The exact solution is proportional to cos(wd t - phi), tan(phi) = zeta w / wd:
    // its zeros are t_j = ((j + 1/2) pi + phi) / wd.
    const double wd = Oscillator::w * std::sqrt(1.0 - Oscillator::zeta * Oscillator::zeta);
    const double phi = std::atan2(Oscillator::zeta * Oscillator::w, wd);
    const int expected = static_cast<int>(std::floor((wd * 2.0 - phi) / M_PI - 0.5)) + 1;
    ASSERT_EQ(static_cast<int>(crossings.size()), expected) << to_string(solver);
    for (std::size_t j = 0; j < crossings.size(); ++j) {
      const double tj = ((static_cast<double>(j) + 0.5) * M_PI + phi) / wd;
      EXPECT_NEAR(crossings[j], tj, 1e-9) << to_string(solver) << ", crossing " << j;
    }
  }
}

TEST(CvodeIntegrator, StiffPairTakesLongStepsWithEitherDenseSolver) {
  long steps[2] = {0, 0};
  int i = 0;
  for (DenseSolver solver : {DenseSolver::Eigen, DenseSolver::Sundials}) {
    StiffPair sp;
    const double y0[2] = {0.0, 1.0};
    CvodeIntegrator cv(sp, 0.0, y0, options(solver, 1e-8));
    double t = 0.0, y[2] = {0.0, 1.0};
    ASSERT_EQ(cv.advance(10.0, t, y), CvodeIntegrator::Status::Reached) << cv.last_error();
    // CVODE controls the local error; over ten time constants the global error is
    // some hundred times rtol, hence 1e-5 relative at rtol 1e-8.
    const double y2 = std::exp(-10.0), y1 = (std::exp(-10.0) - std::exp(-10000.0)) / 999.0;
    EXPECT_NEAR(y[1], y2, 1e-5 * y2) << to_string(solver);
    EXPECT_NEAR(y[0], y1, 1e-4 * y1) << to_string(solver);
    steps[i++] = cv.statistics().steps;
  }
  // An explicit method needs h < 2/1000 here: over 10 s that is at least 5000 steps.
  EXPECT_LT(steps[0], 1000);
  EXPECT_LT(steps[1], 1000);
  EXPECT_NEAR(static_cast<double>(steps[0]), static_cast<double>(steps[1]), 0.1 * steps[1]);
}

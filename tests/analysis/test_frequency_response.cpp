// Hessenberg frequency response against a direct dense complex solve. The direct
// solve runs in extended precision (long double), so that the comparison at
// 1e-12 measures this method's error and not the reference's: a direct solve in
// double itself strays by up to 4e-12 near the antiresonances of these models.
#include <gtest/gtest.h>

#include <random>

#include "analysis/frequency_response.hpp"
#include "linear/rate_loop_model.hpp"
#include "model/model_loader.hpp"

using namespace antservo;

namespace {
using cld = std::complex<long double>;
Eigen::VectorXcd direct_solve(const Eigen::MatrixXd& F, const Eigen::VectorXd& g, const Eigen::MatrixXd& C, double w) {
  const Eigen::Index n = F.rows();
  Eigen::Matrix<cld, Eigen::Dynamic, Eigen::Dynamic> A = -F.cast<long double>().cast<cld>();
  for (Eigen::Index i = 0; i < n; ++i) A(i, i) += cld(0.0L, w);
  const Eigen::Matrix<cld, Eigen::Dynamic, 1> x = A.fullPivLu().solve(g.cast<long double>().cast<cld>());
  const Eigen::Matrix<cld, Eigen::Dynamic, 1> y = C.cast<long double>().cast<cld>() * x;
  Eigen::VectorXcd out(y.size());
  for (Eigen::Index k = 0; k < y.size(); ++k) out(k) = std::complex<double>(double(y(k).real()), double(y(k).imag()));
  return out;
}
}  // namespace

TEST(FrequencyResponse, MatchesDenseSolveAtRandomFrequencies) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> logw(-2.0, 3.0);
  for (const auto& name : model::builtin_model_names())
    for (double zeta : {0.0, 0.003})
      for (auto loop : {linear::Loop::Open, linear::Loop::Closed}) {
        linear::LumpedAxisOptions opt;
        opt.damping = zeta;
        const auto ss = linear::build(linear::lump(model::load_model(name), opt), loop);
        Eigen::MatrixXd C(3, ss.states());
        for (int k = 0; k < 3; ++k) C.row(k) = ss.H[k];
        const analysis::FrequencyResponse fr(ss.F, ss.G, C);
        std::vector<double> omega(300);
        for (double& w : omega) w = std::pow(10.0, logw(rng));
        std::vector<std::complex<double>> all(omega.size() * 3);
        fr.evaluate_many(omega.data(), omega.size(), all.data());
        for (std::size_t i = 0; i < omega.size(); ++i) {
          const double w = omega[i];
          std::complex<double> y[3];
          fr.evaluate(w, y);  // the single-point path agrees with the sweep
          for (int k = 0; k < 3; ++k) ASSERT_EQ(y[k], all[i * 3 + k]);
          const Eigen::VectorXcd ref = direct_solve(ss.F, ss.G, C, w);
          for (int k = 0; k < 3; ++k)
            ASSERT_LT(std::abs(y[k] - ref(k)), 1e-12 * std::abs(ref(k))) << name << " w=" << w << " output " << k;
        }
      }
}

TEST(FrequencyResponse, SmallAndGeneralComplexPoints) {
  Eigen::MatrixXd F(2, 2);
  F << -1.0, 2.0, -3.0, -0.5;
  const Eigen::Vector2d g(1.0, 0.5);
  Eigen::MatrixXd C(1, 2);
  C << 0.3, -2.0;
  const analysis::FrequencyResponse fr(F, g, C);
  for (auto s : {std::complex<double>(0.2, 1.0), std::complex<double>(-3.0, 0.1)}) {
    std::complex<double> y;
    fr.evaluate(s, &y);
    // closed form for 2x2: C adj(sI - F) g / det(sI - F)
    const std::complex<double> a = s + 1.0, b = -2.0, c = 3.0, d = s + 0.5;
    const auto det = a * d - b * c;
    const std::complex<double> x0 = (d * 1.0 - b * 0.5) / det, x1 = (-c * 1.0 + a * 0.5) / det;
    const auto expected = 0.3 * x0 - 2.0 * x1;
    EXPECT_LT(std::abs(y - expected), 1e-14 * std::abs(expected));
  }
}

TEST(FrequencyResponse, UnreachableStatesAndLargeFrequencies) {
  // x3 is not reachable from u (block triangular F): the response is that of x1, x2.
  Eigen::MatrixXd F(3, 3);
  F << -1.0, 2.0, 0.5, -2.0, -0.3, 1.0, 0.0, 0.0, -4.0;
  const Eigen::Vector3d g(1.0, 0.0, 0.0);
  Eigen::MatrixXd C(1, 3);
  C << 0.0, 1.0, 7.0;
  const analysis::FrequencyResponse fr(F, g, C);
  for (double w : {0.1, 1.0, 2.0, 30.0, 1e9}) {
    const auto s = std::complex<double>(0.0, w);
    // closed form: y = x2, (s + 1) x1 - 2 x2 = 1, 2 x1 + (s + 0.3) x2 = 0
    const auto expected = -2.0 / ((s + 1.0) * (s + 0.3) + 4.0);
    EXPECT_LT(std::abs(fr.at(w, 0) - expected), 1e-14 * std::abs(expected)) << w;
  }
  // A long chain at a very high frequency: the recurrence is rescaled, not overflowed.
  const int n = 60;
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) H(i, i) = -1.0;
  for (int i = 1; i < n; ++i) H(i, i - 1) = 1e-3;
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
  b(0) = 1.0;
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(1, n);
  c(0, 0) = 1.0;
  const analysis::FrequencyResponse chain(H, b, c);
  const double w = 1e6;
  const auto y = chain.at(w, 0);
  // H is lower bidiagonal here, so y = 1/(s + 1) exactly.
  const auto expected = 1.0 / (std::complex<double>(0.0, w) + 1.0);
  EXPECT_TRUE(std::isfinite(y.real()) && std::isfinite(y.imag()));
  EXPECT_LT(std::abs(y - expected), 1e-12 * std::abs(expected));
}

TEST(FrequencyResponse, LogSpace) {
  const auto w = analysis::log_space(0.1, 1000.0, 5);
  ASSERT_EQ(w.size(), 5u);
  EXPECT_DOUBLE_EQ(w[0], 0.1);
  EXPECT_NEAR(w[1], 1.0, 1e-14);
  EXPECT_NEAR(w[2], 10.0, 1e-13);
  EXPECT_DOUBLE_EQ(w[4], 1000.0);
  EXPECT_THROW(analysis::log_space(0.0, 1.0, 3), std::invalid_argument);
}

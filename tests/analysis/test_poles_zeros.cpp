// Poles and zeros against closed forms, against independent methods, and the
// origin cancellation of the rate formulation.
#include <gtest/gtest.h>

#include <Eigen/SVD>

#include <cmath>
#include <random>

#include "analysis/frequency_response.hpp"
#include "analysis/linear_analysis.hpp"
#include "analysis/poles_zeros.hpp"
#include "analysis/root_matching.hpp"
#include "linear/rate_loop_model.hpp"
#include "model/model_loader.hpp"

using namespace antservo;
using namespace antservo::analysis;
using linear::Output;

namespace {

// Two inertias J1 (driven by torque) and J2 on a spring k with damper c.
// States [w1, w2, theta1 - theta2].
struct TwoInertia {
  double J1, J2, k, c;
  Eigen::MatrixXd F() const {
    Eigen::MatrixXd A(3, 3);
    A << -c / J1, c / J1, -k / J1,
          c / J2, -c / J2, k / J2,
          1.0, -1.0, 0.0;
    return A;
  }
  Eigen::VectorXd g() const { return Eigen::Vector3d(1.0 / J1, 0.0, 0.0); }
};

Roots quadratic(double a, double b, double c) {
  const std::complex<double> d = std::sqrt(std::complex<double>(b * b - 4 * a * c));
  return {(-b + d) / (2 * a), (-b - d) / (2 * a)};
}

void expect_same_roots(const Roots& expected, const Roots& computed, double rel, const std::string& what) {
  ASSERT_EQ(expected.size(), computed.size()) << what;
  // relative to max(|root|, 1 rad/s), so that a root at the origin is compared absolutely
  const RootMatch m = match_roots(expected, computed, 1.0);
  EXPECT_EQ(m.unmatched_reference, 0) << what;
  EXPECT_LE(m.worst_relative_error(), rel) << what;
}

Roots drop_origin(Roots r) {
  auto it = std::min_element(r.begin(), r.end(), [](auto a, auto b) { return std::abs(a) < std::abs(b); });
  if (it != r.end() && std::abs(*it) < 1e-8) r.erase(it);
  return r;
}

}  // namespace

TEST(PolesZeros, TwoInertiaResonanceAndAntiresonanceClosedForm) {
  for (double c : {0.0, 0.4}) {
    const TwoInertia sys{2.0, 3.0, 600.0, c};
    // Poles: s = 0 and J1 J2 s^2 + c (J1 + J2) s + k (J1 + J2) = 0 (resonance sqrt(k (1/J1 + 1/J2))).
    Roots p = quadratic(sys.J1 * sys.J2, c * (sys.J1 + sys.J2), sys.k * (sys.J1 + sys.J2));
    p.push_back(0.0);
    expect_same_roots(drop_origin(p), drop_origin(poles(sys.F())), 1e-12, "poles");
    const Roots all = poles(sys.F());
    EXPECT_LT(std::abs(*std::min_element(all.begin(), all.end(), [](auto a, auto b) { return std::abs(a) < std::abs(b); })),
              1e-12);
    // Motor rate w1: zeros of J2 s^2 + c s + k (antiresonance sqrt(k/J2)); relative degree 1; gain 1/J1.
    const Eigen::RowVector3d h1(1.0, 0.0, 0.0);
    const ZeroResult z1 = transmission_zeros(sys.F(), sys.g(), h1);
    EXPECT_EQ(z1.relative_degree, 1);
    EXPECT_NEAR(z1.gain, 1.0 / sys.J1, 1e-15);
    expect_same_roots(quadratic(sys.J2, c, sys.k), z1.zeros, 1e-12, "w1 zeros");
    // Load rate w2: (c s + k) / ...: one zero at -k/c when damped (relative degree 2), none otherwise (3).
    const Eigen::RowVector3d h2(0.0, 1.0, 0.0);
    const ZeroResult z2 = transmission_zeros(sys.F(), sys.g(), h2);
    if (c > 0) {
      EXPECT_EQ(z2.relative_degree, 2);
      expect_same_roots({-sys.k / c}, z2.zeros, 1e-12, "w2 zero");
    } else {
      EXPECT_EQ(z2.relative_degree, 3);
      EXPECT_TRUE(z2.zeros.empty());
    }
  }
}

TEST(PolesZeros, IdenticallyZeroTransferFunctionIsAnError) {
  Eigen::MatrixXd F = Eigen::MatrixXd::Zero(2, 2);
  F(0, 0) = -1.0;
  F(1, 1) = -2.0;
  EXPECT_THROW(transmission_zeros(F, Eigen::Vector2d(1, 0), Eigen::RowVector2d(0, 1)), std::domain_error);
}

TEST(PolesZeros, FactoredFormEqualsDirectEvaluationOnRandomSystems) {
  std::mt19937 rng(7);
  std::normal_distribution<double> N(0.0, 1.0);
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 3 + trial % 9;
    const int r = 1 + trial % 4;  // impose relative degree r with a chain structure in h
    Eigen::MatrixXd F(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) F(i, j) = N(rng);
    Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
    g(n - 1) = 1.0 + std::abs(N(rng));
    Eigen::RowVectorXd h(n);
    for (int j = 0; j < n; ++j) h(j) = N(rng);
    // Make h F^k g = 0 for k < r-1 by projecting h on the orthogonal complement of {g, Fg, ...}.
    Eigen::MatrixXd K(n, r - 1);
    Eigen::VectorXd v = g;
    for (int k = 0; k < r - 1; ++k) {
      K.col(k) = v;
      v = F * v;
    }
    if (r > 1 && r - 1 < n) {
      Eigen::HouseholderQR<Eigen::MatrixXd> qr(K);
      const Eigen::MatrixXd Q = qr.householderQ() * Eigen::MatrixXd::Identity(n, r - 1);
      h = h - (h * Q) * Q.transpose();
    }
    const int expected_r = relative_degree(F, g, h);
    if (r - 1 < n) {
      EXPECT_EQ(expected_r, r) << "trial " << trial;
    }
    const FactoredTransferFunction tf = factor(F, g, h, poles(F));
    EXPECT_EQ(tf.relative_degree, expected_r);
    EXPECT_EQ(static_cast<int>(tf.zeros.size()) + (tf.origin_cancelled ? 1 : 0), n - expected_r);
    expect_same_roots(high_gain_zeros(F, g, h), transmission_zeros(F, g, h).zeros, 1e-7, "random pencil vs high-gain");
    for (int k = 0; k < 3; ++k) {
      const std::complex<double> s(N(rng), 3.0 * N(rng));
      const std::complex<double> direct = dense_frequency_response(F, g, h, s)(0);
      EXPECT_LT(std::abs(tf.evaluate(s) - direct), 1e-8 * std::abs(direct)) << "trial " << trial;
    }
  }
}

TEST(PolesZeros, ReportModelsWithDampingPencilAgreesWithHighGain) {
  // The report ran undamped because its zero computation failed with damping.
  for (const auto& name : model::builtin_model_names())
    for (double zeta : {0.003, 0.05}) {
      linear::LumpedAxisOptions opt;
      opt.damping = zeta;
      const auto ax = linear::lump(model::load_model(name), opt);
      for (auto loop : {linear::Loop::Open, linear::Loop::Closed}) {
        const auto ss = linear::build(ax, loop);
        for (Output o : linear::kAllOutputs) {
          const ZeroResult zr = transmission_zeros(ss.F, ss.G, ss.h(o));
          EXPECT_EQ(static_cast<int>(zr.zeros.size()), ss.states() - zr.relative_degree);
          expect_same_roots(high_gain_zeros(ss.F, ss.G, ss.h(o)), zr.zeros, 1e-7,
                            name + " " + linear::to_string(o) + " damped");
          // No zero in the right half plane beyond roundoff (the gear and alidade springs
          // are undamped in this model, so some zeros stay on the imaginary axis; roundoff
          // is measured against |F|).
          for (const auto& z : zr.zeros) {
            EXPECT_LE(z.real(), 1e-12 * ss.F.norm()) << name;
          }
        }
      }
    }
}

TEST(PolesZeros, RelativeDegreesOfTheThreeOutputs) {
  const auto ss = linear::build_open_loop(linear::lump(model::load_model("dsn70m-elevation")));
  // u enters x4; the tachometer x3 is one integration further; bullgear rate is four.
  EXPECT_EQ(transmission_zeros(ss.F, ss.G, ss.h(Output::Tachometer)).relative_degree, 2);
  EXPECT_EQ(transmission_zeros(ss.F, ss.G, ss.h(Output::Encoder)).relative_degree, 4);
  EXPECT_EQ(transmission_zeros(ss.F, ss.G, ss.h(Output::Autocollimator)).relative_degree, 4);
  // gain = omega_m^2 for the tachometer (x3' = x4, x4' = omega_m^2 u)
  EXPECT_NEAR(transmission_zeros(ss.F, ss.G, ss.h(Output::Tachometer)).gain, 9.594 * 9.594, 1e-10);
}

TEST(PolesZeros, MasonPartitionZerosAgreeWithPencil) {
  // The report's method: tachometer zeros = eig(F without rows/cols 3, 4);
  // bullgear-rate zeros = eig(F without rows/cols 1..4). Both exact for the open loop
  // of azimuth; in elevation the bullgear partition is not exact (the gear reaction
  // on J_A1 couples the deleted motor rate x3 into the kept alidade rows), so only the
  // tachometer partition is checked there.
  for (const auto& name : model::builtin_model_names()) {
    const auto ss = linear::build_open_loop(linear::lump(model::load_model(name)));
    expect_same_roots(drop_origin(partition_zeros(ss.F, {2, 3})),
                      drop_origin(transmission_zeros(ss.F, ss.G, ss.h(Output::Tachometer)).zeros), 1e-9,
                      name + " tachometer partition");
    if (name.find("elevation") != std::string::npos) continue;
    Eigen::RowVectorXd bull = Eigen::RowVectorXd::Zero(ss.states());
    bull(0) = 1.0;
    expect_same_roots(drop_origin(partition_zeros(ss.F, {0, 1, 2, 3})),
                      drop_origin(transmission_zeros(ss.F, ss.G, bull).zeros), 1e-8, name + " bullgear partition");
  }
}

TEST(PolesZeros, OriginPoleCancelsOriginZeroInEveryOutput) {
  for (const auto& name : model::builtin_model_names()) {
    linear::LumpedAxisOptions opt;
    opt.damping = 0.003;
    const LinearAnalysis a = analyze_linear(model::load_model(name), opt, {linear::Loop::Open, linear::Loop::Closed});
    for (const auto& loop : a.loops) {
      // F is singular: the rigid rotation of the whole axis at constant rate.
      const Eigen::JacobiSVD<Eigen::MatrixXd> svd(loop.system.F);
      EXPECT_LT(svd.singularValues().minCoeff(), 1e-12 * svd.singularValues().maxCoeff());
      for (Output o : linear::kAllOutputs) {
        const auto& tf = loop.tf(o);
        ASSERT_TRUE(tf.origin_cancelled) << name << " " << linear::to_string(o);
        EXPECT_LT(std::abs(tf.cancelled_pole), 1e-9);
        EXPECT_LT(std::abs(tf.cancelled_zero), 1e-8);
        EXPECT_EQ(tf.poles.size() + 1, static_cast<std::size_t>(loop.system.states()));
        // The minimal form (pair removed) still equals the full response: the cancellation is exact.
        FactoredTransferFunction minimal = tf;
        minimal.origin_cancelled = false;
        for (double w : {0.3, 5.0, 50.0}) {
          const auto s = std::complex<double>(0.0, w);
          const auto direct = dense_frequency_response(loop.system.F, loop.system.G, loop.system.h(o), s)(0);
          EXPECT_LT(std::abs(minimal.evaluate(s) - direct), 1e-7 * std::abs(direct)) << name << " w=" << w;
        }
      }
    }
  }
}

TEST(PolesZeros, ClosedLoopAddsForwardZeroAndFeedbackPoleAsZeros) {
  const auto ax = linear::lump(model::load_model("dsn70m-elevation"));
  const auto open = linear::build_open_loop(ax), closed = linear::build_closed_loop(ax);
  for (Output o : linear::kAllOutputs) {
    Roots expected = transmission_zeros(open.F, open.G, open.h(o)).zeros;
    expected.push_back(-ax.rate_loop.forward_zero);
    expected.push_back(-ax.rate_loop.feedback_pole);
    expect_same_roots(drop_origin(expected), drop_origin(transmission_zeros(closed.F, closed.G, closed.h(o)).zeros), 1e-9,
                      linear::to_string(o));
  }
}

// State matrices against hand-derived entries, the mode-reduction rule, and the
// closed-loop augmentation against the feedback formula built from the open loop.
#include <gtest/gtest.h>

#include "input/yaml_util.hpp"

#include <cmath>
#include <complex>

#include "analysis/frequency_response.hpp"
#include "linear/lumped_axis.hpp"
#include "linear/rate_loop_model.hpp"
#include "model/model_loader.hpp"

using namespace antservo;
using namespace antservo::linear;

namespace {

// A one-mode azimuth axis with round numbers, SI.
model::AxisModel small_azimuth() {
  model::AxisModel m;
  m.name = "small";
  m.axis = model::Axis::Azimuth;
  m.J_B = 2.0;
  m.modes = {{0.5, 3.0, 0.25}};  // J_1 = 1, omega_1 = 3 -> K_1 = 9
  m.J_m = 4.0;
  m.omega_G = 5.0;                // K_G = 25 * 2 = 50
  m.omega_m = 7.0;
  m.D_over_C = 1.5;
  m.gear_ratio = 100.0;
  m.rate_loop = {10.0, 2.0, 0.5, 6.0, 60.0};
  return m;
}

}  // namespace

TEST(RateLoopModel, AzimuthOneModeEntriesByHand) {
  const LumpedAxis ax = lump(small_azimuth());
  const StateSpace s = build_open_loop(ax);
  ASSERT_EQ(s.states(), 2 * 1 + 5);
  const Eigen::MatrixXd& F = s.F;
  // x2' = -((K_G + K_1)/J_B) x1 + (K_1/J_B) x5 + (K_G/J_B) x3
  EXPECT_DOUBLE_EQ(F(1, 0), -(50.0 + 9.0) / 2.0);
  EXPECT_DOUBLE_EQ(F(1, 4), 9.0 / 2.0);
  EXPECT_DOUBLE_EQ(F(1, 2), 50.0 / 2.0);
  // x3' = x4 - (K_G/J_m) x7
  EXPECT_DOUBLE_EQ(F(2, 3), 1.0);
  EXPECT_DOUBLE_EQ(F(2, 6), -50.0 / 4.0);
  // x4' = -omega_m^2 x3 - D/C x4 + omega_m^2 u
  EXPECT_DOUBLE_EQ(F(3, 2), -49.0);
  EXPECT_DOUBLE_EQ(F(3, 3), -1.5);
  EXPECT_DOUBLE_EQ(s.G(3), 49.0);
  // x6' = omega_1^2 (x1 - x5)
  EXPECT_DOUBLE_EQ(F(5, 0), 9.0);
  EXPECT_DOUBLE_EQ(F(5, 4), -9.0);
  // x7' = -x1 + x3
  EXPECT_DOUBLE_EQ(F(6, 0), -1.0);
  EXPECT_DOUBLE_EQ(F(6, 2), 1.0);
  // Every other entry is zero: count nonzeros = 1 (x1'=x2) + 3 + 2 + 2 + 1 (x5'=x6) + 2 + 2
  EXPECT_EQ((F.array() != 0.0).count(), 13);
  // Outputs: tachometer x3, encoder x1, autocollimator a0 x1 + a1 x5.
  EXPECT_DOUBLE_EQ(s.h(Output::Tachometer)(2), 1.0);
  EXPECT_DOUBLE_EQ(s.h(Output::Encoder)(0), 1.0);
  EXPECT_DOUBLE_EQ(s.h(Output::Autocollimator)(0), 0.75);
  EXPECT_DOUBLE_EQ(s.h(Output::Autocollimator)(4), 0.25);
}

TEST(RateLoopModel, ModalDampingFromRatio) {
  LumpedAxisOptions opt;
  opt.damping = 0.003;
  const LumpedAxis ax = lump(small_azimuth(), opt);
  // D_1 = 2 zeta sqrt(K_1 J_1) = 2 * 0.003 * 3
  EXPECT_DOUBLE_EQ(ax.D[0], 0.018);
  const StateSpace s = build_open_loop(ax);
  EXPECT_DOUBLE_EQ(s.F(1, 1), -0.018 / 2.0);
  EXPECT_DOUBLE_EQ(s.F(1, 5), 0.018 / 2.0);
  EXPECT_DOUBLE_EQ(s.F(5, 1), 0.018);
  EXPECT_DOUBLE_EQ(s.F(5, 5), -0.018);
}

TEST(RateLoopModel, ElevationAlidadeEntriesByHand) {
  model::AxisModel m = small_azimuth();
  m.axis = model::Axis::Elevation;
  m.alidade = model::Alidade{0.5, 3.0, 10.0, 2.0};  // K_A1 = 50, K_A2 = 12
  const StateSpace s = build_open_loop(lump(m));
  ASSERT_EQ(s.states(), 2 * 1 + 9);
  const int a1 = 6, a2 = 8, gear = 10;
  EXPECT_DOUBLE_EQ(s.F(1, a1), 50.0 / 2.0);            // (K_G/J_B) x(2N+5)
  EXPECT_DOUBLE_EQ(s.F(2, gear), -50.0 / 4.0);
  EXPECT_DOUBLE_EQ(s.F(a1 + 1, 0), 50.0 / 0.5);        // K_G/J_A1 x1
  EXPECT_DOUBLE_EQ(s.F(a1 + 1, 2), -50.0 / 0.5);       // -K_G/J_A1 x3
  EXPECT_DOUBLE_EQ(s.F(a1 + 1, a1), -(50.0 + 50.0) / 0.5);
  EXPECT_DOUBLE_EQ(s.F(a1 + 1, a2), 50.0 / 0.5);
  EXPECT_DOUBLE_EQ(s.F(a2 + 1, a1), 50.0 / 3.0);
  EXPECT_DOUBLE_EQ(s.F(a2 + 1, a2), -(50.0 + 12.0) / 3.0);
  EXPECT_DOUBLE_EQ(s.F(gear, a1), 1.0);
  EXPECT_DOUBLE_EQ(s.h(Output::Encoder)(a1), -1.0);
}

TEST(RateLoopModel, DroppedModesGoToResidualInertiaAndA0) {
  const model::AxisModel m = model::load_model("dsn70m-azimuth");
  LumpedAxisOptions opt;
  opt.modes = 4;
  const LumpedAxis ax = lump(m, opt);
  // Table 6b header: J_B = 0.1837 ft-lb-s^2 with four modes.
  EXPECT_NEAR(ax.J_B / 1.3558179483314004, 0.1837, 5e-5);
  EXPECT_DOUBLE_EQ(ax.J_B, m.J_B * (1.0 + 0.0132));
  EXPECT_DOUBLE_EQ(ax.a0, 1.0 - (0.1331 + 0.2767 + 0.1169 + 0.0099));
  EXPECT_DOUBLE_EQ(ax.K_G, m.omega_G * m.omega_G * m.J_B);  // listed J_B, not the augmented one
  EXPECT_EQ(build_open_loop(ax).states(), 13);
  EXPECT_EQ(build_closed_loop(ax).states(), 15);
  opt.modes = 6;
  EXPECT_THROW(lump(m, opt), antservo::input::InputError);
}

TEST(RateLoopModel, ClosedLoopEqualsFeedbackFormulaFromOpenLoop) {
  // omega_m^2 u = K_r F(s) (r - B(s) y_tach): y/r = P K_r F / omega_m^2 / (1 + P K_r F B / omega_m^2),
  // with P the open-loop response from u to each output.
  for (const char* name : {"dsn64m-elevation", "dsn70m-azimuth"}) {
    LumpedAxisOptions opt;
    opt.damping = 0.003;
    const LumpedAxis ax = lump(model::load_model(name), opt);
    const StateSpace open = build_open_loop(ax), closed = build_closed_loop(ax);
    Eigen::MatrixXd Co(3, open.states()), Cc(3, closed.states());
    for (int k = 0; k < 3; ++k) {
      Co.row(k) = open.H[k];
      Cc.row(k) = closed.H[k];
    }
    const auto& rl = ax.rate_loop;
    for (double w : {0.05, 0.7, 3.0, 12.5, 40.0, 300.0}) {
      const std::complex<double> s(0.0, w);
      const Eigen::VectorXcd P = analysis::dense_frequency_response(open.F, open.G, Co, s);
      const Eigen::VectorXcd T = analysis::dense_frequency_response(closed.F, closed.G, Cc, s);
      const auto Fs = (s + rl.forward_zero) / (s + rl.forward_pole);
      const auto Bs = (s + rl.feedback_zero) / (s + rl.feedback_pole);
      const double wm2 = ax.omega_m * ax.omega_m;
      const auto loop = ax.K_r * Fs / wm2;
      for (int k = 0; k < 3; ++k) {
        const auto expected = P(k) * loop / (1.0 + P(0) * loop * Bs);
        EXPECT_LT(std::abs(T(k) - expected), 1e-10 * std::abs(expected)) << name << " output " << k << " w " << w;
      }
    }
  }
}

TEST(RateLoopModel, StateNamesFollowTheReport) {
  const StateSpace s = build_closed_loop(lump(model::load_model("dsn70m-elevation")));
  ASSERT_EQ(s.states(), 21);
  EXPECT_EQ(s.state_names[2], "x3 motor rate (tachometer)");
  EXPECT_EQ(s.state_names[18], "x19 reducer extension theta_M - theta_B");
  EXPECT_EQ(s.state_names[20], "x21 forward lag/lead state");
}

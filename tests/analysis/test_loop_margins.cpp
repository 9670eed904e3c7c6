// The loop transfer function and its margins (analysis/loop_margins.hpp) against
// closed forms and independent evaluations: the report's block products, the
// closed rate loop of build_closed_loop, a third-order loop's margins by hand, and
// the hand figures of issue 12 for the 70-m elevation axis.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "analysis/frequency_response.hpp"
#include "analysis/loop_margins.hpp"
#include "linear/lumped_axis.hpp"
#include "linear/rate_loop_model.hpp"
#include "model/model_loader.hpp"

using namespace antservo;
using cd = std::complex<double>;

namespace {
linear::LumpedAxis axis(const char* name, double damping = 0.0) {
  linear::LumpedAxisOptions o;
  o.damping = damping;
  return linear::lump(model::load_model(name), o);
}
cd dense(const Eigen::MatrixXd& F, const Eigen::VectorXd& g, const Eigen::RowVectorXd& h, cd s) {
  Eigen::MatrixXd H(1, h.size());
  H.row(0) = h;
  return analysis::dense_frequency_response(F, g, H, s)(0);
}
}  // namespace

TEST(LoopMargins, TheValveLoopIsTheReportsBlockProduct) {
  // L = (K_r / omega_m^2) F(s) B(s) x3/u, with the plant's tachometer response by a
  // dense solve of the open-loop model; and the closed rate loop from r to the
  // tachometer is (K_r / omega_m^2) F(s) x3/u / (1 + L). Measured agreement 1e-15
  // relative (1e-13 near the resonances).
  for (const char* name : {"dsn70m-elevation", "dsn64m-azimuth"}) {
    const linear::LumpedAxis ax = axis(name, 0.003);
    const auto L = analysis::loop_transfer(ax, analysis::LoopBreak::Valve);
    const linear::StateSpace open = linear::build_open_loop(ax), closed = linear::build_closed_loop(ax);
    const double Kr = ax.K_r, wm2 = ax.omega_m * ax.omega_m;
    const auto& rl = ax.rate_loop;
    for (double w : {0.01, 0.3, 2.0, 9.0, 17.0, 27.8, 60.0, 184.0, 500.0}) {
      const cd s(0.0, w);
      const cd F = (s + rl.forward_zero) / (s + rl.forward_pole), B = (s + rl.feedback_zero) / (s + rl.feedback_pole);
      const cd Pt = dense(open.F, open.G, open.h(linear::Output::Tachometer), s);
      const cd product = Kr / wm2 * F * B * Pt, l = L.at_s(s);
      EXPECT_LT(std::abs(l - product), 1e-11 * std::abs(product)) << name << " " << w;
      const cd T = dense(closed.F, closed.G, closed.h(linear::Output::Tachometer), s);
      const cd from_loop = Kr / wm2 * F * Pt / (1.0 + l);
      EXPECT_LT(std::abs(T - from_loop), 1e-11 * std::abs(T)) << name << " " << w;
    }
  }
}

TEST(LoopMargins, AThirdOrderLoopHasItsClosedFormMargins) {
  // L = k / (s + 1)^3, k = 4: phase crossover at sqrt(3) rad/s with |L| = k/8 (gain
  // margin 20 log10 2 = 6.0206 dB); gain crossover at sqrt(k^(2/3) - 1), phase margin
  // 180 - 3 atan(w_c) deg, delay margin PM / w_c. Measured to 1e-12.
  analysis::LoopTransfer L;
  L.A = Eigen::MatrixXd::Zero(3, 3);
  L.A << -1, 1, 0, 0, -1, 1, 0, 0, -1;
  L.B = Eigen::Vector3d(0, 0, 1);
  L.C = Eigen::RowVector3d(4, 0, 0);
  const auto m = analysis::loop_margins(L);
  ASSERT_EQ(m.phase_crossings.size(), 1u);
  ASSERT_EQ(m.gain_crossings.size(), 1u);
  const double wc = std::sqrt(std::pow(4.0, 2.0 / 3.0) - 1.0), pm = 180.0 - 3.0 * std::atan(wc) * 180.0 / M_PI;
  EXPECT_NEAR(m.phase_crossings[0], std::sqrt(3.0), 1e-9);
  EXPECT_NEAR(*m.gain_margin_dB, 20.0 * std::log10(2.0), 1e-9);
  EXPECT_NEAR(*m.gain_margin_frequency_rad_s, std::sqrt(3.0), 1e-9);
  EXPECT_NEAR(m.gain_crossings[0], wc, 1e-9);
  EXPECT_NEAR(*m.phase_margin_deg, pm, 1e-8);
  EXPECT_NEAR(*m.delay_margin_s, pm * M_PI / 180.0 / wc, 1e-9);
  EXPECT_TRUE(m.stable);
  EXPECT_FALSE(m.marginal);
  // k = 10: beyond the gain margin the loop is unstable and the margin negative
  L.C(0) = 10.0;
  const auto u = analysis::loop_margins(L);
  EXPECT_FALSE(u.stable);
  EXPECT_NEAR(*u.gain_margin_dB, 20.0 * std::log10(8.0 / 10.0), 1e-9);
}

TEST(LoopMargins, The70mElevationRateLoopHasTheHandFigures) {
  // Issue 12's hand rebuild (damping 0): 17 unity crossings and a phase margin of
  // about 21 deg; no phase crossover (the phase tends to -180 deg from above, -179.9996
  // at 1e7 rad/s), so no finite gain margin. Measured: 17 crossings, 21.2696 deg at
  // 184.226 rad/s (the gear mode). Every crossing is |L| = 1 by an independent dense
  // solve, and the count is the sign changes of log|L| on a 1e6-point log grid.
  const linear::LumpedAxis ax = axis("dsn70m-elevation");
  const auto L = analysis::loop_transfer(ax, analysis::LoopBreak::Valve);
  const auto m = analysis::loop_margins(L);
  EXPECT_EQ(m.gain_crossings.size(), 17u);
  EXPECT_TRUE(m.phase_crossings.empty());
  EXPECT_FALSE(m.gain_margin_dB.has_value());
  ASSERT_TRUE(m.phase_margin_deg.has_value());
  EXPECT_NEAR(*m.phase_margin_deg, 21.27, 0.004);  // measured 21.2696
  EXPECT_NEAR(*m.phase_margin_frequency_rad_s, 184.226, 0.002);  // measured 184.2258
  EXPECT_TRUE(m.stable);
  for (double wc : m.gain_crossings) EXPECT_NEAR(std::abs(L.at_s(cd(0.0, wc))), 1.0, 1e-8) << wc;  // measured 2.2e-9 on the steepest flanks
  const std::vector<double> w = analysis::log_space(m.omega_min, m.omega_max, 1000000);
  Eigen::MatrixXd C(1, L.C.size());
  C.row(0) = L.C;
  const analysis::FrequencyResponse fr(L.A, L.B, C);
  std::vector<cd> y(w.size());
  fr.evaluate_many(w.data(), w.size(), y.data());
  int changes = 0;
  for (std::size_t i = 0; i + 1 < w.size(); ++i) changes += (std::abs(y[i]) < 1.0) != (std::abs(y[i + 1]) < 1.0);
  EXPECT_EQ(changes, 17);
  // the phase, unwrapped by the roots, ends near -180 deg (two more poles than zeros)
  const std::vector<double> wp = {1e-3, 1e4};
  std::vector<cd> yp = {L.at_s(cd(0.0, 1e-3)), L.at_s(cd(0.0, 1e4))};
  const auto ph = analysis::unwrapped_phase_deg(L, wp, yp);
  EXPECT_NEAR(ph[0], 0.0, 1.0);
  EXPECT_NEAR(ph[1], -180.0, 1.0);
}

TEST(LoopMargins, ThePositionLoopAtTheRateCommandIsKpOverSAtLowFrequency) {
  // L = B(0) kp (1/s) T_encoder: at low frequency B(0) T(0) = L_v(0) / (1 + L_v(0)),
  // the valve loop's DC loop gain L_v(0) (measured 40.19), so |L| w / kp tends to
  // 40.19/41.19 = 0.9757. With ki, |L| grows as ki/w^2 below ki/kp.
  const linear::LumpedAxis ax = axis("dsn70m-elevation", 0.02);
  const auto Lv = analysis::loop_transfer(ax, analysis::LoopBreak::Valve);
  // (the rate formulation's s = 0 pole and zero cancel: evaluated just off the origin)
  const double l0 = std::abs(Lv.at_s(cd(0.0, 1e-9)));
  analysis::PositionLoopGains g;
  g.kp = 1.0;
  const auto L = analysis::loop_transfer(ax, analysis::LoopBreak::RateCommand, g);
  const double w = 1e-5;
  EXPECT_NEAR(std::abs(L.at_s(cd(0.0, w))) * w / g.kp, l0 / (1.0 + l0), 1e-6);
  EXPECT_NEAR(l0, 40.19, 0.01);
  const auto m = analysis::loop_margins(L);
  ASSERT_TRUE(m.phase_margin_frequency_rad_s.has_value());
  // crossover near kp (a rigid axis: exactly kp times the DC factor); measured 0.897
  EXPECT_NEAR(*m.phase_margin_frequency_rad_s, g.kp, 0.15);
  EXPECT_TRUE(m.stable);
  g.ki = 0.2;
  const auto Lpi = analysis::loop_transfer(ax, analysis::LoopBreak::RateCommand, g);
  EXPECT_NEAR(std::abs(Lpi.at_s(cd(0.0, w))) * w * w / g.ki, l0 / (1.0 + l0), 1e-4);
  g.sensor = linear::Output::Tachometer;
  EXPECT_THROW(analysis::loop_transfer(ax, analysis::LoopBreak::RateCommand, g), std::invalid_argument);
}

TEST(LoopMargins, TheRootLocusCrossesTheAxisAtTheGainMargin) {
  // An independent reading of the gain margin: the closed loop A - g B C loses
  // stability at g = 10^(GM/20), a pole crossing the imaginary axis at the phase
  // crossover frequency. The position loop at the rate command, damping 0.02:
  // GM 17.627 dB at 9.178 rad/s (and Octave control's margin: 7.6092 at 9.1780).
  // Measured: boundary 7.60918 against 10^(GM/20) = 7.60918, at 9.17798 rad/s.
  const linear::LumpedAxis ax = axis("dsn70m-elevation", 0.02);
  const auto L = analysis::loop_transfer(ax, analysis::LoopBreak::RateCommand, {});
  const auto m = analysis::loop_margins(L);
  ASSERT_TRUE(m.gain_margin_dB.has_value());
  const auto b = analysis::stability_boundaries(L, 0.1, 100.0);
  ASSERT_FALSE(b.empty());
  EXPECT_TRUE(b.front().becomes_unstable);
  EXPECT_NEAR(b.front().gain, std::pow(10.0, *m.gain_margin_dB / 20.0), 1e-6 * b.front().gain);
  EXPECT_NEAR(b.front().frequency_rad_s, *m.gain_margin_frequency_rad_s, 1e-4 * b.front().frequency_rad_s);
  // the locus at g = 1 is the closed loop's own poles
  const auto p1 = analysis::root_locus(L, {1.0})[0];
  double worst = -1e300;
  for (const auto& p : p1) worst = std::max(worst, p.real());
  EXPECT_NEAR(worst, m.closed_loop_max_real, 1e-12);
}

// The position loop alone (control/position_loop.hpp): its arithmetic against the
// equations in its doc comment, anti-windup on a rigid rate-limited axis against
// the closed form, and the mode switch's hysteresis.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "control/position_loop.hpp"
#include "input/yaml_util.hpp"

namespace antservo {
namespace {

using S = control::PositionLoopSettings;

S pi_settings(S::AntiWindup aw) {
  S s;
  s.type = S::Type::PI;
  s.kp = 1.0;
  s.ki = 0.2;
  s.anti_windup = aw;
  return s;
}

TEST(PositionLoop, OutputLimitsAndExcess) {
  S s = pi_settings(S::AntiWindup::None);
  s.rate_limit = 3.0;
  s.accel_limit = 10.0;
  const control::PositionLoop loop(s);
  EXPECT_DOUBLE_EQ(loop.output(0.5, 0.1, 0.25), 1.0 * 0.5 + 0.1 + 0.25);
  EXPECT_DOUBLE_EQ(loop.desired_rate(7.0), 3.0);
  EXPECT_DOUBLE_EQ(loop.desired_rate(-7.0), -3.0);
  EXPECT_DOUBLE_EQ(loop.desired_rate(2.0), 2.0);
  EXPECT_DOUBLE_EQ(loop.limiter_demand(1.0, 0.9), 50.0 * 0.1);  // w_a (r_d - r_l)
  EXPECT_DOUBLE_EQ(loop.limiter_rate(1.0, 0.9), 5.0);           // below the limit: unclamped
  EXPECT_DOUBLE_EQ(loop.limiter_rate(1.0, 0.0), 10.0);          // clamped at a
  // Excess u_sat - u: zero in the linear range (limiter unclamped, valve inside).
  EXPECT_DOUBLE_EQ(loop.saturation_excess(1.0, 0.9, 0.0), 0.0);
  // Rate limit: 3 - 7.
  EXPECT_DOUBLE_EQ(loop.saturation_excess(7.0, 3.0, 0.0), -4.0);
  // Limiter clamped: slope 50 (2 - 1) = 50 beyond the clamp 10 by 40, over w_a: 0.8.
  EXPECT_DOUBLE_EQ(loop.saturation_excess(2.0, 1.0, 0.0), -0.8);
  // The valve's excess adds with its sign.
  EXPECT_DOUBLE_EQ(loop.saturation_excess(1.0, 0.9, 0.3), -0.3);
  // A P loop ignores the integrator.
  S p;
  p.kp = 2.0;
  EXPECT_DOUBLE_EQ(control::PositionLoop(p).output(0.5, 100.0, 0.25), 1.25);
  EXPECT_DOUBLE_EQ(control::PositionLoop(p).integrator_rate(0.5, 0.0, 0.0, true), 0.0);
}

TEST(PositionLoop, AntiWindupRules) {
  const control::PositionLoop none(pi_settings(S::AntiWindup::None));
  const control::PositionLoop clamp(pi_settings(S::AntiWindup::Clamping));
  const control::PositionLoop back(pi_settings(S::AntiWindup::BackCalculation));
  // Linear range: all integrate ki e.
  for (const auto* l : {&none, &clamp, &back}) EXPECT_DOUBLE_EQ(l->integrator_rate(0.5, 0.0, 0.0, true), 0.1);
  // Saturated high (excess < 0) with e > 0: clamping holds, back-calculation bleeds
  // at k_t = kp = 1 1/s (the default), none integrates on.
  EXPECT_DOUBLE_EQ(none.integrator_rate(0.5, 0.0, -2.0, true), 0.1);
  EXPECT_DOUBLE_EQ(clamp.integrator_rate(0.5, 0.0, -2.0, true), 0.0);
  EXPECT_DOUBLE_EQ(back.integrator_rate(0.5, 0.0, -2.0, true), 0.1 - 1.0 * 2.0);
  // Saturated high but e < 0 (integrating pulls out of the limit): clamping integrates.
  EXPECT_DOUBLE_EQ(clamp.integrator_rate(-0.5, 0.0, -2.0, true), -0.1);
  // Slew mode discharges the integrator at k_t (kp = 1 1/s) whatever the rule.
  for (const auto* l : {&none, &clamp, &back}) EXPECT_DOUBLE_EQ(l->integrator_rate(0.5, 0.3, -2.0, false), -0.3);
  // The lag network: held while pushing into the limit (clamping), corrected by -Z2
  // times the excess drive (back-calculation), untouched without anti-windup.
  EXPECT_DOUBLE_EQ(none.lag_network_rate(5.0, 3.0, 2.2), 5.0);
  EXPECT_DOUBLE_EQ(clamp.lag_network_rate(5.0, 3.0, 2.2), 0.0);
  EXPECT_DOUBLE_EQ(clamp.lag_network_rate(-5.0, 3.0, 2.2), -5.0);
  EXPECT_DOUBLE_EQ(back.lag_network_rate(5.0, 3.0, 2.2), 5.0 - 2.2 * 3.0);
  S explicit_gain = pi_settings(S::AntiWindup::BackCalculation);
  explicit_gain.tracking_gain = 2.0;
  EXPECT_DOUBLE_EQ(control::PositionLoop(explicit_gain).integrator_rate(0.5, 0.0, -2.0, true), 0.1 - 2.0 * 2.0);
}

TEST(PositionLoop, ModeSwitchHysteresis) {
  S s = pi_settings(S::AntiWindup::Clamping);
  s.slew_threshold = 0.05;
  s.track_threshold = 0.02;
  const control::PositionLoop loop(s);
  EXPECT_TRUE(loop.initial_mode(0.01));
  EXPECT_TRUE(loop.initial_mode(-0.05));
  EXPECT_FALSE(loop.initial_mode(0.3));
  EXPECT_DOUBLE_EQ(loop.mode_margin(-0.07, true), 0.02);   // tracking: |e| - slew threshold
  EXPECT_DOUBLE_EQ(loop.mode_margin(0.03, false), 0.01);   // slewing: |e| - track threshold
  EXPECT_FALSE(loop.next_mode(true, true));   // error rising through 0.05: slew
  EXPECT_TRUE(loop.next_mode(false, false));  // falling through 0.02: track
  EXPECT_TRUE(loop.next_mode(true, false));   // no other crossing switches
  EXPECT_FALSE(loop.next_mode(false, true));
}

TEST(PositionLoop, RejectsInconsistentSettings) {
  S s = pi_settings(S::AntiWindup::None);
  s.kp = 0.0;
  EXPECT_THROW(control::PositionLoop{s}, input::InputError);
  s = pi_settings(S::AntiWindup::None);
  s.slew_threshold = 0.05;
  s.track_threshold = 0.06;  // above the slew threshold: no hysteresis
  EXPECT_THROW(control::PositionLoop{s}, input::InputError);
  S p;
  p.kp = 1.0;
  p.ki = 0.2;  // an integral gain on a P loop
  EXPECT_FALSE(p.validate().empty());
  EXPECT_EQ(p.validate().front().field, "ki");
}

/// A rigid axis behind an ideal rate loop, theta' = r (r the rate command), with a
/// rate limit R: the loop from a large error e0 with the command at rest. While
/// saturated theta' = R; then the unsaturated PI loop e'' + kp e' + ki e = 0.
/// Integrated by RK4 at 1 ms, 60 s; returns the overshoot (the most negative error).
double rigid_overshoot(S::AntiWindup aw, double e0, double R, double tracking_gain = 0.0) {
  S s = pi_settings(aw);
  s.rate_limit = R;
  s.tracking_gain = tracking_gain;
  const control::PositionLoop loop(s);
  double e = e0, xi = 0.0, worst = 0.0;
  auto f = [&](double ee, double xx, double& de, double& dx) {
    const double u = loop.output(ee, xx, 0.0);
    const double r = loop.desired_rate(u);
    de = -r;
    dx = loop.integrator_rate(ee, xx, loop.saturation_excess(u, r, 0.0), true);
  };
  const double h = 1e-3;
  for (int k = 0; k < 60000; ++k) {
    double a1, b1, a2, b2, a3, b3, a4, b4;
    f(e, xi, a1, b1);
    f(e + 0.5 * h * a1, xi + 0.5 * h * b1, a2, b2);
    f(e + 0.5 * h * a2, xi + 0.5 * h * b2, a3, b3);
    f(e + h * a3, xi + h * b3, a4, b4);
    e += h / 6.0 * (a1 + 2 * a2 + 2 * a3 + a4);
    xi += h / 6.0 * (b1 + 2 * b2 + 2 * b3 + b4);
    worst = std::min(worst, e);
  }
  return -worst;
}

TEST(PositionLoop, AntiWindupOnARigidRateLimitedAxisMatchesTheClosedForm) {
  // From e0 = 10 (rate limit 0.25, kp 1, ki 0.2). With clamping the integrator stays
  // at 0 until u = kp e falls to R: the linear loop then starts at e1 = R/kp with
  // e' = -R, x_I = 0. Closed form: roots s1,2 of s^2 + s + 0.2 (-0.2764, -0.7236),
  // e = A e^(s1 t) + B e^(s2 t), A + B = e1, s1 A + s2 B = -R; the overshoot is -e
  // at e' = 0. With R/kp = 0.25: overshoot 0.029062 (0.11625 e1).
  const double R = 0.25, e1 = R / 1.0;
  const double s1 = (-1.0 + std::sqrt(1.0 - 0.8)) / 2.0, s2 = (-1.0 - std::sqrt(1.0 - 0.8)) / 2.0;
  const double A = (-R - s2 * e1) / (s1 - s2), B = e1 - A;
  const double t = std::log((-s2 * B) / (s1 * A)) / (s1 - s2);
  const double closed = -(A * std::exp(s1 * t) + B * std::exp(s2 * t));
  EXPECT_NEAR(closed, 0.11625 * e1, 1e-4 * e1);
  // Measured: clamping 0.029057 against 0.029062 (RK4 at 1 ms, the entry to the
  // linear range taken within a step: 5e-6 apart).
  EXPECT_NEAR(rigid_overshoot(S::AntiWindup::Clamping, 10.0, R), closed, 5e-5);
  // Back-calculation at k_t = kp: while saturated x_I' = ki e + kp (R - kp e - x_I)
  // drives x_I towards R - 0.8 e < 0, so the loop leaves the limit with a negative
  // integrator and comes in without overshoot (measured 0). At k_t = ki/kp it
  // settles at x_I = +R instead and overshoots 0.1905 (measured), 6.6x clamping.
  EXPECT_LT(rigid_overshoot(S::AntiWindup::BackCalculation, 10.0, R), 1e-9);
  EXPECT_NEAR(rigid_overshoot(S::AntiWindup::BackCalculation, 10.0, R, 0.2), 0.1905, 1e-3);
  // Without anti-windup the integrator holds ki times the error's integral, about
  // 0.2 x 10^2 / (2 x 0.25) = 40 at the end of the saturated phase: the overshoot is
  // of the order of the initial error (measured 5.0, half of it).
  EXPECT_GT(rigid_overshoot(S::AntiWindup::None, 10.0, R), 1.0);
}

}  // namespace
}  // namespace antservo

#pragma once
// The servo controller of one axis as plain classes (no Simbody): the command
// shaping ahead of the rate loop (position loop, rate limit, acceleration limiter)
// and the tachometer rate loop of Hill (1987), docs in shared/spec/linear-model.md
// (README "Nonlinear machine"). The machine (multibody/axis_machine.cpp) feeds them
// the measured signals and integrates their states.
namespace antservo::control {

/// Gains of the rate loop (Table 5): omega_m^2 u = K_r F(s) (r - B(s) x3) with
/// F(s) = (s + forward_zero)/(s + forward_pole), B(s) = (s + feedback_zero)/(s + feedback_pole).
struct RateLoopGains {
  double K_r = 0.0;            ///< 1/s^2
  double omega_m = 0.0;        ///< rad/s
  double forward_zero = 0.0, forward_pole = 0.0;    ///< rad/s
  double feedback_zero = 0.0, feedback_pole = 0.0;  ///< rad/s
};

/// The rate loop realised as in the report's closed-loop matrices: with tachometer
/// x3 and network states xM, xM+1,
///   omega_m^2 u = K_r (r - x3) + xM + xM+1,
///   xM'   = -K_r (Z1 - P1) x3 - P1 xM,
///   xM+1' = (Z2 - P2) (K_r (r - x3) + xM) - P2 xM+1,
/// (Z1, P1 the feedback corners, Z2, P2 the forward ones); the valve current is
/// i = u V / K_q (u the valve's no-load flow over the motor displacement).
class RateLoopController {
 public:
  /// `displacement` V (m^3/rad) and `flow_gain` K_q (m^3/s per A): i = u V / K_q.
  RateLoopController(const RateLoopGains& gains, double displacement, double flow_gain);
  /// The loop input r for a commanded rate: r = commanded B(0), B(0) = Z1/P1, so that
  /// the steady rate is the commanded one up to the type-0 loop's DC gain.
  double loop_input(double commanded_rate) const;
  /// omega_m^2 u, motor rad/s^3.
  double drive(double r, double tach, double xM, double xM1) const;
  /// The valve current asked for (before any limit), A.
  double current_demand(double r, double tach, double xM, double xM1) const;
  struct NetworkRates {
    double xM = 0.0, xM1 = 0.0;
  };
  NetworkRates network_rates(double r, double tach, double xM, double xM1) const;
  const RateLoopGains& gains() const { return g_; }

 private:
  RateLoopGains g_;
  double V_, K_q_;
};

/// Command shaping ahead of the rate loop (all motor-shaft units):
///   desired rate  r_d = clamp(K_p (theta_c - theta) + theta_c', +-rate_limit) with a
///                 position loop, clamp(rate command, +-rate_limit) without;
///   limited rate  r_l' = clamp(w_a (r_d - r_l), -a, a) with an acceleration limit a
///                 (r_l follows r_d at the rate w_a, never faster than a), else r_l = r_d.
struct CommandShaping {
  double position_gain = 0.0;        ///< K_p, 1/s
  double rate_limit = 0.0;           ///< rad/s, 0: none
  double accel_limit = 0.0;          ///< rad/s^2, 0: none
  double accel_tracking_rate = 50.0; ///< w_a, 1/s
};
class CommandShaper {
 public:
  explicit CommandShaper(const CommandShaping& s) : s_(s) {}
  /// With a position loop: from the position command, its rate and the sensor angle.
  double desired_rate_position(double command, double command_rate, double feedback) const;
  /// Without: from the rate command.
  double desired_rate(double rate_command) const;
  bool limits_acceleration() const { return s_.accel_limit > 0.0; }
  /// w_a (r_d - r_l), the limiter's unclamped slope (its root is |slope| - a).
  double limiter_demand(double desired, double limited) const;
  /// r_l' (0 without an acceleration limit).
  double limiter_rate(double desired, double limited) const;
  const CommandShaping& shaping() const { return s_; }

 private:
  double clamp_rate(double r) const;
  CommandShaping s_;
};

}  // namespace antservo::control

#pragma once
// The tachometer rate loop of one axis as a plain class (no Simbody; the position
// loop ahead of it is control/position_loop.hpp): the rate loop of Hill (1987),
// docs in docs/linear-model.md (docs/nonlinear-machine.md). The machine
// (multibody/axis_machine.cpp) feeds it the measured signals and integrates its states.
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

}  // namespace antservo::control

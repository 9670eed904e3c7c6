#include "control/rate_loop_controller.hpp"

#include <algorithm>

namespace antservo::control {

RateLoopController::RateLoopController(const RateLoopGains& gains, double displacement, double flow_gain)
    : g_(gains), V_(displacement), K_q_(flow_gain) {}

double RateLoopController::loop_input(double commanded_rate) const { return commanded_rate * g_.feedback_zero / g_.feedback_pole; }

double RateLoopController::drive(double r, double tach, double xM, double xM1) const { return g_.K_r * (r - tach) + xM + xM1; }

double RateLoopController::current_demand(double r, double tach, double xM, double xM1) const {
  return drive(r, tach, xM, xM1) / (g_.omega_m * g_.omega_m) * V_ / K_q_;
}

RateLoopController::NetworkRates RateLoopController::network_rates(double r, double tach, double xM, double xM1) const {
  NetworkRates d;
  d.xM = -g_.K_r * (g_.feedback_zero - g_.feedback_pole) * tach - g_.feedback_pole * xM;
  d.xM1 = (g_.forward_zero - g_.forward_pole) * (g_.K_r * (r - tach) + xM) - g_.forward_pole * xM1;
  return d;
}

double CommandShaper::clamp_rate(double r) const { return s_.rate_limit > 0.0 ? std::clamp(r, -s_.rate_limit, s_.rate_limit) : r; }

double CommandShaper::desired_rate_position(double command, double command_rate, double feedback) const {
  return clamp_rate(s_.position_gain * (command - feedback) + command_rate);
}

double CommandShaper::desired_rate(double rate_command) const { return clamp_rate(rate_command); }

double CommandShaper::limiter_demand(double desired, double limited) const { return s_.accel_tracking_rate * (desired - limited); }

double CommandShaper::limiter_rate(double desired, double limited) const {
  return limits_acceleration() ? std::clamp(limiter_demand(desired, limited), -s_.accel_limit, s_.accel_limit) : 0.0;
}

}  // namespace antservo::control

#include "control/position_loop.hpp"

#include <algorithm>
#include <cmath>

namespace antservo::control {

const char* PositionLoopSettings::name(Type t) { return t == Type::PI ? "pi" : "p"; }
const char* PositionLoopSettings::name(Sensor s) { return s == Sensor::Autocollimator ? "autocollimator" : "encoder"; }
const char* PositionLoopSettings::name(AntiWindup a) {
  switch (a) {
    case AntiWindup::Clamping: return "clamping";
    case AntiWindup::BackCalculation: return "back_calculation";
    case AntiWindup::None: break;
  }
  return "none";
}

model::ValidationIssues PositionLoopSettings::validate() const {
  using model::check_range;
  model::ValidationIssues out;
  check_range(out, "kp", kp, 0.0, 1e3, "position loop gain in 1/s");
  check_range(out, "ki", ki, 0.0, 1e3, "integral gain in 1/s^2");
  if (type == Type::PI && !(kp > 0.0)) out.push_back({"kp", model::value_text(kp), "a gain > 0 (1/s) for a PI loop"});
  if (kp > 0.0 && kp < 1e-6)  // 1/kp, the loop's time constant, must stay a number
    out.push_back({"kp", model::value_text(kp), "a gain of 0 or in [1e-6, 1e3] 1/s"});
  if (type == Type::P && ki != 0.0) out.push_back({"ki", model::value_text(ki), "no integral gain on a P loop (type: pi)"});
  check_range(out, "tracking_gain", tracking_gain, 0.0, 1e4, "back-calculation gain in 1/s (0: kp)");
  check_range(out, "rate_limit", rate_limit, 0.0, 1e5, "rate limit in motor rad/s (0: none)");
  check_range(out, "accel_limit", accel_limit, 0.0, 1e7, "acceleration limit in motor rad/s^2 (0: none)");
  check_range(out, "accel_tracking_rate", accel_tracking_rate, 0.0, 1e5, "tracking rate in 1/s", true);
  check_range(out, "slew_threshold", slew_threshold, 0.0, 1e3, "error threshold in motor rad (0: no slew mode)");
  check_range(out, "track_threshold", track_threshold, 0.0, 1e3, "error threshold in motor rad");
  if (slew_threshold > 0.0) {
    if (type != Type::PI)
      out.push_back({"slew_threshold", model::value_text(slew_threshold), "slew and track modes on a PI loop only (type: pi)"});
    if (!(track_threshold > 0.0 && track_threshold < slew_threshold))
      out.push_back({"track_threshold", model::value_text(track_threshold),
                     "a threshold in (0, slew_threshold) (the hysteresis between the modes)"});
  } else if (track_threshold != 0.0) {
    out.push_back({"track_threshold", model::value_text(track_threshold), "no track threshold without a slew threshold"});
  }
  return out;
}

PositionLoop::PositionLoop(const PositionLoopSettings& s) : s_(s) { model::throw_if_invalid(s_.validate(), "PositionLoopSettings"); }

double PositionLoop::output(double error, double integrator, double command_rate) const {
  return s_.kp * error + (s_.integrates() ? integrator : 0.0) + command_rate;
}

double PositionLoop::desired_rate(double u) const { return s_.rate_limit > 0.0 ? std::clamp(u, -s_.rate_limit, s_.rate_limit) : u; }

double PositionLoop::limiter_demand(double desired, double limited) const { return s_.accel_tracking_rate * (desired - limited); }

double PositionLoop::limiter_rate(double desired, double limited) const {
  return limits_acceleration() ? std::clamp(limiter_demand(desired, limited), -s_.accel_limit, s_.accel_limit) : 0.0;
}

double PositionLoop::saturation_excess(double u, double limited, double valve_excess_rate) const {
  const double r_d = desired_rate(u);
  double s = r_d - u;
  if (limits_acceleration()) {
    const double slope = limiter_demand(r_d, limited);
    s -= (slope - std::clamp(slope, -s_.accel_limit, s_.accel_limit)) / s_.accel_tracking_rate;
  }
  return s - valve_excess_rate;
}

double PositionLoop::integrator_rate(double error, double integrator, double excess, bool track) const {
  if (!s_.integrates()) return 0.0;
  if (!track) return -s_.effective_tracking_gain() * integrator;
  const double nominal = s_.ki * error;
  switch (s_.anti_windup) {
    case PositionLoopSettings::AntiWindup::Clamping: return excess * error < 0.0 ? 0.0 : nominal;
    case PositionLoopSettings::AntiWindup::BackCalculation: return nominal + s_.effective_tracking_gain() * excess;
    case PositionLoopSettings::AntiWindup::None: break;
  }
  return nominal;
}

double PositionLoop::lag_network_rate(double nominal, double drive_excess, double lag_zero) const {
  switch (s_.anti_windup) {
    case PositionLoopSettings::AntiWindup::Clamping: return nominal * drive_excess > 0.0 ? 0.0 : nominal;
    case PositionLoopSettings::AntiWindup::BackCalculation: return nominal - lag_zero * drive_excess;
    case PositionLoopSettings::AntiWindup::None: break;
  }
  return nominal;
}

bool PositionLoop::next_mode(bool track, bool rising) const {
  if (!s_.switches_modes()) return true;
  if (track && rising) return false;
  if (!track && !rising) return true;
  return track;
}

double PositionLoop::mode_margin(double error, bool track) const {
  return std::abs(error) - (track ? s_.slew_threshold : s_.track_threshold);
}

bool PositionLoop::initial_mode(double error) const { return !s_.switches_modes() || std::abs(error) <= s_.slew_threshold; }

}  // namespace antservo::control

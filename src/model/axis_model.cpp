#include "model/axis_model.hpp"

#include <cstdio>

namespace antservo::model {

const char* to_string(Axis axis) { return axis == Axis::Azimuth ? "azimuth" : "elevation"; }



std::vector<ValidationIssue> AxisModel::validate() const {
  using L = ModelLimits;
  std::vector<ValidationIssue> out;
  auto inertia = [&](const std::string& f, double v) { check_range(out, f, v, L::kInertiaMin, L::kInertiaMax, "inertia in kg m^2 at the motor shaft"); };
  auto frequency = [&](const std::string& f, double v) { check_range(out, f, v, L::kFrequencyMin, L::kFrequencyMax, "frequency in rad/s"); };
  inertia("J_B", J_B);
  inertia("J_m", J_m);
  auto to_motor = [&](const std::string& f, double v) {
    if (std::isfinite(v) && std::isfinite(J_m) && J_m > 0.0)
      check_range(out, f, v / J_m, L::kToMotorMin, L::kToMotorMax, "ratio " + f + "/J_m");
  };
  to_motor("J_B", J_B);
  frequency("omega_G", omega_G);
  frequency("omega_m", omega_m);
  check_range(out, "D_over_C", D_over_C, 0.0, L::kDOverCMax, "damping rate in 1/s");
  check_range(out, "gear_ratio", gear_ratio, L::kGearRatioMin, L::kGearRatioMax, "gear ratio (motor rad per axis rad)");
  if (!(std::isfinite(structural_damping) && structural_damping >= 0.0 && structural_damping < 1.0))
    out.push_back({"structural_damping", value_text(structural_damping), "a damping ratio in [0, 1)"});
  if (modes.empty()) out.push_back({"mode_frequencies", "[]", "at least one structural mode"});
  if (modes.size() > static_cast<std::size_t>(kMaxModes))
    out.push_back({"mode_frequencies", std::to_string(modes.size()) + " modes", "at most " + std::to_string(kMaxModes) + " structural modes"});
  double sum_a = 0.0;
  for (std::size_t i = 0; i < modes.size(); ++i) {
    const std::string idx = "[" + std::to_string(i) + "]";
    check_range(out, "inertia_ratios" + idx, modes[i].inertia_ratio, L::kInertiaRatioMin, L::kInertiaRatioMax, "inertia ratio J_i/J_B");
    frequency("mode_frequencies" + idx, modes[i].frequency);
    check_range(out, "a" + idx, modes[i].a, -L::kWeightMax, L::kWeightMax, "autocollimator weight");
    sum_a += modes[i].a;
  }
  if (sum_a > 1.0 + 1e-12)
    out.push_back({"a", "sum " + value_text(sum_a), "autocollimator weights summing to at most 1 (a0 = 1 - sum(a_i) >= 0)"});
  if (axis == Axis::Elevation && !alidade)
    out.push_back({"J_A1", "missing", "alidade data (J_A1, J_A2, omega_A1, omega_A2) for an elevation axis"});
  if (axis == Axis::Azimuth && alidade)
    out.push_back({"J_A1", "present", "no alidade data for an azimuth axis (rigid pedestal)"});
  if (alidade) {
    inertia("J_A1", alidade->J_A1);
    inertia("J_A2", alidade->J_A2);
    to_motor("J_A1", alidade->J_A1);
    to_motor("J_A2", alidade->J_A2);
    frequency("omega_A1", alidade->omega_A1);
    frequency("omega_A2", alidade->omega_A2);
  }
  check_range(out, "rate_loop.K_r", rate_loop.gain_over_omega_m2, 0.0, L::kLoopGainMax,
              "loop gain K_r/omega_m^2 (0 would leave the rate loop open)", true);
  frequency("rate_loop.forward_zero", rate_loop.forward_zero);
  frequency("rate_loop.forward_pole", rate_loop.forward_pole);
  frequency("rate_loop.feedback_zero", rate_loop.feedback_zero);
  frequency("rate_loop.feedback_pole", rate_loop.feedback_pole);
  return out;
}

}  // namespace antservo::model

#include "model/axis_model.hpp"

#include <cstdio>

namespace antservo::model {

const char* to_string(Axis axis) { return axis == Axis::Azimuth ? "azimuth" : "elevation"; }

namespace {
std::string text(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}
void positive(std::vector<ValidationIssue>& out, const std::string& field, double v,
              const char* what) {
  if (!(std::isfinite(v) && v > 0.0))
    out.push_back({field, text(v), std::string("a positive, finite ") + what});
}
void non_negative(std::vector<ValidationIssue>& out, const std::string& field, double v,
                  const char* what) {
  if (!(std::isfinite(v) && v >= 0.0))
    out.push_back({field, text(v), std::string("a non-negative, finite ") + what});
}
}  // namespace

std::vector<ValidationIssue> AxisModel::validate() const {
  std::vector<ValidationIssue> out;
  positive(out, "J_B", J_B, "inertia");
  positive(out, "J_m", J_m, "inertia");
  positive(out, "omega_G", omega_G, "frequency");
  positive(out, "omega_m", omega_m, "frequency");
  non_negative(out, "D_over_C", D_over_C, "damping rate");
  positive(out, "gear_ratio", gear_ratio, "ratio");
  if (!(std::isfinite(structural_damping) && structural_damping >= 0.0 && structural_damping < 1.0))
    out.push_back({"structural_damping", text(structural_damping), "a damping ratio in [0, 1)"});
  if (modes.empty()) out.push_back({"mode_frequencies", "[]", "at least one structural mode"});
  double sum_a = 0.0;
  for (std::size_t i = 0; i < modes.size(); ++i) {
    const std::string idx = "[" + std::to_string(i) + "]";
    positive(out, "inertia_ratios" + idx, modes[i].inertia_ratio, "inertia ratio");
    positive(out, "mode_frequencies" + idx, modes[i].frequency, "frequency");
    if (!std::isfinite(modes[i].a)) out.push_back({"a" + idx, text(modes[i].a), "a finite weight"});
    sum_a += modes[i].a;
  }
  if (sum_a > 1.0 + 1e-12)
    out.push_back({"a", "sum " + text(sum_a), "autocollimator weights summing to at most 1 (a0 = 1 - sum(a_i) >= 0)"});
  if (axis == Axis::Elevation && !alidade)
    out.push_back({"J_A1", "missing", "alidade data (J_A1, J_A2, omega_A1, omega_A2) for an elevation axis"});
  if (axis == Axis::Azimuth && alidade)
    out.push_back({"J_A1", "present", "no alidade data for an azimuth axis (rigid pedestal)"});
  if (alidade) {
    positive(out, "J_A1", alidade->J_A1, "inertia");
    positive(out, "J_A2", alidade->J_A2, "inertia");
    positive(out, "omega_A1", alidade->omega_A1, "frequency");
    positive(out, "omega_A2", alidade->omega_A2, "frequency");
  }
  non_negative(out, "rate_loop.K_r", rate_loop.gain_over_omega_m2, "loop gain");
  positive(out, "rate_loop.forward_zero", rate_loop.forward_zero, "corner frequency");
  positive(out, "rate_loop.forward_pole", rate_loop.forward_pole, "corner frequency");
  positive(out, "rate_loop.feedback_zero", rate_loop.feedback_zero, "corner frequency");
  positive(out, "rate_loop.feedback_pole", rate_loop.feedback_pole, "corner frequency");
  return out;
}

}  // namespace antservo::model

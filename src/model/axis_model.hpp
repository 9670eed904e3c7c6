#pragma once
// The model description of one antenna axis: a plain, validated parameter set in
// SI units, as given by Table 5 of R. E. Hill, "A New State Space Model for the
// NASA/JPL 70-Meter Antenna Servo Controls", JPL TDA Progress Report 42-91 (1987).
// It is built by model_loader.hpp from a YAML model file; the linear system
// (linear/), the nonlinear machine and every analysis take it as input.
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace antservo::model {

enum class Axis { Azimuth, Elevation };
const char* to_string(Axis axis);

constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();

/// One structural mode of R. Levy's condensed model: a modal inertia tied to the
/// residual inertia J_B by a spring.
struct StructureMode {
  double inertia_ratio = kUnset;  ///< J_i / J_B, dimensionless (J_B as listed, all modes present)
  double frequency = kUnset;      ///< (K_i / J_i)^0.5, rad/s
  double a = kUnset;              ///< weight of this mode in the autocollimator (optical) motion, dimensionless
};

/// Elevation only: the alidade carrying the elevation reducers, two inertias.
struct Alidade {
  double J_A1 = kUnset;      ///< inertia where the reducers attach, kg m^2 at the motor shaft
  double J_A2 = kUnset;      ///< second alidade inertia, kg m^2 at the motor shaft
  double omega_A1 = kUnset;  ///< (K_A1 / J_A1)^0.5, rad/s (K_A1 ties J_A1 to J_A2)
  double omega_A2 = kUnset;  ///< (K_A2 / J_A2)^0.5, rad/s (K_A2 ties J_A2 to ground)
};

/// Tachometer rate loop: omega_m^2 u = K_r F(s) (r - B(s) x3) with
/// F(s) = (s + forward_zero)/(s + forward_pole), B(s) = (s + feedback_zero)/(s + feedback_pole).
struct RateLoop {
  /// Dimensionless loop gain K_r / omega_m^2. Table 5 prints "K_R/omega_m^2 = 2302",
  /// which is K_r = 2302 1/s^2 at omega_m = 9.594 rad/s: 2302/9.594^2 = 25.0096 for every axis.
  double gain_over_omega_m2 = kUnset;
  double forward_zero = kUnset;   ///< rad/s (report: 2.2)
  double forward_pole = kUnset;   ///< rad/s (report: 0.12)
  double feedback_zero = kUnset;  ///< rad/s (report: 7.1)
  double feedback_pole = kUnset;  ///< rad/s (report: 81)
};

/// A finding of AxisModel::validate(): the field (YAML key path), its value and the rule it breaks.
struct ValidationIssue {
  std::string field;  ///< e.g. "J_B", "mode_frequencies[2]", "rate_loop.forward_pole"
  std::string value;  ///< the offending value as text
  std::string rule;   ///< what was expected
};

struct AxisModel {
  std::string name;    ///< e.g. "dsn70m-elevation"
  Axis axis = Axis::Azimuth;
  double J_B = kUnset;       ///< residual inertia at the bullgear, kg m^2 at the motor shaft, all listed modes present
  std::vector<StructureMode> modes;
  double J_m = kUnset;       ///< motor + inertia wheels of all reducers, kg m^2 at the motor shaft
  double omega_G = kUnset;   ///< (K_G / J_B)^0.5, rad/s: lumped gear-reducer stiffness over the listed J_B
  double omega_m = kUnset;   ///< hydraulic natural frequency (V^2/(J_m C))^0.5, rad/s
  double D_over_C = kUnset;  ///< valve pressure-flow slope plus leakage over oil compliance, 1/s
  std::optional<Alidade> alidade;  ///< present for elevation, absent for azimuth
  double gear_ratio = kUnset;      ///< motor-shaft rad per axis rad (report: 28 700)
  double structural_damping = 0.0; ///< modal damping ratio zeta on the springs K_i, dimensionless (report ran 0)
  RateLoop rate_loop;

  /// Every broken rule, empty when the model is usable. Rules: inertias, stiffness
  /// frequencies and the hydraulic frequency positive and finite; D/C >= 0;
  /// at least one mode; sum(a_i) <= 1; alidade present exactly for elevation;
  /// damping ratio in [0, 1); rate-loop corners positive and gain >= 0.
  std::vector<ValidationIssue> validate() const;
  bool is_valid() const { return validate().empty(); }
};

}  // namespace antservo::model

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

#include "model/validation.hpp"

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
  /// B(0) = Z1/P1, the one input scaling (docs/linear-model.md, "Input scaling"): a
  /// commanded axis rate enters the loop as r = B(0) times it.
  double input_scale_B0() const { return feedback_zero / feedback_pole; }
};

/// Most structural modes a model may list. Levy's condensed models of the 34-m to
/// 70-m antennas keep 3 to 10 modes (the report's Table 5 lists 5 per axis); 40
/// leaves room for finer models while bounding the work of every analysis (the
/// state count grows by 2 per mode and the eigen-solvers with its cube).
constexpr int kMaxModes = 40;

/// Physical ranges of AxisModel::validate(), SI at the motor shaft. The 64-m and
/// 70-m axes of Table 5 have inertias of 0.02 to 1.4 kg m^2 (J_B/J_m 0.13 to 0.27,
/// J_A1/J_m 0.022, J_i/J_B 0.012 to 1.2) and frequencies of 1 to 100 rad/s; the
/// bounds leave two to three decades either side, so that any real axis fits while
/// overflow (an inertia of 1e308, a frequency of 1e155) and combinations too
/// disparate for the analysis in double precision cannot occur (fuzzing found
/// J_B/J_m = 1.5e4 making the zeros computation see a zero transfer function).
struct ModelLimits {
  static constexpr double kInertiaMin = 1e-4, kInertiaMax = 1e3;        ///< kg m^2
  static constexpr double kToMotorMin = 1e-3, kToMotorMax = 1e3;        ///< J_B/J_m, J_A1/J_m, J_A2/J_m
  static constexpr double kFrequencyMin = 1e-2, kFrequencyMax = 1e4;    ///< rad/s (structure, gear, hydraulics, loop corners)
  static constexpr double kDOverCMax = 1e3;                             ///< 1/s
  static constexpr double kGearRatioMin = 1.0, kGearRatioMax = 1e6;     ///< the report: 28 700
  static constexpr double kInertiaRatioMin = 1e-4, kInertiaRatioMax = 1e2;  ///< J_i / J_B
  static constexpr double kWeightMax = 10.0;                            ///< |a_i|
  static constexpr double kLoopGainMax = 1e4;                           ///< K_r / omega_m^2 (the report: 25.01)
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

  /// Every broken rule, empty when the model is usable. Rules (ModelLimits): inertias,
  /// stiffness frequencies, the hydraulic frequency and the loop corners within
  /// their physical ranges; D/C in [0, 1e4]; 1 to kMaxModes modes; |a_i| <= 10 and
  /// sum(a_i) <= 1; alidade present exactly for elevation; damping ratio in [0, 1);
  /// rate-loop gain positive (0 leaves the loop open: the closed loop's response
  /// to the command is identically zero).
  std::vector<ValidationIssue> validate() const;
  bool is_valid() const { return validate().empty(); }
};

}  // namespace antservo::model

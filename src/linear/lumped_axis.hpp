#pragma once
// The axis parameters the linear model actually uses, after the mode reduction of
// Hill (1987): keep the first N listed modes, add each dropped modal inertia to
// J_B and its autocollimator weight to a0; K_G stays omega_G^2 times the listed
// J_B. All values SI at the motor shaft.
#include <optional>
#include <string>
#include <vector>

#include "model/axis_model.hpp"

namespace antservo::linear {

struct LumpedAxisOptions {
  int modes = -1;                 ///< structure modes kept, 1..listed; -1 keeps all
  std::optional<double> damping;  ///< modal damping ratio zeta; unset -> the model's structural_damping
};

struct LumpedAxis {
  model::Axis axis = model::Axis::Azimuth;
  std::string name;
  int modes = 0;             ///< N, modes kept
  int listed_modes = 0;      ///< modes in the model file
  double damping = 0.0;      ///< zeta used for D_i
  double J_B_listed = 0.0;   ///< kg m^2, as in the file
  double J_B = 0.0;          ///< kg m^2, listed J_B plus dropped modal inertias
  std::vector<double> J;     ///< modal inertias J_i, kg m^2
  std::vector<double> K;     ///< modal stiffness K_i = omega_i^2 J_i, N m/rad
  std::vector<double> D;     ///< modal damping D_i = 2 zeta sqrt(K_i J_i), N m s/rad
  std::vector<double> omega; ///< modal frequencies omega_i, rad/s
  std::vector<double> a;     ///< autocollimator weights a_i
  double a0 = 0.0;           ///< 1 - sum(a_i) over the kept modes
  double J_m = 0.0;          ///< kg m^2
  double K_G = 0.0;          ///< lumped reducer stiffness omega_G^2 J_B_listed, N m/rad
  double omega_m = 0.0;      ///< rad/s
  double D_over_C = 0.0;     ///< 1/s
  bool has_alidade = false;
  double J_A1 = 0.0, J_A2 = 0.0;  ///< kg m^2
  double K_A1 = 0.0, K_A2 = 0.0;  ///< N m/rad
  double K_r = 0.0;               ///< rate-loop gain, 1/s^2: (K_r/omega_m^2) * omega_m^2
  model::RateLoop rate_loop;
};

/// Reduces `m` to the requested modes. Throws std::invalid_argument (message names
/// the option and the limit) for modes outside 1..listed or a bad damping ratio.
LumpedAxis lump(const model::AxisModel& m, const LumpedAxisOptions& options = {});

}  // namespace antservo::linear

#pragma once
// The control-axis state model of R. E. Hill, JPL TDA Progress Report 42-91 (1987),
// restated in docs/linear-model.md. States (1-based, elevation, n = 2N+9):
//   x1, x2        bullgear rate and acceleration (inertial)
//   x3            motor rate relative to its housing (tachometer)
//   x4            hydraulic torque / J_m = P V / J_m
//   x(2i+3), x(2i+4)  rate and acceleration of modal inertia J_i
//   x(2N+5..2N+8) rates and accelerations of alidade J_A1, J_A2
//   x(2N+9)       theta_M - theta_B, reducer torsional extension
// Azimuth (n = 2N+5) drops the alidade; x(2N+5) is then theta_M - theta_B.
// Open loop:
//   x2' = -((K_G + sum K_i)/J_B) x1 - (sum D_i/J_B) x2 + sum[(K_i/J_B) x(2i+3) + (D_i/J_B) x(2i+4)]
//         + (K_G/J_B)(x3 + x_A1)
//   x3' = x4 - (K_G/J_m) x_gear
//   x4' = -omega_m^2 x3 - (D/C) x4 + omega_m^2 u,        u = Q/V
//   x(2i+4)' = omega_i^2 x1 + (D_i/J_i) x2 - omega_i^2 x(2i+3) - (D_i/J_i) x(2i+4)
//   x(2N+6)' = (K_G/J_A1)(x1 - x3) - ((K_G + K_A1)/J_A1) x(2N+5) + (K_A1/J_A1) x(2N+7)
//   x(2N+8)' = (K_A1/J_A2) x(2N+5) - ((K_A1 + K_A2)/J_A2) x(2N+7)
//   x(2N+9)' = -x1 + x3 + x(2N+5)
// Outputs: tachometer x3; encoder x1 (azimuth) or x1 - x(2N+5) (elevation);
// autocollimator a0 x1 + sum a_i x(2i+3).
// Closed rate loop (states xM, xM+1 appended): omega_m^2 u = K_r F(s)(r - B(s) x3),
// F(s) = (s + Z2)/(s + P2) forward, B(s) = (s + Z1)/(s + P1) feedback:
//   xM'   = -K_r (Z1 - P1) x3 - P1 xM
//   xM+1' = -K_r (Z2 - P2) x3 + (Z2 - P2) xM - P2 xM+1 + (Z2 - P2) K_r r
//   x4'   = -(omega_m^2 + K_r) x3 - (D/C) x4 + xM + xM+1 + K_r r
// The housing-acceleration term of the motor equation (1/N_r) is neglected, as in the report.
#include "linear/lumped_axis.hpp"
#include "linear/state_space.hpp"

namespace antservo::linear {

/// Open-loop model, input u = Q/V (valve no-load flow over motor displacement, motor rad/s).
StateSpace build_open_loop(const LumpedAxis& axis);
/// Closed-rate-loop model, input r = rate command in tachometer units (motor rad/s).
StateSpace build_closed_loop(const LumpedAxis& axis);
StateSpace build(const LumpedAxis& axis, Loop loop);

/// 0-based indices of the named states, for the layout above.
struct StateLayout {
  int n;          ///< open-loop state count
  int N;          ///< modes
  int mode_rate(int i) const { return 2 * i + 4; }  ///< i = 0..N-1 -> x(2i+5) 1-based
  int alidade1 = -1, alidade2 = -1;  ///< rate states of J_A1, J_A2 (elevation)
  int gear;       ///< theta_M - theta_B
};
StateLayout layout(const LumpedAxis& axis);

}  // namespace antservo::linear

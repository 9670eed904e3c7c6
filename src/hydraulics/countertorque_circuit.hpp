#pragma once
// The countertorque motors as hydraulic motors on a pressure-regulated supply, as a
// plain class (no Simbody).
//
// Each 70-m axis has four drive and four countertorque bent-axis piston motors; each
// reducer carries one countertorque motor, two pushing one way (reducers 1 and 2)
// and two the other (3 and 4), so that the pairs preload the gear trains against
// each other (R. D. Bartos, "Mathematical Modeling of Bent-Axis Hydraulic Piston
// Motors", JPL TDA Progress Report 42-111, 1992: 16 motors per 70-m antenna, four
// driving and four countertorquing on each axis). Each pair is fed
// from the supply through a pressure-reducing-and-relieving regulator set at P_ct
// above return (assumed: one regulator and one line per pair, which is what lets a
// pair that the moving axis backdrives return its oil through the regulator's
// relieving port). Per pair g (sign s = +1 for reducers 1, 2; -1 for 3, 4), absolute
// pressure P_g:
//   motor torque on reducer k       T_k = s V_ct (P_g - P_R)
//   motor flow drawn from line g    q_k = s V_ct w_k      (w_k the reducer's rate)
//   motor leakage to the case drain l_k = C_ct (P_g - P_R)
//   regulator flow (+ from supply, - relieved to return)
//                                   Q_g = Q_max tanh(G (P_set - P_g) / Q_max),
//                                   P_set = P_R + P_ct, G = C_c / tau
//   continuity                      C_c(P_g) P_g' = Q_g - sum_k (q_k + l_k)
// so the regulator holds P_g at P_set to within Q/G, responds with the time constant
// tau, and passes at most Q_max. Powers (absolute pressures, each loss >= 0):
//   supply     P_S Q_g (Q_g > 0) or P_R Q_g (< 0), less P_R sum (q_k + l_k) to return
//   shaft      sum T_k w_k = (P_g - P_R) sum q_k  (to the gear trains)
//   losses     regulator (P_S - P_g) Q_g or (P_g - P_R)(-Q_g), leakage (P_g - P_R) sum l_k
// and supply - shaft - losses = P_g C_c P_g' = d/dt E(P_g) (line_stored_energy).
// At a constant axis rate w the pushing pair draws 2 V_ct w + 2 l and the backdriven
// pair relieves 2 V_ct w - 2 l: the regulators pass 4 V_ct |w| between them.
#include <string>

#include "hydraulics/fluid_power.hpp"

namespace antservo::hydraulics {

struct CountertorqueCircuitParameters {
  double displacement = 0.0;   ///< V_ct of each motor, m^3/rad at the motor shaft
  double pressure = 0.0;       ///< P_ct, the regulated pressure over return, Pa
  double P_S = 0.0, P_R = 0.0; ///< supply and return, Pa absolute
  LineParameters line;         ///< one pair's line: volume and oil (leakage, valves unused)
  double regulator_max_flow = 0.0;       ///< Q_max, m^3/s
  double regulator_time_constant = 0.0;  ///< tau, s
  double motor_leakage = 0.0;  ///< C_ct per motor, m^3/s per Pa
};

class CountertorqueCircuit {
 public:
  static constexpr int kPairs = 2;
  explicit CountertorqueCircuit(const CountertorqueCircuitParameters& p);

  /// +1 for pair 0 (reducers 1, 2), -1 for pair 1 (reducers 3, 4).
  static double sign(int pair) { return pair == 0 ? 1.0 : -1.0; }
  static int pair_of(int reducer) { return reducer < 2 ? 0 : 1; }
  double setting() const { return P_set_; }  ///< P_R + P_ct, Pa absolute
  double torque(int pair, double P) const { return sign(pair) * p_.displacement * (P - p_.P_R); }
  double regulator_flow(double P) const;

  struct PairEvaluation {
    double dP = 0.0;              ///< Pa/s
    double regulator_flow = 0.0;  ///< m^3/s
    double supply = 0.0, shaft = 0.0, regulator_loss = 0.0, leakage_loss = 0.0;  ///< W
  };
  /// One pair at pressure P with its two reducers turning at w1, w2 (rad/s).
  PairEvaluation evaluate(int pair, double P, double w1, double w2) const;
  /// The pressure at rest, where the regulator passes exactly the pair's leakage.
  double rest_pressure() const { return P_rest_; }
  /// Compression energy of one pair's line relative to the rest pressure, J.
  double stored_energy(double P) const { return line_stored_energy(p_.line, P, P_rest_); }
  const CountertorqueCircuitParameters& parameters() const { return p_; }
  double conductance() const { return G_; }  ///< G, m^3/s per Pa

 private:
  CountertorqueCircuitParameters p_;
  double P_set_ = 0.0, G_ = 0.0, P_rest_ = 0.0;
};

/// The one rule between the countertorque and the drive: the countertorque motors
/// are fed from the supply through a regulator, so P_ct (Pa over return) is at most
/// P_S - P_R. Empty when it holds; else the message (in psi, the scenario's unit),
/// which the scenario loader, Scenario::validate and the machine all give.
std::string countertorque_pressure_problem(double P_ct, double P_S, double P_R);

}  // namespace antservo::hydraulics

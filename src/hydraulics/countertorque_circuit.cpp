#include "hydraulics/countertorque_circuit.hpp"

#include <cmath>
#include <cstdio>

namespace antservo::hydraulics {

CountertorqueCircuit::CountertorqueCircuit(const CountertorqueCircuitParameters& p) : p_(p) {
  P_set_ = p_.P_R + p_.pressure;
  const double C = line_compliance(p_.line, P_set_);
  G_ = p_.regulator_time_constant > 0.0 ? C / p_.regulator_time_constant : 0.0;
  // At rest Q_g = 2 C_ct (P - P_R): P = P_set - (Q_max/G) atanh(2 C_ct (P - P_R)/Q_max),
  // a contraction (its slope 2 C_ct / G is tiny), iterated to rounding.
  P_rest_ = P_set_;
  if (G_ > 0.0 && p_.regulator_max_flow > 0.0)
    for (int k = 0; k < 50; ++k) {
      const double q = 2.0 * p_.motor_leakage * (P_rest_ - p_.P_R) / p_.regulator_max_flow;
      if (!(std::abs(q) < 1.0)) break;  // the regulator cannot pass the leakage: stays at P_set (validated elsewhere)
      const double next = P_set_ - p_.regulator_max_flow / G_ * std::atanh(q);
      if (next == P_rest_) break;
      P_rest_ = next;
    }
}

double CountertorqueCircuit::regulator_flow(double P) const {
  if (!(p_.regulator_max_flow > 0.0)) return 0.0;
  return p_.regulator_max_flow * std::tanh(G_ * (P_set_ - P) / p_.regulator_max_flow);
}

CountertorqueCircuit::PairEvaluation CountertorqueCircuit::evaluate(int pair, double P, double w1, double w2) const {
  PairEvaluation e;
  const double s = sign(pair), over = P - p_.P_R;
  const double motors = s * p_.displacement * (w1 + w2);  // flow the two motors draw
  const double leak = 2.0 * p_.motor_leakage * over;
  const double Q = regulator_flow(P);
  e.regulator_flow = Q;
  e.dP = (Q - motors - leak) / line_compliance(p_.line, P);
  e.supply = (Q > 0.0 ? p_.P_S * Q : p_.P_R * Q) - p_.P_R * (motors + leak);
  e.shaft = over * motors;
  e.regulator_loss = Q > 0.0 ? (p_.P_S - P) * Q : (P - p_.P_R) * (-Q);
  e.leakage_loss = over * leak;
  return e;
}

std::string countertorque_pressure_problem(double P_ct, double P_S, double P_R) {
  if (!std::isfinite(P_ct) || P_ct <= P_S - P_R) return "";
  constexpr double psi = 6894.757293168361;
  char b[256];
  std::snprintf(b, sizeof b,
                "countertorque pressure %.6g psi exceeds the supply over return %.6g psi: expected at most the supply over return "
                "(the countertorque motors are fed from the supply through a regulator)",
                P_ct / psi, (P_S - P_R) / psi);
  return b;
}

}  // namespace antservo::hydraulics

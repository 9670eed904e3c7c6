#include "hydraulics/fluid_power.hpp"

#include <algorithm>
#include <cmath>

namespace antservo::hydraulics {

double signed_sqrt_laminar(double p, double p_t) {
  const double a = std::abs(p);
  if (a >= p_t || p_t <= 0.0) return std::copysign(std::sqrt(a), p);
  const double r = std::sqrt(p_t);
  return 1.25 * p / r - p * p * p / (4.0 * p_t * p_t * r);
}

double signed_sqrt_laminar_slope(double p, double p_t) {
  const double a = std::abs(p);
  if (a >= p_t || p_t <= 0.0) return a > 0.0 ? 0.5 / std::sqrt(a) : INFINITY;
  const double r = std::sqrt(p_t);
  return 1.25 / r - 0.75 * p * p / (p_t * p_t * r);
}

double orifice_flow(double coefficient, double dP, double dP_laminar) {
  return coefficient * signed_sqrt_laminar(dP, dP_laminar);
}

double limit_current(double current, double limit) { return std::clamp(current, -limit, limit); }

PortFlows servovalve_flows(const ServovalveParameters& v, double current, double P_A, double P_B) {
  const double i = limit_current(current, v.current_limit);
  const double open = v.K_v * std::abs(i);
  PortFlows q;
  if (i >= 0.0) {
    q.Q_A = orifice_flow(open, v.P_S - P_A, v.dP_laminar);   // supply -> A
    q.Q_B = -orifice_flow(open, P_B - v.P_R, v.dP_laminar);  // B -> return
  } else {
    q.Q_A = -orifice_flow(open, P_A - v.P_R, v.dP_laminar);  // A -> return
    q.Q_B = orifice_flow(open, v.P_S - P_B, v.dP_laminar);   // supply -> B
  }
  return q;
}

double relief_flow(const LineParameters& l, double p) {
  if (l.relief_pressure <= 0.0 || p <= l.relief_pressure) return 0.0;
  return l.relief_conductance * (p - l.relief_pressure);
}

double cross_relief_flow(const LineParameters& l, double dP) {
  if (l.cross_relief_pressure <= 0.0) return 0.0;
  if (dP > l.cross_relief_pressure) return l.cross_relief_conductance * (dP - l.cross_relief_pressure);
  if (dP < -l.cross_relief_pressure) return l.cross_relief_conductance * (dP + l.cross_relief_pressure);
  return 0.0;
}

double makeup_flow(const LineParameters& l, double p) {
  if (l.makeup_conductance <= 0.0 || p >= l.makeup_pressure) return 0.0;
  return l.makeup_conductance * (l.makeup_pressure - p);
}

double effective_bulk_modulus(const EntrainedAir& air, double p) {
  if (air.fraction <= 0.0) return air.liquid_bulk_modulus;
  const double pa = p + air.p_atm - air.vapour_pressure;  // above vapour pressure, Pa
  const double p0 = air.p_atm - air.vapour_pressure;
  if (!(pa > 0.0)) return 0.0;
  const double a = air.fraction * std::pow(p0 / pa, 1.0 / air.polytropic_index);
  const double alpha = a / (a + 1.0 - air.fraction);
  return 1.0 / ((1.0 - alpha) / air.liquid_bulk_modulus + alpha / (air.polytropic_index * pa));
}

PressureRates line_pressure_rates(const LineParameters& l, double displacement, const PortFlows& q,
                                  double motor_rate, double P_A, double P_B) {
  if (l.air.fraction > 0.0) {  // each line's compliance at its own pressure
    LineParameters a = l, b = l;
    a.air.fraction = b.air.fraction = 0.0;
    a.bulk_modulus = effective_bulk_modulus(l.air, P_A);
    b.bulk_modulus = effective_bulk_modulus(l.air, P_B);
    return {line_pressure_rates(a, displacement, q, motor_rate, P_A, P_B).dP_A,
            line_pressure_rates(b, displacement, q, motor_rate, P_A, P_B).dP_B};
  }
  const double C_l = l.volume / l.bulk_modulus;
  const double leak = l.leakage * (P_A - P_B);
  const double motor = displacement * motor_rate;
  double QA = q.Q_A - motor - leak - relief_flow(l, P_A), QB = q.Q_B + motor + leak - relief_flow(l, P_B);
  if (l.cross_relief_pressure > 0.0 || l.makeup_conductance > 0.0) {  // (kept apart: the default's rounding unchanged)
    const double x = cross_relief_flow(l, P_A - P_B);
    QA += makeup_flow(l, P_A) - x;
    QB += makeup_flow(l, P_B) + x;
  }
  return {QA / C_l, QB / C_l};
}

}  // namespace antservo::hydraulics

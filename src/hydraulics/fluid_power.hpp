#pragma once
// Fluid-power physics of one antenna axis drive, as plain functions (no Simbody):
// the square-root orifice with a laminar region, the four-way critical-center
// servovalve on lines A and B, line compliance, cross-port leakage, the relief
// limit, the hydraulic motor. All SI: pressure Pa, flow m^3/s, displacement
// m^3/rad (all four motors together, referred to the motor shaft), torque N m.
// Pressures are absolute (PhysicalDrive holds the design's gauge values + 1 atm).
// The physics is that of docs/nonlinear-model.md; the linear model of
// Hill (1987) is its linearization (see calibration.hpp).

namespace antservo::hydraulics {

/// Signed square root with a C1 laminar region: sign(p) sqrt(|p|) for |p| >= p_t,
/// and (5/4) p / sqrt(p_t) - p^3 / (4 p_t^(5/2)) inside, which matches the value and
/// the slope at |p| = p_t and keeps the slope finite (5 / (4 sqrt(p_t))) at p = 0.
double signed_sqrt_laminar(double p, double p_t);
double signed_sqrt_laminar_slope(double p, double p_t);

/// Orifice Q = coefficient * signed_sqrt_laminar(dP, dP_laminar): flow reverses with the drop.
double orifice_flow(double coefficient, double dP, double dP_laminar);

struct ServovalveParameters {
  double K_v = 0.0;           ///< flow coefficient per metering edge, m^3/s / (A Pa^0.5)
  double current_limit = 0.0; ///< valve current limit (saturation), A
  double P_S = 0.0;           ///< supply pressure, Pa
  double P_R = 0.0;           ///< return pressure, Pa
  double dP_laminar = 0.0;    ///< drop below which an edge flow is laminar, Pa
  /// The supply-side check valve (in the pressure port): a supply edge passes no
  /// reverse flow, so a line driven above the supply pressure cannot push oil back
  /// into the supply (S_A, S_B >= 0). A kink at P_line = P_S, located as an event.
  bool supply_check = false;
};

struct PortFlows {
  double Q_A = 0.0;  ///< flow into line A, m^3/s
  double Q_B = 0.0;  ///< flow into line B, m^3/s
};

/// The flows through the valve's four metering edges, each positive in the direction
/// of its name (negative: the edge passes flow backwards, e.g. S_A < 0 when P_A > P_S
/// without the supply check valve).
struct ValveEdges {
  double S_A = 0.0;  ///< supply -> A, m^3/s
  double A_R = 0.0;  ///< A -> return
  double S_B = 0.0;  ///< supply -> B
  double B_R = 0.0;  ///< B -> return
  PortFlows ports() const { return {S_A - A_R, S_B - B_R}; }
  /// Port flows split by sign: inflow from the supply, outflow to return (the
  /// linearized valve, which has no edges of its own).
  static ValveEdges from_ports(const PortFlows& q) {
    return {q.Q_A > 0.0 ? q.Q_A : 0.0, q.Q_A < 0.0 ? -q.Q_A : 0.0, q.Q_B > 0.0 ? q.Q_B : 0.0, q.Q_B < 0.0 ? -q.Q_B : 0.0};
  }
};
ValveEdges servovalve_edges(const ServovalveParameters& v, double current, double P_A, double P_B);

/// Critical-center four-way valve: i > 0 opens supply -> A and B -> return,
/// i < 0 opens supply -> B and A -> return; each edge an orifice of opening
/// K_v |i|. The current is clamped to +-current_limit first.
PortFlows servovalve_flows(const ServovalveParameters& v, double current, double P_A, double P_B);

/// Clamps the valve current to its limit.
double limit_current(double current, double limit);

/// Oil with entrained (undissolved) air, for a pressure-dependent effective bulk
/// modulus. The mixture of liquid (bulk modulus beta_L) and air whose volume fraction
/// at atmospheric pressure is alpha_0, the air compressed polytropically
/// (P V^n = const), has at absolute pressure P
///     alpha(P) = a / (a + 1 - alpha_0),  a = alpha_0 (p_0 / (P - P_v))^(1/n),
///     1 / beta_e = (1 - alpha) / beta_L + alpha / (n (P - P_v)),
/// the lumped mixture model of the fluid-power texts (e.g. M. G. Rabie, Fluid Power
/// Engineering, McGraw-Hill 2009, sec. 2.4, with the air fraction there held at its
/// atmospheric value; the pressure-dependent fraction as surveyed by H. Gholizadeh,
/// R. Burton and G. Schoenau, "Fluid bulk modulus: a literature survey", Int. J.
/// Fluid Power 12(3), 2011). P_v (the vapour pressure, assumed 1 kPa) replaces
/// absolute zero: as P falls towards it the mixture becomes all gas, beta_e -> n (P -
/// P_v) -> 0, and a line emptied at a finite flow approaches P_v without reaching it.
/// Pressures are absolute (the machine's line pressures are); p_atm is the pressure
/// at which alpha_0 is given.
struct EntrainedAir {
  double fraction = 0.0;             ///< alpha_0 at atmospheric pressure (0: no air)
  double polytropic_index = 1.4;     ///< n: 1 isothermal (slow), 1.4 adiabatic (fast)
  double liquid_bulk_modulus = 0.0;  ///< beta_L, Pa
  double p_atm = 101325.0;           ///< Pa absolute: where the air fraction is alpha_0
  double vapour_pressure = 1000.0;   ///< P_v, Pa absolute (assumed: mineral oil's is well below)
};
/// beta_e at absolute pressure p (Pa); beta_L when there is no air.
double effective_bulk_modulus(const EntrainedAir& air, double p);

struct LineParameters {
  double volume = 0.0;        ///< oil volume of one line (A or B) with the motor chambers, m^3
  double bulk_modulus = 0.0;  ///< effective bulk modulus of oil and hose, Pa
  double leakage = 0.0;       ///< cross-port leakage coefficient C_L, m^3/s / Pa
  double relief_pressure = 0.0;     ///< relief setting, Pa (0: no relief valve)
  double relief_conductance = 0.0;  ///< relief flow per Pa above the setting, m^3/s / Pa
  /// Cross-port relief valves A->B and B->A: flow from the higher line to the lower
  /// once the difference exceeds the setting (the braking-pressure limit).
  double cross_relief_pressure = 0.0;     ///< differential setting, Pa (0: none)
  double cross_relief_conductance = 0.0;  ///< m^3/s / Pa above the setting
  /// Make-up (anti-cavitation) check valves from the return line into each line:
  /// flow into a line whose pressure falls below makeup_pressure (the return
  /// pressure less the cracking pressure).
  double makeup_pressure = 0.0;     ///< Pa; used when makeup_conductance > 0
  double makeup_conductance = 0.0;  ///< m^3/s / Pa below makeup_pressure (0: none)
  /// Entrained air (0: the bulk modulus is the constant bulk_modulus). See
  /// effective_bulk_modulus: with air the compliance rises as the pressure falls.
  EntrainedAir air;
};

/// Flow through a relief valve to return when p exceeds its setting.
double relief_flow(const LineParameters& l, double p);
/// Cross-port relief flow from A to B (negative: B to A), for dP = P_A - P_B.
double cross_relief_flow(const LineParameters& l, double dP);
/// Make-up check-valve flow into a line at pressure p (>= 0).
double makeup_flow(const LineParameters& l, double p);

struct PressureRates {
  double dP_A = 0.0;  ///< Pa/s
  double dP_B = 0.0;  ///< Pa/s
};

/// Every flow into or out of lines A and B, m^3/s, each positive in its named
/// direction: the valve's edges, the motor's displacement flow V w (out of A, into
/// B), leakage C_L (P_A - P_B) and cross-port relief (A -> B), relief to return and
/// make-up from return.
struct LineFlows {
  ValveEdges valve;
  double motor = 0.0, leakage = 0.0, cross_relief = 0.0;
  double relief_A = 0.0, relief_B = 0.0, makeup_A = 0.0, makeup_B = 0.0;
  double into_A() const { return valve.S_A - valve.A_R - motor - leakage - cross_relief - relief_A + makeup_A; }
  double into_B() const { return valve.S_B - valve.B_R + motor + leakage + cross_relief - relief_B + makeup_B; }
};
LineFlows line_flows(const LineParameters& l, double displacement, const ValveEdges& valve, double motor_rate, double P_A, double P_B);

/// Compliance of one line at absolute pressure p, volume / beta_e(p), m^3/Pa.
double line_compliance(const LineParameters& l, double p);
/// Line continuity from the flows: C_l(P) dP/dt = net inflow, for A and B.
PressureRates line_pressure_rates(const LineParameters& l, const LineFlows& f, double P_A, double P_B);

/// The power of each path of the drive circuit, W (absolute pressures): every path's
/// flow times its pressure drop, so each loss is >= 0 for a passive element.
///   supply            P_S (S_A + S_B) - P_R (A_R + B_R + relief - make-up): the power unit's net output
///   shaft             (P_A - P_B) V w: to the motors
///   valve_throttling  S_A (P_S - P_A) + A_R (P_A - P_R) + S_B (P_S - P_B) + B_R (P_B - P_R)
///   leakage           C_L (P_A - P_B)^2
///   relief_and_check  relief (P - P_R) + cross (P_A - P_B) + make-up (P_R - P)
/// and they close with the lines' stored energy: supply - shaft - losses = P_A into_A
/// + P_B into_B = d/dt [E(P_A) + E(P_B)] (line_stored_energy), an identity of the
/// paths that the integrated balance checks against the state.
struct HydraulicPowers {
  double supply = 0.0, shaft = 0.0, valve_throttling = 0.0, leakage = 0.0, relief_and_check = 0.0;
  double losses() const { return valve_throttling + leakage + relief_and_check; }
};
HydraulicPowers line_powers(const ServovalveParameters& v, const LineFlows& f, double P_A, double P_B);

/// Compression energy stored in one line between absolute pressures p_ref and p, J:
///   E = integral from p_ref to p of s C_l(s) ds,
/// the work p dV done on the oil, consistent with the continuity C_l(P) P' = Q (whose
/// product with P is dE/dt = P Q). Closed form (V / beta)(p^2 - p_ref^2)/2 without air;
/// with air by Gauss-Legendre quadrature in ln(s - P_v) (8 points per 0.5 of it),
/// which is smooth down to the vapour pressure.
double line_stored_energy(const LineParameters& l, double p, double p_ref);

/// Line continuity: C_l dP_A/dt = Q_A - V w - C_L (P_A - P_B) - relief(P_A) - Q_x + Q_mk(P_A),
/// and C_l dP_B/dt = Q_B + V w + C_L (P_A - P_B) - relief(P_B) + Q_x + Q_mk(P_B),
/// C_l = volume / bulk_modulus, w the motor rate relative to its housing (rad/s), V the
/// total displacement (m^3/rad), Q_x the cross-port relief flow A->B, Q_mk the make-up
/// flows. Each valve is a stiff linear conductance beyond its setting (a kink, located
/// as an event by the machine).
PressureRates line_pressure_rates(const LineParameters& l, double displacement, const PortFlows& q,
                                  double motor_rate, double P_A, double P_B);

/// Motor torque V (P_A - P_B), N m, acting on the rotor and, reversed, on the housing.
inline double motor_torque(double displacement, double P_A, double P_B) { return displacement * (P_A - P_B); }

}  // namespace antservo::hydraulics

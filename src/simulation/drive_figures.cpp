#include "simulation/drive_figures.hpp"

#include <cmath>
#include <string>
#include <cstdio>
#include <algorithm>

#include "hydraulics/countertorque_circuit.hpp"
#include "model/units.hpp"

namespace antservo::simulation {

std::vector<DriveFigure> drive_figures(const hydraulics::DriveDesign& d, const multibody::MachineParameters& p) {
  const hydraulics::DriveDesign def;
  const double psi = units::kPsiToPa, N = p.gear_ratio, to_axis_deg = units::kRadToDeg / N;
  const auto& pd = p.drive;
  const auto& ax = p.axis;
  auto chosen = [](double v, double dflt, const std::string& source) {
    return v == dflt ? source : std::string("scenario (drive key)");
  };
  const hydraulics::LinearizedDrive lin = hydraulics::linearize(pd, pd.calibration_rate);
  const double dP = pd.valve.P_S - pd.valve.P_R;
  const double torque = pd.displacement * dP;  // motor shaft, all four motors, full load pressure
  double J_rigid = ax.J_m + ax.J_B;
  for (double J : ax.J) J_rigid += J;
  std::vector<DriveFigure> f = {
      {"supply_pressure_psig", d.P_S / psi,
       chosen(d.P_S, def.P_S, "assumed: Hill (1987) gives the steady valve drop as 2000 to 2500 psi; 2300 psi supply")},
      {"return_pressure_psig", d.P_R / psi, chosen(d.P_R, def.P_R, "assumed: 50 psi")},
      {"bulk_modulus_psi", pd.line.bulk_modulus / psi,
       chosen(d.bulk_modulus, def.bulk_modulus, "Merritt, Hydraulic Control Systems (1967): 100 000 psi design value for oil with hoses")},
      {"displacement_m3_rad", pd.displacement, chosen(d.displacement, def.displacement, "assumed: 3.0e-5 m^3/rad, all four motors")},
      {"max_rate_deg_s", d.max_motor_rate * to_axis_deg,
       chosen(d.max_motor_rate, def.max_motor_rate, "assumed: 0.25 deg/s at rated current, no load")},
      {"rated_current_mA", pd.valve.current_limit * 1e3, chosen(d.rated_current, def.rated_current, "assumed: a 10 mA servovalve")},
      {"calibration_rate_deg_s", pd.calibration_rate * to_axis_deg,
       d.valve_damping_share > 0.0 ? std::string("derived: the rate at which the valve gives valve_damping_share of D")
                                   : chosen(d.operating_motor_rate, def.operating_motor_rate,
                                            "assumed: 2 motor rad/s, a sidereal tracking rate (0.004 deg/s)")},
      {"valve_damping_share", lin.valve_slope / lin.D,
       d.valve_damping_share > 0.0 ? std::string("scenario (drive.valve_damping_share)")
                                   : std::string("derived: the valve's slope at the calibration rate over D (the rest is leakage)")},
      {"line_volume_m3", pd.line.volume, "derived: 2 beta V^2 / (J_m omega_m^2), from Table 5's omega_m"},
      {"valve_flow_coefficient_m3_s_A_sqrtPa", pd.valve.K_v, "derived: the maximum rate at rated current with (P_S - P_R)/2 per edge"},
      {"valve_rated_flow_m3_s", pd.displacement * d.max_motor_rate, "derived: displacement x maximum rate"},
      {"leakage_coefficient_m3_s_Pa", pd.line.leakage, "derived: D - the valve's slope at the calibration rate, D = (D/C) C from Table 5"},
      {"D_over_C_1_s", lin.D_over_C, "Table 5 (Hill 1987), reproduced at the calibration rate"},
      {"motor_torque_at_supply_Nm", torque, "derived: V (P_S - P_R), all four motors at the motor shaft"},
      {"axis_torque_at_supply_Nm", torque * N, "derived: motor torque x gear ratio"},
      {"max_acceleration_deg_s2", torque / J_rigid * to_axis_deg,
       "derived: axis torque over the rigid axis inertia J_m + J_B + sum J_i (referred to the motor shaft)"},
  };
  const auto& L = pd.line;
  if (L.cross_relief_pressure > 0.0)
    f.push_back({"cross_relief_pressure_psid", L.cross_relief_pressure / psi,
                 chosen(d.cross_relief_pressure, def.cross_relief_pressure, "assumed: 2500 psi, about 10 % above the full load pressure")});
  if (L.makeup_conductance > 0.0)
    f.push_back({"makeup_cracking_pressure_psi", (pd.valve.P_R - L.makeup_pressure) / psi,
                 chosen(d.makeup_cracking_pressure, def.makeup_cracking_pressure, "assumed: 5 psi, a typical anti-cavitation check valve")});
  f.push_back({"supply_check_valve", pd.valve.supply_check ? 1.0 : 0.0,
               d.supply_check_valve ? std::string("assumed: a check valve in the pressure port (acts on the sqrt-orifice valve)")
                                    : std::string("scenario (drive.supply_check_valve)")});
  f.push_back({"air_fraction", L.air.fraction,
               chosen(d.air_fraction, def.air_fraction, "assumed: 0.5 % entrained air at atmospheric pressure (typical 0.1 % to 2 %)")});
  if (L.air.fraction > 0.0)
    f.push_back({"liquid_bulk_modulus_psi", L.air.liquid_bulk_modulus / psi,
                 "derived: the liquid (with hoses) whose mixture with the air has bulk_modulus at the mean pressure"});
  const auto& o = p.options;
  if (o.countertorque_pressure > 0.0 && !o.torque_bias) {
    const double Vct = multibody::countertorque_displacement(p);
    f.push_back({"countertorque_pressure_psid", o.countertorque_pressure / psi, "scenario (machine.countertorque_pressure, over return)"});
    f.push_back({"countertorque_displacement_m3_rad", Vct,
                 o.countertorque_displacement > 0.0 ? std::string("scenario (machine.countertorque_displacement)")
                                                    : std::string("assumed: equal to a drive motor's, V/4 (Bartos 1992: alike bent-axis motors)")});
    f.push_back({"countertorque_per_reducer_Nm", o.countertorque_pressure * Vct, "derived: P_ct V_ct at the motor shaft"});
    f.push_back({"countertorque_per_reducer_axis_Nm", o.countertorque_pressure * Vct * N, "derived: P_ct V_ct x gear ratio"});
    if (o.countertorque_on_circuit()) {
      const hydraulics::CountertorqueCircuit ct(multibody::countertorque_circuit_parameters(p));
      const auto& c = ct.parameters();
      f.push_back({"countertorque_regulator_max_flow_m3_s", c.regulator_max_flow,
                   o.countertorque_regulator_max_flow > 0.0 ? std::string("scenario (machine.countertorque_regulator_max_flow)")
                                                            : std::string("assumed: 4 V_ct x the rated motor rate (both pairs at full rate)")});
      f.push_back({"countertorque_regulator_time_constant_s", c.regulator_time_constant,
                   o.countertorque_regulator_time_constant == multibody::MachineOptions{}.countertorque_regulator_time_constant
                       ? std::string("assumed: 20 ms")
                       : std::string("scenario (machine.countertorque_regulator_time_constant)")});
      f.push_back({"countertorque_line_volume_m3", c.line.volume, "assumed: like one drive line"});
      f.push_back({"countertorque_motor_leakage_m3_s_Pa", c.motor_leakage, "assumed: like a drive motor, C_L/4"});
      f.push_back({"countertorque_rest_droop_psi", (ct.setting() - ct.rest_pressure()) / psi,
                   "derived: the regulator's droop passing two motors' leakage at rest"});
      const double q_full = 2.0 * c.displacement * d.max_motor_rate / c.regulator_max_flow;
      if (q_full < 1.0)
        f.push_back({"countertorque_full_rate_droop_psi", c.regulator_max_flow / ct.conductance() * std::atanh(q_full) / psi,
                     "derived: the droop at the maximum rate, (Q_max/G) atanh(2 V_ct w_max / Q_max), leakage aside"});
    }
  }
  if (o.friction) {
    const multibody::MachineOptions def_o;
    auto fr = [&](const std::string& key, double v, double dv, const char* what) {
      f.push_back({key, v, v == dv ? std::string("assumed: ") + what + " (multibody::MachineOptions::friction)" : std::string("scenario (machine.*_friction)")});
    };
    fr("motor_friction_coulomb_Nm", o.motor_friction.coulomb, def_o.motor_friction.coulomb, "1 % of a motor's torque at full load pressure");
    fr("motor_friction_breakaway_Nm", o.motor_friction.breakaway, def_o.motor_friction.breakaway, "1.5 x the Coulomb torque");
    fr("motor_friction_stribeck_rate_rad_s", o.motor_friction.stribeck_rate, def_o.motor_friction.stribeck_rate, "0.5 motor rad/s");
    fr("motor_friction_viscous_Nm_s_rad", o.motor_friction.viscous, def_o.motor_friction.viscous, "0.25 N m at 125 motor rad/s");
    fr("bearing_friction_coulomb_axis_Nm", o.bearing_friction.coulomb, def_o.bearing_friction.coulomb, "2e4 N-m at the axis");
    fr("bearing_friction_breakaway_axis_Nm", o.bearing_friction.breakaway, def_o.bearing_friction.breakaway, "1.5 x the Coulomb torque");
    fr("bearing_friction_stribeck_rate_deg_s", o.bearing_friction.stribeck_rate * units::kRadToDeg,
       def_o.bearing_friction.stribeck_rate * units::kRadToDeg, "0.001 deg/s at the axis");
  }
  if (pd.line.relief_pressure > 0.0) f.push_back({"relief_pressure_psig", d.relief_pressure / psi, "scenario (drive.relief_pressure)"});
  return f;
}

std::vector<DriveFigure> position_loop_figures(const multibody::MachineParameters& p) {
  using S = control::PositionLoopSettings;
  const S& l = p.options.position_loop;
  std::vector<DriveFigure> f;
  const double to_axis_deg = units::kRadToDeg / p.gear_ratio;
  const std::string key = "scenario (machine.position_loop.";
  if (l.position_loop()) {
    f.push_back({"type_pi", l.integrates() ? 1.0 : 0.0, key + "type: " + S::name(l.type) + ")"});
    f.push_back({"sensor_autocollimator", l.sensor == S::Sensor::Autocollimator ? 1.0 : 0.0, key + "sensor: " + S::name(l.sensor) + ")"});
    f.push_back({"kp_1_s", l.kp, key + "kp)"});
    if (l.integrates()) {
      f.push_back({"ki_1_s2", l.ki, key + "ki)"});
      f.push_back({"integral_zero_rad_s", l.ki / l.kp, "derived: ki/kp, the PI's zero"});
    }
    f.push_back({"anti_windup_" + std::string(S::name(l.anti_windup)), 1.0,
                 key + "anti_windup; default none: the loop as written, windup and all)"});
    if (l.anti_windup == S::AntiWindup::BackCalculation || l.switches_modes())
      f.push_back({"tracking_gain_1_s", l.effective_tracking_gain(),
                   l.tracking_gain > 0.0 ? key + "tracking_gain)" : std::string("assumed: kp (the integrator tracks at the loop's own rate)")});
    if (l.switches_modes()) {
      f.push_back({"slew_threshold_mdeg", l.slew_threshold * to_axis_deg * 1e3, key + "slew_threshold)"});
      f.push_back({"track_threshold_mdeg", l.track_threshold * to_axis_deg * 1e3, key + "track_threshold)"});
    }
  }
  if (l.rate_limit > 0.0) f.push_back({"rate_limit_deg_s", l.rate_limit * to_axis_deg, key + "rate_limit)"});
  if (l.accel_limit > 0.0) {
    f.push_back({"accel_limit_deg_s2", l.accel_limit * to_axis_deg, key + "accel_limit)"});
    f.push_back({"accel_tracking_rate_1_s", l.accel_tracking_rate,
                 l.accel_tracking_rate == S{}.accel_tracking_rate ? std::string("assumed: 50 1/s, well above a position loop of about 1/s")
                                                                 : key + "accel_tracking_rate)"});
  }
  return f;
}

std::vector<std::string> command_warnings(const Scenario& sc, const multibody::MachineParameters& p) {
  std::vector<std::string> out;
  const double to_axis_deg = units::kRadToDeg / p.gear_ratio;
  const auto fmt = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.3g", v);
    return std::string(b);
  };
  const double T = sc.simulation.duration;
  double peak_rate = 0.0;  // axis deg/s
  for (int i = 0; i <= 20000; ++i) {
    const double t = T * i / 20000.0;
    peak_rate = std::max(peak_rate, std::abs(sc.position_command ? sc.command.derivative(t) : sc.command(t)));
  }
  const double drive_rate = sc.drive.max_motor_rate * to_axis_deg;
  const std::string what = sc.position_command ? "the position command moves at up to " : "the rate command asks up to ";
  if (peak_rate > drive_rate * (1.0 + 1e-9))
    out.push_back(what + fmt(peak_rate) + " deg/s, more than the drive passes at rated current with no load (" + fmt(drive_rate) +
                  " deg/s, drive.max_rate_deg_s): the axis cannot follow the command");
  const auto& l = p.options.position_loop;
  if (sc.position_command && l.position_loop()) {
    if (l.rate_limit > 0.0 && peak_rate > l.rate_limit * to_axis_deg * (1.0 + 1e-9))
      out.push_back("the position command moves at up to " + fmt(peak_rate) + " deg/s, more than the position loop's rate limit (" +
                    fmt(l.rate_limit * to_axis_deg) + " deg/s, machine.position_loop.rate_limit): the loop cannot follow it");
    if (l.accel_limit > 0.0 && sc.command.kind == Profile::Kind::Slew && sc.command.max_accel > l.accel_limit * to_axis_deg * (1.0 + 1e-9))
      out.push_back("the slew accelerates at " + fmt(sc.command.max_accel) + " deg/s^2 (command.max_accel), more than the position loop's "
                    "acceleration limit (" + fmt(l.accel_limit * to_axis_deg) +
                    " deg/s^2, machine.position_loop.accel_limit): the loop lags the trajectory, and the overshoot includes that lag");
  }
  return out;
}

}  // namespace antservo::simulation

#include "simulation/drive_figures.hpp"

#include <cmath>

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
      {"supply_pressure_psi", pd.valve.P_S / psi,
       chosen(d.P_S, def.P_S, "assumed: Hill (1987) gives the steady valve drop as 2000 to 2500 psi; 2300 psi supply")},
      {"return_pressure_psi", pd.valve.P_R / psi, chosen(d.P_R, def.P_R, "assumed: 50 psi")},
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
  if (pd.line.relief_pressure > 0.0) f.push_back({"relief_pressure_psi", pd.line.relief_pressure / psi, "scenario (drive.relief_pressure)"});
  return f;
}

}  // namespace antservo::simulation

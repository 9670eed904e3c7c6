#include "simulation/output_table.hpp"

#include <cmath>

#include <ostream>
#include <stdexcept>

#include "model/units.hpp"

namespace antservo::simulation {

namespace {
using Row = SampleRow;
double axis_deg(const Row& r, double motor) { return motor * units::kRadToDeg / r.gear_ratio; }

std::vector<TimeSeriesColumn> make_columns() {
  std::vector<TimeSeriesColumn> c = {
      {"time_s", "s", "simulated time", [](const Row& r) { return r.sample.time; }},
      {"rate_command_deg_s", "deg/s at the axis", "the rate the loop is asked for", [](const Row& r) { return axis_deg(r, r.sample.rate_command); }},
      {"tachometer_deg_s", "deg/s at the axis", "mean motor rate relative to the housing, over the gear ratio",
       [](const Row& r) { return axis_deg(r, r.sample.tachometer); }},
      {"encoder_rate_deg_s", "deg/s at the axis", "bullgear rate relative to the alidade", [](const Row& r) { return axis_deg(r, r.sample.encoder_rate); }},
      {"autocollimator_rate_deg_s", "deg/s at the axis", "RF-axis rate a0 theta_B' + sum a_i theta_i'",
       [](const Row& r) { return axis_deg(r, r.sample.autocollimator_rate); }},
      {"position_command_deg", "deg at the axis", "position command (the integral of the rate command for rate scenarios)",
       [](const Row& r) { return axis_deg(r, r.sample.position_command); }},
      {"encoder_error_mdeg", "mdeg at the axis", "position command minus encoder angle", [](const Row& r) { return r.run.encoder_error_mdeg(r.sample); }},
      {"autocollimator_error_mdeg", "mdeg at the axis", "position command minus autocollimator angle",
       [](const Row& r) { return r.run.autocollimator_error_mdeg(r.sample); }},
      {"P_A_psia", "psia", "line A pressure, absolute", [](const Row& r) { return r.sample.P_A / units::kPsiToPa; }},
      {"P_B_psia", "psia", "line B pressure, absolute", [](const Row& r) { return r.sample.P_B / units::kPsiToPa; }},
      {"valve_current_mA", "mA", "valve current after the limit", [](const Row& r) { return r.sample.valve_current * 1e3; }},
      {"valve_saturated", "1", "1 while the current demand exceeds the limit", [](const Row& r) { return r.sample.saturated ? 1.0 : 0.0; }},
  };
  auto per_mesh = [&](const char* prefix, const char* suffix, const char* unit, const char* what, auto get) {
    for (int k = 0; k < 4; ++k)
      c.push_back({std::string(prefix) + std::to_string(k + 1) + suffix, unit, std::string(what) + " of reducer " + std::to_string(k + 1),
                   [k, get](const Row& r) { return get(r.sample, k); }});
  };
  per_mesh("mesh", "_deflection_mrad", "motor mrad", "output-mesh deflection",
           [](const multibody::MachineSample& s, int k) { return s.mesh_deflection[static_cast<std::size_t>(k)] * 1e3; });
  per_mesh("mesh", "_contact", "1", "output-mesh contact (-1, 0 open, +1)",
           [](const multibody::MachineSample& s, int k) { return static_cast<double>(s.mesh_contact[static_cast<std::size_t>(k)]); });
  per_mesh("mesh", "_torque_Nm", "N m at the motor shaft", "output-mesh torque",
           [](const multibody::MachineSample& s, int k) { return s.mesh_torque[static_cast<std::size_t>(k)]; });
  per_mesh("countertorque", "_Nm", "N m at the motor shaft", "countertorque",
           [](const multibody::MachineSample& s, int k) { return s.countertorque[static_cast<std::size_t>(k)]; });
  per_mesh("control_mesh", "_deflection_mrad", "motor mrad", "control-motor mesh deflection (rotor - reducer)",
           [](const multibody::MachineSample& s, int k) { return s.control_mesh_deflection[static_cast<std::size_t>(k)] * 1e3; });
  c.push_back({"wind_torque_axis_Nm", "N m at the axis", "wind torque", [](const Row& r) { return r.sample.wind_torque * r.gear_ratio; }});
  c.push_back({"energy_residual_J", "J", "mechanical energy balance residual since the first row",
               [](const Row& r) { return r.run.energy_residual(r.sample); }});
  c.push_back({"P_ct1_psia", "psia", "countertorque pair 1 (reducers 1, 2) line pressure, absolute (0: ideal countertorque)",
               [](const Row& r) { return r.sample.P_ct[0] / units::kPsiToPa; }});
  c.push_back({"P_ct2_psia", "psia", "countertorque pair 2 (reducers 3, 4) line pressure, absolute (0: ideal countertorque)",
               [](const Row& r) { return r.sample.P_ct[1] / units::kPsiToPa; }});
  c.push_back({"ct_regulator1_flow_L_min", "L/min", "countertorque pair 1's regulator flow (+ from supply, - relieved to return)",
               [](const Row& r) { return r.sample.ct_regulator_flow[0] * 6e4; }});
  c.push_back({"ct_regulator2_flow_L_min", "L/min", "countertorque pair 2's regulator flow (+ from supply, - relieved to return)",
               [](const Row& r) { return r.sample.ct_regulator_flow[1] * 6e4; }});
  c.push_back({"supply_power_kW", "kW", "the power units' net hydraulic output P_S Q_S - P_R Q_R (drive valve and countertorque regulators)",
               [](const Row& r) { return r.sample.supply_power * 1e-3; }});
  c.push_back({"heat_kW", "kW", "heat into the oil: valve throttling, leakage, relief and check valves, countertorque circuit",
               [](const Row& r) { return r.sample.heat_power * 1e-3; }});
  c.push_back({"friction_stuck_joints", "1", "friction joints stuck at rest (the four motors and the axis bearing; 0 without friction)",
               [](const Row& r) { return static_cast<double>(r.sample.stuck_joints); }});
  c.push_back({"hydraulic_residual_J", "J", "hydraulic energy balance residual since the first row",
               [](const Row& r) { return r.run.hydraulic_residual(r.sample); }});
  c.push_back({"valve_current_demand_mA", "mA", "the rate loop's current demand before the valve's limit (above the limit: saturated)",
               [](const Row& r) { return r.sample.valve_current_demand * 1e3; }});
  c.push_back({"loop_integrator_deg_s", "deg/s", "the position loop's integrator x_I at the axis (0 for a P loop)",
               [](const Row& r) { return axis_deg(r, r.sample.loop_integrator); }});
  c.push_back({"loop_tracking", "1", "the position loop's mode: 1 track, 0 slew (control/position_loop.hpp)",
               [](const Row& r) { return r.sample.loop_tracking ? 1.0 : 0.0; }});
  return c;
}

std::vector<SummaryField> make_fields() {
  using K = SummaryField::Kind;
  using S = RunSummary;
  // A field of the summary as the table's getter: a number, a count, a flag or an optional number.
  // A figure that is not a number (a line's stored energy below the oil's vapour
  // pressure, during cavitation) is written as null (an empty cell), never as nan.
  auto number = [](auto S::*m) {
    return [m](const S& s) { return std::isfinite(s.*m) ? std::optional<double>(s.*m) : std::nullopt; };
  };
  auto flag = [](bool S::*m) { return [m](const S& s) { return std::optional<double>(s.*m ? 1.0 : 0.0); }; };
  auto optional = [](std::optional<double> S::*m) { return [m](const S& s) { return s.*m; }; };
  return {
      {"peak_encoder_error_mdeg", K::Number, number(&S::peak_encoder_error_mdeg)},
      {"rms_encoder_error_mdeg", K::Number, number(&S::rms_encoder_error_mdeg)},
      {"peak_autocollimator_error_mdeg", K::Number, number(&S::peak_autocollimator_error_mdeg)},
      {"rms_autocollimator_error_mdeg", K::Number, number(&S::rms_autocollimator_error_mdeg)},
      {"rate_settling_time_s", K::OptionalNumber, optional(&S::rate_settling_time_s)},
      {"peak_pressure_psig", K::Number, number(&S::peak_pressure_psig)},
      {"peak_load_pressure_psid", K::Number, number(&S::peak_load_pressure_psid)},
      {"peak_valve_current_mA", K::Number, number(&S::peak_valve_current_mA)},
      {"valve_current_limit_mA", K::Number, number(&S::valve_current_limit_mA)},
      {"time_in_saturation_s", K::Number, number(&S::time_in_saturation_s)},
      {"saturation_entries", K::Integer, number(&S::saturation_entries)},
      {"backlash_openings", K::Integer, number(&S::backlash_openings)},
      {"backlash_closings", K::Integer, number(&S::backlash_closings)},
      {"control_mesh_openings", K::Integer, number(&S::control_mesh_openings)},
      {"events_located", K::Boolean, flag(&S::events_located)},
      {"first_backlash_opening_s", K::OptionalNumber, optional(&S::first_backlash_opening_s)},
      {"meshes.time_open_s", K::Number, number(&S::meshes_time_open_s)},
      {"meshes.min_load_margin_Nm", K::OptionalNumber, optional(&S::meshes_min_load_margin_Nm)},
      {"meshes.openings_after_settle", K::Integer, number(&S::meshes_openings_after_settle)},
      {"warnings_count", K::Integer, number(&S::warnings_count)},
      {"stayed_linear", K::Boolean, [](const S& s) { return s.stayed_linear ? std::optional<double>(*s.stayed_linear ? 1.0 : 0.0) : std::nullopt; }},
      {"linearity.deviation_tachometer", K::OptionalNumber, optional(&S::linear_deviation_tachometer)},
      {"linearity.deviation_encoder", K::OptionalNumber, optional(&S::linear_deviation_encoder)},
      {"linearity.deviation_autocollimator", K::OptionalNumber, optional(&S::linear_deviation_autocollimator)},
      {"linearity.threshold", K::Number, number(&S::linearity_threshold)},
      {"energy_residual_J", K::Number, number(&S::energy_residual_J)},
      {"energy_throughput_J", K::Number, number(&S::energy_throughput_J)},
      {"energy_residual_relative", K::Number, number(&S::energy_residual_relative)},
      // a dotted name is a field of a nested object in summary.json ("hydraulics": {...})
      {"hydraulics.min_pressure_psia", K::Number, number(&S::min_pressure_psia)},
      {"hydraulics.max_pressure_psia", K::Number, number(&S::max_pressure_psia)},
      {"hydraulics.cavitation_time_s", K::Number, number(&S::cavitation_time_s)},
      {"hydraulics.check_valve_flow_time_s", K::Number, number(&S::check_valve_flow_time_s)},
      {"hydraulics.relief_time_s", K::Number, number(&S::relief_time_s)},
      {"energy.supply_J", K::Number, number(&S::supply_J)},
      {"energy.shaft_work_J", K::Number, number(&S::shaft_work_J)},
      {"energy.losses_J.valve_throttling", K::Number, number(&S::loss_valve_throttling_J)},
      {"energy.losses_J.leakage", K::Number, number(&S::loss_leakage_J)},
      {"energy.losses_J.relief_and_check", K::Number, number(&S::loss_relief_and_check_J)},
      {"energy.losses_J.countertorque", K::Number, number(&S::loss_countertorque_J)},
      {"energy.losses_J.friction", K::Number, number(&S::loss_friction_J)},
      {"energy.stored_change_J", K::Number, number(&S::stored_change_J)},
      {"energy.hydraulic_residual_J", K::Number, number(&S::hydraulic_residual_J)},
      {"energy.hydraulic_residual_relative", K::Number, number(&S::hydraulic_residual_relative)},
      {"energy.mechanical_residual_relative", K::Number, number(&S::energy_residual_relative)},
      {"power.peak_supply_kW", K::Number, number(&S::peak_supply_kW)},
      {"power.mean_supply_kW", K::Number, number(&S::mean_supply_kW)},
      {"power.heat_kW", K::Number, number(&S::heat_kW)},
      {"tracking.error_oscillation_mdeg", K::Number, number(&S::error_oscillation_mdeg)},
      {"tracking.error_period_s", K::OptionalNumber, optional(&S::error_period_s)},
      {"tracking.stuck_fraction", K::Number, number(&S::stuck_fraction)},
      {"pointing.encoder_rms_mdeg", K::Number, number(&S::pointing_encoder_rms_mdeg)},
      {"pointing.rf_rms_mdeg", K::Number, number(&S::pointing_rf_rms_mdeg)},
      {"pointing.encoder_peak_mdeg", K::Number, number(&S::pointing_encoder_peak_mdeg)},
      {"pointing.rf_peak_mdeg", K::Number, number(&S::pointing_rf_peak_mdeg)},
      {"pointing.encoder_rms_linear_mdeg", K::OptionalNumber, optional(&S::pointing_encoder_rms_linear_mdeg)},
      {"pointing.rf_rms_linear_mdeg", K::OptionalNumber, optional(&S::pointing_rf_rms_linear_mdeg)},
      {"wind.peak_axis_Nm", K::Number, number(&S::wind_peak_axis_Nm)},
      {"countertorque.hand_pressure_psi", K::OptionalNumber, optional(&S::countertorque_hand_pressure_psi)},
      {"countertorque.regulator_flow_L_min", K::Number, number(&S::countertorque_flow_L_min)},
      {"countertorque.mean_mesh_load_Nm", K::Number, number(&S::mean_mesh_load_Nm)},
      {"slew.overshoot_mdeg", K::OptionalNumber, optional(&S::slew_overshoot_mdeg)},
      {"slew.settling_time_s", K::OptionalNumber, optional(&S::slew_settling_time_s)},
      {"slew.peak_accel_deg_s2", K::OptionalNumber, optional(&S::slew_peak_accel_deg_s2)},
      {"slew.command_end_s", K::OptionalNumber, optional(&S::slew_command_end_s)},
      {"slew.slew_mode_time_s", K::OptionalNumber, optional(&S::slew_mode_time_s)},
  };
}
}  // namespace

const std::vector<TimeSeriesColumn>& timeseries_columns() {
  static const std::vector<TimeSeriesColumn> columns = make_columns();
  return columns;
}

std::string timeseries_header() {
  std::string h;
  for (const auto& c : timeseries_columns()) h += (h.empty() ? "" : ",") + c.name;
  return h;
}

void write_timeseries_row(std::ostream& os, const SampleRow& row) {
  bool first = true;
  for (const auto& c : timeseries_columns()) {
    if (!first) os << ',';
    first = false;
    os << c.value(row);
  }
}

int timeseries_column(const std::string& name) {
  const auto& cs = timeseries_columns();
  for (std::size_t i = 0; i < cs.size(); ++i)
    if (cs[i].name == name) return static_cast<int>(i) + 1;
  throw std::out_of_range("no time-series column '" + name + "'");
}

const std::vector<SummaryField>& summary_fields() {
  static const std::vector<SummaryField> fields = make_fields();
  return fields;
}

const SummaryField& summary_field(const std::string& name) {
  for (const auto& f : summary_fields())
    if (f.name == name) return f;
  throw std::out_of_range("no summary field '" + name + "'");
}

}  // namespace antservo::simulation

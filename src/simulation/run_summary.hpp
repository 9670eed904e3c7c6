#pragma once
// What a user reads off a whole run of a scenario, in the units users read (mdeg and
// deg/s at the axis, psi, mA, J): accumulated sample by sample as the run goes, then
// finished with the run's result (event counts, integrator statistics). Used by
// `antservo simulate` (summary.json) and `antservo sweep` (one row per run).
#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "multibody/axis_machine.hpp"
#include "simulation/scenario.hpp"
#include "simulation/simulate.hpp"

namespace antservo::simulation {

struct RunSummary {
  bool completed = false;
  double end_time_s = 0.0;
  double peak_encoder_error_mdeg = 0.0, rms_encoder_error_mdeg = 0.0;
  double peak_autocollimator_error_mdeg = 0.0, rms_autocollimator_error_mdeg = 0.0;
  /// The last time the encoder rate is outside +-2 % of the largest rate the scenario
  /// asks for around its final value (the mean over the last tenth of the run); the
  /// loop is type 0, so the band is centred on where the rate settles (0.976 of a
  /// commanded rate), not on the command. Unset when no rate is asked, or when the
  /// rate is outside the band at the end of the run (it never settled).
  std::optional<double> rate_settling_time_s;
  /// The highest line pressure (gauge) and the highest |P_A - P_B| (a differential).
  double peak_pressure_psig = 0.0, peak_load_pressure_psid = 0.0;
  double peak_valve_current_mA = 0.0, valve_current_limit_mA = 0.0;
  double time_in_saturation_s = 0.0;
  int saturation_entries = 0, backlash_openings = 0, backlash_closings = 0;
  int control_mesh_openings = 0;  ///< the control-motor meshes' openings (0 without them)
  std::optional<double> first_backlash_opening_s;
  /// The output meshes after metrics.settle_time_s (issue 20): the longest time any
  /// one mesh was out of contact (between located openings and closings, s), the
  /// smallest mesh-load margin min over t of (T_ct - |T_gear|/4) (motor N-m: the
  /// countertorque per reducer less a quarter of the gear's load, the meshes' torques
  /// summed; sampled at the output rows; below 0 where the load undoes the preload),
  /// and the openings counted after the settling time.
  double meshes_time_open_s = 0.0;
  /// What the command asks that the machine cannot give (simulation::command_warnings).
  std::vector<std::string> warnings;
  int warnings_count = 0;
  std::optional<double> meshes_min_load_margin_Nm;
  int meshes_openings_after_settle = 0;
  bool events_located = false;
  /// For a step input alone (a rate or position step, or a wind step, nothing else
  /// moving): the deviation from the linear model's response to the same step, by
  /// output (tachometer, encoder, autocollimator), max |machine - linear| /
  /// max |linear| (studies/envelope.hpp: the report's closed loop, by exact
  /// discretization), and stayed_linear: every deviation within linearity_threshold.
  /// Unset for other inputs.
  std::optional<double> linear_deviation_tachometer, linear_deviation_encoder, linear_deviation_autocollimator;
  double linearity_threshold = 0.01;
  std::optional<bool> stayed_linear;
  /// The mechanical balance's worst residual, its throughput and their ratio (over
  /// max(throughput, 1 J)).
  double energy_residual_J = 0.0, energy_throughput_J = 0.0, energy_residual_relative = 0.0;
  /// The hydraulic energy balance (hydraulics/fluid_power.hpp: line_powers;
  /// countertorque_circuit.hpp), J over the run: supply = shaft work + losses +
  /// stored change + residual; the residual relative to the integral of |supply power|.
  double supply_J = 0.0, shaft_work_J = 0.0, stored_change_J = 0.0;
  double loss_valve_throttling_J = 0.0, loss_leakage_J = 0.0, loss_relief_and_check_J = 0.0, loss_countertorque_J = 0.0;
  double loss_friction_J = 0.0;  ///< motor and bearing friction (mechanical: not in the hydraulic balance, in the mechanical one)
  double hydraulic_residual_J = 0.0, hydraulic_residual_relative = 0.0;
  /// Supply power: its peak and mean over the run; heat: the mean of every hydraulic loss, kW.
  double peak_supply_kW = 0.0, mean_supply_kW = 0.0, heat_kW = 0.0;
  /// The encoder error over the second half of the run (where a loop has settled or
  /// hunts): half its peak-to-peak, mdeg, and the period of its oscillation about its
  /// mean, s (from the mean crossings: unset with fewer than five, two periods), and
  /// the fraction of that time with any friction joint stuck.
  double error_oscillation_mdeg = 0.0, stuck_fraction = 0.0;
  std::optional<double> error_period_s;
  /// Pointing error (command minus angle, mdeg at the axis) from the scenario's
  /// pointing.settle_time_s on: rms and peak at the encoder and the RF axis
  /// (autocollimator); and, for a gust, the linear model's spectral rms
  /// (studies/pointing.hpp), set by the caller.
  double pointing_encoder_rms_mdeg = 0.0, pointing_rf_rms_mdeg = 0.0, pointing_encoder_peak_mdeg = 0.0, pointing_rf_peak_mdeg = 0.0;
  std::optional<double> pointing_encoder_rms_linear_mdeg, pointing_rf_rms_linear_mdeg;
  /// A position command's move, at the encoder (unset for a rate command):
  /// overshoot: how far the encoder passes the final command in the direction of the
  /// move, mdeg (0 when it never does); settling time: from the end of the commanded
  /// motion (the last sample where the command changes) to the first sample after
  /// which |encoder error| stays within 1 mdeg, s (0 when already within it; unset
  /// when the error is outside 1 mdeg at the end of the run: it never settled); peak
  /// acceleration: the largest |change of encoder rate| over an output interval,
  /// deg/s^2 at the axis (the structure's ringing above the output rate averages
  /// out); the time the position loop spent in slew mode, s.
  std::optional<double> slew_overshoot_mdeg, slew_settling_time_s, slew_peak_accel_deg_s2, slew_command_end_s, slew_mode_time_s;
  /// The wind and the countertorque's cost: the largest |wind torque| at the axis,
  /// N-m (0 without wind); the countertorque pressure a hand check asks to keep every
  /// mesh preloaded under it, P = T_peak / (4 V_ct N) over return, psi (unset
  /// without wind: the meshes unload when the wind exceeds the four reducers'
  /// countertorque 4 T_ct N at the axis); the mean flow through the countertorque
  /// regulators, L/min (|pair 1| + |pair 2|; 0 with the ideal countertorque); the mean
  /// mesh load, the time mean of the four output meshes' mean |torque|, N-m at the
  /// motor shaft.
  double wind_peak_axis_Nm = 0.0, countertorque_flow_L_min = 0.0, mean_mesh_load_Nm = 0.0;
  std::optional<double> countertorque_hand_pressure_psi;
  /// Line pressures, absolute, psia; and the time any line spends
  /// within 1 psi of vapour pressure, any make-up valve passes flow, and any relief
  /// valve (to return or cross-port) passes flow, s (from the samples).
  double min_pressure_psia = 0.0, max_pressure_psia = 0.0;
  double cavitation_time_s = 0.0, check_valve_flow_time_s = 0.0, relief_time_s = 0.0;
};

class RunSummarizer {
 public:
  RunSummarizer(const Scenario& scenario, const multibody::MachineParameters& params);
  void add(const multibody::MachineSample& s);
  RunSummary finish(const SimulationResult& result) const;

  /// Position errors of a sample, command minus angle, mdeg at the axis.
  double encoder_error_mdeg(const multibody::MachineSample& s) const;
  double autocollimator_error_mdeg(const multibody::MachineSample& s) const;
  /// Energy residual against the run's first sample (zero before any), J.
  double energy_residual(const multibody::MachineSample& s) const;
  /// Hydraulic energy residual against the run's first sample (zero before any), J.
  double hydraulic_residual(const multibody::MachineSample& s) const;

 private:
  const Scenario& sc_;
  double N_, to_mdeg_, current_limit_;
  bool have_first_ = false;
  multibody::MachineSample first_;
  long n_ = 0;
  double peak_enc_ = 0, sum2_enc_ = 0, peak_ac_ = 0, sum2_ac_ = 0;
  double peak_pressure_ = 0, peak_load_pressure_ = 0, peak_current_ = 0;
  multibody::MachineSample last_;
  double worst_hydraulic_residual_ = 0, peak_supply_ = 0;
  double time_saturated_ = 0, max_rate_asked_ = 0, last_time_ = 0, worst_residual_ = 0, throughput_ = 0;
  bool prev_saturated_ = false;
  hydraulics::LineParameters line_;
  double min_p_ = 1e300, max_p_ = -1e300;  // absolute Pa
  double cavitation_ = 0, check_flow_ = 0, relief_ = 0;
  bool prev_cavitating_ = false, prev_check_ = false, prev_relief_ = false;
  std::vector<std::pair<double, double>> encoder_rates_;  // (t, motor rad/s)
  std::vector<std::pair<double, double>> encoder_errors_;  // (t, mdeg)
  std::vector<char> stuck_;  // any friction joint stuck, per sample
  std::vector<double> encoder_angles_;  // motor rad, per sample (position commands)
  double command_end_ = 0.0, first_command_ = 0.0, peak_accel_ = 0.0, slew_mode_time_ = 0.0;
  bool prev_slewing_ = false;
  std::array<double, 4> mesh_sign_{{1.0, 1.0, 1.0, 1.0}}, mesh_margin_{{1e300, 1e300, 1e300, 1e300}};
  std::array<bool, 4> mesh_open_at_start_{};
  bool have_margin_ = false;
  std::array<bool, 4> mesh_open_sampled_{};
  std::array<double, 4> mesh_open_time_sampled_{};
  double V_ct_ = 0.0, wind_peak_ = 0.0, ct_flow_sum_ = 0.0, mesh_load_sum_ = 0.0;
  std::vector<std::string> warnings_;  ///< command_warnings, at construction
  double p_n_ = 0, p_enc2_ = 0, p_rf2_ = 0, p_enc_peak_ = 0, p_rf_peak_ = 0;  // pointing, after the settling time
};

}  // namespace antservo::simulation

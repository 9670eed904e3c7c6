#include "simulation/run_summary.hpp"

#include "simulation/drive_figures.hpp"

#include <algorithm>
#include <cmath>

#include "model/units.hpp"

namespace antservo::simulation {

RunSummarizer::RunSummarizer(const Scenario& scenario, const multibody::MachineParameters& params)
    : sc_(scenario),
      N_(params.gear_ratio),
      to_mdeg_(units::kRadToMdeg / params.gear_ratio),
      current_limit_(params.drive.valve.current_limit),
      line_(params.drive.line),
      V_ct_(multibody::countertorque_displacement(params)),
      warnings_(command_warnings(scenario, params)) {}

double RunSummarizer::encoder_error_mdeg(const multibody::MachineSample& s) const {
  return (s.position_command - s.encoder_angle) * to_mdeg_;
}

double RunSummarizer::autocollimator_error_mdeg(const multibody::MachineSample& s) const {
  return (s.position_command - s.autocollimator_angle) * to_mdeg_;
}

double RunSummarizer::energy_residual(const multibody::MachineSample& s) const {
  return have_first_ ? s.energy_residual(first_) : 0.0;
}

double RunSummarizer::hydraulic_residual(const multibody::MachineSample& s) const {
  return have_first_ ? s.hydraulic_residual(first_) : 0.0;
}

void RunSummarizer::add(const multibody::MachineSample& s) {
  if (!have_first_) {
    first_ = s;
    have_first_ = true;
    for (int k = 0; k < 4; ++k) {
      // the preloaded flank: the countertorque's side (the mesh torque's at the start without one)
      const double ref = s.countertorque[k] != 0.0 ? s.countertorque[k] : s.mesh_torque[k];
      mesh_sign_[k] = ref < 0.0 ? -1.0 : 1.0;
      mesh_open_at_start_[k] = s.mesh_contact[k] == 0;
      mesh_open_sampled_[k] = mesh_open_at_start_[k];
    }
  }
  {
    // the mesh metrics after the settling time (time open from the samples too, for
    // the integrators that locate no events)
    const double settle = sc_.metrics_settle_time;
    for (int k = 0; k < 4; ++k) {
      if (mesh_open_sampled_[k] && s.time > settle) mesh_open_time_sampled_[k] += s.time - std::max(last_time_, settle);
      mesh_open_sampled_[k] = s.mesh_contact[k] == 0;
    }
    if (s.time >= settle) {
      // T_ct - |T_gear|/4: the countertorque per reducer less a quarter of the gear's
      // load (the meshes' torques on the bullgear summed; the countertorques cancel in
      // pairs), continuous through an opening, below 0 where a mesh must open
      double T_ct = 0.0, T_gear = 0.0;
      for (int k = 0; k < 4; ++k) {
        T_ct += 0.25 * std::abs(s.countertorque[k]);
        T_gear += s.mesh_torque[k];
      }
      mesh_margin_[0] = std::min(mesh_margin_[0], T_ct - 0.25 * std::abs(T_gear));
      have_margin_ = true;
    }
  }
  ++n_;
  const double enc = encoder_error_mdeg(s), ac = autocollimator_error_mdeg(s);
  if (prev_saturated_) time_saturated_ += s.time - last_time_;
  prev_saturated_ = s.saturated;
  // Pressure events over the interval, from the state at its start (as saturation).
  const double dt = s.time - last_time_;
  if (prev_cavitating_) cavitation_ += dt;
  if (prev_check_) check_flow_ += dt;
  if (prev_relief_) relief_ += dt;
  const double lo = std::min(s.P_A, s.P_B), hi = std::max(s.P_A, s.P_B);
  min_p_ = std::min(min_p_, lo);
  max_p_ = std::max(max_p_, hi);
  prev_cavitating_ = lo <= line_.air.vapour_pressure + units::kPsiToPa;
  prev_check_ = line_.makeup_conductance > 0.0 && lo < line_.makeup_pressure;
  prev_relief_ = (line_.relief_pressure > 0.0 && hi > line_.relief_pressure) ||
                 (line_.cross_relief_pressure > 0.0 && std::abs(s.P_A - s.P_B) > line_.cross_relief_pressure);
  last_time_ = s.time;
  peak_enc_ = std::max(peak_enc_, std::abs(enc));
  peak_ac_ = std::max(peak_ac_, std::abs(ac));
  sum2_enc_ += enc * enc;
  sum2_ac_ += ac * ac;
  peak_pressure_ = std::max(peak_pressure_, (hi - units::kAtmospherePa) / units::kPsiToPa);
  peak_load_pressure_ = std::max(peak_load_pressure_, std::abs(s.P_A - s.P_B) / units::kPsiToPa);
  peak_current_ = std::max(peak_current_, std::abs(s.valve_current));
  // the rate the scenario asks for (a position profile's rate, not the loop's output), motor rad/s
  const double asked = (sc_.position_command ? sc_.command.derivative(s.time) : sc_.command(s.time)) * units::kPi / 180.0 * N_;
  max_rate_asked_ = std::max(max_rate_asked_, std::abs(asked));
  encoder_rates_.emplace_back(s.time, s.encoder_rate);
  encoder_errors_.emplace_back(s.time, enc);
  if (s.time >= sc_.pointing_settle_time) {
    ++p_n_;
    p_enc2_ += enc * enc;
    p_rf2_ += ac * ac;
    p_enc_peak_ = std::max(p_enc_peak_, std::abs(enc));
    p_rf_peak_ = std::max(p_rf_peak_, std::abs(ac));
  }
  stuck_.push_back(s.stuck_joints > 0 ? 1 : 0);
  wind_peak_ = std::max(wind_peak_, std::abs(s.wind_torque) * N_);
  ct_flow_sum_ += (std::abs(s.ct_regulator_flow[0]) + std::abs(s.ct_regulator_flow[1])) * 6e4;
  mesh_load_sum_ += 0.25 * (std::abs(s.mesh_torque[0]) + std::abs(s.mesh_torque[1]) + std::abs(s.mesh_torque[2]) + std::abs(s.mesh_torque[3]));
  if (sc_.position_command) {
    if (n_ == 1) first_command_ = s.position_command;
    else if (s.position_command != last_.position_command) command_end_ = s.time;
    if (n_ > 1 && dt > 0.0) peak_accel_ = std::max(peak_accel_, std::abs(s.encoder_rate - last_.encoder_rate) / dt);
    if (prev_slewing_) slew_mode_time_ += dt;
    prev_slewing_ = !s.loop_tracking;
    encoder_angles_.push_back(s.encoder_angle);
  }
  worst_residual_ = std::max(worst_residual_, std::abs(energy_residual(s)));
  throughput_ = s.energy_throughput;
  worst_hydraulic_residual_ = std::max(worst_hydraulic_residual_, std::abs(s.hydraulic_residual(first_)));
  peak_supply_ = std::max(peak_supply_, s.supply_power);
  last_ = s;
}

RunSummary RunSummarizer::finish(const SimulationResult& res) const {
  RunSummary r;
  r.min_pressure_psia = min_p_ / units::kPsiToPa;
  r.max_pressure_psia = max_p_ / units::kPsiToPa;
  if (have_first_) {
    const multibody::MachineSample& a = first_;
    const multibody::MachineSample& b = last_;
    r.supply_J = b.supply_energy - a.supply_energy;
    r.shaft_work_J = b.hydraulic_work - a.hydraulic_work;
    r.stored_change_J = b.stored_energy - a.stored_energy;
    r.loss_valve_throttling_J = b.valve_loss - a.valve_loss;
    r.loss_leakage_J = b.leakage_loss - a.leakage_loss;
    r.loss_relief_and_check_J = b.relief_check_loss - a.relief_check_loss;
    r.loss_countertorque_J = b.countertorque_loss - a.countertorque_loss;
    r.loss_friction_J = b.friction_loss - a.friction_loss;
    r.hydraulic_residual_J = worst_hydraulic_residual_;
    const double through = b.supply_throughput - a.supply_throughput;
    r.hydraulic_residual_relative = through > 0.0 ? worst_hydraulic_residual_ / through : 0.0;
    const double T = b.time - a.time;
    r.peak_supply_kW = peak_supply_ * 1e-3;
    r.mean_supply_kW = T > 0.0 ? r.supply_J / T * 1e-3 : 0.0;
    r.heat_kW = T > 0.0 ? (b.hydraulic_losses() - a.hydraulic_losses()) / T * 1e-3 : 0.0;
  }
  r.warnings = warnings_;
  r.warnings_count = static_cast<int>(warnings_.size());
  r.cavitation_time_s = cavitation_;
  r.check_valve_flow_time_s = check_flow_;
  r.relief_time_s = relief_;
  r.completed = res.completed;
  r.end_time_s = res.end_time;
  const double n = static_cast<double>(std::max<long>(n_, 1));
  r.peak_encoder_error_mdeg = peak_enc_;
  r.rms_encoder_error_mdeg = std::sqrt(sum2_enc_ / n);
  r.peak_autocollimator_error_mdeg = peak_ac_;
  r.rms_autocollimator_error_mdeg = std::sqrt(sum2_ac_ / n);
  if (max_rate_asked_ > 0.0 && !encoder_rates_.empty()) {
    const std::size_t tail = std::max<std::size_t>(1, encoder_rates_.size() / 10);
    double final_rate = 0.0;
    for (std::size_t i = encoder_rates_.size() - tail; i < encoder_rates_.size(); ++i) final_rate += encoder_rates_[i].second;
    final_rate /= static_cast<double>(tail);
    const double band = 0.02 * std::max(max_rate_asked_, std::abs(final_rate));
    double settled = encoder_rates_.front().first;
    for (const auto& [t, w] : encoder_rates_)
      if (std::abs(w - final_rate) > band) settled = t;
    // outside the band at the last sample: it never settled (no time is reported)
    if (!(std::abs(encoder_rates_.back().second - final_rate) > band)) r.rate_settling_time_s = settled;
  }
  if (!encoder_errors_.empty()) {
    const double t_half = 0.5 * (encoder_errors_.front().first + encoder_errors_.back().first);
    double lo = 1e300, hi = -1e300, sum = 0.0;
    long n = 0, stuck = 0;
    for (std::size_t i = 0; i < encoder_errors_.size(); ++i)
      if (encoder_errors_[i].first >= t_half) {
        lo = std::min(lo, encoder_errors_[i].second);
        hi = std::max(hi, encoder_errors_[i].second);
        sum += encoder_errors_[i].second;
        stuck += stuck_[i];
        ++n;
      }
    const double mean = sum / static_cast<double>(std::max<long>(n, 1));
    r.error_oscillation_mdeg = n > 0 ? 0.5 * (hi - lo) : 0.0;
    r.stuck_fraction = n > 0 ? static_cast<double>(stuck) / static_cast<double>(n) : 0.0;
    std::vector<double> crossings;
    for (std::size_t i = 1; i < encoder_errors_.size(); ++i) {
      const auto& [t0, e0] = encoder_errors_[i - 1];
      const auto& [t1, e1] = encoder_errors_[i];
      if (t0 >= t_half && (e0 - mean) * (e1 - mean) < 0.0) crossings.push_back(t0 + (t1 - t0) * (mean - e0) / (e1 - e0));
    }
    if (crossings.size() >= 5) r.error_period_s = 2.0 * (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
  }
  if (p_n_ > 0) {
    r.pointing_encoder_rms_mdeg = std::sqrt(p_enc2_ / p_n_);
    r.pointing_rf_rms_mdeg = std::sqrt(p_rf2_ / p_n_);
    r.pointing_encoder_peak_mdeg = p_enc_peak_;
    r.pointing_rf_peak_mdeg = p_rf_peak_;
  }
  if (sc_.position_command && have_first_) {
    // overshoot past the final command along the move; settling into 1 mdeg after its end
    const double final_command = last_.position_command, dir = final_command >= first_command_ ? 1.0 : -1.0;
    double over = 0.0;
    for (double a : encoder_angles_) over = std::max(over, dir * (a - final_command));
    r.slew_overshoot_mdeg = over * to_mdeg_;
    r.slew_command_end_s = command_end_;
    r.slew_peak_accel_deg_s2 = peak_accel_ * 180.0 / units::kPi / N_;
    r.slew_mode_time_s = slew_mode_time_;
    if (std::abs(encoder_errors_.back().second) <= 1.0) {
      double settled = command_end_;
      for (const auto& [t, e] : encoder_errors_)
        if (t > command_end_ && std::abs(e) > 1.0) settled = t;
      // the first sample after the last one outside the band
      if (settled > command_end_)
        for (const auto& [t, e] : encoder_errors_)
          if (t > settled) {
            settled = t;
            break;
          }
      r.slew_settling_time_s = settled - command_end_;
    }
  }
  r.wind_peak_axis_Nm = wind_peak_;
  if (wind_peak_ > 0.0 && V_ct_ > 0.0) r.countertorque_hand_pressure_psi = wind_peak_ / (4.0 * V_ct_ * N_) / units::kPsiToPa;
  r.countertorque_flow_L_min = ct_flow_sum_ / n;
  r.mean_mesh_load_Nm = mesh_load_sum_ / n;
  r.peak_pressure_psig = peak_pressure_;
  r.peak_load_pressure_psid = peak_load_pressure_;
  r.peak_valve_current_mA = peak_current_ * 1e3;
  r.valve_current_limit_mA = current_limit_ * 1e3;
  r.time_in_saturation_s = time_saturated_;
  r.saturation_entries = res.stats.saturation_entries;
  r.backlash_openings = res.stats.backlash_openings;
  r.backlash_closings = res.stats.backlash_closings;
  r.control_mesh_openings = res.stats.control_mesh_openings;
  if (res.stats.first_backlash_opening >= 0.0) r.first_backlash_opening_s = res.stats.first_backlash_opening;
  {
    // time open per mesh from the located contact changes, clipped to [settle, end]
    const double settle = sc_.metrics_settle_time, end = last_time_;
    std::array<double, 4> open_time{}, open_since{};
    std::array<bool, 4> open = mesh_open_at_start_, opened_after_settle{};
    for (int k = 0; k < 4; ++k) open_since[k] = first_.time;
    for (const auto& e : res.stats.mesh_events) {
      const int k = e.mesh;
      if (k < 0 || k > 3) continue;
      if (e.opening && !open[k]) {
        open[k] = true;
        open_since[k] = e.time;
        if (e.time >= settle) {
          ++r.meshes_openings_after_settle;
          opened_after_settle[k] = true;
        }
      } else if (!e.opening && open[k]) {
        open[k] = false;
        open_time[k] += std::max(0.0, e.time - std::max(open_since[k], settle));
      }
    }
    for (int k = 0; k < 4; ++k) {
      if (open[k]) open_time[k] += std::max(0.0, end - std::max(open_since[k], settle));
      if (!res.stats.events_located) open_time[k] = mesh_open_time_sampled_[k];
      r.meshes_time_open_s = std::max(r.meshes_time_open_s, open_time[k]);
    }
    if (have_margin_) r.meshes_min_load_margin_Nm = mesh_margin_[0];
  }
  r.events_located = res.stats.events_located;

  r.energy_residual_J = worst_residual_;
  r.energy_throughput_J = throughput_;
  // over the throughput, or over 1 J when less passed (a run that starts in
  // equilibrium and stays there moves picojoules: their ratio is rounding, not balance)
  r.energy_residual_relative = throughput_ > 0.0 ? worst_residual_ / std::max(throughput_, 1.0) : 0.0;
  return r;
}

}  // namespace antservo::simulation

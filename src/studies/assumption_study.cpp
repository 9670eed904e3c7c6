#include "studies/assumption_study.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "analysis/poles_zeros.hpp"
#include "report/json_writer.hpp"
#include "linear/rate_loop_model.hpp"
#include "model/units.hpp"
#include "studies/linearize.hpp"

namespace antservo::studies {

namespace {

struct Case {
  std::string assumption, setting;
  simulation::Scenario scenario;
};

std::vector<Case> cases(const simulation::Scenario& base) {
  std::vector<Case> c;
  c.push_back({"as given", "-", base});
  auto with = [&](const std::string& key, const std::string& setting, auto change) {
    simulation::Scenario s = base;
    change(s);
    c.push_back({key, setting, s});
  };
  const auto& o = base.machine;
  with("machine.orifice", o.linearized_orifice ? "sqrt" : "linearized",
       [](simulation::Scenario& s) { s.machine.linearized_orifice = !s.machine.linearized_orifice; });
  with("machine.leakage", o.leakage ? "false" : "true", [](simulation::Scenario& s) { s.machine.leakage = !s.machine.leakage; });
  with("machine.housing_acceleration", o.housing_acceleration ? "false" : "true",
       [](simulation::Scenario& s) { s.machine.housing_acceleration = !s.machine.housing_acceleration; });
  with("machine.valve_bandwidth_hz", o.valve_bandwidth_hz > 0.0 ? "0 (ideal valve)" : "50 (the report's figure)",
       [](simulation::Scenario& s) { s.machine.valve_bandwidth_hz = s.machine.valve_bandwidth_hz > 0.0 ? 0.0 : 50.0; });
  const double zeta = linear::lump(base.model, base.lump).damping;
  with("damping", zeta > 0.0 ? "0" : "0.003 (the report's best estimate)",
       [zeta](simulation::Scenario& s) { s.lump.damping = zeta > 0.0 ? 0.0 : 0.003; });
  with("machine.contact_damping_ratio", o.contact_damping_ratio > 0.0 ? "0" : "0.02",
       [](simulation::Scenario& s) { s.machine.contact_damping_ratio = s.machine.contact_damping_ratio > 0.0 ? 0.0 : 0.02; });
  using CtModel = multibody::MachineOptions::CountertorqueModel;
  const bool preloaded = o.countertorque_pressure > 0.0;
  if (o.backlash) {
    with("machine.backlash", "false", [](simulation::Scenario& s) { s.machine.backlash = false; });
  } else {
    // Without a preload the case adds one, as an ideal torque so that the row measures
    // the backlash alone.
    with("machine.backlash", preloaded ? "true, 0.02 rad clearance" : "true, 0.02 rad clearance, 1000 psi ideal countertorque on V/4",
         [preloaded](simulation::Scenario& s) {
           s.machine.backlash = true;
           s.machine.clearance = 0.02;
           if (!preloaded) {
             s.machine.countertorque_pressure = 1000.0 * units::kPsiToPa;
             s.machine.countertorque_model = CtModel::Ideal;
           }
         });
  }
  // The pressure physics: the air changes the compliance only away from the mean
  // pressure, and the countertorque circuit adds its regulator's stiffness and
  // damping on each reducer (the valves, closed at an operating point, move nothing).
  with("machine.friction", o.friction ? "false" : "true (the default motor and bearing friction)",
       [](simulation::Scenario& s) { s.machine.friction = !s.machine.friction; });
  with("drive.air_fraction", base.drive.air_fraction > 0.0 ? "0" : "0.005",
       [](simulation::Scenario& s) { s.drive.air_fraction = s.drive.air_fraction > 0.0 ? 0.0 : 0.005; });
  if (preloaded && !o.torque_bias)
    with("machine.countertorque_model", o.countertorque_model == CtModel::Hydraulic ? "ideal" : "hydraulic", [](simulation::Scenario& s) {
      s.machine.countertorque_model = s.machine.countertorque_model == CtModel::Hydraulic ? CtModel::Ideal : CtModel::Hydraulic;
    });
  return c;
}

}  // namespace

std::vector<AssumptionResult> assumption_study(const simulation::Scenario& scenario, const std::vector<double>& omega) {
  // The reference: the analytic loop of the scenario as given (closed by its position
  // loop for a position command).
  const linear::StateSpace reference = analytic_reference(simulation::machine_parameters(scenario), scenario.position_command);
  const auto analytic = analysis::poles(reference.F);
  std::vector<AssumptionResult> out;
  for (const Case& c : cases(scenario)) {
    AssumptionResult r;
    r.assumption = c.assumption;
    r.setting = c.setting;
    const multibody::AxisMachine machine(simulation::machine_parameters(c.scenario), c.scenario.inputs());
    simulation::SimulationOptions so = c.scenario.simulation;
    so.integrator = simulation::Integrator::Cvode;
    const simulation::SimulationResult run = simulation::simulate(machine, so, [](const multibody::MachineSample&) {});
    r.completed = run.completed;
    r.stop_reason = run.stop_reason;
    if (run.completed) {
      const MachineLinearization lin = linearize_machine(machine, run.end_time, run.final_y);
      const ModeIdentification id = identify_modes(lin.eigenvalues, analytic);
      for (std::size_t i = 0; i < id.relative_error.size(); ++i)
        if (id.relative_error[i] > r.largest_pole_shift || i == 0) {
          r.largest_pole_shift = id.relative_error[i];
          r.most_shifted_pole = analytic[i];
          r.most_shifted_to = id.matched_machine[i];
        }
      const FrequencyResponseComparison fr = compare_frequency_response(lin, reference, omega);
      r.response_difference = fr.worst_relative_difference;
      for (int k = 0; k < 3; ++k) {
        const auto &m = fr.machine_peak[k], &a = fr.analytic_peak[k];
        r.peak_frequency_shift[k] = a.frequency_rad_s > 0.0 ? m.frequency_rad_s / a.frequency_rad_s - 1.0 : 0.0;
        r.peak_undamped[k] = m.undamped || a.undamped;
        r.peak_height_shift_dB[k] = r.peak_undamped[k] || !(m.height > 0.0 && a.height > 0.0)
                                        ? std::numeric_limits<double>::quiet_NaN()
                                        : 20.0 * std::log10(m.height / a.height);
      }
      // damping ratio and natural frequency shifts: the dominant pole and the structural ones
      auto zeta = [](std::complex<double> p) { return std::abs(p) > 0.0 ? -p.real() / std::abs(p) : 0.0; };
      std::size_t dom = analytic.size();
      for (std::size_t i = 0; i < analytic.size(); ++i)
        if (analytic[i].imag() > 1e-9 && zeta(analytic[i]) >= 0.2 && (dom == analytic.size() || std::abs(analytic[i]) < std::abs(analytic[dom])))
          dom = i;
      if (dom < analytic.size()) {
        r.dominant_zeta_shift = zeta(id.matched_machine[dom]) - zeta(analytic[dom]);
        r.dominant_wn_shift = std::abs(id.matched_machine[dom]) / std::abs(analytic[dom]) - 1.0;
      }
      for (std::size_t i = 0; i < analytic.size(); ++i) {
        if (!(analytic[i].imag() > 0.0 && zeta(analytic[i]) < 0.2)) continue;
        const double dz = zeta(id.matched_machine[i]) - zeta(analytic[i]);
        const double dw = std::abs(id.matched_machine[i]) / std::abs(analytic[i]) - 1.0;
        if (std::abs(dz) > std::abs(r.structural_zeta_shift)) r.structural_zeta_shift = dz;
        if (std::abs(dw) > std::abs(r.structural_wn_shift)) r.structural_wn_shift = dw;
      }
      r.max_real_part = -1e300;
      double scale = 0.0;
      for (const auto& e : lin.eigenvalues) {
        scale = std::max(scale, std::abs(e));
        if (std::abs(e) > 1e-6) r.max_real_part = std::max(r.max_real_part, e.real());
      }
      // an undamped mode's real part is zero to rounding (1e-14 of the fastest pole's
      // size): stable unless a real part stands above that
      r.stable = r.max_real_part < 1e-12 * scale;
    }
    out.push_back(r);
  }
  return out;
}

std::vector<AssumptionResult> assumption_ladder(const std::string& scenario_path, const std::vector<input::Override>& overrides,
                                                const std::string& key, const std::vector<double>& values,
                                                const std::vector<double>& omega) {
  std::vector<AssumptionResult> out;
  if (key.empty() || values.empty()) return assumption_study(simulation::load_scenario(scenario_path, overrides), omega);
  for (double v : values) {
    std::vector<input::Override> o = overrides;
    o.push_back({key, report::JsonWriter::number(v)});
    for (AssumptionResult r : assumption_study(simulation::load_scenario(scenario_path, o), omega)) {
      r.operating_key = key;
      r.operating_value = v;
      out.push_back(r);
    }
  }
  return out;
}

}  // namespace antservo::studies

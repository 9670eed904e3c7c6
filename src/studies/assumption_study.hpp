#pragma once
// What each of the report's simplifications is worth at an operating point: the
// scenario is run to its end as given (normally with the report's assumptions on),
// and again with one assumption switched at a time; each run's machine is
// linearized there (linearize_machine) and its poles and frequency responses from
// the command are set against the analytic closed rate loop of Hill (1987) for the
// same axis (closed by the position loop for a position command). A function of (scenario, frequency grid); the runs are independent.
#include <array>
#include <complex>
#include <string>
#include <vector>

#include "simulation/scenario.hpp"

namespace antservo::studies {

struct AssumptionResult {
  std::string assumption;  ///< "as given", or the scenario key switched (e.g. "machine.leakage")
  std::string setting;     ///< the value it was switched to, and why where it is not obvious
  bool completed = false;  ///< the run to the operating point completed
  std::string stop_reason;
  /// max over the analytic poles p of |p_machine - p| / max(|p|, 1), the machine
  /// eigenvalue paired with each (identify_modes)
  double largest_pole_shift = 0.0;
  std::complex<double> most_shifted_pole{0.0, 0.0};  ///< the analytic pole it belongs to
  std::complex<double> most_shifted_to{0.0, 0.0};    ///< where the machine has it
  /// frequency responses from the command: max |machine - analytic| over the grid
  /// relative to the larger of the two peaks, by linear::Output (bounded by 2; an
  /// undamped resonance's own frequency, where a response is infinite, left out)
  std::array<double, 3> response_difference{};
  /// The largest resonance of each response, by output, reported apart so that an
  /// undamped mode (no finite peak height) still has a defined row: the peak
  /// frequency's shift (machine / analytic - 1), the peak height's shift in dB
  /// (machine - analytic; NaN, JSON null, when either peak is undamped), and whether
  /// either is undamped (FrequencyResponseComparison::Peak).
  std::array<double, 3> peak_frequency_shift{}, peak_height_shift_dB{};
  std::array<bool, 3> peak_undamped{};
  /// The operating point: the ladder key and its value (empty key: the scenario as given).
  std::string operating_key;
  double operating_value = 0.0;
  /// The dominant pole (the analytic complex pair of least |p| with a damping ratio of
  /// at least 0.2: the loop's, not the structure's) and
  /// the structural ones (damping ratio below 0.2): the shift of the damping ratio
  /// (machine - analytic, absolute) and of the natural frequency (relative), the
  /// largest over the structural poles by magnitude, sign kept.
  double dominant_zeta_shift = 0.0, dominant_wn_shift = 0.0;
  double structural_zeta_shift = 0.0, structural_wn_shift = 0.0;
  /// The largest real part of the machine's eigenvalues (those of |lambda| > 1e-6:
  /// the bookkeeping states' zeros aside), 1/s, and whether it is below 1e-12 of the
  /// largest |lambda| (an undamped mode's real part is zero to that rounding).
  double max_real_part = 0.0;
  bool stable = true;
};

/// The switches tried, each from the scenario's own setting: the orifice
/// (linearized <-> sqrt), leakage (on <-> off), the housing-motion term (off <-> on),
/// the valve (ideal <-> 50 Hz, the report's figure, or back to ideal), structural
/// damping (0 <-> 0.003, the report's best estimate, or back to 0), mesh contact
/// damping (0 <-> 0.02, or back to 0), and backlash (off <-> on with a 0.02 rad
/// clearance; preloaded by the scenario's countertorque, or by 1000 psi on
/// 1.7e-6 m^3/rad when it has none). A position-command scenario is set against the
/// analytic loop closed by its position loop (analytic_reference).
std::vector<AssumptionResult> assumption_study(const simulation::Scenario& scenario, const std::vector<double>& omega);

/// The study at a ladder of operating points: the scenario file loaded with
/// `key` = each value (e.g. command.value over constant rates from sidereal to the
/// maximum), each row tagged with its value. An empty key: the scenario as given.
std::vector<AssumptionResult> assumption_ladder(const std::string& scenario_path, const std::vector<input::Override>& overrides,
                                                const std::string& key, const std::vector<double>& values,
                                                const std::vector<double>& omega);

}  // namespace antservo::studies

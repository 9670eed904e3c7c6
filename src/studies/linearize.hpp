#pragma once
// Linearization of the nonlinear machine about an operating point: the Jacobian
// A = df/dy of the whole Simbody state y = (q, u, z) by central differences of the
// system's derivative, its eigenvalues, and their identification against the
// analytic matrices of Hill (1987): with the report's assumptions on and every mesh
// preloaded, each pole of the closed-rate-loop F must appear, and the machine's
// extra modes are the ones the lumped model has no room for (the reducers moving
// against one another at sqrt(K_G/J_m), the mean line pressure at -k_e/C_l, and
// zero eigenvalues of the bookkeeping states).
// Includes Eigen and Simbody, so SimTK names are always qualified (its operator
// templates break Eigen's headers when the namespace is opened).
#include <Eigen/Dense>
#include <array>
#include <complex>
#include <string>
#include <vector>

#include "linear/lumped_axis.hpp"
#include "linear/state_space.hpp"
#include "multibody/axis_machine.hpp"

namespace antservo::studies {

struct MachineLinearization {
  Eigen::MatrixXd A;  ///< df/dy at the operating point
  /// df/dv for an additive offset v on the command: the rate command (motor rad/s;
  /// the loop input is v B(0), as for any commanded rate) or, when the machine runs a
  /// position loop, the position command (motor rad).
  Eigen::VectorXd B;
  bool position_input = false;  ///< true: B is for the position command
  /// df/dw for an additive wind torque w on the bullgear (N m at the motor shaft).
  Eigen::VectorXd B_wind;
  /// Outputs by y, one row each: tachometer, encoder rate, autocollimator rate
  /// (motor rad/s), in the order of linear::Output.
  Eigen::MatrixXd C;
  std::vector<std::complex<double>> eigenvalues;
  double time = 0.0;
};

/// Jacobian at the state y (q, u, z) and time t, with the input and output matrices;
/// `y` from simulation::SimulationResult::final_y or the machine's initial state when empty.
MachineLinearization linearize_machine(const multibody::AxisMachine& machine, double t, std::vector<double> y = {});

/// The machine's frequency responses from the rate command to the tachometer,
/// encoder and autocollimator rates, C (j omega I - A)^-1 B, against the analytic
/// closed-rate-loop H (j omega I - F)^-1 G B(0) of the same axis (the machine's loop
/// input is the commanded rate times B(0)).
struct FrequencyResponseComparison {
  std::vector<double> omega;  ///< rad/s: the grid asked for and the analytic resonances inside it, sorted
  std::array<std::vector<std::complex<double>>, 3> machine, analytic;  ///< by linear::Output
  /// max over omega of |machine - analytic| / max over omega of max(|machine|, |analytic|),
  /// by output: bounded by 2 and defined when either model has an undamped mode (the
  /// points at an undamped pole itself, where a response is infinite, are left out).
  std::array<double, 3> worst_relative_difference{};
  /// The largest resonance of each response, by output: the grid's largest |H| refined
  /// by golden-section search between its neighbours. An undamped mode (damping ratio
  /// below 1e-9 at the pole nearest the peak) has no finite height: `undamped` is set,
  /// the frequency is the pole's |Im p| and the height is infinite, so a study reports
  /// peak frequency and peak height separately instead of a grid-dependent number.
  struct Peak {
    double frequency_rad_s = 0.0;
    double height = 0.0;  ///< |H| at the peak (+inf when undamped)
    bool undamped = false;
  };
  std::array<Peak, 3> machine_peak{}, analytic_peak{};
};
/// The analytic model a linearization is set against, input scaled like the
/// machine's: for a rate input, the closed rate loop of Hill (1987) with G B(0)
/// (input: the commanded rate, motor rad/s); for a position input, that loop closed
/// by the machine's position loop K_p on its sensor angle theta (encoder or
/// autocollimator), one state more:
///   [x; theta]' = [[F, -G B(0) K_p], [h_sensor, 0]] [x; theta] + [G B(0) K_p; 0] theta_c,
/// outputs the three rates (H, 0) (input: the position command, motor rad).
linear::StateSpace analytic_reference(const multibody::MachineParameters& p, bool position_input);
/// Against `reference` (analytic_reference of the same machine and input).
FrequencyResponseComparison compare_frequency_response(const MachineLinearization& lin, const linear::StateSpace& reference,
                                                       const std::vector<double>& omega);
/// Rate input against the analytic closed rate loop of `axis` (position_input false).
FrequencyResponseComparison compare_frequency_response(const MachineLinearization& lin, const linear::LumpedAxis& axis,
                                                       const std::vector<double>& omega);

struct ModeIdentification {
  std::vector<std::complex<double>> matched_machine;  ///< machine eigenvalue for each analytic pole, in order
  std::vector<double> relative_error;                 ///< |machine - analytic| / max(|analytic|, 1)
  std::vector<std::complex<double>> extra;            ///< machine eigenvalues with no analytic counterpart
};
/// What the machine's extra modes (those the lumped model has no room for) look like:
/// the reducers moving against one another at +-j sqrt(K_G/J_m), and the mean line
/// pressure, a real mode at -k_e/C_l (twice the valve slope over one line's compliance).
struct ExtraModeKinds {
  double reducer_frequency = 0.0;   ///< sqrt(K_G/J_m), rad/s
  double mean_pressure_rate = 0.0;  ///< -k_e/C_l, 1/s
  /// -(G + 2 C_ct)/C_c, 1/s: each countertorque pair's line on its regulator (0 without one)
  double countertorque_rate = 0.0;
};
ExtraModeKinds extra_mode_kinds(const multibody::MachineParameters& p);
/// "zero (bookkeeping state or rigid rotation)", "reducers against one another",
/// "mean line pressure", "countertorque regulator" or "other" (a mode the lumped model does not have, e.g. from
/// an open mesh or the sqrt orifice away from the report's assumptions).
const char* classify_extra_mode(const std::complex<double>& eigenvalue, const ExtraModeKinds& kinds);

/// Pairs each analytic pole with the nearest unused machine eigenvalue.
ModeIdentification identify_modes(const std::vector<std::complex<double>>& machine,
                                  const std::vector<std::complex<double>>& analytic);

}  // namespace antservo::studies

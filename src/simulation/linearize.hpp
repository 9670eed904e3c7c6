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
#include <complex>
#include <string>
#include <vector>

#include "multibody/axis_machine.hpp"

namespace antservo::simulation {

struct MachineLinearization {
  Eigen::MatrixXd A;  ///< df/dy at the operating point
  std::vector<std::complex<double>> eigenvalues;
  double time = 0.0;
};

/// Jacobian at the state y (q, u, z) and time t; `y` from SimulationResult::final_y
/// or the machine's initial state when empty.
MachineLinearization linearize_machine(const multibody::AxisMachine& machine, double t, std::vector<double> y = {});

struct ModeIdentification {
  std::vector<std::complex<double>> matched_machine;  ///< machine eigenvalue for each analytic pole, in order
  std::vector<double> relative_error;                 ///< |machine - analytic| / max(|analytic|, 1)
  std::vector<std::complex<double>> extra;            ///< machine eigenvalues with no analytic counterpart
};
/// Pairs each analytic pole with the nearest unused machine eigenvalue.
ModeIdentification identify_modes(const std::vector<std::complex<double>>& machine,
                                  const std::vector<std::complex<double>>& analytic);

}  // namespace antservo::simulation

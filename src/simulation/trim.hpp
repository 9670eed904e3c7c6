#pragma once
// The steady state a run starts from (issue 20): the machine at equilibrium under its
// inputs at t = 0 (the wind torque, the rate or position command and its rate), found
// by Newton's method on the machine's own derivative.
//
// Unknowns and equations: every q, u and z entry of y = (q, u, z) except the free ones
// (the energy accumulators, the command angle, the discrete friction and loop modes),
// each with its own equation: for an absolute angle (bullgear, modes, alidade) its rate
// equals the bullgear's (the structure moves as one: no relative motion), for the
// bullgear itself, with a position loop, the commanded axis rate (without one the
// bullgear's angle is free and its rate follows from the rest), for a relative angle
// (the reducers) zero rate, and zero rate for every u and z entry. So the structure
// stands deflected under the mean wind, each mesh carries T_ct +- T_gear/4, the line
// pressures and the valve current hold the load, and the loops' integrators sit at
// their holding values. Friction is left out of the solve (the frictionless
// equilibrium: a stuck joint then carries no torque at t = 0, and a joint that must
// slip is released by the run's breakaway check at t = 0). The Jacobian is by forward
// differences with the state table's scales; steps are damped until the scaled
// residual falls.
#include <string>
#include <vector>

#include "multibody/axis_machine.hpp"

namespace antservo::simulation {

struct TrimResult {
  std::vector<double> y;         ///< the trimmed state (y0 where the solve failed)
  bool converged = false;
  int iterations = 0;
  /// |ydot| over the solved entries, each divided by its state scale (1/s), after the
  /// trim over before it (at the preloaded rest state), or over 1/s when the rest
  /// state's is smaller (a run with no load at t = 0, already in equilibrium).
  /// Converged: after <= max(1e-10 x before, 1e-6 1/s).
  double residual_relative = 0.0;
  double residual_before = 0.0, residual_after = 0.0;  ///< the scaled norms, 1/s
  std::string problem;           ///< why it did not converge
};

/// The equilibrium of `machine` under `inputs` at t = 0, from `y0` (its initial_state).
/// `with_friction`: solve on the machine itself, its friction joints in the modes y0
/// holds (a moving trim's second pass, the moving joints slipping), rather than on the
/// frictionless machine.
TrimResult trim(const multibody::AxisMachine& machine, const multibody::MachineInputs& inputs, const std::vector<double>& y0,
                bool with_friction = false);

}  // namespace antservo::simulation

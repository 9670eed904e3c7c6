#pragma once
// Every number of the drive that sets an answer, with its source or "assumed":
// the physical choices (DriveDesign) and what the calibration derives from them and
// from the model's omega_m and D/C. Printed by `antservo simulate --describe` and
// written into summary.json's "drive" block.
#include <string>
#include <vector>

#include "simulation/scenario.hpp"

#include "hydraulics/calibration.hpp"
#include "multibody/axis_machine.hpp"

namespace antservo::simulation {

struct DriveFigure {
  std::string key;     ///< JSON key, unit in the name: "line_volume_m3"
  double value = 0.0;  ///< in the unit of the key
  std::string source;  ///< where it comes from: a citation, "assumed: ...", "derived: ...", or "scenario"
};

/// The figures of the drive of `p`, which `design` was calibrated into.
std::vector<DriveFigure> drive_figures(const hydraulics::DriveDesign& design, const multibody::MachineParameters& p);

/// The position loop's settings of `p` (control/position_loop.hpp), in axis units,
/// each with its source (the scenario's key, or the default and why). Empty without
/// a position loop or limits. Written into summary.json's "position_loop" block.
std::vector<DriveFigure> position_loop_figures(const multibody::MachineParameters& p);

/// What the scenario's command asks that the machine cannot give (issue 20), each a
/// sentence with the figures and the keys: a position trajectory faster than the
/// position loop's rate limit or accelerating harder than its acceleration limit,
/// or a rate (commanded, or a position trajectory's) above the drive's at rated
/// current with no load. Empty when the command can be followed. The command is
/// sampled at 20 000 points over the run (the slew's acceleration is its own).
std::vector<std::string> command_warnings(const Scenario& sc, const multibody::MachineParameters& p);

}  // namespace antservo::simulation

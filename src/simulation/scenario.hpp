#pragma once
// A simulation scenario (config/scenarios/*.yaml): the model file, the nonlinear
// machine's options and drive design, the command and the wind torque in axis
// units (deg, deg/s, deg/s^2, N-m at the axis, psi), duration and output options.
// The loader rejects bad scenarios like the model loader (file, line, key, reason)
// and converts everything to the motor-shaft SI quantities of the machine.
#include "wind/gust.hpp"
#include <functional>
#include "wind/gust.hpp"
#include <string>
#include "wind/gust.hpp"
#include <vector>

#include "wind/gust.hpp"
#include "hydraulics/calibration.hpp"
#include "wind/gust.hpp"
#include "linear/lumped_axis.hpp"
#include "wind/gust.hpp"
#include "model/axis_model.hpp"
#include "wind/gust.hpp"
#include "input/yaml_util.hpp"
#include "wind/gust.hpp"
#include "multibody/axis_machine.hpp"
#include "wind/gust.hpp"
#include "simulation/simulate.hpp"

namespace antservo::simulation {

/// Most rows of a scenario's CSV table.
constexpr std::size_t kMaxTableRows = 200000;

/// The magnitude a profile's values may reach, in its unit (axis units).
struct ProfileLimits {
  double value = 0.0;  ///< |value|, |amplitude|, |distance|, table values
  const char* unit = "";
};

/// A scalar time function, piecewise from a few kinds (see scenario.cpp).
struct Profile {
  enum class Kind { None, Constant, Step, Ramp, Sine, Table, Slew, Gust };
  Kind kind = Kind::None;
  double time = 0.0, value = 0.0, rate = 0.0, max = 0.0, amplitude = 0.0, frequency = 0.0, mean = 0.0;
  double distance = 0.0, max_rate = 0.0, max_accel = 0.0;  ///< slew
  double initial = 0.0;  ///< a step's value before its time
  /// Gust (wind only): the spectrum's parameters (wind/gust.hpp), and the generated
  /// series on a uniform grid of step grid_dt (in v), built by build_gust.
  wind::GustSpec gust;
  wind::GustSeries gust_series;
  /// Generates the gust series over [0, duration] s (std::invalid_argument when it
  /// would need more samples than its limit).
  void build_gust(double duration);
  std::vector<double> t, v;  ///< table
  double operator()(double t) const;  ///< value (axis units)
  double derivative(double t) const;  ///< d/dt, analytic (per second; a step's jump is not included)
  /// Every broken rule, fields under `path` ("command", "wind"): finite values within
  /// the limits (a rate command within +-10 deg/s, a position within +-1e4 deg, wind
  /// within +-1e9 N-m at the axis), times in [0, 1e6] s, sine frequency (0, 1e4] Hz,
  /// slew rate (0, 1e3] deg/s and acceleration (0, 1e4] deg/s^2, a table of 1 to
  /// kMaxTableRows rows with increasing times.
  model::ValidationIssues validate(const std::string& path, const ProfileLimits& limits) const;
};

struct Scenario {
  std::string file;
  std::string name;
  model::AxisModel model;
  linear::LumpedAxisOptions lump;
  hydraulics::DriveDesign drive;
  multibody::MachineOptions machine;
  bool position_command = false;  ///< command is a position (slew/table) through the position loop
  Profile command;                ///< axis deg/s (rate) or deg (position)
  Profile wind;                   ///< N-m at the axis
  /// The summary's pointing block counts from this time on (scenario key
  /// pointing.settle_time_s), s: after the transient of a wind's start.
  double pointing_settle_time = 0.0;
  /// The mesh metrics (summary meshes.*) count from here (metrics.settle_time_s), s.
  double metrics_settle_time = 0.0;
  SimulationOptions simulation;
  /// Time functions at the motor shaft for the machine.
  multibody::MachineInputs inputs() const;
  /// Every broken rule of the parts (model, drive.*, machine.*, command.*, wind.*,
  /// the simulation keys), fields as the scenario's keys: the loader reports the
  /// first at its line; code that builds a Scenario can call it too.
  model::ValidationIssues validate() const;
};

/// Reads a scenario file (a regular file of bounded size, io::read_input_file) and
/// parses it with parse_scenario. Every rejection is an InputError naming the file,
/// the line and the key.
Scenario load_scenario(const std::string& path, const std::vector<input::Override>& overrides = {});
/// A scenario from its text; `path` names it in messages and its folder is where
/// the model and table files it names are looked for.
Scenario parse_scenario(const std::string& text, const std::string& path, const std::vector<input::Override>& overrides = {});

/// The machine of a scenario (the drive calibrated to its model); a drive that
/// cannot be calibrated is an InputError naming the scenario file and key 'drive'.
multibody::MachineParameters machine_parameters(const Scenario& scenario);

/// The unit a scenario key's value is written in (the scenario files' axis units:
/// deg, deg/s, N-m at the axis, psi, s), for labels: e.g. "psi" for
/// machine.countertorque_pressure, "1" for a ratio; "" when the key has no fixed unit
/// (command.value: deg/s for a rate command, deg for a position command).
std::string scenario_key_unit(const std::string& key);

}  // namespace antservo::simulation

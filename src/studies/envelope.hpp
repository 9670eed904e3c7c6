#pragma once
// The validity envelope (a study of kind: envelope): up to what input amplitude does
// the linear model describe the machine? For each amplitude of a step input (a rate
// step, a position step or a wind-torque step), the machine is simulated and the
// linear model's response to the same input is computed by exact discretization
// (matrix exponential of the linear system on the machine's output grid, the
// step's instant split exactly; no ODE solver). The deviation per output
// (tachometer, encoder rate, autocollimator rate) is
//   d = max over the run of |machine - linear| / max |linear|     (and rms(machine - linear) / max |linear|)
// with both responses taken from the initial state. The linear model: the report's
// closed rate loop (analytic_reference) for a rate step, that loop closed by the
// machine's position loop for a position step, and the machine linearized at its
// initial state (friction off) for a wind step, which the analytic model has no
// input for. The amplitudes where d crosses each threshold are found on a log ladder
// and then by bisection to a relative width `tolerance`.
//
// Study file:
//   scenario: ../scenarios/linear-rate-step-70m-elevation.yaml
//   kind: envelope
//   envelope:
//     input: rate_step            # rate_step | position_step | wind_step
//     key: command.value          # the scenario key that holds the step's amplitude
//     units: deg/s                # the amplitude's units as the scenario reads them (for the table)
//     from: 0.001                 # the amplitudes searched, > 0
//     to: 0.25
//     ladder: 10                  # log-spaced amplitudes before the bisection (3 to 40)
//     thresholds: [0.01, 0.05]
//     tolerance: 0.02             # relative width of the bisected bracket
//   set: {machine.friction: false}   # optional, as for every study
#include <array>
#include <complex>
#include <optional>
#include <string>
#include <vector>

#include "input/yaml_util.hpp"
#include "multibody/axis_machine.hpp"
#include "simulation/run_summary.hpp"
#include "simulation/scenario.hpp"

namespace antservo::studies {

struct EnvelopeSpec {
  std::string file, text, scenario;
  std::string input = "rate_step", key, units;
  double from = 0.0, to = 0.0, tolerance = 0.02;
  int ladder = 10;
  std::vector<double> thresholds{0.01, 0.05};
  std::vector<input::Override> base;
};

/// Reads the study file's envelope block (InputError with file, line and key).
EnvelopeSpec load_envelope(const std::string& path, const std::vector<input::Override>& overrides = {});
/// The same from the study's text (`path` names it and locates the scenario).
EnvelopeSpec parse_envelope(const std::string& text, const std::string& path, const std::vector<input::Override>& overrides = {});

/// The two linear models a run is set against: the report's (Hill 1987: the closed
/// rate loop, or that loop closed by the position loop; none for a wind step, which it
/// has no input for) and the machine's own linearization at its starting state
/// (friction off, the trimmed state of the same inputs at t = 0): against the first
/// the deviation is the amplitude nonlinearity plus the model form, against the
/// second the amplitude nonlinearity alone.
enum class Reference { ReportModel = 0, Linearization = 1 };
inline const char* reference_name(Reference r) { return r == Reference::ReportModel ? "against_report_model" : "against_linearization"; }

struct Deviation {
  bool available = false;                              ///< false: no such reference for this input (the report for a wind step)
  std::array<double, 3> max_relative{}, rms_relative{};  ///< by output: tachometer, encoder, autocollimator
};

struct EnvelopePoint {
  double amplitude = 0.0;
  bool completed = false;
  std::string reason;
  /// The study's own measure (its `crossings`, results.csv's *_max_relative): against
  /// the report's model, or for a wind step against the linearization.
  std::array<double, 3> max_relative{}, rms_relative{};
  std::array<Deviation, 2> by_reference{};  ///< indexed by Reference
  std::string reference_problem;  ///< why the other reference is not available (completed points)
};

/// One amplitude: the machine against the linear model.
EnvelopePoint envelope_point(const EnvelopeSpec& spec, double amplitude);

/// Fills the summary's linearity fields when the scenario's input is a single step
/// (a rate or position step with no wind, or a wind step with no command motion) and
/// the run completed with at most 200 000 samples; leaves them unset otherwise.
void add_linearity(simulation::RunSummary& summary, const simulation::Scenario& sc, const multibody::MachineParameters& params,
                   const std::vector<multibody::MachineSample>& samples, bool completed);

/// The deviation of a run already made from the linear model `reference`'s response
/// to the same step input (`input`: rate_step, position_step or wind_step; `t_step`
/// the step's time): max |machine - linear| / max |linear| and the rms over the same
/// peak, by output; `options` (the run's) set the linearization's starting state.
/// Throws std::runtime_error with fewer than two samples, std::invalid_argument for
/// the report's model of a wind step (it has no wind input).
Deviation linear_deviation(const multibody::MachineParameters& params, const multibody::MachineInputs& in, const std::string& input,
                           double t_step, const std::vector<multibody::MachineSample>& samples, Reference reference,
                           const simulation::SimulationOptions& options);

struct EnvelopeCrossing {
  std::string output;
  Reference reference = Reference::ReportModel;
  double threshold = 0.0;
  /// The largest amplitude of the band where the deviation stays within the
  /// threshold (from the ladder's best point up), bisected; unset when no amplitude
  /// searched is within it. `above_range`: within it up to `to`.
  std::optional<double> amplitude, lower_amplitude;
  bool above_range = false;
};

/// The operating-point view beside the envelope: the drive linearized at a constant
/// rate (hydraulics::linearize: D/C, the valve's flow gain) and, for a rate step, the
/// machine linearized in a steady run at that rate (its eigenvalue paired with the
/// analytic dominant pole, the loop's complex pair of least |p|).
struct OperatingPoint {
  double rate_deg_s = 0.0;
  double D_over_C = 0.0;      ///< 1/s
  double flow_gain = 0.0;     ///< K_q, m^3/s per A
  std::optional<std::complex<double>> dominant_pole, analytic_dominant_pole;  ///< 1/s
};

/// One model-form switch set to the report's assumption at the floor's amplitude.
struct FloorSwitch {
  std::string name;       ///< contact_damping, countertorque_circuit, valve_null_slope, air, friction, backlash, ...
  std::string key, value;  ///< the scenario key and the report's value
  bool completed = false;
  std::string reason;
  std::array<std::array<double, 3>, 2> change{};  ///< [reference][output]: deviation with the switch minus the floor
  /// [reference][output]: the deviation with this effect alone (every other switch at
  /// the report's assumption), its floor when the effects do not add
  bool alone_completed = false;
  std::array<std::array<double, 3>, 2> alone{};
};

/// The small-amplitude floor: the deviation at the smallest amplitude searched, by
/// reference and output, and its attribution: the change when each model-form switch
/// alone is set to the report's assumption, the deviation with that effect alone (the
/// others at the report's), and the deviation with all of them set (what is left:
/// the integrator's tolerance and the amplitude nonlinearity at that amplitude).
struct EnvelopeFloor {
  double amplitude = 0.0;
  std::vector<FloorSwitch> switches;
  bool all_completed = false;
  std::array<std::array<double, 3>, 2> all_report{};  ///< [reference][output], every switch at once
};

struct EnvelopeResult {
  std::string axis, model;
  std::vector<OperatingPoint> operating_points;  ///< 0.004 (sidereal), 0.01, 0.03, 0.1, 0.2 deg/s
  std::vector<EnvelopePoint> points;  ///< every amplitude evaluated, ascending
  std::vector<EnvelopeCrossing> crossings;  ///< the study's own measure (EnvelopePoint::max_relative)
  /// by Reference; [ReportModel] is empty for a wind step
  std::array<std::vector<EnvelopeCrossing>, 2> by_reference;
  EnvelopeFloor floor;
};

/// The model-form switches the floor is attributed to, as {name, scenario key, the
/// report's value}: mesh contact damping 0, the ideal countertorque P_ct V_ct, the
/// linearized valve (its slope at null), no entrained air, no friction, no backlash,
/// no housing acceleration, an ideal valve (no spool lag), and for a wind step the
/// wind on the bullgear.
std::vector<FloorSwitch> model_form_switches(const std::string& input);

/// The ladder (in `jobs` threads), the bisections against each reference and the
/// floor's attribution; writes DIR/results.csv (one row per amplitude),
/// DIR/envelope.json ({"crossings": [...], "against_linearization": {"crossings",
/// "floor"}, "against_report_model": {...}}), DIR/envelope.svg and DIR/study.json.
EnvelopeResult run_envelope(const EnvelopeSpec& spec, const std::string& dir, int jobs);

}  // namespace antservo::studies

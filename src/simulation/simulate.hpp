#pragma once
// Time integration of an AxisMachine: SUNDIALS CVODE (BDF, Newton, dense) on the
// whole Simbody state y = (q, u, z) through the system's derivative, with every
// mesh contact change and valve saturation switch located as a root so no step
// straddles one; or a Simbody integrator (Runge-Kutta-Merson, CPodes) as a
// cross-check (no event location). Samples are handed out as they are computed,
// so an interrupted or failed run keeps what it computed.
#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "model/validation.hpp"
#include "multibody/axis_machine.hpp"
#include "simulation/cvode_integrator.hpp"

namespace antservo::simulation {

enum class Integrator { Cvode, SimbodyRKM, SimbodyCPodes };
const char* to_string(Integrator i);
Integrator parse_integrator(const std::string& s);  ///< "cvode", "simbody-rkm", "simbody-cpodes"

/// How CVODE's right-hand side is evaluated. Both give the same derivative to
/// rounding (tests/simulation/test_axis_machine.cpp); Direct is several times cheaper.
enum class DerivativePath {
  Direct,          ///< AxisMachine::derivative: the force code with Simbody's constant M^-1
  SimbodyRealize,  ///< system().realize(state, Stage::Acceleration), then the State's YDot
};
const char* to_string(DerivativePath d);
DerivativePath parse_derivative_path(const std::string& s);  ///< "direct", "simbody-realize"

/// Bounds of a run, so that any input ends in bounded time and memory.
struct SimulationLimits {
  static constexpr double kMaxDuration = 1e6;           ///< s (11.6 days of simulated time)
  static constexpr double kMinOutputInterval = 1e-6;    ///< s
  static constexpr long kMaxOutputRows = 1000000;       ///< CSV rows, duration / output_interval (about 400 MB of CSV)
  static constexpr double kMaxStepsPerSecond = 1e7;     ///< the largest work budget a scenario may ask
};

struct SimulationOptions {
  double duration = 1.0;         ///< s
  double output_interval = 0.01; ///< s
  double tolerance = 1e-7;       ///< relative; absolute tolerances scale with it
  Integrator integrator = Integrator::Cvode;
  /// Restart CVODE's multistep history at every located event. The machine's events
  /// are kinks (mesh torque and valve flow are continuous, their slopes jump), so
  /// stopping at them and continuing is as accurate (energy residual 3e-9 either way
  /// on the saturating slew) and 25 % cheaper; the restart stays available.
  bool restart_at_events = false;
  /// CVODE steps between Jacobian evaluations (CVODE's default 51): the machine is
  /// nearly linear between events, so 1000 saves a third of the derivative calls.
  long jacobian_interval = 1000;
  DerivativePath derivative = DerivativePath::Direct;  ///< CVODE only; Simbody's integrators always realize
  DenseSolver dense_solver = DenseSolver::Eigen;       ///< CVODE's Newton LU (cvode_integrator.hpp)
  /// When set and true, the run stops after the output row in progress (e.g. set by
  /// a SIGINT handler): not completed, stop_reason "interrupted at t = ...".
  const std::atomic<bool>* stop_request = nullptr;
  /// The run's inputs (command, wind) when set: the machine is built once and runs
  /// with any inputs (CVODE on the direct derivative path only; the Simbody paths
  /// read the machine's own). nullptr: the machine's own inputs.
  const multibody::MachineInputs* inputs = nullptr;
  /// Where a run starts (issue 20): Trim, the steady state of its inputs at t = 0
  /// (simulation/trim.hpp; CVODE only), or Rest, the preloaded rest state (a true
  /// start-up transient). Either way a friction joint stuck at t = 0 that needs more
  /// than its breakaway torque slips at once.
  enum class Initial { Trim, Rest };
  Initial initial = Initial::Trim;
  /// Work budget: the run stops (not completed, with the reason) when the
  /// integrator's steps exceed min_step_budget + max_steps_per_second x the
  /// simulated time so far. The shipped scenarios take 35 to 375 steps per
  /// simulated second (the 60 s saturating slew: 22 512); a run far beyond
  /// 1e5 per second is stiff beyond use (e.g. a contact stiffer than any gear).
  double max_steps_per_second = 1e5;
  long min_step_budget = 100000;

  /// Every broken rule (fields as the scenario's keys): duration (0, 1e6] s;
  /// output_interval [1e-6 s, duration] with at most 1e6 rows; tolerance
  /// [1e-12, 1e-2); jacobian_interval [1, 1e6]; max_steps_per_second [1, 1e7];
  /// min_step_budget [1, 1e9].
  model::ValidationIssues validate() const;
  /// Rows of output the run writes: the initial row plus ceil(duration / output_interval).
  long output_rows() const;
};

struct SimulationStatistics {
  long steps = 0, rhs_evaluations = 0, jacobian_evaluations = 0, error_test_failures = 0;
  long nonlinear_iterations = 0, nonlinear_failures = 0, root_stops = 0;
  int backlash_openings = 0, backlash_closings = 0;
  int control_mesh_openings = 0, control_mesh_closings = 0;  ///< the control-motor meshes (machine.control_motor_mesh)
  int saturation_entries = 0;
  double first_backlash_opening = -1.0;  ///< s; -1: none
  /// Each output mesh's located contact changes, in time order (at most
  /// kMaxMeshEvents; the counts above go on past it).
  struct MeshEvent {
    double time;
    int mesh;      ///< 0..3
    bool opening;  ///< true: the mesh left contact; false: it closed on a flank
  };
  std::vector<MeshEvent> mesh_events;
  static constexpr std::size_t kMaxMeshEvents = 1000000;
  /// true: the event counts are CVODE's located roots. false (Simbody's integrators,
  /// which locate no events here): they are counted from the output samples, so an
  /// opening and closing between two samples is missed and times are to one interval.
  bool events_located = false;
  double wall_seconds = 0.0;
};

struct SimulationResult {
  bool completed = false;
  double end_time = 0.0;
  std::string stop_reason;  ///< empty when completed; else where and why it stopped
  SimulationStatistics stats;
  std::vector<double> final_y;  ///< the state (q, u, z) where the run ended
  /// The start: "trim" or "rest"; the trim's residual relative to the rest state's
  /// (simulation::TrimResult), whether it converged, and why not.
  std::string initial_mode = "rest";
  double trim_residual_relative = 0.0;
  bool trim_converged = false;
  int trim_iterations = 0;
  std::string trim_problem;
  int breakaways_at_start = 0;  ///< friction joints released at t = 0
};

/// The state (q, u, z) a CVODE run of `machine` under `options` starts from: its
/// trim (options.initial) with the stuck joints past breakaway released, as
/// simulate() does at t = 0; `info` receives the trim's fields.
std::vector<double> initial_state_vector(const multibody::AxisMachine& machine, const SimulationOptions& options,
                                         SimulationResult* info = nullptr);

SimulationResult simulate(const multibody::AxisMachine& machine, const SimulationOptions& options,
                          const std::function<void(const multibody::MachineSample&)>& on_sample,
                          const std::function<void(double)>& on_progress = {});

}  // namespace antservo::simulation

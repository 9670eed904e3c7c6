#pragma once
// The nonlinear machine of one antenna axis (docs/nonlinear-model.md), in
// Simbody, everything referred to the motor shaft as in the linear model:
//   bodies: one MobilizedBody::Pin about the common axis for the bullgear J_B, each
//     modal inertia J_i, the alidade J_A1, J_A2 (elevation) and four gear reducers
//     (J_m/4 each, coordinate = motor angle relative to its housing J_A1 or ground);
//   forces (one Force::Custom, AxisForce, a thin adapter over drivetrain/ and
//     hydraulics/): modal springs K_i with dampers D_i and alidade springs K_A1, K_A2,
//     each reducer's output mesh a dead-zone spring of stiffness K_G/4 on the
//     deflection theta_Mk + theta_A1 - theta_B, the hydraulic motor torques
//     V/4 (P_A - P_B), the countertorques +-T_ct, and the wind torque on the bullgear;
//   continuous Z states of a custom subsystem (ControlSubsystem): line pressures
//     P_A, P_B, the rate-loop network states xM, xM+1 (linear-model equations) and
//     energy accumulators, so one (q, u, z) holds the whole machine.
// As in the report, the housing's motion in the motor equation (1/N_r) is left out
// by default: each reducer coordinate is its own pin to ground. With
// MachineOptions::housing_acceleration the reducers are pins on their housing, J_A1
// in elevation (coordinate theta_M - (1 - 1/N_r) theta_A1, inertial angle
// theta_M + theta_A1/N_r) or the turning structure J_B in azimuth (coordinate
// theta_M - (1 + 1/N_r) theta_B, inertial angle theta_M - theta_B/N_r).
// The SimTK namespace is never opened wholesale here: Eigen headers must stay usable beside it.
#include <Simbody.h>

#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "control/position_loop.hpp"
#include "drivetrain/friction.hpp"
#include "drivetrain/gear_mesh.hpp"
#include "hydraulics/calibration.hpp"
#include "hydraulics/countertorque_circuit.hpp"
#include "linear/lumped_axis.hpp"
#include "model/axis_model.hpp"

namespace antservo::multibody {

/// Model options: each simplification of the report is a switch, on by default
/// where the report makes it.
struct MachineOptions {
  bool linearized_orifice = true;   ///< report: linearized valve (false: sqrt-orifice edges)
  bool backlash = false;            ///< report: backlash removed by countertorque (true: dead-zone meshes)
  bool leakage = true;              ///< cross-port leakage (false: C_L = 0, D from the valve only)
  /// Keep the housing's motion in the motor equation, which the report drops (a
  /// 1/N_r effect). Elevation: the housing-acceleration term, each motor's inertial
  /// angle theta_M + theta_A1/N_r (reducers mounted on J_A1). Azimuth: the N-1/N
  /// revolution difference, the motors riding on the turning structure so that a
  /// motor turns N_r - 1 times in inertial space for N_r turns relative to its
  /// housing, inertial angle theta_M - theta_B/N_r (reducers mounted on J_B).
  bool housing_acceleration = false;
  double clearance = 0.0;           ///< total output-mesh backlash beta, motor-shaft rad
  double contact_damping_ratio = 0.02;  ///< mesh contact damping as a ratio of 2 sqrt(k J_m/4)
  /// Mesh contact law: false, a linear damper from the first instant of contact (a
  /// torque jump of c x' at closure); true, Hunt-Crossley T = k d (1 + c_hc d'),
  /// continuous at closure, c_hc = c / T_0 so that it damps like the linear law at
  /// the preload T_0 (drivetrain/gear_mesh.hpp). Scenario key machine.contact_law.
  bool hunt_crossley_contact = false;
  double countertorque_pressure = 0.0;  ///< P_ct, Pa over return (gauge differential)
  /// V_ct of each countertorque motor, m^3/rad at the motor shaft; 0: equal to a drive
  /// motor's, V/4 (assumed: the 70-m axes' eight motors are alike, Bartos 1992).
  double countertorque_displacement = 0.0;
  /// How the countertorque acts: an ideal torque P_ct V_ct (the report), or hydraulic
  /// motors on a pressure-regulated pair of lines (hydraulics/countertorque_circuit.hpp)
  /// whose pressure droops with flow, with their flow, leakage and heat. Scenario key
  /// machine.countertorque_model: ideal | hydraulic.
  enum class CountertorqueModel { Ideal, Hydraulic };
  CountertorqueModel countertorque_model = CountertorqueModel::Hydraulic;
  /// Whether the countertorque motors run on their regulated circuit: the hydraulic
  /// model, a countertorque pressure set, and no torque-bias profile in its place.
  bool countertorque_on_circuit() const {
    return countertorque_model == CountertorqueModel::Hydraulic && !torque_bias && countertorque_pressure > 0.0;
  }
  double countertorque_regulator_time_constant = 0.02;  ///< tau, s (assumed: a 50 ms-class pressure regulator)
  double countertorque_regulator_max_flow = 0.0;        ///< Q_max, m^3/s; 0: 4 V_ct x the rated motor rate (assumed)
  double valve_bandwidth_hz = 0.0;  ///< first-order valve (spool) bandwidth, Hz; 0: ideal valve (report; it quotes 50 Hz)
  bool torque_bias = false;         ///< countertorque follows the drive load (drivetrain::torque_bias) instead of P_ct V_ct
  drivetrain::TorqueBiasProfile torque_bias_profile;  ///< per reducer, N m at the motor shaft
  /// Optional control-motor rotor per reducer, meshing with the reducer's first gear
  /// through a second dead zone that the countertorque cannot preload (the report:
  /// backlash is removed everywhere but there). The hydraulic torque then acts on
  /// the rotor, the countertorque on the reducer, and the tachometer reads the rotor.
  bool control_motor_mesh = false;
  double control_motor_inertia_fraction = 0.5;  ///< rotor's share of J_m/4 (0..1)
  double control_motor_stiffness = 0.0;         ///< N m/rad at the motor shaft
  double control_motor_clearance = 0.0;         ///< total backlash, motor-shaft rad (0: none)
  /// The position loop ahead of the rate loop (control/position_loop.hpp): P or PI
  /// on the encoder (bullgear relative to the alidade) or the autocollimator
  /// (a0 theta_B + sum a_i theta_i, the RF axis in inertial space, as the linear
  /// model's autocollimator output), its rate and acceleration limits (which also
  /// act on a rate command), anti-windup and modes. Scenario block machine.position_loop.
  control::PositionLoopSettings position_loop;
  using PositionSensor = control::PositionLoopSettings::Sensor;
  /// Friction (drivetrain/friction.hpp: Coulomb + viscous + Stribeck, a stick state
  /// at rest, breakaway and sticking as located events) on each hydraulic motor
  /// (motor shaft, relative to its housing) and on the axis bearing (the bullgear
  /// relative to the alidade in elevation, to the ground in azimuth; referred to the
  /// motor shaft). Assumed values (no published figure for the DSN drives): each motor
  /// T_c = 1.2 N m, 1 % of its torque at full load pressure (116 N m), breakaway 1.5 T_c,
  /// Stribeck rate 0.5 motor rad/s (0.001 deg/s at the 70-m axes), viscous 2e-3 N m s/rad
  /// (0.25 N m at the full 125 motor rad/s); the bearing T_c = 2e4 N m at the axis
  /// (0.70 N m at the 70-m motor shaft), breakaway 1.5 T_c, Stribeck 0.001 deg/s, no
  /// viscous term. Sweep T_c over 0.1 % to 3 % of the rated torque and T_s/T_c over
  /// 1 to 2. Scenario keys machine.friction, machine.motor_friction.*,
  /// machine.bearing_friction.*.
  /// How the wind torque spreads over the structure: all on the bullgear (the
  /// residual body; the report's linear model), by inertia (each structure body's
  /// share J_k / (J_B + sum J_i) over the residual and the kept modal bodies: a wind
  /// pressure spread like the mass; the elevation alidade carries the gear's reaction,
  /// not wind), or by explicit shares [residual, mode 1, ..., mode N] summing to 1.
  /// Scenario key wind.distribution.
  enum class WindDistribution { Bullgear, Inertia, Shares };
  WindDistribution wind_distribution = WindDistribution::Inertia;
  std::vector<double> wind_shares;  ///< for Shares: 1 + the kept modes entries, summing to 1
  bool friction = true;
  drivetrain::FrictionParameters motor_friction{1.2, 1.8, 0.5, 2e-3};
  /// At the axis: N m, axis rad/s (1.745e-5 = 0.001 deg/s), N m s/rad; the machine
  /// refers it to the motor shaft through the gear ratio (T/N, v N, b/N^2).
  drivetrain::FrictionParameters bearing_friction{2e4, 3e4, 1.745e-5, 0.0};

  /// The report's machine: these defaults with friction off and the ideal
  /// countertorque P_ct V_ct (the other defaults are the report's already).
  static MachineOptions report() {
    MachineOptions o;
    o.friction = false;
    o.countertorque_model = CountertorqueModel::Ideal;
    o.wind_distribution = WindDistribution::Bullgear;
    return o;
  }

  /// Every broken rule, empty when usable; field names are the scenario's machine.*
  /// keys, values SI at the motor shaft. Ranges: clearances [0, 10] motor rad (the
  /// shipped 0.02 is 0.04 mdeg at the axis), positive when backlash is on; contact
  /// damping ratio [0, 2]; countertorque pressure [0, 1e8] Pa and displacement
  /// [0, 1e-2] m^3/rad; valve bandwidth [0, 1e4] Hz; torque-bias torques [0, 1e6]
  /// N m with max >= min and gain [0, 1e3]; control-motor inertia fraction (0, 1) and
  /// stiffness (0, 1e12] N m/rad; position gain [0, 1e3] 1/s; rate limit [0, 1e5]
  /// motor rad/s; acceleration limit [0, 1e7] motor rad/s^2 with tracking rate
  /// (0, 1e5] 1/s.
  model::ValidationIssues validate() const;
};

struct MachineParameters {
  linear::LumpedAxis axis;           ///< structure, motor, rate loop (SI, motor shaft)
  hydraulics::PhysicalDrive drive;   ///< valve, lines, displacement
  double calibration_rate = 0.0;     ///< motor rad/s at which the linearized orifice holds
  double gear_ratio = 1.0;
  MachineOptions options;
};

/// V_ct of each countertorque motor: the option, or a drive motor's V/4 when it is 0.
double countertorque_displacement(const MachineParameters& p);
/// The countertorque circuit of `p` (its regulator, lines and motors; used when
/// options.countertorque_model is Hydraulic).
hydraulics::CountertorqueCircuitParameters countertorque_circuit_parameters(const MachineParameters& p);

/// Parameters from a model description: the lumped axis of the linear model, the
/// drive calibrated to its omega_m and D/C (hydraulics::calibrate), the options.
MachineParameters machine_parameters(const model::AxisModel& model, const linear::LumpedAxisOptions& lump_options,
                                     const hydraulics::DriveDesign& design, const MachineOptions& options);

/// Time functions supplied by a scenario, all at the motor shaft.
struct MachineInputs {
  /// rad/s, the rate asked of the axis (the loop input is this times B(0), so that
  /// the steady rate equals it up to the rate loop's finite DC gain: 0.976 of it), or
  std::function<double(double)> rate_command;
  std::function<double(double)> position_command;  ///< rad (angle of the position sensor), used when set
  std::function<double(double)> position_rate;     ///< rad/s, feed-forward of the position command
  std::function<double(double)> wind_torque;       ///< N m in all, spread by MachineOptions::wind_distribution
};

/// Additive offsets on the inputs at one evaluation, beside the state (as a Drake
/// Context carries inputs beside the state): linearize perturbs them on one machine
/// to get the input matrices. Zero in every integration.
struct InputOffsets {
  double command = 0.0;      ///< on the rate command (motor rad/s) or, with a position loop, the position command (motor rad)
  double wind_torque = 0.0;  ///< N m in all (motor shaft), spread like the wind
};

/// What a user reads off one instant.
struct MachineSample {
  double time = 0.0;
  double rate_command = 0.0;     ///< motor rad/s
  double tachometer = 0.0;       ///< mean motor rate relative to housing, rad/s
  double encoder_angle = 0.0, encoder_rate = 0.0;       ///< rad, rad/s (bullgear relative to alidade)
  double autocollimator_angle = 0.0, autocollimator_rate = 0.0;
  double position_command = 0.0; ///< rad (integral of the rate command for rate scenarios)
  double P_A = 0.0, P_B = 0.0;   ///< Pa
  double valve_current = 0.0;    ///< A, after the limit
  double valve_current_demand = 0.0;  ///< A, before the limit
  bool saturated = false;
  std::array<double, 4> mesh_deflection{};  ///< motor rad
  std::array<int, 4> mesh_contact{};        ///< -1, 0, +1
  std::array<double, 4> mesh_torque{};      ///< N m
  std::array<double, 4> countertorque{};    ///< N m
  std::array<double, 4> control_mesh_deflection{};  ///< rotor - reducer, motor rad (0 without control-motor meshes)
  std::array<int, 4> control_mesh_contact{};        ///< -1, 0, +1
  double wind_torque = 0.0;      ///< N m in all (motor shaft), over the structure by wind_distribution
  double kinetic = 0.0, potential = 0.0;    ///< J
  double hydraulic_work = 0.0, dissipated = 0.0, external_work = 0.0;  ///< J, integrated
  double energy_throughput = 0.0;  ///< J: integral of |hydraulic| + |countertorque| + |wind| power + dissipation
  // The hydraulic circuits (absolute pressures, Pa; energies J integrated from the start).
  std::array<double, 2> P_ct{};   ///< countertorque pair pressures (0 with the ideal countertorque)
  std::array<double, 2> ct_regulator_flow{};  ///< m^3/s through each pair's regulator (+ from supply, - relieved)
  double supply_energy = 0.0;     ///< integral of the power units' net output P_S Q_S - P_R Q_R
  double supply_throughput = 0.0; ///< integral of |that power|
  double valve_loss = 0.0, leakage_loss = 0.0, relief_check_loss = 0.0, countertorque_loss = 0.0;
  double stored_energy = 0.0;     ///< compression energy of every line relative to rest (a function of the state)
  double supply_power = 0.0, heat_power = 0.0;  ///< W at this instant (heat: every hydraulic loss)
  double hydraulic_losses() const { return valve_loss + leakage_loss + relief_check_loss + countertorque_loss; }
  double friction_loss = 0.0;     ///< J dissipated by friction (motors and bearing), integrated
  int stuck_joints = 0;           ///< friction joints stuck at this instant
  double loop_integrator = 0.0;   ///< the position loop's integrator x_I, motor rad/s (0 for a P loop)
  bool loop_tracking = true;      ///< the position loop's mode: track (true) or slew
  /// Supply energy - shaft work - losses - stored-energy change since `first`: zero
  /// but for integration error. The shaft work is the mechanical side's (hydraulic_work:
  /// each motor's torque times its rate), so continuity is checked against the mechanics.
  double hydraulic_residual(const MachineSample& first) const {
    return (supply_energy - first.supply_energy) - (hydraulic_work - first.hydraulic_work) -
           (hydraulic_losses() - first.hydraulic_losses()) - (stored_energy - first.stored_energy);
  }
  /// (KE + PE) - (KE + PE)_0 - (hydraulic + external work - dissipation): zero but for integration error.
  double energy_residual(const MachineSample& first) const {
    return (kinetic + potential) - (first.kinetic + first.potential) - (hydraulic_work + external_work - dissipated);
  }
};

/// One root function of the machine (AxisMachine::root_table): its name and what a
/// sign change means, read by the integrators' event counting.
struct RootInfo {
  enum class Kind {
    MeshContact,         ///< an output mesh's contact margin: falling = opening, rising = closing
    ValveSaturation,     ///< |i| - limit: rising = entering saturation
    Relief,              ///< a line pressure minus the relief setting
    ControlMeshContact,  ///< a control-motor mesh's contact margin
    AccelerationLimit,   ///< the limiter's |slope| - limit
    CrossRelief,         ///< |P_A - P_B| - the cross-port relief setting
    MakeUp,              ///< a line pressure minus the make-up valves' opening pressure
    SupplyCheck,         ///< a line pressure minus the supply pressure (the supply check valve)
    Friction,            ///< a friction joint: its rate while it slips, |torque| - breakaway while stuck
    RateLimit,           ///< |position-loop output| - the rate limit (clamping anti-windup only)
    LoopMode,            ///< |position error| - the current mode's threshold (slew/track switching)
  };
  std::string name;  ///< e.g. "mesh 2 contact", "valve saturation", "relief A"
  Kind kind;
  int index = 0;     ///< the mesh or line (0-based) for per-item kinds
};

/// One entry of the state vector y = (q, u, z) (AxisMachine::state_table): its name,
/// unit and characteristic size, from which the integrator's absolute tolerances
/// (scale x rtol/1e-7) and linearize's difference steps are taken.
struct StateInfo {
  std::string name;  ///< e.g. "q bullgear", "u mode 2", "P_A"
  std::string unit;  ///< SI: "rad", "rad/s", "Pa", "J", "A"
  double scale = 1.0;  ///< the absolute tolerance at rtol 1e-7, in unit
};

class AxisMachine {
 public:
  /// `inputs` are the machine's own (the Simbody force element and subsystem read
  /// them); the overloads below take a run's inputs beside the state instead.
  AxisMachine(const MachineParameters& p, MachineInputs inputs);
  ~AxisMachine();

  const SimTK::MultibodySystem& system() const;
  SimTK::MultibodySystem& system();
  /// The preloaded equilibrium at rest (meshes at +-T_ct, pressures at mid supply).
  SimTK::State initial_state() const;
  SimTK::State initial_state(const MachineInputs& inputs) const;  ///< for a run with other inputs
  /// Reads the signals off a state (no realization needed: every signal is a
  /// function of t and y = (q, u, z)).
  MachineSample sample(const SimTK::State& s) const;
  MachineSample sample(double t, const double* y) const;
  MachineSample sample(double t, const double* y, const MachineInputs& inputs) const;
  /// Number of entries of y = (q, u, z), the State's Y layout.
  int state_size() const;
  /// Whether the state has discrete entries (the friction modes) that only
  /// handle_events changes: integrators must call it at every located root.
  bool has_discrete_states() const;
  /// At a located root (`fired`: the integrator's root flags, in root_table order):
  /// switches the friction joints whose root fired (a slipping joint that came to
  /// rest sticks, unless it then needs more than its breakaway torque; a stuck one at
  /// its breakaway torque slips along the net torque) and holds the stuck joints'
  /// rates at zero. Returns true when it changed y (the integrator must restart).
  bool handle_events(double t, double* y, const std::vector<int>& fired, const MachineInputs& inputs) const;
  /// The system's derivative y' = f(t, y), evaluated straight from the force code
  /// without a Simbody realization: q' = u for every pin, u' = M^-1 f with M from
  /// Simbody's calcM (constant: every body turns about the one common axis with its
  /// centre of mass on it, so M does not depend on q and there are no velocity
  /// terms), z' from the control subsystem's equations. It equals
  /// system().realize(s, Stage::Acceleration) followed by s.getYDot() to rounding
  /// (tested for every option), at a fraction of the cost.
  void derivative(double t, const double* y, double* ydot) const;
  /// The same with offsets on the inputs (linearize's B columns).
  void derivative(double t, const double* y, double* ydot, const InputOffsets& offsets) const;
  /// The same for other inputs than the machine's own: the constant part (bodies,
  /// drive, controller, M^-1) is built once and serves runs with any inputs
  /// (SimulationOptions::inputs); every evaluation reads only its arguments.
  void derivative(double t, const double* y, double* ydot, const MachineInputs& inputs, const InputOffsets& offsets = {}) const;
  /// Root functions for event location, one entry of root_table() each, in its
  /// order: mesh contact margins (4, when backlash is on), the valve saturation
  /// margin |i| - limit, the relief margins P_A - P_relief, P_B - P_relief (when a
  /// relief valve is set), the control-motor mesh margins (4, when those meshes have
  /// a clearance), and the acceleration limiter's clamp margin (when a limit is set).
  const std::vector<RootInfo>& root_table() const;
  int root_count() const;
  void roots(const SimTK::State& s, double* g) const;
  void roots(double t, const double* y, double* g) const;
  void roots(double t, const double* y, double* g, const MachineInputs& inputs) const;
  /// Every entry of y = (q, u, z) in order, named, with its unit and size.
  const std::vector<StateInfo>& state_table() const;
  /// Absolute tolerances per Y entry (q, u, z): state_table()'s scale times `scale`.
  std::vector<double> absolute_tolerances(double scale) const;
  const MachineParameters& parameters() const;
  const MachineInputs& inputs() const;

  struct Impl;  ///< the Simbody system and the force elements' shared state (opaque)

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace antservo::multibody

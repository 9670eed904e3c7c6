#include "multibody/axis_machine.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "control/rate_loop_controller.hpp"
#include "drivetrain/friction.hpp"
#include "drivetrain/power_ledger.hpp"
#include "hydraulics/countertorque_circuit.hpp"
#include "hydraulics/drive.hpp"
#include "hydraulics/fluid_power.hpp"
#include "input/yaml_util.hpp"

namespace antservo::multibody {

namespace {
constexpr int kReducers = 4;
constexpr int kMaxMobilities = 64;  // room for the mobility forces on the stack (the machine has at most 1 + modes + 2 + 8)
constexpr std::array<int, 4> kCountertorqueSign = {+1, +1, -1, -1};
/// The machine's state as the force code reads it: time and the system's Y = (q, u, z),
/// whether it comes from a SimTK::State or straight from an integrator's vector.
/// The inputs travel with the state (a Drake Context's inputs): the machine's own
/// ones, or those of one run (AxisMachine's overloads taking MachineInputs).
struct View {
  double t;
  const double* y;
  const MachineInputs* in;
  InputOffsets du{};  ///< zero but in linearize's input perturbations
};
View view(const SimTK::State& s, const MachineInputs& in) { return {s.getTime(), &s.getY()[0], &in, {}}; }
enum Z {
  kPA = 0, kPB, kXM, kXM1, kCommandAngle, kHydraulicWork, kDissipated, kExternalWork, kThroughput, kValve, kLimitedRate,
  kPct0, kPct1, kSupplyEnergy, kSupplyThroughput, kValveLoss, kLeakageLoss, kReliefCheckLoss, kCountertorqueLoss,
  kFrictionLoss, kFriction0, kFriction1, kFriction2, kFriction3, kFriction4, kIntegrator, kLoopMode, kZCount
};
constexpr int kMaxJoints = 5;  // four motors and the axis bearing
/// The Z states' table, in enum order: name, unit and characteristic size (the
/// absolute tolerance at rtol 1e-7). Pressures 1 Pa; the rate-loop networks 1e-6
/// (their units are those of K_r x rate, 1/s^3); the command angle 1e-9 rad; energies
/// 1e-9 J; the spool current 1e-9 A; the limited rate 1e-8 rad/s.
struct ZInfo {
  Z index;
  const char* name;
  const char* unit;
  double scale;
};
constexpr ZInfo kZTable[] = {
    {kPA, "P_A", "Pa", 1.0},
    {kPB, "P_B", "Pa", 1.0},
    {kXM, "xM rate-loop feedback network", "rad/s^3", 1e-6},
    {kXM1, "xM+1 rate-loop forward network", "rad/s^3", 1e-6},
    {kCommandAngle, "command angle", "rad", 1e-9},
    {kHydraulicWork, "hydraulic work", "J", 1e-9},
    {kDissipated, "dissipated energy", "J", 1e-9},
    {kExternalWork, "external work", "J", 1e-9},
    {kThroughput, "energy throughput", "J", 1e-9},
    {kValve, "valve spool current", "A", 1e-9},
    {kLimitedRate, "limited rate command", "rad/s", 1e-8},
    {kPct0, "P_ct pair 1 (reducers 1, 2)", "Pa", 1.0},
    {kPct1, "P_ct pair 2 (reducers 3, 4)", "Pa", 1.0},
    {kSupplyEnergy, "supply energy", "J", 1e-9},
    {kSupplyThroughput, "supply throughput", "J", 1e-9},
    {kValveLoss, "valve throttling loss", "J", 1e-9},
    {kLeakageLoss, "leakage loss", "J", 1e-9},
    {kReliefCheckLoss, "relief and check-valve loss", "J", 1e-9},
    {kCountertorqueLoss, "countertorque circuit loss", "J", 1e-9},
    {kFrictionLoss, "friction loss", "J", 1e-9},
    // friction modes: -1, +1 slipping that way, 0 stuck (discrete: rate 0, set at events)
    {kFriction0, "friction mode motor 1", "1", 1.0},
    {kFriction1, "friction mode motor 2", "1", 1.0},
    {kFriction2, "friction mode motor 3", "1", 1.0},
    {kFriction3, "friction mode motor 4", "1", 1.0},
    {kFriction4, "friction mode axis bearing", "1", 1.0},
    {kIntegrator, "position-loop integrator", "rad/s", 1e-8},
    // discrete: 1 track, 0 slew (control/position_loop.hpp), set at events
    {kLoopMode, "position-loop mode", "1", 1.0},
};
static_assert(sizeof(kZTable) / sizeof(kZTable[0]) == kZCount, "one kZTable entry per Z state");
constexpr bool z_table_in_order() {
  for (int i = 0; i < kZCount; ++i)
    if (kZTable[i].index != i) return false;
  return true;
}
static_assert(z_table_in_order(), "kZTable in the order of enum Z");
}  // namespace

double countertorque_displacement(const MachineParameters& p) {
  return p.options.countertorque_displacement > 0.0 ? p.options.countertorque_displacement : p.drive.displacement / kReducers;
}

hydraulics::CountertorqueCircuitParameters countertorque_circuit_parameters(const MachineParameters& p) {
  hydraulics::CountertorqueCircuitParameters c;
  const auto& d = p.drive;
  c.displacement = countertorque_displacement(p);
  c.pressure = p.options.countertorque_pressure;
  c.P_S = d.valve.P_S;
  c.P_R = d.valve.P_R;
  // Assumed: each pair's line like one drive line (volume, oil, air); each motor
  // leaks like a drive motor (a quarter of the drive's C_L).
  c.line.volume = d.line.volume;
  c.line.bulk_modulus = d.line.bulk_modulus;
  c.line.air = d.line.air;
  c.motor_leakage = d.line.leakage / kReducers;
  c.regulator_time_constant = p.options.countertorque_regulator_time_constant;
  // Assumed by default: enough for both pairs at the valve's rated motor rate,
  // 4 V_ct w_max (w_max = the rated flow over V).
  const double rated_rate = d.valve.K_v * d.valve.current_limit * std::sqrt(0.5 * (d.valve.P_S - d.valve.P_R)) / d.displacement;
  c.regulator_max_flow = p.options.countertorque_regulator_max_flow > 0.0 ? p.options.countertorque_regulator_max_flow
                                                                          : 4.0 * c.displacement * rated_rate;
  return c;
}

struct AxisMachine::Impl {
  MachineParameters p;
  MachineInputs in;
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter;
  SimTK::GeneralForceSubsystem forces;
  SimTK::MobilizedBody bull;
  std::vector<SimTK::MobilizedBody> modes;
  SimTK::MobilizedBody A1, A2;
  bool has_alidade = false;
  std::array<SimTK::MobilizedBody, kReducers> reducers;
  std::array<SimTK::MobilizedBody, kReducers> rotors;  // control-motor rotors (optional)
  bool has_rotors = false;
  drivetrain::GearMesh control_mesh;
  SimTK::SubsystemIndex control_index;
  std::vector<RootInfo> root_table;
  std::vector<StateInfo> state_table;
  // The physics parts, plain classes without Simbody (hydraulics/drive.hpp,
  // control/rate_loop_controller.hpp): this struct is the plumbing between them.
  hydraulics::HydraulicDrive drive;
  bool ct_hydraulic = false;  // countertorque motors on their regulated circuit (else an ideal torque)
  hydraulics::CountertorqueCircuit ct;
  control::RateLoopController controller;
  control::PositionLoop loop;
  double current_per_rate = 0.0;   // valve current per unit rate command (feed-through), A s/rad
  double current_per_drive = 0.0;  // valve current per unit drive omega_m^2 u, A s^3/rad
  /// A friction joint (drivetrain/friction.hpp): its relative rate v = sum c_i u_i over
  /// at most two generalized speeds, its torque applied along the same direction.
  struct FrictionJoint {
    drivetrain::FrictionParameters f;
    int n = 0;
    std::array<int, 2> y_index{}, mobility{};  // into Y (u entries) and the mobility forces
    std::array<double, 2> c{};
    int slot = 0;  // its mode is Z entry kFriction0 + slot (motors 0-3, the bearing 4)
  };
  std::vector<FrictionJoint> joints;  // the joints with friction
  std::vector<double> wind_share;     // [residual, mode 1..N]: each body's share of the wind torque
  // derived
  drivetrain::GearMesh mesh;
  double T_ct = 0.0, P_mid = 0.0, V = 0.0;
  hydraulics::LineParameters line;

  static control::RateLoopGains gains(const linear::LumpedAxis& ax) {
    return {ax.K_r, ax.omega_m, ax.rate_loop.forward_zero, ax.rate_loop.forward_pole, ax.rate_loop.feedback_zero, ax.rate_loop.feedback_pole};
  }
  Impl(const MachineParameters& params, MachineInputs inputs)
      : p(params),
        in(std::move(inputs)),
        matter(system),
        forces(system),
        drive(params.drive, params.calibration_rate,
              {params.options.linearized_orifice, params.options.leakage, params.options.valve_bandwidth_hz}),
        ct_hydraulic(params.options.countertorque_on_circuit()),
        ct(countertorque_circuit_parameters(params)),
        controller(gains(params.axis), drive.displacement(), drive.flow_gain()),
        loop(params.options.position_loop) {
    current_per_drive = controller.current_demand(0.0, 0.0, 1.0, 0.0);
    current_per_rate = controller.current_demand(controller.loop_input(1.0), 0.0, 0.0, 0.0);
  }

  const double* z(const View& s) const { return s.y + z_start; }
  // Each pin's q and u index in the system's state, found once: MobilizedBody::getOneQ
  // looks the matter subsystem up (dynamic_cast) on every call, and the root
  // functions need no realization at all.
  std::vector<int> q_index, u_index;  // by MobilizedBodyIndex, into the system's Y
  std::vector<int> mobility_index;     // by MobilizedBodyIndex, into the matter's mobility forces
  int z_start = 0, n_q = 0, n_u = 0, n_y = 0;  // the control subsystem's first Z entry in Y; sizes
  void index_states() {
    const SimTK::State& s = system.getDefaultState();
    z_start = s.getZStart() + s.getZStart(control_index);
    n_q = s.getNQ();
    n_u = s.getNU();
    n_y = s.getNY();
    const int nb = matter.getNumBodies();
    q_index.assign(static_cast<std::size_t>(nb), -1);
    u_index.assign(static_cast<std::size_t>(nb), -1);
    mobility_index.assign(static_cast<std::size_t>(nb), -1);
    const int q0 = s.getQStart(), u0 = s.getUStart();
    for (SimTK::MobilizedBodyIndex b(1); b < nb; ++b) {
      const SimTK::MobilizedBody& mb = matter.getMobilizedBody(b);
      q_index[b] = q0 + mb.getFirstQIndex(s);
      u_index[b] = u0 + mb.getFirstUIndex(s);
      mobility_index[b] = mb.getFirstUIndex(s);
    }
  }
  /// Adds a torque on body b's pin to the mobility forces (MobilizedBody::applyOneMobilityForce
  /// without its per-call subsystem lookup).
  void apply(const SimTK::MobilizedBody& b, double torque, double* mobility) const {
    mobility[mobility_index[b.getMobilizedBodyIndex()]] += torque;
  }
  double q(const SimTK::MobilizedBody& b, const View& s) const { return s.y[q_index[b.getMobilizedBodyIndex()]]; }
  double u(const SimTK::MobilizedBody& b, const View& s) const { return s.y[u_index[b.getMobilizedBodyIndex()]]; }
  double housing_q(const View& s) const { return has_alidade ? q(A1, s) : 0.0; }
  double housing_u(const View& s) const { return has_alidade ? u(A1, s) : 0.0; }

  /// The body the hydraulic motor turns: the control-motor rotor when modeled.
  const SimTK::MobilizedBody& motor(int k) const { return has_rotors ? rotors[k] : reducers[k]; }
  // Housing-mounted bodies (reducers, rotors): their motor angle relative to the
  // housing theta_M = q + c theta_mount with the housing-motion term kept (pins on
  // J_A1, c = 1 - 1/N_r, in elevation; on J_B, c = 1 + 1/N_r, in azimuth), c = 0 when
  // they are pins to ground.
  double housing_coupling = 0.0;
  SimTK::MobilizedBody mount;  // the body the reducers are pins on when housing_coupling != 0 (J_A1 or J_B)
  double mq(const SimTK::MobilizedBody& b, const View& s) const {
    return housing_coupling == 0.0 ? q(b, s) : q(b, s) + housing_coupling * q(mount, s);
  }
  double mu(const SimTK::MobilizedBody& b, const View& s) const {
    return housing_coupling == 0.0 ? u(b, s) : u(b, s) + housing_coupling * u(mount, s);
  }
  /// A torque on theta_M: T on the body's own mobility and c T on the mount (virtual work).
  void apply_motor(const SimTK::MobilizedBody& b, double torque, double* mobility) const {
    apply(b, torque, mobility);
    if (housing_coupling != 0.0) apply(mount, housing_coupling * torque, mobility);
  }
  double tachometer(const View& s) const {
    double t = 0.0;
    for (int k = 0; k < kReducers; ++k) t += mu(motor(k), s);
    return t / kReducers;
  }
  double control_deflection(int k, const View& s) const { return mq(rotors[k], s) - mq(reducers[k], s); }
  double control_deflection_rate(int k, const View& s) const { return mu(rotors[k], s) - mu(reducers[k], s); }
  /// Torque the rotor applies to the reducer through the control-motor mesh.
  double control_torque(int k, const View& s) const {
    return drivetrain::mesh_torque(control_mesh, control_deflection(k, s), control_deflection_rate(k, s));
  }
  double control_elastic(int k, const View& s) const {
    return drivetrain::mesh_elastic_torque(control_mesh, control_deflection(k, s));
  }
  double control_energy(int k, const View& s) const { return drivetrain::mesh_energy(control_mesh, control_deflection(k, s)); }
  double encoder_angle(const View& s) const { return q(bull, s) - housing_q(s); }
  double encoder_rate(const View& s) const { return u(bull, s) - housing_u(s); }
  double autocollimator_angle(const View& s) const {
    double a = p.axis.a0 * q(bull, s);
    for (std::size_t j = 0; j < modes.size(); ++j) a += p.axis.a[j] * q(modes[j], s);
    return a;
  }
  double autocollimator_rate(const View& s) const {
    double a = p.axis.a0 * u(bull, s);
    for (std::size_t j = 0; j < modes.size(); ++j) a += p.axis.a[j] * u(modes[j], s);
    return a;
  }
  double position_feedback(const View& s) const {
    return p.options.position_loop.sensor == MachineOptions::PositionSensor::Autocollimator ? autocollimator_angle(s)
                                                                                             : encoder_angle(s);
  }
  /// The position loop's error theta_c - theta, motor rad (0 without a position command).
  double position_error(const View& s) const {
    const MachineInputs& in = *s.in;
    return in.position_command ? in.position_command(s.t) + s.du.command - position_feedback(s) : 0.0;
  }
  /// The position loop's output u before the rate limit (control::PositionLoop), or
  /// the rate command without a position command, motor rad/s.
  double loop_output(const View& s) const {
    const double t = s.t;
    const MachineInputs& in = *s.in;
    if (in.position_command)
      return loop.output(position_error(s), z(s)[kIntegrator], in.position_rate ? in.position_rate(t) : 0.0);
    return (in.rate_command ? in.rate_command(t) : 0.0) + s.du.command;
  }
  /// The rate the command asks for before the acceleration limit.
  double desired_rate(const View& s) const { return loop.desired_rate(loop_output(s)); }
  /// The rate command the loop acts on: the desired rate, or the limiter's state r_l.
  double rate_command(const View& s) const { return loop.limits_acceleration() ? z(s)[kLimitedRate] : desired_rate(s); }
  double limiter_demand(const View& s) const { return loop.limiter_demand(desired_rate(s), z(s)[kLimitedRate]); }
  bool tracking_mode(const View& s) const { return std::lround(z(s)[kLoopMode]) != 0; }
  double current_demand(const View& s) const {
    const double* zz = z(s);
    return controller.current_demand(controller.loop_input(rate_command(s)), tachometer(s), zz[kXM], zz[kXM1]);
  }
  /// The current the valve acts on: the limited demand, or the spool state.
  double valve_current(const View& s) const { return drive.has_spool() ? z(s)[kValve] : drive.limit(current_demand(s)); }
  /// Countertorque on reducer k: +-P_ct V_ct, or the torque-bias profile of the drive's load share.
  double countertorque(int k, const View& s) const {
    if (ct_hydraulic) {
      const int pair = hydraulics::CountertorqueCircuit::pair_of(k);
      return ct.torque(pair, z(s)[kPct0 + pair]);
    }
    if (!p.options.torque_bias) return kCountertorqueSign[k] * T_ct;
    const double* zz = z(s);
    const double share = hydraulics::motor_torque(V / kReducers, zz[kPA], zz[kPB]);
    return kCountertorqueSign[k] * drivetrain::torque_bias(p.options.torque_bias_profile, share);
  }
  double deflection(int k, const View& s) const { return mq(reducers[k], s) + housing_q(s) - q(bull, s); }
  double deflection_rate(int k, const View& s) const { return mu(reducers[k], s) + housing_u(s) - u(bull, s); }
  // Output meshes: with backlash off the clearance is 0, a permanently engaged spring.
  double mesh_torque(int k, const View& s) const {
    return drivetrain::mesh_torque(mesh, deflection(k, s), deflection_rate(k, s));
  }
  double mesh_elastic(int k, const View& s) const { return drivetrain::mesh_elastic_torque(mesh, deflection(k, s)); }
  double mesh_energy(int k, const View& s) const { return drivetrain::mesh_energy(mesh, deflection(k, s)); }
  double wind(const View& s) const { return (s.in->wind_torque ? s.in->wind_torque(s.t) : 0.0) + s.du.wind_torque; }
  // The governing equations, written once over a View: the Simbody force element and
  // subsystem below are thin adapters over these, and derivative() calls them directly.

  /// Mobility forces (generalized torques, N m, indexed like the matter's u) of every
  /// force element; adds into `mobility`.
  void mobility_forces(const View& s, double* mobility, double* lambda = nullptr) const {
    const auto& ax = p.axis;
    const double qB = q(bull, s), uB = u(bull, s);
    const double W = wind(s);
    double TB = wind_share[0] * W;
    for (std::size_t i = 0; i < modes.size(); ++i) {
      const double T = -ax.K[i] * (q(modes[i], s) - qB) - ax.D[i] * (u(modes[i], s) - uB);
      apply(modes[i], T + wind_share[i + 1] * W, mobility);
      TB -= T;
    }
    double TA1 = 0.0;
    if (has_alidade) {
      const double q1 = q(A1, s), q2 = q(A2, s);
      const double T12 = -ax.K_A1 * (q1 - q2);
      TA1 += T12;
      apply(A2, -T12 - ax.K_A2 * q2, mobility);
    }
    const double* zz = z(s);
    const double Th = hydraulics::motor_torque(V / kReducers, zz[kPA], zz[kPB]);
    for (int k = 0; k < kReducers; ++k) {
      const double T = mesh_torque(k, s);
      if (has_rotors) {
        const double Tc = control_torque(k, s);
        apply_motor(rotors[k], Th - Tc, mobility);
        apply_motor(reducers[k], -T + Tc + countertorque(k, s), mobility);
      } else {
        apply_motor(reducers[k], -T + Th + countertorque(k, s), mobility);
      }
      TA1 -= T;
      TB += T;
    }
    if (has_alidade) apply(A1, TA1, mobility);
    apply(bull, TB, mobility);
    friction_forces(s, mobility, lambda);
  }
  double joint_rate(const FrictionJoint& j, const View& s) const {
    double v = 0.0;
    for (int i = 0; i < j.n; ++i) v += j.c[i] * s.y[j.y_index[i]];
    return v;
  }
  void apply_joint(const FrictionJoint& j, double torque, double* mobility) const {
    for (int i = 0; i < j.n; ++i) mobility[j.mobility[i]] += j.c[i] * torque;
  }
  /// a_j^T M^-1 x for a joint's direction a_j and a vector x indexed like the mobilities.
  double joint_inverse_mass(const FrictionJoint& j, const double* x) const {
    double r = 0.0;
    for (int i = 0; i < j.n; ++i) {
      const double* row = M_inv.data() + static_cast<std::size_t>(j.mobility[i]) * static_cast<std::size_t>(n_u);
      double a = 0.0;
      for (int k = 0; k < n_u; ++k) a += row[k] * x[k];
      r += j.c[i] * a;
    }
    return r;
  }
  /// The friction torques: slip friction on each slipping joint, and on the stuck ones
  /// the constraint torques lambda that hold their relative acceleration at zero,
  /// (A M^-1 A^T) lambda = -A M^-1 f (f every other mobility force). `lambda` (may be
  /// null) receives each stuck joint's torque by slot, 0 for a slipping one.
  void friction_forces(const View& s, double* mobility, double* lambda) const {
    if (joints.empty()) return;
    const double* zz = z(s);
    std::array<int, kMaxJoints> stuck{};
    int ns = 0;
    for (std::size_t j = 0; j < joints.size(); ++j) {
      const int mode = static_cast<int>(std::lround(zz[kFriction0 + joints[j].slot]));
      if (lambda) lambda[j] = 0.0;
      if (mode != 0) apply_joint(joints[j], drivetrain::slip_friction(joints[j].f, mode, joint_rate(joints[j], s)), mobility);
      else stuck[static_cast<std::size_t>(ns++)] = static_cast<int>(j);
    }
    if (ns == 0) return;
    // G lambda = r, G_ik = a_i^T M^-1 a_k, r_i = -a_i^T M^-1 f; ns <= 5: Gaussian elimination.
    double G[kMaxJoints][kMaxJoints + 1];
    std::array<double, kMaxMobilities> e{};
    for (int a = 0; a < ns; ++a) {
      const FrictionJoint& ja = joints[static_cast<std::size_t>(stuck[static_cast<std::size_t>(a)])];
      G[a][ns] = -joint_inverse_mass(ja, mobility);
      for (int b = 0; b < ns; ++b) {
        const FrictionJoint& jb = joints[static_cast<std::size_t>(stuck[static_cast<std::size_t>(b)])];
        e.fill(0.0);
        apply_joint(jb, 1.0, e.data());
        G[a][b] = joint_inverse_mass(ja, e.data());
      }
    }
    for (int c = 0; c < ns; ++c) {
      int piv = c;
      for (int r = c + 1; r < ns; ++r)
        if (std::abs(G[r][c]) > std::abs(G[piv][c])) piv = r;
      for (int k = 0; k <= ns; ++k) std::swap(G[c][k], G[piv][k]);
      for (int r = c + 1; r < ns; ++r) {
        const double q = G[r][c] / G[c][c];
        for (int k = c; k <= ns; ++k) G[r][k] -= q * G[c][k];
      }
    }
    std::array<double, kMaxJoints> l{};
    for (int c = ns - 1; c >= 0; --c) {
      double v = G[c][ns];
      for (int k = c + 1; k < ns; ++k) v -= G[c][k] * l[static_cast<std::size_t>(k)];
      l[static_cast<std::size_t>(c)] = v / G[c][c];
    }
    for (int a = 0; a < ns; ++a) {
      const std::size_t j = static_cast<std::size_t>(stuck[static_cast<std::size_t>(a)]);
      apply_joint(joints[j], l[static_cast<std::size_t>(a)], mobility);
      if (lambda) lambda[j] = l[static_cast<std::size_t>(a)];
    }
  }
  /// Friction power dissipated (slipping joints), W.
  double friction_dissipation(const View& s) const {
    double P = 0.0;
    const double* zz = z(s);
    for (std::size_t j = 0; j < joints.size(); ++j) {
      const int mode = static_cast<int>(std::lround(zz[kFriction0 + joints[j].slot]));
      if (mode == 0) continue;
      const double v = joint_rate(joints[j], s);
      P -= drivetrain::slip_friction(joints[j].f, mode, v) * v;
    }
    return P;
  }
  /// Potential energy of the springs and meshes, J.
  double potential_energy(const View& s) const {
    const auto& ax = p.axis;
    const double qB = q(bull, s);
    double e = 0.0;
    for (std::size_t i = 0; i < modes.size(); ++i) {
      const double d = q(modes[i], s) - qB;
      e += 0.5 * ax.K[i] * d * d;
    }
    if (has_alidade) {
      const double q1 = q(A1, s), q2 = q(A2, s);
      e += 0.5 * ax.K_A1 * (q1 - q2) * (q1 - q2) + 0.5 * ax.K_A2 * q2 * q2;
    }
    for (int k = 0; k < kReducers; ++k) {
      e += mesh_energy(k, s);
      if (has_rotors) e += control_energy(k, s);
    }
    return e;
  }
  /// The hydraulic circuits at one instant: the drive's lines and, when modelled, the
  /// countertorque pairs, each path's flow and power (hydraulics/drive.hpp,
  /// hydraulics/countertorque_circuit.hpp).
  struct HydraulicState {
    hydraulics::HydraulicDrive::Evaluation drive;
    std::array<hydraulics::CountertorqueCircuit::PairEvaluation, 2> pair{};
    double supply() const { return drive.powers.supply + pair[0].supply + pair[1].supply; }
    double countertorque_loss() const {
      return pair[0].regulator_loss + pair[0].leakage_loss + pair[1].regulator_loss + pair[1].leakage_loss;
    }
    double heat() const { return drive.powers.losses() + countertorque_loss(); }
  };
  HydraulicState hydraulic_state(const View& s, double current, double tach) const {
    const double* zz = z(s);
    HydraulicState h;
    h.drive = drive.evaluate(current, tach, zz[kPA], zz[kPB]);
    if (ct_hydraulic)
      for (int g = 0; g < 2; ++g) h.pair[g] = ct.evaluate(g, zz[kPct0 + g], mu(reducers[2 * g], s), mu(reducers[2 * g + 1], s));
    return h;
  }
  /// Compression energy of every line, J, relative to the rest state (lines at mid
  /// pressure, countertorque pairs at their rest pressure).
  double stored_energy(const View& s) const {
    const double* zz = z(s);
    double e = drive.stored_energy(zz[kPA], zz[kPB]);
    if (ct_hydraulic) e += ct.stored_energy(zz[kPct0]) + ct.stored_energy(zz[kPct1]);
    return e;
  }
  /// Z-state rates: line pressures, rate-loop networks, command integral, valve spool,
  /// and the power bookkeeping (hydraulic, dissipated, external, gross).
  void control_rates(const View& s, double* zd) const {
    const auto& ax = p.axis;
    const double* zz = z(s);
    // The command, the tachometer and the valve demand once per evaluation.
    const double commanded = rate_command(s), tach = tachometer(s), r = controller.loop_input(commanded);
    const double demand = controller.current_demand(r, tach, zz[kXM], zz[kXM1]);
    const double limited = drive.limit(demand);
    const double i = drive.has_spool() ? zz[kValve] : limited;
    zd[kValve] = drive.spool_rate(limited, zz[kValve]);
    const HydraulicState h = hydraulic_state(s, i, tach);
    zd[kPA] = h.drive.rates.dP_A;
    zd[kPB] = h.drive.rates.dP_B;
    for (int g = 0; g < 2; ++g) zd[kPct0 + g] = h.pair[g].dP;
    zd[kSupplyEnergy] = h.supply();
    zd[kSupplyThroughput] = std::abs(h.supply());
    zd[kValveLoss] = h.drive.powers.valve_throttling;
    zd[kLeakageLoss] = h.drive.powers.leakage;
    zd[kReliefCheckLoss] = h.drive.powers.relief_and_check;
    zd[kCountertorqueLoss] = h.countertorque_loss();
    const control::RateLoopController::NetworkRates nr = controller.network_rates(r, tach, zz[kXM], zz[kXM1]);
    zd[kXM] = nr.xM;
    // Anti-windup (control::PositionLoop): the valve's excess demand, in drive and in
    // rate-command units, acts on the lag network and, with the rate and
    // acceleration limits, on the integrator.
    const double valve_excess = demand - limited;
    zd[kXM1] = loop.lag_network_rate(nr.xM1, valve_excess / current_per_drive, p.axis.rate_loop.forward_zero);
    zd[kCommandAngle] = s.in->position_command ? 0.0 : commanded;
    const double u_loop = loop_output(s);
    zd[kLimitedRate] = loop.limiter_rate(loop.desired_rate(u_loop), zz[kLimitedRate]);
    zd[kIntegrator] = s.in->position_command
                          ? loop.integrator_rate(position_error(s), zz[kIntegrator],
                                                 loop.saturation_excess(u_loop, zz[kLimitedRate], valve_excess / current_per_rate),
                                                 tracking_mode(s))
                          : 0.0;
    zd[kLoopMode] = 0.0;  // discrete: changed only by handle_events
    // Power bookkeeping (drivetrain::PowerLedger).
    const double Th = hydraulics::motor_torque(V / kReducers, zz[kPA], zz[kPB]);
    drivetrain::PowerLedger ledger;
    {
      const double W = wind(s);
      ledger.external(wind_share[0] * W, u(bull, s));
      for (std::size_t i = 0; i < modes.size(); ++i)
        if (wind_share[i + 1] != 0.0) ledger.external(wind_share[i + 1] * W, u(modes[i], s));
    }
    for (int k = 0; k < kReducers; ++k) {
      ledger.reducer(Th, mu(motor(k), s), countertorque(k, s), mu(reducers[k], s), ct_hydraulic);
      ledger.dissipation((mesh_torque(k, s) - mesh_elastic(k, s)) * deflection_rate(k, s));
      if (has_rotors) ledger.dissipation((control_torque(k, s) - control_elastic(k, s)) * control_deflection_rate(k, s));
    }
    for (std::size_t j = 0; j < modes.size(); ++j) {
      const double du = u(modes[j], s) - u(bull, s);
      ledger.dissipation(ax.D[j] * du * du);
    }
    const double friction = friction_dissipation(s);
    ledger.dissipation(friction);
    zd[kFrictionLoss] = friction;
    for (int j = kFriction0; j <= kFriction4; ++j) zd[j] = 0.0;  // discrete: changed only by handle_events
    zd[kHydraulicWork] = ledger.hydraulic();
    zd[kDissipated] = ledger.dissipated();
    zd[kExternalWork] = ledger.external();
    zd[kThroughput] = ledger.throughput();
  }

  // The mass matrix. Every mobilizer is a pin about the one common axis and every
  // body's centre of mass lies on it, so M does not depend on q and there are no
  // velocity (Coriolis, gyroscopic) terms: M u' = f exactly. M and its inverse are
  // taken from Simbody (calcM, calcMInv) once, at construction.
  std::vector<double> M, M_inv;  // n_u x n_u, row-major
  double kinetic_energy(const View& s) const {
    const double* u0 = s.y + n_q;
    double e = 0.0;
    for (int i = 0; i < n_u; ++i) {
      double r = 0.0;
      for (int j = 0; j < n_u; ++j) r += M[static_cast<std::size_t>(i * n_u + j)] * u0[j];
      e += u0[i] * r;
    }
    return 0.5 * e;
  }
};

namespace {

/// All the machine's force elements in one Force::Custom (one pass per realization
/// instead of ten): the modal springs K_i and dampers D_i to the bullgear, the
/// alidade springs K_A1 (J_A1-J_A2) and K_A2 (J_A2-ground); the four output meshes
/// (drivetrain::mesh_torque on theta_Mk + theta_A1 - theta_B: -T on reducer k and on
/// its housing J_A1, +T on the bullgear); the hydraulic motor torques V/4 (P_A - P_B)
/// and the countertorques on each reducer coordinate (relative to the housing, so no
/// reaction term in these coordinates); and the wind torque on the bullgear.
class AxisForce : public SimTK::Force::Custom::Implementation {
 public:
  explicit AxisForce(const AxisMachine::Impl* m) : m_(m) {}
  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>&, SimTK::Vector_<SimTK::Vec3>&,
                 SimTK::Vector& mobility) const override {
    std::array<double, kMaxMobilities> f{};
    m_->mobility_forces(view(s, m_->in), f.data());
    for (int i = 0; i < m_->n_u; ++i) mobility[i] += f[static_cast<std::size_t>(i)];
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State& s) const override { return m_->potential_energy(view(s, m_->in)); }

 private:
  const AxisMachine::Impl* m_;
};

/// Z states: line pressures, rate-loop networks, the integral of the rate command,
/// and the energy accumulators (hydraulic work, dissipation, external work).
class ControlGuts : public SimTK::Subsystem::Guts {
 public:
  explicit ControlGuts(const AxisMachine::Impl* m) : Guts("antservo control", "1"), m_(m) {}
  Guts* cloneImpl() const override { return new ControlGuts(*this); }
  int realizeSubsystemTopologyImpl(SimTK::State& s) const override {
    allocateZ(s, SimTK::Vector(kZCount, 0.0));
    return 0;
  }
  int realizeSubsystemAccelerationImpl(const SimTK::State& s) const override {
    std::array<double, kZCount> zd{};
    m_->control_rates(view(s, m_->in), zd.data());
    SimTK::Vector& out = updZDot(s);
    for (int i = 0; i < kZCount; ++i) out[i] = zd[static_cast<std::size_t>(i)];
    return 0;
  }

 private:
  const AxisMachine::Impl* m_;
};

class ControlSubsystem : public SimTK::Subsystem {
 public:
  ControlSubsystem(SimTK::MultibodySystem& sys, const AxisMachine::Impl* m) {
    adoptSubsystemGuts(new ControlGuts(m));
    sys.adoptSubsystem(*this);
  }
};

SimTK::Body::Rigid rotor(double J) {
  // Only the inertia about the pin axis (z) matters; a sphere-like inertia keeps it valid.
  return SimTK::Body::Rigid(SimTK::MassProperties(1.0, SimTK::Vec3(0), SimTK::Inertia(J, J, J)));
}

}  // namespace

model::ValidationIssues MachineOptions::validate() const {
  using model::check_range;
  model::ValidationIssues out;
  check_range(out, "clearance_motor_rad", clearance, 0.0, 10.0, "backlash clearance in motor rad");
  if (backlash && !(clearance > 0.0))
    out.push_back({"clearance_motor_rad", model::value_text(clearance), "a positive clearance (backlash is on)"});
  check_range(out, "contact_damping_ratio", contact_damping_ratio, 0.0, 2.0, "mesh contact damping ratio");
  check_range(out, "countertorque_pressure", countertorque_pressure, 0.0, 1e8, "countertorque pressure in Pa");
  check_range(out, "countertorque_displacement", countertorque_displacement, 0.0, 1e-2, "countertorque motor displacement in m^3/rad (0: a drive motor's)");
  check_range(out, "countertorque_regulator_time_constant", countertorque_regulator_time_constant, 1e-5, 10.0, "regulator time constant in s");
  check_range(out, "countertorque_regulator_max_flow", countertorque_regulator_max_flow, 0.0, 1.0, "regulator flow in m^3/s (0: 4 V_ct w_max)");
  check_range(out, "valve_bandwidth_hz", valve_bandwidth_hz, 0.0, 1e4, "valve bandwidth in Hz (0: ideal valve)");
  if (torque_bias) {
    check_range(out, "torque_bias.min_motor_Nm", torque_bias_profile.T_min, 0.0, 1e6, "torque in N m at the motor shaft");
    check_range(out, "torque_bias.gain", torque_bias_profile.gain, 0.0, 1e3, "dimensionless gain");
    check_range(out, "torque_bias.max_motor_Nm", torque_bias_profile.T_max, 0.0, 1e6, "torque in N m at the motor shaft");
    if (torque_bias_profile.T_max < torque_bias_profile.T_min)
      out.push_back({"torque_bias.max_motor_Nm", model::value_text(torque_bias_profile.T_max), "max_motor_Nm >= min_motor_Nm"});
  }
  if (control_motor_mesh) {
    check_range(out, "control_motor_mesh.inertia_fraction", control_motor_inertia_fraction, 0.0, 1.0, "fraction of J_m/4", true);
    if (control_motor_inertia_fraction >= 1.0) out.push_back({"control_motor_mesh.inertia_fraction", model::value_text(control_motor_inertia_fraction), "a fraction below 1"});
    check_range(out, "control_motor_mesh.stiffness", control_motor_stiffness, 0.0, 1e12, "mesh stiffness in N m/rad", true);
    check_range(out, "control_motor_mesh.clearance_motor_rad", control_motor_clearance, 0.0, 10.0, "clearance in motor rad");
  }
  for (auto& issue : model::prefixed(position_loop.validate(), "position_loop")) out.push_back(std::move(issue));
  if (wind_distribution == WindDistribution::Shares) {
    double sum = 0.0;
    for (std::size_t i = 0; i < wind_shares.size(); ++i) {
      check_range(out, "wind.distribution[" + std::to_string(i) + "]", wind_shares[i], 0.0, 1.0, "a body's share of the wind torque");
      sum += wind_shares[i];
    }
    if (wind_shares.empty() || !(std::abs(sum - 1.0) <= 1e-9))
      out.push_back({"wind.distribution", model::value_text(sum) + " in all", "shares that sum to 1 (to 1e-9)"});
  }
  if (friction) {
    auto check_friction = [&](const std::string& key, const drivetrain::FrictionParameters& f, const char* unit) {
      check_range(out, key + ".coulomb", f.coulomb, 0.0, 1e8, unit);
      check_range(out, key + ".breakaway", f.breakaway, 0.0, 1e8, unit);
      if (f.breakaway < f.coulomb) out.push_back({key + ".breakaway", model::value_text(f.breakaway), "a breakaway torque at least the Coulomb torque"});
      check_range(out, key + ".stribeck_rate", f.stribeck_rate, 0.0, 1e5, "Stribeck rate in rad/s", true);
      check_range(out, key + ".viscous", f.viscous, 0.0, 1e8, "viscous coefficient in N m s/rad");
    };
    check_friction("motor_friction", motor_friction, "torque in N m at the motor shaft");
    check_friction("bearing_friction", bearing_friction, "torque in N m at the axis");
  }
  return out;
}

MachineParameters machine_parameters(const model::AxisModel& model, const linear::LumpedAxisOptions& lump_options,
                                     const hydraulics::DriveDesign& design, const MachineOptions& options) {
  MachineParameters p;
  p.axis = linear::lump(model, lump_options);
  p.drive = hydraulics::calibrate(model.J_m, model.omega_m, model.D_over_C, design);
  p.calibration_rate = p.drive.calibration_rate;
  p.gear_ratio = model.gear_ratio;
  p.options = options;
  return p;
}

namespace {
/// The parameters, once their options are valid (before any part is built from them).
const MachineParameters& validated(const MachineParameters& p) {
  model::throw_if_invalid(p.options.validate(), "MachineOptions");
  return p;
}
}  // namespace

AxisMachine::AxisMachine(const MachineParameters& params, MachineInputs inputs)
    : impl_(std::make_unique<Impl>(validated(params), std::move(inputs))) {
  Impl& m = *impl_;
  const auto& ax = m.p.axis;
  const auto& o = m.p.options;
  if (const std::string problem = hydraulics::countertorque_pressure_problem(o.countertorque_pressure, m.p.drive.valve.P_S, m.p.drive.valve.P_R);
      !problem.empty())
    model::throw_if_invalid({{"countertorque_pressure", model::value_text(o.countertorque_pressure) + " Pa", problem}}, "MachineParameters");
  if (m.ct_hydraulic) {
    const auto& c = m.ct.parameters();
    const double leak = 2.0 * c.motor_leakage * c.pressure;
    if (!(leak < c.regulator_max_flow))
      model::throw_if_invalid({{"countertorque_regulator_max_flow", model::value_text(c.regulator_max_flow) + " m^3/s",
                                "a regulator flow above the leakage of two motors at P_ct, " + model::value_text(leak) + " m^3/s"}},
                              "MachineParameters");
  }
  m.V = m.drive.displacement();
  m.line = m.drive.line();
  m.P_mid = m.drive.mid_pressure();
  // The countertorque at rest: P_ct V_ct (ideal), or V_ct (P_rest - P_R) on the
  // regulated circuit (P_rest a droop Q_leak/G below the setting).
  m.T_ct = m.ct_hydraulic ? m.ct.torque(0, m.ct.rest_pressure()) : o.countertorque_pressure * countertorque_displacement(m.p);
  m.mesh.stiffness = ax.K_G / kReducers;
  m.mesh.clearance = o.backlash ? o.clearance : 0.0;
  m.mesh.contact_damping = o.contact_damping_ratio * 2.0 * std::sqrt(m.mesh.stiffness * ax.J_m / kReducers);
  if (o.hunt_crossley_contact) {
    // Damps like the linear law at the preload's overtravel d_ref = T_0/k (T_0 the
    // countertorque at rest), or at half the clearance without a preload (assumed).
    const double T0 = o.torque_bias ? drivetrain::torque_bias(o.torque_bias_profile, 0.0) : m.T_ct;
    const double d_ref = T0 > 0.0 ? T0 / m.mesh.stiffness : 0.5 * m.mesh.clearance;
    m.mesh.hunt_crossley = d_ref > 0.0;
    m.mesh.hunt_crossley_damping = d_ref > 0.0 ? m.mesh.contact_damping / (m.mesh.stiffness * d_ref) : 0.0;
  }

  const SimTK::Transform X;
  m.bull = SimTK::MobilizedBody::Pin(m.matter.Ground(), X, rotor(ax.J_B), X);
  for (int i = 0; i < ax.modes; ++i) {
    m.modes.push_back(SimTK::MobilizedBody::Pin(m.matter.Ground(), X, rotor(ax.J[i]), X));
  }
  if (ax.has_alidade) {
    m.has_alidade = true;
    m.A1 = SimTK::MobilizedBody::Pin(m.matter.Ground(), X, rotor(ax.J_A1), X);
    m.A2 = SimTK::MobilizedBody::Pin(m.matter.Ground(), X, rotor(ax.J_A2), X);
  }
  m.has_rotors = o.control_motor_mesh;
  const double f = m.has_rotors ? o.control_motor_inertia_fraction : 0.0;
  if (m.has_rotors) {
    m.control_mesh.stiffness = o.control_motor_stiffness;
    m.control_mesh.clearance = o.control_motor_clearance;
    m.control_mesh.contact_damping = o.contact_damping_ratio * 2.0 * std::sqrt(o.control_motor_stiffness * f * ax.J_m / kReducers);
    if (o.hunt_crossley_contact && o.control_motor_clearance > 0.0) {  // no preload: d_ref = clearance/2 (assumed)
      m.control_mesh.hunt_crossley = true;
      m.control_mesh.hunt_crossley_damping = m.control_mesh.contact_damping / (o.control_motor_stiffness * 0.5 * o.control_motor_clearance);
    }
  }
  // Housing motion in the motor equation (see MachineOptions::housing_acceleration):
  // elevation, reducers on J_A1, inertial angle theta_M + theta_A1/N_r; azimuth,
  // reducers on the turning structure J_B, inertial angle theta_M - theta_B/N_r.
  // A pin on the mount with coordinate theta_M - c theta_mount has inertial angle
  // theta_M + (1 - c) theta_mount.
  if (o.housing_acceleration) {
    const double N = m.p.gear_ratio;
    m.mount = m.has_alidade ? m.A1 : m.bull;
    m.housing_coupling = m.has_alidade ? 1.0 - 1.0 / N : 1.0 + 1.0 / N;
  }
  SimTK::MobilizedBody& mount = o.housing_acceleration ? m.mount : m.matter.updGround();
  for (int k = 0; k < kReducers; ++k) {
    m.reducers[k] = SimTK::MobilizedBody::Pin(mount, X, rotor((1.0 - f) * ax.J_m / kReducers), X);
    if (m.has_rotors) m.rotors[k] = SimTK::MobilizedBody::Pin(mount, X, rotor(f * ax.J_m / kReducers), X);
  }
  SimTK::Force::Custom(m.forces, new AxisForce(&m));
  ControlSubsystem control(m.system, &m);
  m.control_index = control.getMySubsystemIndex();
  m.system.realizeTopology();
  m.system.realizeModel(m.system.updDefaultState());
  m.index_states();
  if (m.z_start + kZCount != m.n_y || m.n_q != m.n_u)
    throw std::logic_error("AxisMachine: unexpected state layout (pins and one control subsystem expected)");
  if (m.n_u > kMaxMobilities)
    throw std::invalid_argument("AxisMachine: " + std::to_string(m.n_u) + " bodies, more than the " +
                                std::to_string(kMaxMobilities) + " it has room for");
  // The wind's spread over the structure (MachineOptions::wind_distribution).
  {
    const std::size_t nb = 1 + static_cast<std::size_t>(ax.modes);
    m.wind_share.assign(nb, 0.0);
    if (o.wind_distribution == MachineOptions::WindDistribution::Bullgear) {
      m.wind_share[0] = 1.0;
    } else if (o.wind_distribution == MachineOptions::WindDistribution::Inertia) {
      double J = ax.J_B;
      for (int i = 0; i < ax.modes; ++i) J += ax.J[static_cast<std::size_t>(i)];
      m.wind_share[0] = ax.J_B / J;
      for (int i = 0; i < ax.modes; ++i) m.wind_share[static_cast<std::size_t>(i) + 1] = ax.J[static_cast<std::size_t>(i)] / J;
    } else {
      if (o.wind_shares.size() != nb)
        model::throw_if_invalid({{"wind.distribution", std::to_string(o.wind_shares.size()) + " shares",
                                  std::to_string(nb) + " shares: the residual body and each of the " + std::to_string(ax.modes) + " kept modes"}},
                                "MachineParameters");
      m.wind_share = o.wind_shares;
    }
  }
  // Friction joints (drivetrain/friction.hpp): each hydraulic motor in its housing
  // (the rotor when control-motor meshes are modelled), and the axis bearing (the
  // bullgear relative to the alidade in elevation, to the ground in azimuth).
  if (o.friction) {
    auto joint = [&](const drivetrain::FrictionParameters& f, int slot, const SimTK::MobilizedBody& b, const SimTK::MobilizedBody* other,
                     double c_other) {
      if (!f.active()) return;
      Impl::FrictionJoint j;
      j.f = f;
      j.slot = slot;
      const auto add = [&](const SimTK::MobilizedBody& body, double c) {
        j.y_index[static_cast<std::size_t>(j.n)] = m.u_index[body.getMobilizedBodyIndex()];
        j.mobility[static_cast<std::size_t>(j.n)] = m.mobility_index[body.getMobilizedBodyIndex()];
        j.c[static_cast<std::size_t>(j.n)] = c;
        ++j.n;
      };
      add(b, 1.0);
      if (other && c_other != 0.0) add(*other, c_other);
      m.joints.push_back(j);
    };
    for (int k = 0; k < kReducers; ++k) joint(o.motor_friction, k, m.motor(k), &m.mount, m.housing_coupling);
    const double N = m.p.gear_ratio;
    drivetrain::FrictionParameters bearing = o.bearing_friction;  // at the axis: to the motor shaft
    bearing.coulomb /= N;
    bearing.breakaway /= N;
    bearing.stribeck_rate *= N;
    bearing.viscous /= N * N;
    joint(bearing, 4, m.bull, m.has_alidade ? &m.A1 : nullptr, -1.0);
  }
  // The contracts' tables: roots and states.
  if (o.backlash)
    for (int k = 0; k < kReducers; ++k) m.root_table.push_back({"mesh " + std::to_string(k + 1) + " contact", RootInfo::Kind::MeshContact, k});
  m.root_table.push_back({"valve saturation", RootInfo::Kind::ValveSaturation, 0});
  if (m.line.relief_pressure > 0.0) {
    m.root_table.push_back({"relief A", RootInfo::Kind::Relief, 0});
    m.root_table.push_back({"relief B", RootInfo::Kind::Relief, 1});
  }
  if (m.has_rotors && m.control_mesh.clearance > 0.0)
    for (int k = 0; k < kReducers; ++k)
      m.root_table.push_back({"control mesh " + std::to_string(k + 1) + " contact", RootInfo::Kind::ControlMeshContact, k});
  if (o.position_loop.accel_limit > 0.0) m.root_table.push_back({"acceleration limit", RootInfo::Kind::AccelerationLimit, 0});
  if (m.line.cross_relief_pressure > 0.0) m.root_table.push_back({"cross-port relief", RootInfo::Kind::CrossRelief, 0});
  if (m.line.makeup_conductance > 0.0) {
    m.root_table.push_back({"make-up valve A", RootInfo::Kind::MakeUp, 0});
    m.root_table.push_back({"make-up valve B", RootInfo::Kind::MakeUp, 1});
  }
  for (std::size_t j = 0; j < m.joints.size(); ++j) {
    const int slot = m.joints[j].slot;
    m.root_table.push_back({slot < 4 ? "motor " + std::to_string(slot + 1) + " friction" : std::string("bearing friction"),
                            RootInfo::Kind::Friction, static_cast<int>(j)});
  }
  if (!o.linearized_orifice && m.p.drive.valve.supply_check) {
    m.root_table.push_back({"supply check A", RootInfo::Kind::SupplyCheck, 0});
    m.root_table.push_back({"supply check B", RootInfo::Kind::SupplyCheck, 1});
  }
  // Clamping anti-windup switches the integrator's rate where the rate limit engages
  // (the valve's and the limiter's roots are above): located, so the integrator
  // takes no step across it.
  const auto& pl = o.position_loop;
  if (pl.integrates() && pl.anti_windup == control::PositionLoopSettings::AntiWindup::Clamping && pl.rate_limit > 0.0)
    m.root_table.push_back({"rate limit", RootInfo::Kind::RateLimit, 0});
  if (pl.switches_modes()) m.root_table.push_back({"slew/track switch", RootInfo::Kind::LoopMode, 0});
  {
    // q and u per pin (angles 1e-9 rad at the motor shaft, about 2e-12 deg at the
    // axis; rates 1e-8 rad/s), then the Z table.
    std::vector<std::string> body(static_cast<std::size_t>(m.n_u));
    const SimTK::State& s0 = m.system.getDefaultState();
    auto name = [&](const SimTK::MobilizedBody& b, const std::string& n) {
      body[static_cast<std::size_t>(b.getFirstUIndex(s0))] = n;
    };
    name(m.bull, "bullgear");
    for (std::size_t i = 0; i < m.modes.size(); ++i) name(m.modes[i], "mode " + std::to_string(i + 1));
    if (m.has_alidade) {
      name(m.A1, "alidade 1");
      name(m.A2, "alidade 2");
    }
    for (int k = 0; k < kReducers; ++k) {
      name(m.reducers[k], "reducer " + std::to_string(k + 1));
      if (m.has_rotors) name(m.rotors[k], "control rotor " + std::to_string(k + 1));
    }
    for (const auto& b : body) m.state_table.push_back({"q " + b, "rad", 1e-9});
    for (const auto& b : body) m.state_table.push_back({"u " + b, "rad/s", 1e-8});
    for (const ZInfo& z : kZTable) m.state_table.push_back({z.name, z.unit, z.scale});
    if (static_cast<int>(m.state_table.size()) != m.n_y) throw std::logic_error("AxisMachine: the state table does not match Y");
  }
  // M and M^-1 from Simbody, once (see Impl::M): constant for pins about one axis.
  SimTK::State s0 = m.system.getDefaultState();
  m.system.realize(s0, SimTK::Stage::Position);
  SimTK::Matrix M, M_inv;
  m.matter.calcM(s0, M);
  m.matter.calcMInv(s0, M_inv);
  for (int i = 0; i < m.n_u; ++i)
    for (int j = 0; j < m.n_u; ++j) {
      m.M.push_back(M(i, j));
      m.M_inv.push_back(M_inv(i, j));
    }
}

AxisMachine::~AxisMachine() = default;

const SimTK::MultibodySystem& AxisMachine::system() const { return impl_->system; }
SimTK::MultibodySystem& AxisMachine::system() { return impl_->system; }
const MachineParameters& AxisMachine::parameters() const { return impl_->p; }
const MachineInputs& AxisMachine::inputs() const { return impl_->in; }

SimTK::State AxisMachine::initial_state() const { return initial_state(impl_->in); }

SimTK::State AxisMachine::initial_state(const MachineInputs& inputs) const {
  const Impl& m = *impl_;
  SimTK::State s = m.system.getDefaultState();
  // Preloaded equilibrium: each mesh carries its countertorque (at zero load).
  const double T0 = m.p.options.torque_bias ? drivetrain::torque_bias(m.p.options.torque_bias_profile, 0.0) : m.T_ct;
  for (int k = 0; k < kReducers; ++k) {
    const double T = kCountertorqueSign[k] * T0;
    double x = T / m.mesh.stiffness;
    if (m.p.options.backlash && T != 0.0) x += std::copysign(0.5 * m.mesh.clearance, T);
    m.reducers[k].setOneQ(s, 0, x);
    if (m.has_rotors) m.rotors[k].setOneQ(s, 0, x);  // control mesh centred in its clearance
  }
  SimTK::Vector& z = s.updZ(m.control_index);
  z[kPA] = m.P_mid;
  z[kPB] = m.P_mid;
  z[kPct0] = z[kPct1] = m.ct_hydraulic ? m.ct.rest_pressure() : 0.0;
  z[kLoopMode] = m.loop.initial_mode(m.position_error(view(s, inputs))) ? 1.0 : 0.0;
  z[kLimitedRate] = m.desired_rate(view(s, inputs));  // the limiter starts where the command does
  m.system.realizeModel(s);
  return s;
}

MachineSample AxisMachine::sample(const SimTK::State& state) const { return sample(state.getTime(), &state.getY()[0]); }

MachineSample AxisMachine::sample(double t, const double* y) const { return sample(t, y, impl_->in); }

MachineSample AxisMachine::sample(double t, const double* y, const MachineInputs& inputs) const {
  const Impl& m = *impl_;
  const View s{t, y, &inputs, {}};
  MachineSample o;
  const double* z = m.z(s);
  o.time = t;
  o.rate_command = m.rate_command(s);
  o.tachometer = m.tachometer(s);
  o.encoder_angle = m.encoder_angle(s);
  o.encoder_rate = m.encoder_rate(s);
  o.autocollimator_angle = m.autocollimator_angle(s);
  o.autocollimator_rate = m.autocollimator_rate(s);
  o.position_command = inputs.position_command ? inputs.position_command(o.time) : z[kCommandAngle];
  o.P_A = z[kPA];
  o.P_B = z[kPB];
  o.valve_current_demand = m.current_demand(s);
  o.valve_current = m.valve_current(s);
  o.saturated = std::abs(o.valve_current_demand) > m.p.drive.valve.current_limit;
  for (int k = 0; k < kReducers; ++k) {
    o.mesh_deflection[k] = m.deflection(k, s);
    o.mesh_contact[k] = static_cast<int>(drivetrain::mesh_contact(m.mesh, o.mesh_deflection[k]));
    o.mesh_torque[k] = m.mesh_torque(k, s);
    o.countertorque[k] = m.countertorque(k, s);
    if (m.has_rotors) {
      o.control_mesh_deflection[k] = m.control_deflection(k, s);
      o.control_mesh_contact[k] = static_cast<int>(drivetrain::mesh_contact(m.control_mesh, o.control_mesh_deflection[k]));
    }
  }
  o.wind_torque = m.wind(s);
  o.kinetic = m.kinetic_energy(s);
  o.potential = m.potential_energy(s);
  o.hydraulic_work = z[kHydraulicWork];
  o.dissipated = z[kDissipated];
  o.external_work = z[kExternalWork];
  o.energy_throughput = z[kThroughput];
  o.P_ct = {z[kPct0], z[kPct1]};
  o.supply_energy = z[kSupplyEnergy];
  o.supply_throughput = z[kSupplyThroughput];
  o.valve_loss = z[kValveLoss];
  o.leakage_loss = z[kLeakageLoss];
  o.relief_check_loss = z[kReliefCheckLoss];
  o.countertorque_loss = z[kCountertorqueLoss];
  o.stored_energy = m.stored_energy(s);
  o.friction_loss = z[kFrictionLoss];
  for (const auto& j : m.joints)
    if (std::lround(z[kFriction0 + j.slot]) == 0) ++o.stuck_joints;
  o.loop_integrator = z[kIntegrator];
  o.loop_tracking = m.tracking_mode(s);
  const Impl::HydraulicState h = m.hydraulic_state(s, o.valve_current, o.tachometer);
  o.supply_power = h.supply();
  o.ct_regulator_flow = {h.pair[0].regulator_flow, h.pair[1].regulator_flow};
  o.heat_power = h.heat();
  return o;
}

const std::vector<RootInfo>& AxisMachine::root_table() const { return impl_->root_table; }
int AxisMachine::root_count() const { return static_cast<int>(impl_->root_table.size()); }

void AxisMachine::roots(const SimTK::State& state, double* g) const { roots(state.getTime(), &state.getY()[0], g); }

void AxisMachine::roots(double t, const double* y, double* g) const { roots(t, y, g, impl_->in); }

void AxisMachine::roots(double t, const double* y, double* g, const MachineInputs& inputs) const {
  const Impl& m = *impl_;
  const View s{t, y, &inputs, {}};
  int n = 0;  // state variables only: no realization needed
  // The stuck joints' constraint torques, when any joint has friction.
  std::array<double, kMaxJoints> lambda{};
  bool any_stuck = false;  // the constraint torques (a full force pass) only when a joint is stuck
  for (const auto& j : m.joints) any_stuck = any_stuck || std::lround(m.z(s)[kFriction0 + j.slot]) == 0;
  if (any_stuck) {
    std::array<double, kMaxMobilities> f{};
    m.mobility_forces(s, f.data(), lambda.data());
  }
  for (const RootInfo& r : m.root_table) {
    switch (r.kind) {
      case RootInfo::Kind::MeshContact: g[n++] = drivetrain::mesh_contact_margin(m.mesh, m.deflection(r.index, s)); break;
      case RootInfo::Kind::ValveSaturation: g[n++] = std::abs(m.current_demand(s)) - m.p.drive.valve.current_limit; break;
      case RootInfo::Kind::Relief: g[n++] = m.z(s)[r.index == 0 ? kPA : kPB] - m.line.relief_pressure; break;
      case RootInfo::Kind::ControlMeshContact:
        g[n++] = drivetrain::mesh_contact_margin(m.control_mesh, m.control_deflection(r.index, s));
        break;
      case RootInfo::Kind::AccelerationLimit: g[n++] = std::abs(m.limiter_demand(s)) - m.p.options.position_loop.accel_limit; break;
      case RootInfo::Kind::RateLimit: g[n++] = std::abs(m.loop_output(s)) - m.p.options.position_loop.rate_limit; break;
      case RootInfo::Kind::LoopMode: g[n++] = m.loop.mode_margin(m.position_error(s), m.tracking_mode(s)); break;
      case RootInfo::Kind::CrossRelief: g[n++] = std::abs(m.z(s)[kPA] - m.z(s)[kPB]) - m.line.cross_relief_pressure; break;
      case RootInfo::Kind::MakeUp: g[n++] = m.z(s)[r.index == 0 ? kPA : kPB] - m.line.makeup_pressure; break;
      case RootInfo::Kind::SupplyCheck: g[n++] = m.z(s)[r.index == 0 ? kPA : kPB] - m.p.drive.valve.P_S; break;
      case RootInfo::Kind::Friction: {
        // slipping: its rate (slip ends where it crosses zero); stuck: |lambda| - T_s (breakaway)
        const auto& j = m.joints[static_cast<std::size_t>(r.index)];
        const int mode = static_cast<int>(std::lround(m.z(s)[kFriction0 + j.slot]));
        // (the slip's end sits 1e-6 of the Stribeck rate past zero, against the motion:
        // a joint that has just broken away starts at exactly zero rate, and with the
        // Stribeck curve's breakaway torque at zero rate its net torque is near zero
        // too, so a root at exactly zero rate sat on zero across the restart and CVODE
        // stopped: "root found at and very near t")
        g[n++] = mode != 0 ? m.joint_rate(j, s) + mode * 1e-6 * j.f.stribeck_rate
                           : std::abs(lambda[static_cast<std::size_t>(r.index)]) - j.f.breakaway;
        break;
      }
    }
  }
}

int AxisMachine::state_size() const { return impl_->n_y; }

bool AxisMachine::has_discrete_states() const { return !impl_->joints.empty() || impl_->p.options.position_loop.switches_modes(); }

bool AxisMachine::handle_events(double t, double* y, const std::vector<int>& fired, const MachineInputs& inputs) const {
  const Impl& m = *impl_;
  bool switched = false;
  // The slew/track switch (control::PositionLoop::next_mode): track -> slew on the
  // error rising through the slew threshold, slew -> track on it falling through the
  // track threshold; the states are continuous across it (bumpless).
  for (std::size_t r = 0; r < m.root_table.size() && r < fired.size(); ++r)
    if (m.root_table[r].kind == RootInfo::Kind::LoopMode && fired[r] != 0) {
      double& mode = y[m.z_start + kLoopMode];
      const bool track = std::lround(mode) != 0;
      const bool next = m.loop.next_mode(track, fired[r] > 0);
      if (next != track) {
        mode = next ? 1.0 : 0.0;
        switched = true;
      }
    }
  if (m.joints.empty()) return switched;
  const View s{t, y, &inputs, {}};
  const std::size_t nj = m.joints.size();
  auto mode = [&](std::size_t j) -> double& { return y[m.z_start + kFriction0 + m.joints[j].slot]; };
  auto lambdas = [&]() {
    std::array<double, kMaxJoints> l{};
    std::array<double, kMaxMobilities> f{};
    m.mobility_forces(s, f.data(), l.data());
    return l;
  };
  // The joints whose root fired: a slipping one has come to rest (it sticks, for now),
  // a stuck one has reached its breakaway torque (it slips along the net torque).
  bool changed = false;
  const std::array<double, kMaxJoints> before = lambdas();
  std::size_t first = 0;
  while (first < m.root_table.size() && m.root_table[first].kind != RootInfo::Kind::Friction) ++first;
  // (CVODE's flags give the direction: +1 the root function rising, -1 falling. Only
  // a slipping joint's rate falling through zero against its motion ends the slip; a
  // joint that has just broken away crosses zero the other way, which is no event.)
  for (std::size_t j = 0; j < nj; ++j) {
    if (first + j >= fired.size() || fired[first + j] == 0) continue;
    const long md = std::lround(mode(j));
    if (md != 0 && fired[first + j] == -md) {
      mode(j) = 0.0;
      changed = true;
    } else if (md == 0 && fired[first + j] > 0) {
      mode(j) = before[j] > 0.0 ? -1.0 : 1.0;
      changed = true;
    }
  }
  if (!changed) return switched;
  // The stuck set held at rest: project the stuck joints' rates to zero
  // (u <- u - M^-1 A^T (A M^-1 A^T)^-1 A u, a momentum-consistent impulse), then each
  // must need at most its breakaway torque, or it slips; repeat until consistent.
  for (std::size_t pass = 0; pass <= nj; ++pass) {
    std::vector<std::size_t> stuck;
    for (std::size_t j = 0; j < nj; ++j)
      if (std::lround(mode(j)) == 0) stuck.push_back(j);
    if (stuck.empty()) break;
    for (int sweep = 0; sweep < 3; ++sweep)  // the joints share bodies: a few Gauss-Seidel sweeps converge to rounding
      for (std::size_t j : stuck) {
        const auto& J = m.joints[j];
        std::array<double, kMaxMobilities> a{};
        m.apply_joint(J, 1.0, a.data());
        const double g = m.joint_inverse_mass(J, a.data()), v = m.joint_rate(J, s);
        if (g <= 0.0) continue;
        // du = -M^-1 a (v / g): the rate of this joint to zero
        for (int i = 0; i < m.n_u; ++i) {
          const double* row = m.M_inv.data() + static_cast<std::size_t>(i) * static_cast<std::size_t>(m.n_u);
          double Ma = 0.0;
          for (int k = 0; k < m.n_u; ++k) Ma += row[k] * a[static_cast<std::size_t>(k)];
          y[m.n_q + i] -= Ma * v / g;
        }
      }
    const std::array<double, kMaxJoints> l = lambdas();
    std::size_t worst = nj;
    // A joint sticks only with a margin below its breakaway torque: one that comes to
    // rest at the breakaway torque itself (a joint that has just broken away, its rate
    // still at rounding level) slips on instead of chattering between the two modes.
    double ratio = 1.0 - 1e-6;
    for (std::size_t j : stuck) {
      const double r = std::abs(l[j]) / m.joints[j].f.breakaway;
      if (r > ratio) {
        ratio = r;
        worst = j;
      }
    }
    if (worst == nj) break;
    mode(worst) = l[worst] > 0.0 ? -1.0 : 1.0;
  }
  return true;
}

void AxisMachine::derivative(double t, const double* y, double* ydot) const { derivative(t, y, ydot, impl_->in, InputOffsets{}); }

void AxisMachine::derivative(double t, const double* y, double* ydot, const InputOffsets& offsets) const {
  derivative(t, y, ydot, impl_->in, offsets);
}

void AxisMachine::derivative(double t, const double* y, double* ydot, const MachineInputs& inputs, const InputOffsets& offsets) const {
  const Impl& m = *impl_;
  const View s{t, y, &inputs, offsets};
  // q' = u for every pin: each body's q takes the rate of its own u.
  for (std::size_t b = 1; b < m.q_index.size(); ++b) ydot[m.q_index[b]] = y[m.u_index[b]];
  std::array<double, kMaxMobilities> f{};
  m.mobility_forces(s, f.data());
  double* udot = ydot + m.n_q;
  for (int i = 0; i < m.n_u; ++i) {
    const double* row = m.M_inv.data() + static_cast<std::size_t>(i) * static_cast<std::size_t>(m.n_u);
    double a = 0.0;
    for (int j = 0; j < m.n_u; ++j) a += row[j] * f[static_cast<std::size_t>(j)];
    udot[i] = a;
  }
  m.control_rates(s, ydot + m.z_start);
}

const std::vector<StateInfo>& AxisMachine::state_table() const { return impl_->state_table; }

std::vector<double> AxisMachine::absolute_tolerances(double scale) const {
  std::vector<double> atol;
  for (const StateInfo& st : impl_->state_table) atol.push_back(st.scale * scale);
  return atol;
}

}  // namespace antservo::multibody

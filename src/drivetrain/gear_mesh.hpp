#pragma once
// Gear-mesh backlash and countertorque preload, as plain functions (no Simbody).
// Each of the four reducers meets the bullgear through an output mesh of
// stiffness K_G/4 with a total clearance beta (docs/nonlinear-model.md).

namespace antservo::drivetrain {

/// Dead-zone spring with contact damping. deflection = theta_reducer - theta_bullgear
/// (motor-shaft rad); zero torque inside |deflection| < clearance/2, beyond it
///     T = k (deflection -/+ clearance/2) + c d(deflection)/dt,
/// clamped so that a separating contact never pulls (T keeps the sign of the
/// overtravel): the torque the reducer applies to the bullgear, N m.
/// A clearance of 0 means a permanently engaged mesh: the linear spring and damper
/// T = k x + c dx/dt, which may pull, and is never open.
///
/// Contact laws (GearMesh::hunt_crossley):
///  - linear damper (default): the damping c x' acts from the first instant of
///    contact, so the torque jumps from 0 to c x' at closure (with the shipped
///    contact damping ratio 0.02 and closing rates of the shipped scenarios, a few
///    N m against preloads of tens of N m). It is the report's linear spring and
///    damper beyond the dead zone, and the linearization about a preloaded mesh is
///    exactly that of the report's gear spring.
///  - Hunt-Crossley (K. H. Hunt and F. R. E. Crossley, "Coefficient of restitution
///    interpreted as damping in vibroimpact", J. Appl. Mech. 42, 1975, the law of
///    Simbody's HuntCrossleyForce with a linear rather than Hertzian spring):
///        T = k d (1 + c_hc d'),  d the overtravel,
///    continuous in force at closure (T = 0 at d = 0 for any rate) and dissipating
///    k d c_hc d'^2 >= 0. With c_hc = c / (k d_ref) it damps like the linear law at
///    the overtravel d_ref (the machine takes the preload's overtravel T_ct/k), so the
///    linearization about a preloaded mesh is the same.
struct GearMesh {
  double stiffness = 0.0;        ///< N m/rad (K_G/4 per reducer)
  double clearance = 0.0;        ///< total backlash beta, rad at the motor shaft
  double contact_damping = 0.0;  ///< N m s/rad while in contact (linear damper)
  bool hunt_crossley = false;    ///< the Hunt-Crossley law instead of the linear damper
  double hunt_crossley_damping = 0.0;  ///< c_hc, s/rad
};

enum class MeshContact { Negative = -1, Open = 0, Positive = 1 };

MeshContact mesh_contact(const GearMesh& m, double deflection);
double mesh_torque(const GearMesh& m, double deflection, double deflection_rate);
/// The elastic part of mesh_torque (no damping): k times the overtravel.
double mesh_elastic_torque(const GearMesh& m, double deflection);
/// Elastic energy stored in the mesh, J.
double mesh_energy(const GearMesh& m, double deflection);
/// Signed distance to the nearer contact edge (zero at contact change), for event location:
/// positive in contact, negative in the gap.
double mesh_contact_margin(const GearMesh& m, double deflection);

/// Countertorque motors on a regulated pressure P_ct: T_ct = P_ct V_ct on each
/// reducer body, + on two reducers and - on the other two (sign +1 or -1), so the
/// net torque on the bullgear is zero while every mesh is preloaded.
inline double countertorque(double P_ct, double V_ct, int sign) { return sign * P_ct * V_ct; }

/// Torque-bias profile (later DSN practice): the bias follows the drive's load,
///     T_bias = max(T_min, gain |T_load|), capped at T_max,
/// so that the mesh preload grows with the load instead of being fixed.
struct TorqueBiasProfile {
  double T_min = 0.0;  ///< N m
  double gain = 0.0;   ///< dimensionless
  double T_max = 0.0;  ///< N m
};
double torque_bias(const TorqueBiasProfile& p, double load_torque);

}  // namespace antservo::drivetrain

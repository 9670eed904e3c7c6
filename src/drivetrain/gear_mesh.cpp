#include "drivetrain/gear_mesh.hpp"

#include <algorithm>
#include <cmath>

namespace antservo::drivetrain {

MeshContact mesh_contact(const GearMesh& m, double x) {
  if (m.clearance <= 0.0) return x >= 0.0 ? MeshContact::Positive : MeshContact::Negative;
  const double h = 0.5 * m.clearance;
  if (x > h) return MeshContact::Positive;
  if (x < -h) return MeshContact::Negative;
  return MeshContact::Open;
}

double mesh_torque(const GearMesh& m, double x, double xdot) {
  if (m.clearance <= 0.0) return m.stiffness * x + m.contact_damping * xdot;  // permanently engaged
  const double h = 0.5 * m.clearance;
  if (m.hunt_crossley) {
    const double d = x > h ? x - h : (x < -h ? x + h : 0.0);
    const double T = m.stiffness * d * (1.0 + m.hunt_crossley_damping * (d > 0.0 ? xdot : -xdot));
    return d > 0.0 ? std::max(0.0, T) : std::min(0.0, T);
  }
  if (x > h) return std::max(0.0, m.stiffness * (x - h) + m.contact_damping * xdot);
  if (x < -h) return std::min(0.0, m.stiffness * (x + h) + m.contact_damping * xdot);
  return 0.0;
}

double mesh_elastic_torque(const GearMesh& m, double x) {
  const double h = 0.5 * std::max(m.clearance, 0.0);
  const double over = x > h ? x - h : (x < -h ? x + h : 0.0);
  return m.stiffness * over;
}

double mesh_energy(const GearMesh& m, double x) {
  const double h = 0.5 * m.clearance;
  const double over = x > h ? x - h : (x < -h ? x + h : 0.0);
  return 0.5 * m.stiffness * over * over;
}

double mesh_contact_margin(const GearMesh& m, double x) { return std::abs(x) - 0.5 * m.clearance; }

double torque_bias(const TorqueBiasProfile& p, double load_torque) {
  return std::min(p.T_max, std::max(p.T_min, p.gain * std::abs(load_torque)));
}

}  // namespace antservo::drivetrain

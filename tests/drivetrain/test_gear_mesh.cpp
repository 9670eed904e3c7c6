#include <gtest/gtest.h>

#include "drivetrain/gear_mesh.hpp"
#include "drivetrain/power_ledger.hpp"

using namespace antservo::drivetrain;

TEST(GearMesh, DeadZoneSpringWithContactDamping) {
  const GearMesh m{100.0, 0.02, 3.0};
  EXPECT_EQ(mesh_torque(m, 0.005, 1.0), 0.0);  // inside the clearance
  EXPECT_EQ(mesh_contact(m, 0.005), MeshContact::Open);
  EXPECT_DOUBLE_EQ(mesh_torque(m, 0.03, 0.0), 100.0 * 0.02);
  EXPECT_DOUBLE_EQ(mesh_torque(m, -0.03, 0.0), -100.0 * 0.02);
  EXPECT_DOUBLE_EQ(mesh_torque(m, 0.03, 0.5), 100.0 * 0.02 + 1.5);
  // a fast separation does not pull
  EXPECT_EQ(mesh_torque(m, 0.011, -10.0), 0.0);
  EXPECT_DOUBLE_EQ(mesh_energy(m, 0.03), 0.5 * 100.0 * 0.02 * 0.02);
  EXPECT_DOUBLE_EQ(mesh_contact_margin(m, 0.01), 0.0);
  EXPECT_EQ(mesh_contact(m, -0.03), MeshContact::Negative);
  // energy is the integral of the elastic torque
  const double x0 = 0.012, x1 = 0.04;
  double work = 0.0;
  const int n = 10000;
  for (int i = 0; i < n; ++i) {
    const double x = x0 + (x1 - x0) * (i + 0.5) / n;
    work += mesh_torque(m, x, 0.0) * (x1 - x0) / n;
  }
  EXPECT_NEAR(work, mesh_energy(m, x1) - mesh_energy(m, x0), 1e-9);
}

TEST(GearMesh, CountertorqueIsPressureTimesDisplacementWithItsSign) {
  const double T = countertorque(5e6, 2e-6, +1);
  EXPECT_DOUBLE_EQ(T, 10.0);
  EXPECT_DOUBLE_EQ(countertorque(5e6, 2e-6, -1), -10.0);  // opposed pairs; that they cancel on the
                                                          // bullgear is tested on the machine
                                                          // (AxisMachine.PreloadedRestIsAnEquilibrium)
  const TorqueBiasProfile p{5.0, 0.6, 50.0};
  EXPECT_DOUBLE_EQ(torque_bias(p, 2.0), 5.0);
  EXPECT_DOUBLE_EQ(torque_bias(p, -40.0), 24.0);
  EXPECT_DOUBLE_EQ(torque_bias(p, 400.0), 50.0);
}

TEST(GearMesh, ZeroClearanceIsAPermanentlyEngagedSpring) {
  const GearMesh m{100.0, 0.0, 3.0};
  EXPECT_DOUBLE_EQ(mesh_torque(m, 0.01, -10.0), 1.0 - 30.0);  // may pull: no clamp
  EXPECT_DOUBLE_EQ(mesh_elastic_torque(m, -0.01), -1.0);
  EXPECT_DOUBLE_EQ(mesh_energy(m, 0.01), 0.5 * 100.0 * 1e-4);
  EXPECT_EQ(mesh_contact(m, 0.0), MeshContact::Positive);
  EXPECT_EQ(mesh_contact(m, -1e-9), MeshContact::Negative);
  const GearMesh b{100.0, 0.02, 3.0};
  EXPECT_DOUBLE_EQ(mesh_elastic_torque(b, 0.03), 100.0 * 0.02);
  EXPECT_EQ(mesh_elastic_torque(b, 0.005), 0.0);
}

TEST(PowerLedger, WorkTermsAndThroughput) {
  // A motor driving (+), one braking (-), wind against the motion, a damper.
  PowerLedger l;
  l.motor(10.0, 2.0);
  l.motor(-4.0, 2.0);
  l.external(-3.0, 1.0);
  l.dissipation(5.0);
  EXPECT_DOUBLE_EQ(l.hydraulic(), 20.0 - 8.0);
  EXPECT_DOUBLE_EQ(l.external(), -3.0);
  EXPECT_DOUBLE_EQ(l.dissipated(), 5.0);
  // gross: every work term by magnitude (a braking motor's work is not netted away), plus dissipation
  EXPECT_DOUBLE_EQ(l.throughput(), 20.0 + 8.0 + 3.0 + 5.0);
  l.reducer(10.0, -1.0, 2.0, 3.0);  // a braking motor with its countertorque
  EXPECT_DOUBLE_EQ(l.hydraulic(), 12.0 - 10.0);
  EXPECT_DOUBLE_EQ(l.external(), -3.0 + 6.0);
  EXPECT_DOUBLE_EQ(l.throughput(), 36.0 + 10.0 + 6.0);
}

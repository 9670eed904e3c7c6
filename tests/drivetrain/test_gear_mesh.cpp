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

TEST(GearMesh, HuntCrossleyIsContinuousAtClosureAndDampsLikeTheLinearLawAtTheReference) {
  const double k = 100.0, h = 0.01, c = 3.0, d0 = 0.02;  // d0: the reference overtravel
  GearMesh lin{k, 2 * h, c};
  GearMesh hc = lin;
  hc.hunt_crossley = true;
  hc.hunt_crossley_damping = c / (k * d0);
  // At closure the linear law jumps to c x'; Hunt-Crossley starts from zero.
  EXPECT_NEAR(mesh_torque(lin, h + 1e-12, 10.0), c * 10.0, 1e-6);
  EXPECT_NEAR(mesh_torque(hc, h + 1e-12, 10.0), 0.0, 1e-8);
  EXPECT_NEAR(mesh_torque(hc, -h - 1e-12, -10.0), 0.0, 1e-8);
  // At the reference overtravel both have the damping c (central difference in x').
  for (double side : {+1.0, -1.0}) {
    const double x = side * (h + d0), v = 1e-3;
    EXPECT_NEAR((mesh_torque(hc, x, v) - mesh_torque(hc, x, -v)) / (2 * v), c, 1e-9) << side;
    EXPECT_NEAR((mesh_torque(lin, x, v) - mesh_torque(lin, x, -v)) / (2 * v), c, 1e-9) << side;
  }
  // Passive: the damping part never adds energy, and a fast separation does not pull.
  for (double x : {0.012, 0.03, -0.015, -0.05})
    for (double v : {-5.0, -0.1, 0.1, 5.0}) EXPECT_GE((mesh_torque(hc, x, v) - mesh_elastic_torque(hc, x)) * v, 0.0) << x << " " << v;
  EXPECT_EQ(mesh_torque(hc, 0.011, -1e6), 0.0);
}

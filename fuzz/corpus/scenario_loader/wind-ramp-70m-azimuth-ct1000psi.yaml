# Scenario for antservo simulate. Units (checked by the loader): angles deg and
# rates deg/s at the axis, torque N-m at the axis, pressure psi, time s; the
# machine's clearance is in motor-shaft rad, displacements in m^3/rad.
# The drive is calibrated to the model's omega_m and D/C (src/hydraulics/calibration.hpp);
# its physical numbers and their sources are in README ("Nonlinear machine").
name: wind-ramp-70m-azimuth-ct1000psi
model: ../../models/dsn70m-azimuth.yaml
units: {angle: deg, rate: deg/s, torque: N-m, pressure: psi, time: s}
machine:
  orifice: sqrt
  backlash: true
  clearance_motor_rad: 0.02
  countertorque_pressure: 1000     # psi; T_ct = P_ct V_ct per reducer at the motor shaft
  countertorque_displacement: 1.7e-6
  position_gain: 1.0             # hold position against the wind
command: {kind: slew, time: 0.0, distance: 0.0, max_rate: 0.25, max_accel: 0.2}
# wind torque ramping up to beyond what the countertorque preload can hold:
# the positive-preload meshes unload when the wind exceeds 4 T_ct (times 28 700 at the axis)
wind: {kind: ramp, time: 1.0, rate: 1.5e5, max: 3.6e6}
duration: 30
output_interval: 0.02

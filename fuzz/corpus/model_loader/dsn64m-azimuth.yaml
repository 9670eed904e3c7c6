# Azimuth axis of the NASA/JPL DSN 64-m antenna: control-axis structure and servo
# parameters as printed in Table 5 of R. E. Hill, "A New State Space Model for the
# NASA/JPL 70-Meter Antenna Servo Controls", JPL TDA Progress Report 42-91 (1987).
# Every inertia is referred to the hydraulic-motor shaft (gear ratio motor-to-axis
# gear_ratio); the report's kg-m^2 value is in the comment. Azimuth is modeled at 90 deg elevation.
# Units of every value are declared in 'units' and converted to SI by the loader.
name: dsn64m-azimuth
axis: azimuth
units:
  inertia: ft-lb-s^2        # J_B, J_m, J_A1, J_A2 (also accepted: kg-m^2)
  frequency: rad/s          # omega_G, mode_frequencies, omega_m, omega_A1, omega_A2 (also: Hz)
  D_over_C: 1/s
J_B: 0.1783                 # residual inertia at the bullgear (0.2418 kg-m^2)
inertia_ratios: [0.3097, 0.1092, 0.0505, 0.0975]   # J_i / J_B, dimensionless
J_m: 0.6640                 # motor + inertia wheels, all four reducers (0.9006 kg-m^2)
omega_G: 38.3639            # (K_gear / J_B)^0.5, rad/s
mode_frequencies: [15.0500, 25.7600, 32.0800, 36.0200]   # (K_i / J_i)^0.5, rad/s
omega_m: 9.5940             # hydraulic motor natural frequency (V^2/(J_m C))^0.5, rad/s
D_over_C: 1.2000            # valve pressure-flow slope + leakage over oil compliance, 1/s
a: [0.1318, 0.2022, 0.1040, 0.0618]   # autocollimator weights a_i, dimensionless; a0 = 1 - sum(a_i)
gear_ratio: 28700           # motor-shaft rad per axis rad (Table 5 note)
structural_damping: 0.0     # modal damping ratio zeta, dimensionless: the report ran 0; its best estimate is 0.003
rate_loop:
  # Table 5 prints "K_R/omega_m^2 = 2302"; 2302 is K_r in 1/s^2 at omega_m = 9.594 rad/s
  # and reproduces every axis's closed-loop table as one dimensionless gain
  # K_r/omega_m^2 = 2302/9.594^2 (see README, "Rate-loop gain").
  K_r: 2302                 # 1/s^2, as printed
  K_r_at_omega_m: 9.594     # rad/s: the omega_m at which K_r applies; the gain used is K_r/K_r_at_omega_m^2 * omega_m^2
  forward_zero: 2.2         # lag/lead (s + 2.2)/(s + 0.12) on the rate error, rad/s
  forward_pole: 0.12        # rad/s
  feedback_zero: 7.1        # lead/lag (s + 7.1)/(s + 81) on the tachometer, rad/s
  feedback_pole: 81.0       # rad/s

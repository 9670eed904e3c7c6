# Study for antservo study (kind: slew, with a search): the largest rate the 70-m
# elevation axis slews at with no valve saturation, found by bisection to 0.5 %
# (not read off a grid), against the trajectory's acceleration and the
# countertorque pressure. Each run is the 10 deg trapezoid of
# config/scenarios/slew-70m-elevation-10deg-pi.yaml (PI position loop on the encoder)
# with the trajectory's rate and the loop's rate limit set together to the value
# searched, so that the loop slews at it. The closed form for an unloaded drive is
# the valve's no-load rate at rated current, 0.25 deg/s (--describe's
# max_rate_deg_s): the answers fall below it by the loop's rate overshoot at the end
# of the ramp (linear in the acceleration), the countertorque circuit's drag and the
# friction. DSN 810-005 gives 0.23 deg/s for the 70-m axes' slew and 0.2 deg/s^2.
# Output: slew.json (per case largest_unsaturated, bracket, status), rate_search.csv
# (every run), with the grid's own results.csv. 9 cases: about a minute on two cores.
scenario: ../scenarios/slew-70m-elevation-10deg-pi.yaml
kind: slew
grid:
  command.max_accel: [0.05, 0.1, 0.2]                     # deg/s^2
  machine.countertorque_pressure: [500, 1000, 1500]      # psi over return
set:
  machine.position_loop.accel_limit: 0.25                 # above every trajectory's acceleration
search:
  key: [command.max_rate, machine.position_loop.rate_limit]
  units: deg/s
  from: 0.1
  to: 0.4
  tolerance: 0.005

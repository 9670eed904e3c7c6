# Validation data: the poles and zeros printed in Table 6a-6c of R. E. Hill,
# "A New State Space Model for the NASA/JPL 70-Meter Antenna Servo Controls",
# JPL TDA Progress Report 42-91 (1987), as [real, imag] in rad/s (copied from
# shared/data/paper-table6.yaml), with the accuracy criteria of each set added:
#   accuracy measure: relative error |computed - paper| / |paper| of each root,
#     paired closest-first; the set passes when the worst pair is within tolerance.
#   tolerance.poles / tolerance.zeros: the thresholds (2e-4 for the azimuth sets,
#     the report prints 5 digits; 2e-3 for the 64-m elevation sets, whose J_A1 is
#     printed with 3 digits).
#   zeros_method: exact - the report's zeros are exact and are tested against them;
#     report-superposition - the report computed these zeros by its approximate
#     superposition of characteristic polynomials (it warns it loses accuracy
#     beyond three modes): the deviation is shown, and the zeros are instead tested
#     against a second exact method (high-gain limit) to exact_tolerance.
#   complete: false - the scan lists only some of the roots (the others are shown
#     as computed, not as failures).
exact_tolerance: 1.0e-8     # pencil zeros vs high-gain zeros, relative
tables:
  - model: dsn64m-azimuth
    modes: 3
    loop: closed
    output: tachometer
    source: "Table 6a"
    tolerance: {poles: 2e-04, zeros: 2e-04}
    zeros_method: exact
    complete: true
    poles: [[-3.1927, 44.833], [-3.1927, -44.833], [-0.55539, 31.564], [-0.55539, -31.564], [-0.86159, 25.261], [-0.86159, -25.261], [-0.53122, 14.465], [-0.53122, -14.465], [-12.952, 16.448], [-12.952, -16.448], [-1.4483, 0], [-44.686, 0]]
    zeros: [[0, 40.634], [0, -40.634], [0, 31.012], [0, -31.012], [0, 24.712], [0, -24.712], [0, 14.625], [0, -14.625], [-2.2, 0], [-81, 0]]
  - model: dsn64m-azimuth
    modes: 3
    loop: closed
    output: autocollimator
    source: "Table 6a; second pole/zero column pair, unlabeled in the scan"
    tolerance: {poles: 2e-04, zeros: 2e-04}
    zeros_method: exact
    complete: true
    poles: [[-3.1927, 44.833], [-3.1927, -44.833], [-0.55539, 31.564], [-0.55539, -31.564], [-0.86159, 25.261], [-0.86159, -25.261], [-0.53122, 14.465], [-0.53122, -14.465], [-12.952, 16.448], [-12.952, -16.448], [-1.4483, 0], [-44.686, 0]]
    zeros: [[0, 36.678], [0, -36.678], [0, 28.297], [0, -28.297], [0, 15.985], [0, -15.985], [-2.2, 0], [-81, 0]]
  - model: dsn70m-azimuth
    modes: 4
    loop: open
    output: tachometer
    source: "Table 6b, valve current to motor shaft; the scan stops before the hydraulic-motor pole pair"
    tolerance: {poles: 2e-04, zeros: 2e-04}
    zeros_method: exact
    complete: false
    poles: [[-0.0031307, 42.053], [-0.0031307, -42.053], [-0.0028774, 13.785], [-0.0028774, -13.785], [-0.061942, 10.306], [-0.061942, -10.306], [-0.076929, 8.9059], [-0.076929, -8.9059], [-0.0059236, 8.0631], [-0.0059236, -8.0631]]
    zeros: [[0, 38.858], [0, -38.858], [0, 13.706], [0, -13.706], [0, 9.8101], [0, -9.8101], [0, 8.2325], [0, -8.2325], [0, 7.9107], [0, -7.9107]]
  - model: dsn70m-azimuth
    modes: 4
    loop: closed
    output: encoder
    source: "Table 6b"
    tolerance: {poles: 2e-04, zeros: 2e-04}
    zeros_method: exact
    complete: true
    poles: [[-1.5156, 42.566], [-1.5156, -42.566], [-0.048021, 13.696], [-0.048021, -13.696], [-0.067226, 9.7472], [-0.067226, -9.7472], [-0.036465, 8.1685], [-0.036465, -8.1685], [-0.091012, 7.8285], [-0.091012, -7.8285], [-8.4011, 13.145], [-8.4011, -13.145], [-60.554, 0], [-1.4472, 0]]
    zeros: [[0, 13.747], [0, -13.747], [0, 9.89], [0, -9.89], [0, 8.312], [0, -8.312], [0, 7.967], [0, -7.967], [-81, 0], [-2.2, 0]]
  - model: dsn70m-azimuth
    modes: 4
    loop: closed
    output: tachometer
    source: "Table 6b"
    tolerance: {poles: 2e-04, zeros: 2e-04}
    zeros_method: exact
    complete: true
    poles: [[-1.5156, 42.566], [-1.5156, -42.566], [-0.048021, 13.696], [-0.048021, -13.696], [-0.067226, 9.7472], [-0.067226, -9.7472], [-0.036465, 8.1685], [-0.036465, -8.1685], [-0.091012, 7.8285], [-0.091012, -7.8285], [-8.4011, 13.145], [-8.4011, -13.145], [-60.554, 0], [-1.4472, 0]]
    zeros: [[0, 38.858], [0, -38.858], [0, 13.706], [0, -13.706], [0, 9.8101], [0, -9.8101], [0, 8.2325], [0, -8.2325], [0, 7.9107], [0, -7.9107], [-81, 0], [-2.2, 0]]
  - model: dsn70m-azimuth
    modes: 4
    loop: closed
    output: autocollimator
    source: "Table 6b; second column pair, unlabeled in the scan; one pole printed with a + sign, corrected here"
    tolerance: {poles: 2e-04, zeros: 2e-04}
    zeros_method: report-superposition
    complete: true
    poles: [[-1.5156, 42.566], [-1.5156, -42.566], [-0.048021, 13.696], [-0.048021, -13.696], [-0.067226, 9.7472], [-0.067226, -9.7472], [-0.036465, 8.1685], [-0.036465, -8.1685], [-0.091012, 7.8285], [-0.091012, -7.8285], [-8.4011, 13.145], [-8.4011, -13.145], [-60.554, 0], [-1.4472, 0]]
    zeros: [[0, 13.353], [0, -13.353], [0, 13.009], [0, -13.009], [0, 9.2957], [0, -9.2957], [0, 8.0628], [0, -8.0628], [-81, 0], [-2.2, 0]]
  - model: dsn64m-elevation
    modes: 3
    loop: open
    output: tachometer
    source: "Table 6c, valve current to motor shaft"
    tolerance: {poles: 2e-03, zeros: 2e-03}
    zeros_method: exact
    complete: true
    poles: [[-2.2606e-05, 186.61], [-2.2606e-05, -186.61], [-0.00052814, 43.688], [-0.00052814, -43.688], [-3.8028e-05, 31.688], [-3.8028e-05, -31.688], [-0.00029061, 23.835], [-0.00029061, -23.835], [-0.00017055, 19.984], [-0.00017055, -19.984], [-0.090286, 14.827], [-0.090286, -14.827], [-0.50871, 8.0624], [-0.50871, -8.0624]]
    zeros: [[0, 185.28], [0, -185.28], [0, 43.309], [0, -43.309], [0, 31.678], [0, -31.678], [0, 23.806], [0, -23.806], [0, 19.976], [0, -19.976], [0, 12.709], [0, -12.709]]
  - model: dsn64m-elevation
    modes: 3
    loop: closed
    output: encoder
    source: "Table 6c"
    tolerance: {poles: 2e-03, zeros: 2e-03}
    zeros_method: report-superposition
    complete: true
    poles: [[-0.032473, 186.68], [-0.032473, -186.68], [-0.29969, 43.696], [-0.29969, -43.696], [-0.009681, 31.684], [-0.009681, -31.684], [-0.022261, 23.809], [-0.022261, -23.809], [-0.0043576, 19.975], [-0.0043576, -19.975], [-0.49794, 12.338], [-0.49794, -12.338], [-20.885, 16.166], [-20.885, -16.166], [-37.37, 0], [-1.4486, 0]]
    zeros: [[0, 44.681], [0, -44.681], [0, 31.582], [0, -31.582], [0, 23.968], [0, -23.968], [0, 19.799], [0, -19.799], [0, 13.135], [0, -13.135], [-81, 0], [-2.2, 0]]
  - model: dsn64m-elevation
    modes: 3
    loop: closed
    output: tachometer
    source: "Table 6c"
    tolerance: {poles: 2e-03, zeros: 2e-03}
    zeros_method: exact
    complete: true
    poles: [[-0.032473, 186.68], [-0.032473, -186.68], [-0.29969, 43.696], [-0.29969, -43.696], [-0.009681, 31.684], [-0.009681, -31.684], [-0.022261, 23.809], [-0.022261, -23.809], [-0.0043576, 19.975], [-0.0043576, -19.975], [-0.49794, 12.338], [-0.49794, -12.338], [-20.885, 16.166], [-20.885, -16.166], [-37.37, 0], [-1.4486, 0]]
    zeros: [[0, 185.28], [0, -185.28], [0, 43.309], [0, -43.309], [0, 31.678], [0, -31.678], [0, 23.806], [0, -23.806], [0, 19.976], [0, -19.976], [0, 12.709], [0, -12.709], [-81, 0], [-2.2, 0]]
  - model: dsn64m-elevation
    modes: 3
    loop: closed
    output: autocollimator
    source: "Table 6c; second column pair, unlabeled in the scan"
    tolerance: {poles: 2e-03, zeros: 2e-03}
    zeros_method: exact
    complete: true
    poles: [[-0.032473, 186.68], [-0.032473, -186.68], [-0.29969, 43.696], [-0.29969, -43.696], [-0.009681, 31.684], [-0.009681, -31.684], [-0.022261, 23.809], [-0.022261, -23.809], [-0.0043576, 19.975], [-0.0043576, -19.975], [-0.49794, 12.338], [-0.49794, -12.338], [-20.885, 16.166], [-20.885, -16.166], [-37.37, 0], [-1.4486, 0]]
    zeros: [[0, 72.267], [0, -72.267], [0, 34.188], [0, -34.188], [0, 30.055], [0, -30.055], [0, 22.681], [0, -22.681], [0, 19.844], [0, -19.844], [-81, 0], [-2.2, 0]]

#pragma once
// Pointing error under a gust from the linear model, by the spectral sum
//   sigma^2 = sum_k |H(j 2 pi f_k)|^2 S_T(f_k) df,   rms^2 = (H(0) T_mean)^2 + sigma^2,
// over the gust generator's own components f_k = k df up to its cut-off
// (wind/gust.hpp): the same frequencies the simulated wind carries, so a linear
// machine run over one whole period of the series sees exactly this variance, and
// the grid (df = 1 / period) resolves the lightly damped structural peaks. H is the
// machine linearized at rest (studies/linearize.hpp: A, B_wind, and output rows for
// the encoder angle theta_B - theta_A1 and the RF axis a0 theta_B + sum a_i theta_i)
// from the total wind torque to each angle, evaluated in O(n^2) per frequency
// (analysis::FrequencyResponse). The pointing error is the command minus the angle,
// for a held command. Pass a machine without friction (`simulate` does): at rest a
// stuck joint would hold its angle at zero in the linearization.
#include <optional>

#include "multibody/axis_machine.hpp"
#include "simulation/run_summary.hpp"
#include "simulation/scenario.hpp"
#include "wind/gust.hpp"

namespace antservo::studies {

struct SpectralPointing {
  double encoder_rms_mdeg = 0.0, rf_rms_mdeg = 0.0;        ///< at the axis, mean included
  double encoder_mean_mdeg = 0.0, rf_mean_mdeg = 0.0;      ///< H(0) T_mean
  double encoder_sigma_mdeg = 0.0, rf_sigma_mdeg = 0.0;    ///< the fluctuation alone
  long components = 0;
};

/// `gust` in axis N-m (the scenario's units), `series` the generated one (its df);
/// the machine's gear ratio takes it to the motor shaft.
SpectralPointing spectral_pointing(const multibody::AxisMachine& machine, const wind::GustSpec& gust, const wind::GustSeries& series);

/// For a gust scenario, the summary's spectral rms (pointing.*_rms_linear_mdeg) from a
/// friction-free copy of the machine (at rest a stuck joint would hold its angle at
/// zero); nothing for other winds.
void add_spectral_pointing(simulation::RunSummary& summary, const simulation::Scenario& sc, const multibody::MachineParameters& params);

}  // namespace antservo::studies

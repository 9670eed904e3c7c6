// The pointing error under a gust: the machine simulated against the linear model's
// spectral sum (studies/pointing.hpp), the first independent check of the machine
// under random load.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "simulation/run_summary.hpp"
#include "simulation/scenario.hpp"
#include "studies/pointing.hpp"
#include "wind/gust.hpp"

using namespace antservo;

TEST(Pointing, SimulatedRmsUnderAGustMatchesTheSpectralSum) {
  // A held 70-m azimuth axis (position loop on the encoder, the report's linear drive,
  // every mesh preloaded, no friction) in a 30 mph-class gust spread over the
  // structure by inertia: mean 1 MN-m at the axis (assumed), I = 0.15, U = 13.4 m/s,
  // to 1 Hz. Structural damping 0.02 lets the start's transient die within the 100 s
  // settling time; the run then covers exactly one period of the series (204.8 s), so
  // its variance is that of the components the spectral sum adds up.
  for (const char* spectrum : {"davenport"}) {  // Kaimal's series is checked alone in tests/wind
    const std::string path = std::string(ANTSERVO_BINARY_DIR) + "/pointing-" + spectrum + ".yaml";
    std::ofstream(path) << "name: pointing\nmodel: dsn70m-azimuth\ndamping: 0.02\n"
                           "units: {angle: deg, rate: deg/s, torque: N-m, pressure: psi, time: s}\n"
                           "machine: {orifice: linearized, position_loop: {kp: 1.0}, friction: false, countertorque_model: ideal}\n"
                           "drive: {air_fraction: 0, makeup_valves: false, cross_relief_pressure: 0, supply_check_valve: false}\n"
                           "command: {kind: slew, time: 0.0, distance: 0.0, max_rate: 0.25, max_accel: 0.2}\n"
                           "wind: {kind: gust, mean: 1.0e6, turbulence_intensity: 0.15, mean_speed: 13.4, spectrum: "
                        << spectrum
                        << ", seed: 11, max_frequency_hz: 1.0}\n"
                           "pointing: {settle_time_s: 100}\n"
                           "duration: 304.8\noutput_interval: 0.05\n";
    simulation::Scenario sc = simulation::load_scenario(path);
    // one block of the seed's realization, periodic: 2^12 samples at 50 ms, 204.8 s
    sc.wind.gust_series = wind::gust_block(sc.wind.gust, 0, 4096);
    ASSERT_NEAR(sc.wind.gust_series.period(), 204.8, 1e-9);
    const auto params = simulation::machine_parameters(sc);
    const multibody::AxisMachine machine(params, sc.inputs());
    simulation::RunSummarizer summary(sc, params);
    const auto res = simulation::simulate(machine, sc.simulation, [&](const multibody::MachineSample& s) {
      if (s.time < sc.simulation.duration - 1e-9) summary.add(s);  // one whole period: the last row would repeat the first
    });
    ASSERT_TRUE(res.completed) << res.stop_reason;
    const simulation::RunSummary r = summary.finish(res);
    const studies::SpectralPointing sp = studies::spectral_pointing(machine, sc.wind.gust, sc.wind.gust_series);
    // measured: encoder 0.06664 mdeg simulated against 0.06673 (mean 0.0252, sigma
    // 0.0618; 1.4e-3 apart), RF axis 1.15208 against 1.15216 (7e-5 apart), from 204
    // components. The issue asks 5 %.
    EXPECT_NEAR(r.pointing_encoder_rms_mdeg / sp.encoder_rms_mdeg, 1.0, 0.014) << spectrum;
    EXPECT_NEAR(r.pointing_rf_rms_mdeg / sp.rf_rms_mdeg, 1.0, 7e-4) << spectrum;
    EXPECT_GT(sp.rf_rms_mdeg, 2.0 * sp.encoder_rms_mdeg);  // spread over the structure, the RF axis moves most
  }
}

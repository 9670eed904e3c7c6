// The nonlinear machine: 70-m elevation axis, all 5 modes, the shipped 60 s
// saturating slew with backlash events (config/scenarios/slew-70m-elevation-saturating.yaml),
// on one core: wall time, real-time factor and integrator statistics for CVODE
// (with event location) beside the same run with Simbody's Runge-Kutta-Merson
// integrator. A timed run that prints its figures; run it as
//   taskset -c 0 build/bench/bench_simulation [SCENARIO.yaml]
#include <chrono>
#include <cstdio>
#include <string>

#include "simulation/scenario.hpp"
#include "simulation/simulate.hpp"

using namespace antservo;

int main(int argc, char** argv) {
  const std::string file = argc > 1 ? argv[1] : std::string(ANTSERVO_SOURCE_DIR) + "/config/scenarios/slew-70m-elevation-saturating.yaml";
  simulation::Scenario sc = simulation::load_scenario(file);
  const auto params = simulation::machine_parameters(sc);
  const multibody::AxisMachine machine(params, sc.inputs());
  std::printf("%s: %s, %d modes, %.0f s simulated, tolerance %.0e, output every %.3f s\n", sc.name.c_str(),
              sc.model.name.c_str(), params.axis.modes, sc.simulation.duration, sc.simulation.tolerance,
              sc.simulation.output_interval);
  double cvode_wall = 0.0;
  for (auto integ : {simulation::Integrator::Cvode, simulation::Integrator::SimbodyRKM}) {
    sc.simulation.integrator = integ;
    long samples = 0;
    const auto res = simulation::simulate(machine, sc.simulation, [&](const multibody::MachineSample&) { ++samples; });
    const auto& st = res.stats;
    if (integ == simulation::Integrator::Cvode) cvode_wall = st.wall_seconds;
    std::printf("%-12s %s: wall %.3f s, real-time factor %.1f, %ld steps, %ld rhs, %ld jacobians, %ld error-test failures, "
                "%ld event stops, %d backlash openings, %d saturation entries%s\n",
                simulation::to_string(integ), res.completed ? "completed" : "STOPPED", st.wall_seconds,
                res.end_time / st.wall_seconds, st.steps, st.rhs_evaluations, st.jacobian_evaluations,
                st.error_test_failures, st.root_stops, st.backlash_openings, st.saturation_entries,
                integ == simulation::Integrator::Cvode ? "" : " (no event location)");
    if (integ != simulation::Integrator::Cvode)
      std::printf("ratio: Simbody RKM / CVODE wall time = %.2f\n", st.wall_seconds / cvode_wall);
  }
  std::printf("goal: CVODE at least 200 times faster than real time\n");
  return 0;
}

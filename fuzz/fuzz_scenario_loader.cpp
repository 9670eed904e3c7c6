// Fuzz target: a scenario file's text through the loader, then the machine it
// describes (drive calibration, Simbody system, its initial state and one
// derivative): every accepted scenario must build, every rejected one must say why.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_common.hpp"
#include "io/text.hpp"
#include "simulation/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace antservo;
  const std::string text(reinterpret_cast<const char*>(data), size);
  ANTSERVO_FUZZ_GUARD({
    // Named inside the shipped scenarios' folder, so that relative model and table names resolve as they do there.
    const simulation::Scenario sc = simulation::parse_scenario(text, ANTSERVO_SCENARIO_DIR "/fuzz-scenario.yaml");
    const multibody::MachineParameters p = simulation::machine_parameters(sc);
    const multibody::AxisMachine machine(p, sc.inputs());
    const SimTK::State s = machine.initial_state();
    std::vector<double> ydot(static_cast<std::size_t>(machine.state_size()));
    machine.derivative(0.0, &s.getY()[0], ydot.data());
    (void)machine.sample(s);
  });
  return 0;
}

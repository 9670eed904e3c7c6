// Fuzz target: --set KEY=VALUE overrides (one per input line) on a built-in model
// and on a shipped scenario, as `antservo linear --set ...` and
// `antservo simulate SCENARIO --set ...` apply them, then the analysis each runs.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "analysis/linear_analysis.hpp"
#include "fuzz_common.hpp"
#include "io/input_file.hpp"
#include "io/text.hpp"
#include "model/model_loader.hpp"
#include "simulation/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace antservo;
  if (size > 4096) return 0;
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<input::Override> overrides;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line) && overrides.size() < 16;) {
    try {
      overrides.push_back(input::parse_override(line));
    } catch (const std::invalid_argument&) {  // no '=': the CLI's usage error
      return 0;
    }
  }
  ANTSERVO_FUZZ_GUARD({
    const model::AxisModel m = model::load_model("dsn70m-elevation", overrides, {});
    (void)analysis::analyze_linear(m, {}, {linear::Loop::Closed});
  });
  ANTSERVO_FUZZ_GUARD({
    static const std::string scenario = io::read_input_file(ANTSERVO_SCENARIO_DIR "/linear-rate-step-70m-elevation.yaml", "scenario");
    const simulation::Scenario sc = simulation::parse_scenario(scenario, ANTSERVO_SCENARIO_DIR "/linear-rate-step-70m-elevation.yaml", overrides);
    const multibody::AxisMachine machine(simulation::machine_parameters(sc), sc.inputs());
    (void)machine.initial_state();
  });
  return 0;
}

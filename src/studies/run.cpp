#include "studies/run.hpp"

#include <vector>

#include "studies/envelope.hpp"
#include "studies/pointing.hpp"

namespace antservo::studies {

ScenarioRun run_scenario(const simulation::Scenario& sc, const RunObserver& observer) {
  ScenarioRun out;
  out.params = simulation::machine_parameters(sc);
  const multibody::AxisMachine machine(out.params, sc.inputs());
  simulation::RunSummarizer summarizer(sc, out.params);
  simulation::SimulationOptions so = sc.simulation;
  so.stop_request = observer.stop;
  // the samples of a step input, for the deviation from the linear model (bounded)
  const bool step_input = sc.command.kind == simulation::Profile::Kind::Step || sc.wind.kind == simulation::Profile::Kind::Step;
  std::vector<multibody::MachineSample> kept;
  out.result = simulation::simulate(
      machine, so,
      [&](const multibody::MachineSample& s) {
        summarizer.add(s);
        if (step_input && kept.size() <= 200000) kept.push_back(s);
        if (observer.on_sample) observer.on_sample(s, summarizer);
      },
      observer.on_progress);
  out.summary = summarizer.finish(out.result);
  add_linearity(out.summary, sc, out.params, kept, out.result.completed);
  add_spectral_pointing(out.summary, sc, out.params);
  return out;
}

}  // namespace antservo::studies

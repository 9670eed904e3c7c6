#pragma once
// One run of a scenario, the pipeline every caller shares (antservo simulate, the
// study engine, the tests): the machine built from the scenario, simulated from its
// start (simulation::SimulationOptions::initial), every sample into the run
// summary, then the summary's linear-model figures: the deviation from the linear
// model for a single step input (studies/envelope.hpp: add_linearity) and the
// spectral pointing of a gust run (studies/pointing.hpp).
#include <atomic>
#include <functional>

#include "multibody/axis_machine.hpp"
#include "simulation/run_summary.hpp"
#include "simulation/scenario.hpp"
#include "simulation/simulate.hpp"

namespace antservo::studies {

struct RunObserver {
  /// Each output sample, after the summary has taken it (the summarizer's running
  /// figures, which the time series' columns read).
  std::function<void(const multibody::MachineSample&, const simulation::RunSummarizer&)> on_sample;
  std::function<void(double)> on_progress;  ///< the fraction of the duration done
  const std::atomic<bool>* stop = nullptr;  ///< a stop request (SIGINT, SIGTERM)
};

struct ScenarioRun {
  multibody::MachineParameters params;
  simulation::SimulationResult result;
  simulation::RunSummary summary;
};

/// Runs `sc` to its end or its stop; what the observer throws stops it and passes on.
ScenarioRun run_scenario(const simulation::Scenario& sc, const RunObserver& observer = {});

}  // namespace antservo::studies

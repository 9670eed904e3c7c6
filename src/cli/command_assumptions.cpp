// antservo assumptions: what each of the report's simplifications moves at an
// operating point (studies/assumption_study.hpp).
#include <cstdio>
#include <iostream>

#include "analysis/frequency_response.hpp"
#include "cli/arguments.hpp"
#include "cli/commands.hpp"
#include "report/json_writer.hpp"
#include "studies/assumption_study.hpp"

namespace antservo::cli {

namespace {
const char* const kHelp =
    "usage: antservo assumptions SCENARIO.yaml [--set KEY=VALUE]... [--format table|json]\n\n"
    "Runs a scenario to its end (the operating point, e.g. a steady slow\n"
    "slew) as given and once more with each of the report's simplifications switched:\n"
    "the orifice (linearized or sqrt), leakage, the housing-motion term, a 50 Hz valve,\n"
    "structural damping 0.003, mesh contact damping, backlash under countertorque\n"
    "preload. Each run's machine is linearized there and set against the analytic\n"
    "closed rate loop of the scenario as given (closed by its position loop for a\n"
    "position command): the largest relative shift of a pole (and which), and the\n"
    "largest difference of the frequency responses from the command to the\n"
    "tachometer, encoder and autocollimator rates (0.1 to 300 rad/s, 400 points, and\n"
    "the resonances) relative to the analytic peak.\n";
}  // namespace

int run_assumptions(int argc, char** argv) {
  const Arguments args = parse(argc, argv, 2, {"--set", "--format"});
  if (args.help) {
    std::cout << kHelp;
    return kExitOk;
  }
  if (args.positional.size() != 1) throw UsageError("expected one SCENARIO.yaml");
  const std::string format = args.get("--format", "table");
  if (format != "table" && format != "json") throw UsageError("--format expects table or json, got '" + format + "'");
  const simulation::Scenario sc = simulation::load_scenario(args.positional[0], set_overrides(args));
  const auto results = simulation::assumption_study(sc, analysis::log_space(0.1, 300.0, 400));
  int rc = kExitOk;
  if (format == "json") {
    report::JsonWriter w(std::cout);
    w.begin_object().field("scenario", sc.name).field("model", sc.model.name);
    w.field("reference", "analytic closed rate loop of the scenario as given");
    w.key("cases").begin_array();
    for (const auto& r : results) {
      w.begin_object().field("assumption", r.assumption).field("setting", r.setting).field("completed", r.completed);
      if (!r.completed) {
        w.field("stop_reason", r.stop_reason).end_object();
        continue;
      }
      w.field("largest_pole_shift", r.largest_pole_shift);
      w.key("at_analytic_pole").begin_array().value(r.most_shifted_pole.real()).value(r.most_shifted_pole.imag()).end_array();
      w.key("moved_to").begin_array().value(r.most_shifted_to.real()).value(r.most_shifted_to.imag()).end_array();
      w.key("response_difference").begin_object();
      w.field("tachometer", r.response_difference[0]).field("encoder", r.response_difference[1]);
      w.field("autocollimator", r.response_difference[2]).end_object();
      w.end_object();
    }
    w.end_array().end_object();
  } else {
    std::printf("%s (%s): each simplification switched at the operating point, against the analytic closed loop\n",
                sc.name.c_str(), sc.model.name.c_str());
    std::printf("%-30s %-52s %10s  %-26s %-26s %10s %10s %10s\n", "assumption", "setting", "pole shift", "at analytic pole",
                "moved to", "tach", "encoder", "autocoll.");
    for (const auto& r : results) {
      if (!r.completed) {
        std::printf("%-30s %-52s run stopped: %s\n", r.assumption.c_str(), r.setting.c_str(), r.stop_reason.c_str());
        rc = kExitFailure;
        continue;
      }
      std::printf("%-30s %-52s %10.2e  %12.5g %12.5gj %12.5g %12.5gj %10.2e %10.2e %10.2e\n", r.assumption.c_str(),
                  r.setting.c_str(), r.largest_pole_shift, r.most_shifted_pole.real(), r.most_shifted_pole.imag(),
                  r.most_shifted_to.real(), r.most_shifted_to.imag(), r.response_difference[0], r.response_difference[1],
                  r.response_difference[2]);
    }
    std::printf("pole shift: |p_machine - p| / max(|p|, 1), largest over the analytic poles; tach, encoder, autocoll.:\n"
                "max |H_machine - H_analytic| over 0.1..300 rad/s relative to max |H_analytic|\n");
  }
  for (const auto& r : results)
    if (!r.completed) rc = kExitFailure;
  return rc;
}

}  // namespace antservo::cli

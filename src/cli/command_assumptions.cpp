// antservo assumptions: what each of the report's simplifications moves at an
// operating point (studies/assumption_study.hpp).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>

#include "analysis/frequency_response.hpp"
#include "cli/arguments.hpp"
#include "cli/commands.hpp"
#include "io/text.hpp"
#include "report/json_writer.hpp"
#include "studies/assumption_study.hpp"

namespace antservo::cli {

namespace {
const char* const kHelp =
    "usage: antservo assumptions SCENARIO.yaml [--set KEY=VALUE]... [--format table|json]\n"
    "                            [--ladder KEY=V1,V2,...|none]\n\n"
    "Runs a scenario to its end (the operating point, e.g. a steady slow\n"
    "slew) as given and once more with each of the report's simplifications switched:\n"
    "the orifice (linearized or sqrt), leakage, the housing-motion term, a 50 Hz valve,\n"
    "structural damping 0.003, mesh contact damping, backlash under countertorque\n"
    "preload. Each run's machine is linearized there and set against the analytic\n"
    "closed rate loop of the scenario as given (closed by its position loop for a\n"
    "position command): the largest relative shift of a pole (and which), and the\n"
    "largest difference of the frequency responses from the command to the\n"
    "tachometer, encoder and autocollimator rates (0.1 to 300 rad/s, 400 points, and\n"
    "the resonances) relative to the analytic peak; the damping-ratio and natural-frequency\n"
    "shifts of the dominant pole and of the structural poles (damping ratio below 0.2), and\n"
    "the largest real part of the machine's eigenvalues (stable: below 0).\n"
    "The study runs at a ladder of operating points: --ladder KEY=V1,V2,... (scenario\n"
    "units); by default, for a constant rate command, command.value at 0.004 (about\n"
    "sidereal), 0.02, 0.1 and 0.2 deg/s and the scenario's own rate; --ladder none: the\n"
    "scenario as given.\n";
}  // namespace

int run_assumptions(int argc, char** argv) {
  const Arguments args = parse(argc, argv, 2, {"--set", "--format", "--ladder"});
  if (args.help) {
    std::cout << kHelp;
    return kExitOk;
  }
  if (args.positional.size() != 1) throw UsageError("expected one SCENARIO.yaml");
  const std::string format = args.get("--format", "table");
  if (format != "table" && format != "json") throw UsageError("--format expects table or json, got '" + format + "'");
  const simulation::Scenario sc = simulation::load_scenario(args.positional[0], set_overrides(args));
  std::string key;
  std::vector<double> values;
  const std::string ladder = args.single("--ladder", "");
  if (ladder.empty()) {
    if (!sc.position_command && sc.command.kind == simulation::Profile::Kind::Constant) {
      key = "command.value";
      values = {0.004, 0.02, 0.1, 0.2};
      if (std::find(values.begin(), values.end(), sc.command.value) == values.end()) values.push_back(sc.command.value);
      std::sort(values.begin(), values.end());
    }
  } else if (ladder != "none") {
    const auto eq = ladder.find('=');
    if (eq == std::string::npos || eq == 0) throw UsageError("--ladder expects KEY=V1,V2,... or none, got '" + io::printable(ladder) + "'");
    key = ladder.substr(0, eq);
    std::string rest = ladder.substr(eq + 1);
    std::size_t start = 0;
    while (start <= rest.size()) {
      const std::size_t comma = rest.find(',', start);
      const std::string item = rest.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
      char* end = nullptr;
      const double v = std::strtod(item.c_str(), &end);
      if (item.empty() || !end || *end != '\0' || !std::isfinite(v)) throw UsageError("--ladder: '" + io::printable(item) + "' is not a number");
      values.push_back(v);
      if (values.size() > 50) throw UsageError("--ladder: at most 50 values");
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
  }
  const auto results = studies::assumption_ladder(args.positional[0], set_overrides(args), key, values, analysis::log_space(0.1, 300.0, 400));
  int rc = kExitOk;
  if (format == "json") {
    report::JsonWriter w(std::cout);
    w.begin_object().field("scenario", sc.name).field("model", sc.model.name);
    w.field("reference", "analytic closed rate loop of the scenario as given");
    w.key("cases").begin_array();
    for (const auto& r : results) {
      w.begin_object().field("assumption", r.assumption).field("setting", r.setting).field("completed", r.completed);
      if (!r.operating_key.empty()) w.field("operating_key", r.operating_key).field("operating_value", r.operating_value);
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
      w.key("peak").begin_object();
      for (int k = 0; k < 3; ++k) {
        static const char* const names[3] = {"tachometer", "encoder", "autocollimator"};
        w.key(names[k]).begin_object().field("frequency_shift_relative", r.peak_frequency_shift[k]);
        if (std::isfinite(r.peak_height_shift_dB[k])) w.field("height_shift_dB", r.peak_height_shift_dB[k]);
        else w.key("height_shift_dB").null();
        w.field("undamped", r.peak_undamped[k]).end_object();
      }
      w.end_object();
      w.field("dominant_zeta_shift", r.dominant_zeta_shift).field("dominant_wn_shift_relative", r.dominant_wn_shift);
      w.field("structural_zeta_shift", r.structural_zeta_shift).field("structural_wn_shift_relative", r.structural_wn_shift);
      w.field("max_real_part_1_s", r.max_real_part).field("stable", r.stable);
      w.end_object();
    }
    w.end_array().end_object();
  } else {
    std::printf("%s (%s): each simplification switched at the operating point, against the analytic closed loop\n",
                sc.name.c_str(), sc.model.name.c_str());
    std::printf("%-9s %-30s %-52s %10s  %-26s %-26s %10s %10s %10s %9s %9s %9s %9s %10s %9s %9s\n", "rate", "assumption", "setting", "pole shift",
                "at analytic pole", "moved to", "tach", "encoder", "autocoll.", "dzeta dom", "dwn dom", "dzeta str", "dwn str", "max Re",
                "peak df", "peak dB");
    for (const auto& r : results) {
      char rate[32] = "-";
      if (!r.operating_key.empty()) std::snprintf(rate, sizeof rate, "%.4g", r.operating_value);
      if (!r.completed) {
        std::printf("%-9s %-30s %-52s run stopped: %s\n", rate, r.assumption.c_str(), r.setting.c_str(), r.stop_reason.c_str());
        rc = kExitFailure;
        continue;
      }
      // the peaks: the largest shifts over the three outputs ("undamped" where a peak has no height)
      double df = 0.0, db = 0.0;
      bool undamped = false;
      for (int k = 0; k < 3; ++k) {
        if (std::abs(r.peak_frequency_shift[k]) > std::abs(df)) df = r.peak_frequency_shift[k];
        if (r.peak_undamped[k]) undamped = true;
        else if (std::abs(r.peak_height_shift_dB[k]) > std::abs(db)) db = r.peak_height_shift_dB[k];
      }
      char dbs[32];
      if (undamped) std::snprintf(dbs, sizeof dbs, "undamped");
      else std::snprintf(dbs, sizeof dbs, "%.3g", db);
      std::printf("%-9s %-30s %-52s %10.2e  %12.5g %12.5gj %12.5g %12.5gj %10.2e %10.2e %10.2e %9.2e %9.2e %9.2e %9.2e %10.3g %9.2e %9s%s\n", rate,
                  r.assumption.c_str(), r.setting.c_str(), r.largest_pole_shift, r.most_shifted_pole.real(), r.most_shifted_pole.imag(),
                  r.most_shifted_to.real(), r.most_shifted_to.imag(), r.response_difference[0], r.response_difference[1],
                  r.response_difference[2], r.dominant_zeta_shift, r.dominant_wn_shift, r.structural_zeta_shift, r.structural_wn_shift,
                  r.max_real_part, df, dbs, r.stable ? "" : " UNSTABLE");
    }
    std::printf("rate: the operating point (%s); pole shift: |p_machine - p| / max(|p|, 1), largest over the analytic poles;\n"
                "tach, encoder, autocoll.: max |H_machine - H_analytic| over 0.1..300 rad/s relative to the larger peak;\n"
                "dzeta, dwn: damping-ratio shift (absolute) and natural-frequency shift (relative) of the dominant pole and the\n"
                "largest over the structural poles; max Re: the machine's largest eigenvalue real part, 1/s;\n"
                "peak df, peak dB: the largest resonance's frequency shift (relative) and height shift (dB), largest over the\n"
                "outputs (undamped: a peak with no finite height, an undamped or unstable mode)\n",
                key.empty() ? "the scenario as given" : key.c_str());
  }
  for (const auto& r : results)
    if (!r.completed) rc = kExitFailure;
  return rc;
}

}  // namespace antservo::cli

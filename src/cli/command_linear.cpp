#include <iostream>
#include <sstream>

#include "analysis/linear_analysis.hpp"
#include "cli/arguments.hpp"
#include "cli/commands.hpp"
#include "report/linear_report.hpp"
#include "report/gnuplot.hpp"
#include "report/octave_export.hpp"

namespace antservo::cli {

namespace {
const char* const kHelp =
    "usage: antservo linear MODEL.yaml [--modes N] [--damping Z] [--set KEY=VALUE]...\n"
    "                       [--loop open|closed|both] [--format table|json|csv|octave]\n"
    "                       [--plot FILE.svg|FILE.png]\n\n"
    "State matrices F, G, H of the axis (open loop: input u = Q/V, valve flow over motor\n"
    "displacement; closed rate loop: input r, rate command), their poles, the exact zeros\n"
    "of the tachometer, encoder and autocollimator rates and the factored transfer\n"
    "functions GAIN*prod(s-z)/prod(s-p). Rates in motor-shaft rad/s.\n\n"
    "options:\n"
    "%s"
    "  --loop L             open, closed or both (default both)\n"
    "  --format F           table (like the report's Table 6, default), json, csv, or\n"
    "                       octave (a script defining the matrices for Octave/MATLAB)\n"
    "  --plot FILE          also write a pole-zero map (gnuplot), .svg or .png: the\n"
    "                       poles of each loop and the zeros of each output, in the\n"
    "                       s-plane and as natural frequency against damping ratio\n";
}  // namespace

int run_linear(int argc, char** argv) {
  const Arguments args = parse(argc, argv, 2, {"--modes", "--damping", "--set", "--loop", "--format", "--plot"});
  if (args.help) {
    std::printf(kHelp, kModelOptionsHelp);
    return kExitOk;
  }
  const std::string loop = args.get("--loop", "both");
  std::vector<linear::Loop> loops;
  if (loop == "open" || loop == "both") loops.push_back(linear::Loop::Open);
  if (loop == "closed" || loop == "both") loops.push_back(linear::Loop::Closed);
  if (loops.empty()) throw UsageError("--loop expects open, closed or both, got '" + loop + "'");
  const std::string format = args.get("--format", "table");
  if (format != "table" && format != "json" && format != "csv" && format != "octave")
    throw UsageError("--format expects table, json, csv or octave, got '" + format + "'");
  const std::string plot = plot_option(args, "--plot");
  const ModelSelection sel = select_model(args);
  const analysis::LinearAnalysis a = analysis::analyze_linear(sel.model, sel.options, loops);
  if (format == "table") report::write_linear_table(std::cout, a);
  else if (format == "json") report::write_linear_json(std::cout, a);
  else if (format == "csv") report::write_linear_csv(std::cout, a);
  else report::write_linear_octave(std::cout, a);
  if (!plot.empty()) {
    std::vector<report::RootSeries> series;
    for (const auto& l : a.loops) {
      const std::string name = std::string(linear::to_string(l.system.loop)) + " loop";
      series.push_back({name + " poles", l.poles, false});
      for (auto o : {linear::Output::Tachometer, linear::Output::Encoder, linear::Output::Autocollimator})
        series.push_back({name + ", " + linear::to_string(o) + " zeros", l.tf(o).zeros, true});
    }
    std::ostringstream title;
    title << a.model.name << ", " << a.axis.modes << " modes, damping " << a.axis.damping;
    return write_plot("linear", "pole-zero map", plot, [&] { report::write_pole_zero_map(plot, title.str(), series); });
  }
  return kExitOk;
}

}  // namespace antservo::cli

// antservo step / antservo lsim: time responses of the linear model (the report's
// closed rate loop, or the open loop) by exact discretization
// (analysis/time_response.hpp), with stepinfo-style metrics, CSV and an SVG plot.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "analysis/frequency_response.hpp"
#include "analysis/time_response.hpp"
#include "cli/arguments.hpp"
#include "cli/commands.hpp"
#include "io/input_file.hpp"
#include "io/output_file.hpp"
#include "io/text.hpp"
#include "linear/rate_loop_model.hpp"
#include "input/yaml_util.hpp"
#include "report/json_writer.hpp"
#include "report/svg_chart.hpp"

namespace antservo::cli {

namespace {
const char* const kStepHelp =
    "usage: antservo step MODEL.yaml [--modes N] [--damping Z] [--set KEY=VALUE]...\n"
    "                     [--loop closed|open] [--input r|axis-rate] [--amplitude A]\n"
    "                     [--duration T] [--dt DT] [--format table|json|csv] [--plot FILE.svg]\n"
    "       antservo lsim MODEL.yaml --input-file FILE.csv [same options, no --amplitude]\n\n"
    "The linear model's response to a step (step) or to an input read from a file (lsim),\n"
    "by exact discretization: the matrix exponential over each sample step, the input\n"
    "linear between samples (a step is constant), so the samples are exact to rounding.\n"
    "Input and outputs are motor-shaft rad/s (the report's units):\n"
    "  --loop closed  (default) the closed rate loop; --input r (default) is its command in\n"
    "                 tachometer units, entering before the forward network as in the report\n"
    "                 (DC gain to the tachometer close to 1/B(0) = P1/Z1, as freqresp shows);\n"
    "                 --input axis-rate is a commanded axis rate, r = B(0) times it (DC gain\n"
    "                 close to 1, as antservo linearize and the position loop use it)\n"
    "  --loop open    u = Q/V, the valve's no-load flow over the motor displacement\n"
    "step metrics per output (as MATLAB stepinfo): final value (the DC gain times A), rise\n"
    "time 10-90 %%, settling time to 2 %%, overshoot and undershoot (%%), peak and its time.\n"
    "Formats (standard output): table (default: the metrics), json (the metrics and the\n"
    "series), csv (time_s, input_rad_s, tachometer_rad_s, encoder_rad_s, autocollimator_rad_s).\n\n"
    "options:\n"
    "%s"
    "  --amplitude A        the step's size, motor rad/s (default 1)\n"
    "  --duration T         s (default 10; lsim: the file's span)\n"
    "  --dt DT              sample step, s (default T/2000; at least T/1e6)\n"
    "  --input-file FILE    lsim: a CSV of time_s,value rows (a header row first), times\n"
    "                       increasing, at most 1e6 rows; value in the input's units\n"
    "  --plot FILE.svg      the three outputs against time (and the input)\n";

constexpr long kMaxSamples = 1000000;
constexpr double kMaxInputValue = 1e6;  ///< |u| of an lsim input, in the input's units
constexpr double kMaxInputTime = 1e7;   ///< |t| of an lsim input, s (116 days)
const char* const kOutputNames[3] = {"tachometer", "encoder", "autocollimator"};

/// An lsim input file: time_s,value rows (io::parse_time_value_table); errors name file and line.
void read_input_csv(const std::string& path, std::vector<double>& t, std::vector<double>& u) {
  io::TimeValueTable table = io::parse_time_value_table(io::read_input_file(path, "lsim input"), path, kMaxSamples);
  if (table.t.size() < 2) throw input::InputError(path, 0, "row", "expected at least two rows of time_s,value");
  // bounded, so that every response stays a number (a value of 1e308 overflowed it)
  for (std::size_t i = 0; i < table.t.size(); ++i) {
    if (std::abs(table.v[i]) > kMaxInputValue)
      throw input::InputError(path, 0, "value", "expected inputs within +-1e6 (row " + std::to_string(i + 1) + " of the data has " +
                                                    report::JsonWriter::number(table.v[i]) + ")");
    if (std::abs(table.t[i]) > kMaxInputTime)
      throw input::InputError(path, 0, "time_s", "expected times within +-1e7 s (row " + std::to_string(i + 1) + " of the data has " +
                                                     report::JsonWriter::number(table.t[i]) + ")");
  }
  t = std::move(table.t);
  u = std::move(table.v);
}

int run_time_response(int argc, char** argv, bool lsim) {
  std::set<std::string> valued = {"--modes", "--damping", "--set", "--loop", "--input", "--duration", "--dt", "--format", "--plot"};
  valued.insert(lsim ? "--input-file" : "--amplitude");
  const Arguments args = parse(argc, argv, 2, valued);
  if (args.help) {
    std::printf(kStepHelp, kModelOptionsHelp);
    return kExitOk;
  }
  const std::string loop_s = args.single("--loop", "closed");
  if (loop_s != "open" && loop_s != "closed") throw UsageError("--loop expects open or closed, got '" + io::printable(loop_s) + "'");
  const std::string input = args.single("--input", "r");
  if (input != "r" && input != "axis-rate") throw UsageError("--input expects r or axis-rate, got '" + io::printable(input) + "'");
  if (loop_s == "open" && input != "r") throw UsageError("--input axis-rate is the closed loop's (the open loop's input is u = Q/V)");
  const std::string format = args.single("--format", "table");
  if (format != "table" && format != "json" && format != "csv") throw UsageError("--format expects table, json or csv, got '" + io::printable(format) + "'");
  const std::string plot = plot_option(args, "--plot");
  if (!plot.empty() && plot.compare(plot.size() - 4, 4, ".svg") != 0) throw UsageError("--plot: time-response plots are SVG (FILE.svg)");
  std::vector<double> t, u;
  const double amplitude = lsim ? 1.0 : args.get_double("--amplitude", 1.0);
  if (lsim) {
    if (!args.has("--input-file")) throw UsageError("lsim needs --input-file FILE.csv");
    if (args.has("--duration") || args.has("--dt")) throw UsageError("lsim takes its times from --input-file (no --duration or --dt)");
    read_input_csv(args.single("--input-file", ""), t, u);
  } else {
    const double T = args.get_double("--duration", 10.0);
    if (!(T > 0.0 && T <= 1e6)) throw UsageError("--duration expects a time in (0, 1e6] s");
    const double dt = args.get_double("--dt", T / 2000.0);
    if (!(dt > 0.0) || T / dt > static_cast<double>(kMaxSamples)) throw UsageError("--dt expects a step > 0 with at most 1e6 samples (T/dt)");
    const long n = static_cast<long>(std::ceil(T / dt - 1e-9));
    for (long k = 0; k <= n; ++k) {
      t.push_back(std::min(T, k * dt));
      u.push_back(amplitude);
    }
  }
  const ModelSelection sel = select_model(args);
  const linear::LumpedAxis axis = linear::lump(sel.model, sel.options);
  const linear::StateSpace ss = linear::build(axis, loop_s == "open" ? linear::Loop::Open : linear::Loop::Closed);
  const double B0 = axis.rate_loop.input_scale_B0();
  Eigen::VectorXd G = ss.G;
  if (input == "axis-rate") G *= B0;
  Eigen::MatrixXd C(3, ss.states());
  for (int k = 0; k < 3; ++k) C.row(k) = ss.H[k];
  const Eigen::MatrixXd Y = analysis::linear_simulation(ss.F, G, C, t, u);
  // the DC gain, just off the origin (the rate formulation's s = 0 pole and zero cancel)
  const Eigen::VectorXcd dc = analysis::dense_frequency_response(ss.F, G, C, std::complex<double>(1e-9, 0.0));
  std::vector<analysis::StepInfo> info;
  for (int k = 0; k < 3; ++k) {
    std::vector<double> y(t.size());
    for (std::size_t i = 0; i < t.size(); ++i) y[i] = Y(static_cast<Eigen::Index>(i), k);
    info.push_back(analysis::step_info(t, y, dc(k).real() * amplitude));
  }
  const std::string input_desc = loop_s == "open" ? "u = Q/V (motor rad/s)"
                                 : input == "r"   ? "r, the rate command in tachometer units (motor rad/s)"
                                                  : "a commanded axis rate (motor rad/s), r = B(0) times it";
  auto opt = [](const std::optional<double>& v) {
    if (!v) return std::string("-");
    char b[32];
    std::snprintf(b, sizeof b, "%.6g", *v);
    return std::string(b);
  };
  if (format == "csv") {
    std::ostringstream o;
    o << "time_s,input_rad_s,tachometer_rad_s,encoder_rad_s,autocollimator_rad_s\n";
    for (std::size_t i = 0; i < t.size(); ++i) {
      o << report::JsonWriter::number(t[i]) << ',' << report::JsonWriter::number(u[i]);
      for (int k = 0; k < 3; ++k) o << ',' << report::JsonWriter::number(Y(static_cast<Eigen::Index>(i), k));
      o << '\n';
    }
    std::cout << o.str();
  } else if (format == "json") {
    report::JsonWriter w(std::cout);
    w.begin_object().field("model", sel.model.name).field("modes", axis.modes).field("structural_damping", axis.damping);
    w.field("loop", loop_s).field("input", input_desc).field("input_scale_B0", B0).field("units", "motor-shaft rad/s; time s");
    if (!lsim) w.field("amplitude_rad_s", amplitude);
    w.key("metrics").begin_object();
    for (int k = 0; k < 3; ++k) {
      const auto& s = info[k];
      w.key(kOutputNames[k]).begin_object().field("final_value_rad_s", s.final_value);
      w.key("rise_time_s");
      if (s.rise_time_s) w.value(*s.rise_time_s);
      else w.null();
      w.key("settling_time_s");
      if (s.settling_time_s) w.value(*s.settling_time_s);
      else w.null();
      w.field("overshoot_percent", s.overshoot_percent).field("undershoot_percent", s.undershoot_percent);
      w.field("peak_rad_s", s.peak).field("peak_time_s", s.peak_time_s).end_object();
    }
    w.end_object();
    w.key("time_s").begin_array();
    for (double v : t) w.value(v);
    w.end_array();
    for (int k = 0; k < 3; ++k) {
      w.key(std::string(kOutputNames[k]) + "_rad_s").begin_array();
      for (std::size_t i = 0; i < t.size(); ++i) w.value(Y(static_cast<Eigen::Index>(i), k));
      w.end_array();
    }
    w.end_object();
    std::cout << '\n';
  } else {
    std::printf("%s (%s), %d modes, damping %g, %s loop: %s of %s\n", sel.model.name.c_str(), model::to_string(sel.model.axis), axis.modes,
                axis.damping, loop_s.c_str(), lsim ? "lsim" : "step", input_desc.c_str());
    if (lsim) std::printf("(the metrics below treat the run as a step to the input's final value times the DC gain)\n");
    std::printf("%-15s %14s %11s %11s %11s %11s %12s %10s\n", "output", "final, rad/s", "rise, s", "settle, s", "overshoot%",
                "undershoot%", "peak, rad/s", "peak at, s");
    for (int k = 0; k < 3; ++k) {
      const auto& s = info[k];
      std::printf("%-15s %14.6g %11s %11s %11.4g %11.4g %12.6g %10.4g\n", kOutputNames[k], s.final_value, opt(s.rise_time_s).c_str(),
                  opt(s.settling_time_s).c_str(), s.overshoot_percent, s.undershoot_percent, s.peak, s.peak_time_s);
    }
    std::printf("rise 10-90 %%, settling to 2 %% of the final value; '-': not within the record\n");
  }
  if (!plot.empty()) {
    report::Chart c;
    c.title = sel.model.name + ", " + loop_s + " loop: " + (lsim ? "lsim" : "step") + " of " + input_desc;
    c.x_label = "time, s";
    c.y_label = "rate, motor rad/s";
    c.markers = false;
    c.series.push_back({"input", t, u});
    for (int k = 0; k < 3; ++k) {
      report::ChartSeries s{kOutputNames[k], t, {}};
      for (std::size_t i = 0; i < t.size(); ++i) s.y.push_back(Y(static_cast<Eigen::Index>(i), k));
      c.series.push_back(s);
    }
    if (!lsim) c.marks.push_back({false, info[0].final_value, "tachometer final value"});
    io::OutputFile f(plot);
    f << report::svg_chart(c);
    f.close();
    std::fflush(stdout);
    std::fprintf(stderr, "written: %s\n", plot.c_str());
  }
  return kExitOk;
}
}  // namespace

int run_step(int argc, char** argv) { return run_time_response(argc, argv, false); }
int run_lsim(int argc, char** argv) { return run_time_response(argc, argv, true); }

}  // namespace antservo::cli

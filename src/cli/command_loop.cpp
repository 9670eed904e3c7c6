// antservo loop: the loop transfer function L(s) at a break point, its gain, phase
// and delay margins with every crossover (MATLAB allmargin's figures), and Nyquist
// and Nichols plots (analysis/loop_margins.hpp).
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "analysis/frequency_response.hpp"
#include "analysis/loop_margins.hpp"
#include "cli/arguments.hpp"
#include "cli/commands.hpp"
#include "io/output_file.hpp"
#include "io/text.hpp"
#include "linear/rate_loop_model.hpp"
#include "report/json_writer.hpp"
#include "report/octave_export.hpp"
#include "report/svg_chart.hpp"

namespace antservo::cli {

namespace {
const char* const kHelp =
    "usage: antservo loop MODEL.yaml [--modes N] [--damping Z] [--set KEY=VALUE]...\n"
    "                     [--break valve|rate-command] [--kp KP] [--ki KI] [--sensor encoder|autocollimator]\n"
    "                     [--format table|json|csv|octave] [--omega FROM:TO:COUNT] [--plot FILE.svg]\n\n"
    "The loop transfer function L(s) opened at a break point (negative feedback: the\n"
    "loop closes as 1 + L), its margins and every crossover:\n"
    "  valve         between the rate-loop compensation's output and the valve input:\n"
    "                L = (K_r/omega_m^2) F(s) B(s) x3(s)/u(s) (default)\n"
    "  rate-command  the position loop at the rate command, the rate loop closed:\n"
    "                L = B(0) (kp + ki/s) (1/s) sensor rate / r\n"
    "Gain crossovers |L| = 1 and phase crossovers arg L = -180 deg are found on a dense\n"
    "grid (20000 points and 80 around every lightly damped pole) and refined by bisection.\n"
    "Formats (standard output):\n"
    "  table   the margins and every crossover (default)\n"
    "  json    phase_margin_deg, phase_margin_frequency_rad_s (the smallest), gain_margin_dB,\n"
    "          gain_margin_frequency_rad_s (null without a phase crossover), delay_margin_s,\n"
    "          crossings {gain, phase} (rad/s), stable, and the margins at every crossover\n"
    "  csv     omega_rad_s, L_magnitude_dB, L_phase_deg (unwrapped), L_real, L_imag on --omega\n"
    "  octave  L as A, B, C, D with StateName, InputName, OutputName (ss and allmargin when\n"
    "          the control package or toolbox is there)\n\n"
    "options:\n"
    "%s"
    "  --break B            valve (default) or rate-command\n"
    "  --kp KP, --ki KI     position loop gains for rate-command, 1/s and 1/s^2 (default 1 and 0,\n"
    "                       the designed P loop of docs/position-loop.md)\n"
    "  --sensor S           the position loop's sensor: encoder (default) or autocollimator\n"
    "  --omega F:T:N        the csv grid and the plots' range, rad/s (default 1e-3:1e4:4000)\n"
    "  --plot FILE.svg      Nyquist (near the critical point), Nichols and Bode plots of L\n"
    "  --locus F:T:N        the root locus instead: the closed-loop poles (eigenvalues of\n"
    "                       A - g B C) at N log-spaced gain factors g from F to T on L (on the\n"
    "                       valve loop g scales K_r), CSV gain_factor,pole_real_1_s,pole_imag_rad_s;\n"
    "                       the stability boundaries (g where a pole crosses the imaginary\n"
    "                       axis, by bisection) on standard error; with --plot, the s-plane\n";

constexpr long kMaxFrequencies = 1000000;

std::string opt_number(const std::optional<double>& v) {
  if (!v) return "none";
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", *v);
  return b;
}
std::string fixed1(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", v);
  return b;
}
}  // namespace

int run_loop(int argc, char** argv) {
  const Arguments args = parse(argc, argv, 2,
                               {"--modes", "--damping", "--set", "--break", "--kp", "--ki", "--sensor", "--format", "--omega", "--plot", "--locus"});
  if (args.help) {
    std::printf(kHelp, kModelOptionsHelp);
    return kExitOk;
  }
  analysis::LoopBreak at;
  try {
    at = analysis::parse_loop_break(args.single("--break", "valve"));
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--break: ") + e.what());
  }
  analysis::PositionLoopGains pos;
  pos.kp = args.get_double("--kp", 1.0);
  pos.ki = args.get_double("--ki", 0.0);
  const std::string sensor = args.single("--sensor", "encoder");
  if (sensor == "encoder") pos.sensor = linear::Output::Encoder;
  else if (sensor == "autocollimator") pos.sensor = linear::Output::Autocollimator;
  else throw UsageError("--sensor expects encoder or autocollimator, got '" + io::printable(sensor) + "'");
  if (at == analysis::LoopBreak::Valve && (args.has("--kp") || args.has("--ki") || args.has("--sensor")))
    throw UsageError("--kp, --ki and --sensor are the position loop's: they go with --break rate-command");
  if (const std::string problem = pos.validate(); !problem.empty()) throw UsageError("position loop: " + problem);
  const std::string format = args.single("--format", "table");
  if (format != "table" && format != "json" && format != "csv" && format != "octave")
    throw UsageError("--format expects table, json, csv or octave, got '" + io::printable(format) + "'");
  io::Range range{1e-3, 1e4, 4000};
  if (args.has("--omega")) {
    try {
      range = io::parse_range(args.single("--omega", ""), 2, kMaxFrequencies, "--omega");
    } catch (const io::ParseError& e) {
      throw UsageError(e.what());
    }
    if (!(range.from > 0.0 && range.to > range.from)) throw UsageError("--omega needs 0 < FROM < TO");
  }
  const std::string plot = plot_option(args, "--plot");
  if (!plot.empty() && plot.size() >= 4 && plot.compare(plot.size() - 4, 4, ".svg") != 0)
    throw UsageError("--plot: loop plots are SVG (FILE.svg)");

  io::Range locus{0, 0, 0};
  if (args.has("--locus")) {
    try {
      locus = io::parse_range(args.single("--locus", ""), 2, 10000, "--locus");
    } catch (const io::ParseError& e) {
      throw UsageError(e.what());
    }
    if (!(locus.from > 0.0 && locus.to > locus.from)) throw UsageError("--locus needs 0 < FROM < TO (gain factors)");
  }
  const ModelSelection sel = select_model(args);
  const linear::LumpedAxis axis = linear::lump(sel.model, sel.options);
  const analysis::LoopTransfer L = analysis::loop_transfer(axis, at, pos);
  if (locus.count > 0) {
    const std::vector<double> g = analysis::log_space(locus.from, locus.to, static_cast<int>(locus.count));
    const auto poles = analysis::root_locus(L, g);
    std::string out = "gain_factor,pole_real_1_s,pole_imag_rad_s\n";
    for (std::size_t i = 0; i < g.size(); ++i)
      for (const auto& p : poles[i]) {
        report::JsonWriter::append_number(out, g[i]);
        out += ',';
        report::JsonWriter::append_number(out, p.real());
        out += ',';
        report::JsonWriter::append_number(out, p.imag());
        out += '\n';
      }
    std::fwrite(out.data(), 1, out.size(), stdout);
    std::fflush(stdout);
    for (const auto& b : analysis::stability_boundaries(L, locus.from, locus.to))
      std::fprintf(stderr, "stability boundary: gain factor %.8g (%.4f dB), a pole crosses the imaginary axis at %.6g rad/s, %s above\n",
                   b.gain, 20.0 * std::log10(b.gain), b.frequency_rad_s, b.becomes_unstable ? "unstable" : "stable");
    if (!plot.empty()) {
      report::Chart c;
      c.title = "root locus of the " + std::string(analysis::to_string(at)) + " loop, gain factor " + report::JsonWriter::number(locus.from) +
                " to " + report::JsonWriter::number(locus.to) + ": " + sel.model.name;
      c.x_label = "real part, 1/s";
      c.y_label = "imaginary part, rad/s";
      report::ChartSeries lo{"g = " + report::JsonWriter::number(locus.from), {}, {}}, mid{"between", {}, {}},
          hi{"g = " + report::JsonWriter::number(locus.to), {}, {}}, one{"g = 1 (the model)", {}, {}};
      for (std::size_t i = 0; i < g.size(); ++i)
        for (const auto& p : poles[i]) {
          auto& s = i == 0 ? lo : i + 1 == g.size() ? hi : mid;
          s.x.push_back(p.real());
          s.y.push_back(p.imag());
          s.x.push_back(std::nan(""));  // points, not a line
          s.y.push_back(std::nan(""));
        }
      const std::vector<std::complex<double>> at_one = analysis::root_locus(L, {1.0})[0];  // a copy: the locus is a temporary
      for (const auto& p : at_one) {
        one.x.push_back(p.real());
        one.y.push_back(p.imag());
        one.x.push_back(std::nan(""));
        one.y.push_back(std::nan(""));
      }
      c.series = {mid, lo, hi, one};
      c.marks.push_back({true, 0.0, "imaginary axis"});
      io::OutputFile f(plot);
      f << report::svg_chart(c);
      f.close();
      std::fprintf(stderr, "written: %s\n", plot.c_str());
    }
    return kExitOk;
  }
  const analysis::LoopMargins m = analysis::loop_margins(L);
  const std::string what = std::string(analysis::to_string(at)) +
                           (at == analysis::LoopBreak::RateCommand
                                ? " (position loop kp " + report::JsonWriter::number(pos.kp) + " 1/s, ki " + report::JsonWriter::number(pos.ki) +
                                      " 1/s^2, " + sensor + ")"
                                : "");
  const double dc = std::abs(L.at_s(std::complex<double>(range.from, 0.0)));

  if (format == "json") {
    report::JsonWriter w(std::cout);
    auto opt = [&](const char* k, const std::optional<double>& v) {
      w.key(k);
      if (v) w.value(*v);
      else w.null();
    };
    auto arr = [&](const char* k, const std::vector<double>& v) {
      w.key(k).begin_array();
      for (double x : v) w.value(x);
      w.end_array();
    };
    w.begin_object().field("model", sel.model.name).field("modes", axis.modes).field("structural_damping", axis.damping);
    w.field("break", analysis::to_string(at)).field("input", L.input_name).field("output", L.output_name);
    if (at == analysis::LoopBreak::RateCommand)
      w.key("position_loop").begin_object().field("kp_1_s", pos.kp).field("ki_1_s2", pos.ki).field("sensor", sensor).end_object();
    opt("phase_margin_deg", m.phase_margin_deg);
    opt("phase_margin_frequency_rad_s", m.phase_margin_frequency_rad_s);
    opt("gain_margin_dB", m.gain_margin_dB);
    opt("gain_margin_frequency_rad_s", m.gain_margin_frequency_rad_s);
    opt("delay_margin_s", m.delay_margin_s);
    w.key("crossings").begin_object();
    arr("gain", m.gain_crossings);
    arr("phase", m.phase_crossings);
    w.end_object();
    arr("phase_margins_deg", m.phase_margins_deg);
    arr("gain_margins_dB", m.gain_margins_dB);
    arr("delay_margins_s", m.delay_margins_s);
    w.field("stable", m.stable).field("marginal", m.marginal).field("closed_loop_max_real_1_s", m.closed_loop_max_real);
    w.key("searched_rad_s").begin_array().value(m.omega_min).value(m.omega_max).end_array();
    w.end_object();
    std::cout << '\n';
  } else if (format == "table") {
    std::printf("%s (%s), %d modes, damping %g: loop opened at the %s\n", sel.model.name.c_str(), model::to_string(sel.model.axis),
                axis.modes, axis.damping, what.c_str());
    std::printf("  injected: %s\n  returned: %s\n", L.input_name.c_str(), L.output_name.c_str());
    std::printf("  |L| at %g rad/s: %.4g (%.2f dB)\n", range.from, dc, 20.0 * std::log10(dc));
    std::printf("  phase margin  %s deg at %s rad/s (nearest 0)\n", opt_number(m.phase_margin_deg).c_str(),
                opt_number(m.phase_margin_frequency_rad_s).c_str());
    std::printf("  gain margin   %s dB at %s rad/s (nearest 0 dB)\n", opt_number(m.gain_margin_dB).c_str(),
                opt_number(m.gain_margin_frequency_rad_s).c_str());
    std::printf("  delay margin  %s s\n", opt_number(m.delay_margin_s).c_str());
    std::printf("  closed loop   %s (largest real part %.4g 1/s)\n",
                m.marginal ? "marginally stable (an undamped mode)" : m.stable ? "stable" : "UNSTABLE", m.closed_loop_max_real);
    std::printf("  %zu gain crossovers (|L| = 1):\n", m.gain_crossings.size());
    for (std::size_t i = 0; i < m.gain_crossings.size(); ++i)
      std::printf("    %12.6g rad/s  phase margin %9.3f deg  delay margin %.4g s\n", m.gain_crossings[i], m.phase_margins_deg[i],
                  m.delay_margins_s[i]);
    std::printf("  %zu phase crossovers (arg L = -180 deg):\n", m.phase_crossings.size());
    for (std::size_t i = 0; i < m.phase_crossings.size(); ++i)
      std::printf("    %12.6g rad/s  gain margin %9.3f dB\n", m.phase_crossings[i], m.gain_margins_dB[i]);
  } else if (format == "octave") {
    std::ostringstream o;
    o << "% antservo loop " << sel.model.name << ": L(s) opened at the " << what << ", " << axis.modes << " modes, damping "
      << report::JsonWriter::number(axis.damping) << ".\n"
      << "% Negative feedback: the loop closes as 1 + L. Injected: " << L.input_name << ".\n"
      << "% Returned: " << L.output_name << ".\n"
      << "% antservo's margins: phase " << opt_number(m.phase_margin_deg) << " deg at " << opt_number(m.phase_margin_frequency_rad_s)
      << " rad/s, gain " << opt_number(m.gain_margin_dB) << " dB at " << opt_number(m.gain_margin_frequency_rad_s) << " rad/s.\n";
    o << "loop = struct();\n";
    report::write_octave_ss(o, "loop", L.A, L.B, L.C, Eigen::MatrixXd::Zero(1, 1), L.state_names, {"loop_input"}, {"loop_return"});
    o << "loop.phase_margin_deg = " << (m.phase_margin_deg ? report::JsonWriter::number(*m.phase_margin_deg) : "[]") << ";\n";
    o << "loop.gain_margin_dB = " << (m.gain_margin_dB ? report::JsonWriter::number(*m.gain_margin_dB) : "[]") << ";\n";
    o << "if isfield(loop, 'sys') && (any(exist('allmargin') == [2 5]) || ~isempty(which('allmargin')))\n"
      << "  loop.allmargin = allmargin(loop.sys);\nend\n";
    std::cout << o.str();
  }
  if (format == "csv" || !plot.empty()) {
    // the csv on the grid asked for; the plots on it densified around the resonances
    const std::vector<double> w = format == "csv" ? analysis::log_space(range.from, range.to, static_cast<int>(range.count))
                                                  : analysis::loop_grid(L, range.from, range.to, static_cast<int>(range.count));
    Eigen::MatrixXd C(1, L.C.size());
    C.row(0) = L.C;
    const analysis::FrequencyResponse fr(L.A, L.B, C);
    std::vector<std::complex<double>> y(w.size());
    fr.evaluate_many(w.data(), w.size(), y.data());
    const std::vector<double> ph = analysis::unwrapped_phase_deg(L, w, y);
    std::vector<double> mag(w.size());
    for (std::size_t i = 0; i < w.size(); ++i) mag[i] = 20.0 * std::log10(std::abs(y[i]));
    if (format == "csv") {
      std::ostringstream o;
      o << "omega_rad_s,L_magnitude_dB,L_phase_deg,L_real,L_imag\n";
      for (std::size_t i = 0; i < w.size(); ++i)
        o << report::JsonWriter::number(w[i]) << ',' << report::JsonWriter::number(mag[i]) << ',' << report::JsonWriter::number(ph[i])
          << ',' << report::JsonWriter::number(y[i].real()) << ',' << report::JsonWriter::number(y[i].imag()) << '\n';
      std::cout << o.str();
    }
    if (!plot.empty()) {
      const std::string title = sel.model.name + ", loop at the " + what;
      report::Chart ny;
      ny.title = "Nyquist: " + title;
      ny.x_label = "Re L";
      ny.y_label = "Im L";
      ny.markers = false;
      ny.x_lo = -3.0, ny.x_hi = 1.0, ny.y_lo = -2.0, ny.y_hi = 2.0;  // near the critical point
      report::ChartSeries pos_w{"omega > 0", {}, {}}, neg_w{"omega < 0 (mirror)", {}, {}};
      for (const auto& v : y) {
        pos_w.x.push_back(v.real());
        pos_w.y.push_back(v.imag());
        neg_w.x.push_back(v.real());
        neg_w.y.push_back(-v.imag());
      }
      ny.series = {pos_w, neg_w};
      ny.points.push_back({-1.0, 0.0, "-1"});
      // the unit circle: a gain crossover is where L meets it
      report::ChartSeries circle{"|L| = 1", {}, {}};
      for (int k = 0; k <= 180; ++k) {
        circle.x.push_back(std::cos(2.0 * M_PI * k / 180.0));
        circle.y.push_back(std::sin(2.0 * M_PI * k / 180.0));
      }
      ny.series.push_back(circle);
      report::Chart ni;
      ni.title = "Nichols: " + title;
      ni.x_label = "phase of L, deg (unwrapped)";
      ni.y_label = "|L|, dB";
      ni.markers = false;
      ni.series = {{"L(j omega)", ph, mag}};
      for (double p0 = -180.0; p0 >= -1800.0; p0 -= 360.0) {
        bool reached = false;
        for (double p : ph) reached = reached || (p <= p0 + 180.0 && p >= p0 - 180.0);
        if (reached) ni.points.push_back({p0, 0.0, "critical " + report::JsonWriter::number(p0) + " deg"});
      }
      ni.marks.push_back({false, 0.0, "0 dB"});
      report::Chart bm;
      bm.title = "|L|: " + title;
      bm.x_label = "omega, rad/s";
      bm.y_label = "|L|, dB";
      bm.x_log = true;
      bm.markers = false;
      bm.series = {{"|L|", w, mag}};
      bm.marks.push_back({false, 0.0, "0 dB"});
      if (m.phase_margin_frequency_rad_s)
        bm.marks.push_back({true, *m.phase_margin_frequency_rad_s,
                            "PM " + fixed1(*m.phase_margin_deg) + " deg"});
      report::Chart bp = bm;
      bp.title = "arg L: " + title;
      bp.y_label = "phase of L, deg (unwrapped)";
      bp.series = {{"arg L", w, ph}};
      bp.marks = {};
      if (m.gain_margin_frequency_rad_s)
        bp.marks.push_back({true, *m.gain_margin_frequency_rad_s,
                            "GM " + fixed1(*m.gain_margin_dB) + " dB"});
      io::OutputFile f(plot);
      f << report::svg_charts({ny, ni, bm, bp}, 2);
      f.close();
      std::fflush(stdout);
      std::fprintf(stderr, "written: %s\n", plot.c_str());
    }
  }
  return kExitOk;
}

}  // namespace antservo::cli

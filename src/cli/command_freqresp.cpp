#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "analysis/frequency_response.hpp"
#include "cli/arguments.hpp"
#include "io/output_file.hpp"
#include "io/text.hpp"
#include "io/workers.hpp"
#include "cli/commands.hpp"
#include "linear/rate_loop_model.hpp"
#include "model/units.hpp"
#include "report/gnuplot.hpp"
#include "report/json_writer.hpp"
#include "report/shortest_double.hpp"

namespace antservo::cli {

namespace {
const char* const kHelp =
    "usage: antservo freqresp MODEL.yaml [--modes N] [--damping Z] [--set KEY=VALUE]...\n"
    "                         --loop open|closed [--output tachometer|encoder|autocollimator]\n"
    "                         [--omega FROM:TO:COUNT] [--format csv|json] [--plot FILE.svg|FILE.png]\n\n"
    "Frequency response y(jw)/u(jw) at COUNT log-spaced frequencies (rad/s), computed by\n"
    "one Hessenberg reduction and an O(n^2) solve per frequency. Open loop: u = Q/V to the\n"
    "output rate; closed rate loop: rate command to the output rate (both motor-shaft\n"
    "rad/s, so dimensionless). The closed loop's input r is the report's, in tachometer\n"
    "units before the forward network: its DC gain is about 1/B(0) = P1/Z1 (+21.1 dB on the\n"
    "70-m axes); a commanded axis rate is r = B(0) times it (0 dB, as antservo linearize and\n"
    "step --input axis-rate use it). CSV columns: omega_rad_s, then for each output\n"
    "<output>_magnitude_dB (20 log10 |y/u|) and <output>_phase_deg (unwrapped).\n"
    "Without --output all three outputs are written and overlaid in the plot.\n\n"
    "options:\n"
    "%s"
    "  --loop L             open or closed (required)\n"
    "  --output Y           one output (default: all three)\n"
    "  --omega F:T:N        from F to T rad/s, N points (default 0.1:1000:2000;\n"
    "                       N from 2 to 1e6)\n"
    "  --format F           csv (default) or json, written to standard output\n"
    "  --plot FILE          also write a Bode plot (gnuplot), .svg or .png\n";

/// Most frequencies of one call: 1e6 points of 3 outputs hold 48 MB of responses.
constexpr long kMaxFrequencies = 1000000;
struct Range {
  double from, to;
  int count;
};

Range parse_range(const std::string& s) {
  io::Range r;
  try {
    r = io::parse_range(s, 2, kMaxFrequencies, "--omega");
  } catch (const io::ParseError& e) {
    throw UsageError(e.what());
  }
  if (!(r.from > 0.0 && r.to > r.from)) throw UsageError("--omega needs 0 < FROM < TO, got '" + s + "'");
  return {r.from, r.to, static_cast<int>(r.count)};
}

/// The CSV of the responses at `omega` to standard output, streamed in blocks so that
/// memory stays bounded (about 0.6 MB however many frequencies) and spread over the
/// cores. Per block: (1) every core computes the responses, 20 log10 |y| and arg y of
/// its slice; (2) the phases are unwrapped here, in order, against the previous point
/// (BodeSeries::append's rule, so the numbers are the JSON's bit for bit); (3) every
/// core formats its slice (shortest round-trip, std::to_chars's bytes:
/// report/shortest_double.hpp); the slices are then written in order. One core writes
/// the same bytes.
void write_csv(const analysis::FrequencyResponse& fr, const std::vector<double>& omega,
               const std::vector<linear::Output>& outputs) {
  const std::size_t m = outputs.size();
  std::string header = "omega_rad_s";
  for (auto o : outputs) header += std::string(",") + linear::to_string(o) + "_magnitude_dB," + linear::to_string(o) + "_phase_deg";
  header += '\n';
  const auto put = [](const char* data, std::size_t size) {
    if (std::fwrite(data, 1, size, stdout) != size) throw io::WriteError("standard output", std::strerror(errno));
  };
  put(header.data(), header.size());
  // 2048 frequencies a block: the fewest page faults (each costs about 20 us on this
  // virtual machine) for few stage switches; 1e5 frequencies take 49 blocks.
  const std::size_t kBlock = std::min<std::size_t>(2048, omega.size());
  io::Workers workers(io::Workers::for_this_machine());
  const std::size_t parts = workers.parts();
  std::vector<analysis::FrequencyResponse> solvers(parts, fr);  // one work buffer per core
  std::vector<double> mag_db(kBlock * m), phase(kBlock * m), last_phase(m, 0.0);
  std::vector<std::complex<double>> response(kBlock * m);
  // each part's text, sized once for its longest slice (no clearing, no growth): each
  // number and its separator take at most 25 characters, and the last number's writer
  // needs its room past it
  const std::size_t longest_slice = (kBlock + parts - 1) / parts;
  std::vector<std::vector<char>> text(parts, std::vector<char>(longest_slice * (2 * m + 1) * (report::kShortestMaxChars + 1) + report::JsonWriter::kMaxNumberChars));
  std::vector<std::size_t> length(parts, 0);
  for (std::size_t i0 = 0; i0 < omega.size(); i0 += kBlock) {
    const std::size_t n = std::min(kBlock, omega.size() - i0), slice = (n + parts - 1) / parts;
    workers.run([&](std::size_t p) {
      const std::size_t a = std::min(n, p * slice), b = std::min(n, a + slice);
      solvers[p].evaluate_many(omega.data() + i0 + a, b - a, response.data() + a * m);
      for (std::size_t j = a * m; j < b * m; ++j) {
        const double mag = std::abs(response[j]);
        mag_db[j] = mag > 0.0 ? 20.0 * std::log10(mag) : -400.0;
        phase[j] = std::arg(response[j]) * (180.0 / M_PI);
      }
    });
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t k = 0; k < m; ++k) {
        double& ph = phase[i * m + k];
        if (i0 + i > 0) ph += 360.0 * std::round((last_phase[k] - ph) / 360.0);  // unwrapped, as BodeSeries does
        last_phase[k] = ph;
      }
    workers.run([&](std::size_t p) {
      const std::size_t a = std::min(n, p * slice), b = std::min(n, a + slice);
      char* const first = text[p].data();
      char* c = first;
      for (std::size_t i = a; i < b; ++i) {
        c = report::JsonWriter::put_number(c, omega[i0 + i]);
        for (std::size_t k = 0; k < m; ++k) {
          *c++ = ',';
          c = report::JsonWriter::put_number(c, mag_db[i * m + k]);
          *c++ = ',';
          c = report::JsonWriter::put_number(c, phase[i * m + k]);
        }
        *c++ = '\n';
      }
      length[p] = static_cast<std::size_t>(c - first);
    });
    for (std::size_t p = 0; p < parts; ++p) put(text[p].data(), length[p]);
  }
  if (std::fflush(stdout) != 0) throw io::WriteError("standard output", std::strerror(errno));
}
}  // namespace

int run_freqresp(int argc, char** argv) {
  const Arguments args =
      parse(argc, argv, 2, {"--modes", "--damping", "--set", "--loop", "--output", "--omega", "--format", "--plot"});
  if (args.help) {
    std::printf(kHelp, kModelOptionsHelp);
    return kExitOk;
  }
  if (!args.has("--loop")) throw UsageError("--loop open|closed is required");
  const std::string loop_s = args.get("--loop", "");
  if (loop_s != "open" && loop_s != "closed") throw UsageError("--loop expects open or closed, got '" + loop_s + "'");
  const linear::Loop loop = loop_s == "open" ? linear::Loop::Open : linear::Loop::Closed;
  std::vector<linear::Output> outputs(linear::kAllOutputs.begin(), linear::kAllOutputs.end());
  if (args.has("--output")) {
    try {
      outputs = {linear::parse_output(args.get("--output", ""))};
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--output: ") + e.what());
    }
  }
  const Range range = parse_range(args.get("--omega", "0.1:1000:2000"));
  const std::string format = args.get("--format", "csv");
  if (format != "csv" && format != "json") throw UsageError("--format expects csv or json, got '" + format + "'");
  const std::string plot = plot_option(args, "--plot");

  const ModelSelection sel = select_model(args);
  const linear::LumpedAxis axis = linear::lump(sel.model, sel.options);
  const linear::StateSpace ss = linear::build(axis, loop);
  Eigen::MatrixXd C(static_cast<Eigen::Index>(outputs.size()), ss.states());
  for (std::size_t k = 0; k < outputs.size(); ++k) C.row(static_cast<Eigen::Index>(k)) = ss.h(outputs[k]);
  const analysis::FrequencyResponse fr(ss.F, ss.G, C);
  const std::vector<double> omega = analysis::log_space(range.from, range.to, range.count);

  // The CSV streams (write_csv); JSON and the plot hold the whole series.
  const std::size_t m = outputs.size();
  std::vector<report::BodeSeries> series(m);
  for (std::size_t k = 0; k < m; ++k) series[k].name = linear::to_string(outputs[k]);
  if (format == "csv") write_csv(fr, omega, outputs);
  if (format == "json" || !plot.empty()) {
    std::vector<std::complex<double>> response(omega.size() * m);
    fr.evaluate_many(omega.data(), omega.size(), response.data());
    for (std::size_t i = 0; i < omega.size(); ++i)
      for (std::size_t k = 0; k < m; ++k) series[k].append(omega[i], response[i * m + k]);
  }

  if (format == "json") {
    report::JsonWriter w(std::cout);
    w.begin_object().field("model", sel.model.name).field("loop", loop_s).field("modes", axis.modes);
    w.field("structural_damping", axis.damping).field("units", "omega rad/s; magnitude dB (20 log10 |y/u|); phase deg, unwrapped");
    // the one input scaling (docs/linear-model.md, "Input scaling")
    w.field("input", ss.input_name);
    w.field("input_scale_B0", axis.rate_loop.input_scale_B0());
    w.key("omega_rad_s").begin_array();
    for (double v : omega) w.value(v);
    w.end_array();
    w.key("outputs").begin_object();
    for (const auto& s : series) {
      w.key(s.name).begin_object();
      w.key("magnitude_dB").begin_array();
      for (double v : s.magnitude_db) w.value(v);
      w.end_array();
      w.key("phase_deg").begin_array();
      for (double v : s.phase_deg) w.value(v);
      w.end_array();
      w.end_object();
    }
    w.end_object().end_object();
  }

  if (!plot.empty()) {
    std::ostringstream title;
    title << sel.model.name << ", " << axis.modes << " modes, " << loop_s << " loop, damping " << axis.damping;
    return write_plot("freqresp", "Bode plot", plot, [&] { report::write_bode_plot(plot, title.str(), series); });
  }
  return kExitOk;
}

}  // namespace antservo::cli

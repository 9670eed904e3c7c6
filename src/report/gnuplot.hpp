#pragma once
// Plots rendered by gnuplot (gnuplot-nox): the data is written into the script as
// a datablock and the script is piped to gnuplot; the terminal follows the file
// extension (.svg or .png).
#include <complex>
#include <stdexcept>
#include <string>
#include <vector>

namespace antservo::report {

struct BodeSeries {
  std::string name;
  std::vector<double> omega;      ///< rad/s
  std::vector<double> magnitude_db;
  std::vector<double> phase_deg;  ///< unwrapped
  bool dashed = false;            ///< drawn dashed (e.g. a reference over a computed curve)
  int color = 0;                  ///< 1-based colour index; 0: the series' own
  /// Adds the response y at omega: 20 log10 |y| (-400 dB for 0) and the phase in
  /// degrees, unwrapped against the previous point.
  void append(double omega, std::complex<double> y);
};

class PlotError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Bode plot (amplitude in dB and phase against log frequency, like the report's
/// Figs. 5 and 6), all series overlaid. Throws PlotError (gnuplot missing, bad
/// extension, gnuplot failure).
void write_bode_plot(const std::string& path, const std::string& title, const std::vector<BodeSeries>& series);

/// A horizontal line across a panel: a limit (supply pressure, absolute zero, the
/// clearance band), drawn dashed in black with its label.
struct LimitLine {
  double value = 0.0;
  std::string label;
};
/// One panel of a time-series plot: CSV columns (1-based) against column 1. Each
/// column gets its own colour and dash type, so identical traces stay apart; the
/// legend sits outside the plot area, right of it.
struct Panel {
  std::string ylabel;
  std::vector<std::pair<int, std::string>> columns;  ///< column, legend
  std::vector<LimitLine> limits;
};
/// The x axis of a column plot: time by default; a swept value for a sweep.
struct ColumnAxis {
  std::string label = "time, s";
  bool log = false;
  bool points = false;  ///< mark each row (few rows, e.g. a sweep)
  double from = 0.0, to = 0.0;  ///< the range of every panel (from < to); autoscaled otherwise
};
/// Stacked panels of CSV columns against column 1, from a CSV file with a header row.
void write_timeseries_plot(const std::string& path, const std::string& title, const std::string& csv,
                           const std::vector<Panel>& panels, const ColumnAxis& x = {});

/// An event on the x axis (a saturation entry, a mesh opening): a dotted vertical
/// line through every panel, coloured by kind, with one legend entry per kind.
struct EventMark {
  double x = 0.0;
  int kind = 0;  ///< index into TimeseriesPlot::event_kinds
};

/// Several such plots of one CSV file, all rendered by one gnuplot process.
struct TimeseriesPlot {
  std::string path, title;
  std::vector<Panel> panels;
  ColumnAxis x;
  std::vector<EventMark> events;          ///< at most 40 are drawn (the first ones)
  std::vector<std::string> event_kinds;   ///< legend text per kind
};
void write_timeseries_plots(const std::string& csv, const std::vector<TimeseriesPlot>& plots);

/// gnuplot's messages from the last successful run (warnings), empty when it printed
/// none; antservo also says them on stderr, prefixed "gnuplot warning".
const std::string& last_gnuplot_messages();

/// One set of roots on a pole-zero map.
struct RootSeries {
  std::string name;
  std::vector<std::complex<double>> roots;  ///< 1/s
  bool zeros = false;                       ///< drawn as circles; poles as crosses
};
/// Pole-zero map in two panels: the s-plane (real against imaginary part, rad/s)
/// and, for every root off the origin, natural frequency |s| (log) against damping
/// ratio -Re(s)/|s|, where the structure's lightly damped modes separate. Roots in
/// the lower half plane are drawn in the s-plane only.
void write_pole_zero_map(const std::string& path, const std::string& title, const std::vector<RootSeries>& series);

/// The gnuplot "set terminal" line for a path ending .svg or .png.
std::string terminal_for(const std::string& path, int width, int height);

}  // namespace antservo::report

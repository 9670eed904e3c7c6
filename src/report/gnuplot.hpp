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

/// One panel of a time-series plot: CSV columns (1-based) against column 1.
struct Panel {
  std::string ylabel;
  std::vector<std::pair<int, std::string>> columns;  ///< column, legend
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

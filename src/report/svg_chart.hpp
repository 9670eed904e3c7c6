#pragma once
// A small self-contained SVG line chart (no gnuplot): the study charts, inlined in
// the HTML report. The legend sits outside the plot area, on the right, so it never
// covers data; each series has its own colour, dash pattern and marker, so that
// identical traces stay distinguishable; marks (a recommended setting, a limit) are
// vertical or horizontal lines with their label.
#include <limits>
#include <string>
#include <vector>

namespace antservo::report {

struct ChartSeries {
  std::string label;
  std::vector<double> x, y;  ///< NaN y: a gap
};

struct ChartMark {
  bool vertical = true;  ///< a vertical line at x = value, else horizontal at y = value
  double value = 0.0;
  std::string label;
};

/// A labelled point drawn as a cross (e.g. the Nyquist plot's critical point -1).
struct ChartPoint {
  double x = 0.0, y = 0.0;
  std::string label;
};

struct Chart {
  std::string title, x_label, y_label;
  bool x_log = false, y_log = false;
  std::vector<ChartSeries> series;
  std::vector<ChartMark> marks;
  std::vector<ChartPoint> points;
  int width = 880, height = 420;
  /// Fixed axis ranges (NaN: from the data); a point outside is a gap in its curve.
  double x_lo = std::numeric_limits<double>::quiet_NaN(), x_hi = std::numeric_limits<double>::quiet_NaN();
  double y_lo = std::numeric_limits<double>::quiet_NaN(), y_hi = std::numeric_limits<double>::quiet_NaN();
  bool markers = true;  ///< a marker at every point (off for dense curves)
};

/// Text escaped for XML and HTML (&, <, >, ").
std::string xml_escape(const std::string& s);

/// The chart as an <svg> element (no XML prolog: it can be inlined in HTML or written
/// as a file). Empty data gives a chart frame with "no data" in it, never an error.
std::string svg_chart(const Chart& c);

/// Several charts side by side in rows of `per_row`, as one <svg>.
std::string svg_charts(const std::vector<Chart>& charts, int per_row);

}  // namespace antservo::report

#include "report/svg_chart.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace antservo::report {

std::string xml_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '&') o += "&amp;";
    else if (c == '"') o += "&quot;";
    else o += c;
  }
  return o;
}

namespace {
/// Series k's marker at (X, Y): circle, square, triangle, diamond by series.
std::string marker(std::size_t k, const char* col, double X, double Y) {
  std::ostringstream m;
  switch (k % 4) {
    case 0: m << "<circle class=\"marker\" cx=\"" << X << "\" cy=\"" << Y << "\" r=\"3.5\" fill=\"" << col << "\"/>"; break;
    case 1: m << "<rect class=\"marker\" x=\"" << X - 3.5 << "\" y=\"" << Y - 3.5 << "\" width=\"7\" height=\"7\" fill=\"none\" stroke=\"" << col << "\"/>"; break;
    case 2: m << "<path class=\"marker\" d=\"M" << X << " " << Y - 4 << " L" << X + 4 << " " << Y + 3 << " L" << X - 4 << " " << Y + 3 << " Z\" fill=\"" << col << "\"/>"; break;
    default: m << "<path class=\"marker\" d=\"M" << X << " " << Y - 4.5 << " L" << X + 4.5 << " " << Y << " L" << X << " " << Y + 4.5 << " L" << X - 4.5 << " " << Y << " Z\" fill=\"none\" stroke=\"" << col << "\"/>"; break;
  }
  return m.str();
}


const char* const kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf", "#8c564b", "#e377c2"};
const char* const kDashes[] = {"", "8,4", "2,3", "10,3,2,3", "5,5", "1,2", "12,4,4,4", "6,2"};

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

struct Axis {
  double lo = 0.0, hi = 1.0;
  bool log = false;
  double map(double v, double a, double b) const {
    const double t = log ? (std::log10(v) - std::log10(lo)) / (std::log10(hi) - std::log10(lo)) : (v - lo) / (hi - lo);
    return a + t * (b - a);
  }
  /// At most about a dozen ticks, by an integer index (never `v += step`, which
  /// cannot advance when the step is below the values' resolution), for any axis.
  std::vector<double> ticks() const {
    std::vector<double> t;
    if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return {lo, hi};
    if (log) {
      if (!(lo > 0.0) || hi / lo > 1e306) return {lo, hi};
      const long e0 = static_cast<long>(std::floor(std::log10(lo))), e1 = static_cast<long>(std::ceil(std::log10(hi)));
      const long every = std::max(1L, (e1 - e0 + 11) / 12);  // a label every `every` decades
      for (long e = e0; e <= e1; ++e) {
        if ((e - e0) % every != 0) continue;
        const double d = std::pow(10.0, static_cast<double>(e));
        if (d > 0.0 && std::isfinite(d) && d >= lo * 0.9999999 && d <= hi * 1.0000001) t.push_back(d);
      }
      if (t.size() < 2) t = {lo, hi};
      return t;
    }
    const double span = hi - lo, raw = span / 5.0, mag = std::pow(10.0, std::floor(std::log10(raw)));
    const double step = raw / mag < 1.5 ? mag : raw / mag < 3.5 ? 2 * mag : raw / mag < 7.5 ? 5 * mag : 10 * mag;
    if (!std::isfinite(step) || !(step > 0.0)) return {lo, hi};
    const double n0 = std::ceil(lo / step);
    for (int i = 0; i < 50; ++i) {
      const double v = (n0 + i) * step;
      if (v > hi + 1e-9 * span) break;
      if (!t.empty() && !(v > t.back())) return {lo, hi};  // below the values' resolution
      t.push_back(std::abs(v) < 1e-12 * span ? 0.0 : v);
    }
    if (t.size() < 2) t = {lo, hi};
    return t;
  }
};

Axis axis_of(const std::vector<double>& vals, bool log, const std::vector<double>& extra) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  auto take = [&](double v) {
    if (!std::isfinite(v) || (log && v <= 0.0)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  };
  for (double v : vals) take(v);
  for (double v : extra) take(v);
  Axis a;
  a.log = log;
  if (!std::isfinite(lo)) {
    a.lo = log ? 1.0 : 0.0;
    a.hi = log ? 10.0 : 1.0;
    return a;
  }
  // values too close to tell apart on a chart (adjacent doubles, 1e16 and 1e16 + 2)
  // are drawn as one value; values near the limits of double stay finite on the axis
  lo = std::max(lo, -1e306);
  hi = std::min(hi, 1e306);
  if (hi - lo <= 1e-9 * std::max(std::abs(lo), std::abs(hi))) hi = lo;
  if (log) {  // a log axis from 1e-300: below it (subnormals) halving reaches 0
    lo = std::max(lo, 1e-300);
    hi = std::max(hi, 1e-300);
  }
  if (hi == lo) {
    const double d = lo == 0.0 ? 1.0 : std::abs(lo) * 0.1;
    lo = log ? lo / 2.0 : lo - d;
    hi = log ? hi * 2.0 : hi + d;
  } else if (!log) {
    const double pad = 0.05 * (hi - lo);
    lo -= pad;
    hi += pad;
  } else {
    lo /= 1.2;
    hi *= 1.2;
  }
  a.lo = lo;
  a.hi = hi;
  return a;
}

void chart_body(std::ostringstream& o, const Chart& c, double ox, double oy) {
  const double W = c.width, H = c.height;
  const double left = 70, right = 310, top = 34, bottom = 52;  // the legend lives in the right margin
  const double x0 = ox + left, x1 = ox + W - right, y0 = oy + H - bottom, y1 = oy + top;
  std::vector<double> xs, ys, xm, ym;
  for (const auto& s : c.series) {
    xs.insert(xs.end(), s.x.begin(), s.x.end());
    ys.insert(ys.end(), s.y.begin(), s.y.end());
  }
  for (const auto& m : c.marks) (m.vertical ? xm : ym).push_back(m.value);
  for (const auto& p : c.points) {
    xm.push_back(p.x);
    ym.push_back(p.y);
  }
  Axis ax = axis_of(xs, c.x_log, xm), ay = axis_of(ys, c.y_log, ym);
  if (std::isfinite(c.x_lo) && std::isfinite(c.x_hi) && c.x_hi > c.x_lo) ax.lo = c.x_lo, ax.hi = c.x_hi;
  if (std::isfinite(c.y_lo) && std::isfinite(c.y_hi) && c.y_hi > c.y_lo) ay.lo = c.y_lo, ay.hi = c.y_hi;
  auto inside = [&](double x, double y) {
    const double ex = 1e-9 * (ax.hi - ax.lo), ey = 1e-9 * (ay.hi - ay.lo);
    return x >= ax.lo - ex && x <= ax.hi + ex && y >= ay.lo - ey && y <= ay.hi + ey;
  };
  o << "<g font-family=\"sans-serif\" font-size=\"12\">\n";
  o << "<rect x=\"" << ox << "\" y=\"" << oy << "\" width=\"" << W << "\" height=\"" << H << "\" fill=\"white\"/>\n";
  o << "<text x=\"" << ox + W / 2 << "\" y=\"" << oy + 20 << "\" text-anchor=\"middle\" font-size=\"14\">" << xml_escape(c.title) << "</text>\n";
  o << "<rect x=\"" << x0 << "\" y=\"" << y1 << "\" width=\"" << x1 - x0 << "\" height=\"" << y0 - y1
    << "\" fill=\"none\" stroke=\"#444\"/>\n";
  for (double t : ax.ticks()) {
    const double X = ax.map(t, x0, x1);
    o << "<line x1=\"" << X << "\" y1=\"" << y0 << "\" x2=\"" << X << "\" y2=\"" << y1 << "\" stroke=\"#e4e4e4\"/>";
    o << "<text x=\"" << X << "\" y=\"" << y0 + 16 << "\" text-anchor=\"middle\">" << num(t) << "</text>\n";
  }
  for (double t : ay.ticks()) {
    const double Y = ay.map(t, y0, y1);
    o << "<line x1=\"" << x0 << "\" y1=\"" << Y << "\" x2=\"" << x1 << "\" y2=\"" << Y << "\" stroke=\"#e4e4e4\"/>";
    o << "<text x=\"" << x0 - 6 << "\" y=\"" << Y + 4 << "\" text-anchor=\"end\">" << num(t) << "</text>\n";
  }
  o << "<text x=\"" << (x0 + x1) / 2 << "\" y=\"" << y0 + 38 << "\" text-anchor=\"middle\">" << xml_escape(c.x_label) << "</text>\n";
  o << "<text transform=\"translate(" << ox + 16 << "," << (y0 + y1) / 2 << ") rotate(-90)\" text-anchor=\"middle\">"
    << xml_escape(c.y_label) << "</text>\n";
  bool any = false;
  for (std::size_t k = 0; k < c.series.size(); ++k) {
    const auto& s = c.series[k];
    const char* col = kColours[k % 8];
    const char* dash = kDashes[k % 8];
    std::string path;
    bool pen = false;
    std::ostringstream marks;
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      const bool ok = std::isfinite(s.x[i]) && std::isfinite(s.y[i]) && (!c.x_log || s.x[i] > 0) && (!c.y_log || s.y[i] > 0) &&
                      inside(s.x[i], s.y[i]);
      if (!ok) {
        pen = false;
        continue;
      }
      any = true;
      const double X = ax.map(s.x[i], x0, x1), Y = ay.map(s.y[i], y0, y1);
      path += (pen ? " L" : " M") + num(X) + " " + num(Y);
      pen = true;
      if (c.markers) marks << marker(k, col, X, Y);
    }
    if (!path.empty())
      o << "<path class=\"series\" d=\"" << path << "\" fill=\"none\" stroke=\"" << col << "\" stroke-width=\"1.8\""
        << (dash[0] ? std::string(" stroke-dasharray=\"") + dash + "\"" : std::string()) << "/>\n";
    o << marks.str() << "\n";
    // legend entry, outside the plot area
    const double ly = y1 + 8 + 20.0 * static_cast<double>(k);
    o << "<line x1=\"" << x1 + 14 << "\" y1=\"" << ly << "\" x2=\"" << x1 + 44 << "\" y2=\"" << ly << "\" stroke=\"" << col
      << "\" stroke-width=\"1.8\"" << (dash[0] ? std::string(" stroke-dasharray=\"") + dash + "\"" : std::string()) << "/>";
    if (c.markers) o << marker(k, col, x1 + 29, ly);  // the series' marker on its legend line
    o << "<text x=\"" << x1 + 50 << "\" y=\"" << ly + 4 << "\">" << xml_escape(s.label) << "</text>\n";
  }
  for (const auto& m : c.marks) {
    if (m.vertical) {
      const double X = ax.map(m.value, x0, x1);
      o << "<line class=\"mark\" x1=\"" << X << "\" y1=\"" << y0 << "\" x2=\"" << X << "\" y2=\"" << y1
        << "\" stroke=\"#000\" stroke-dasharray=\"3,3\"/><text x=\"" << (X > x1 - 160 ? X - 4 : X + 4) << "\" y=\"" << y1 + 14
        << "\" font-size=\"11\"" << (X > x1 - 160 ? " text-anchor=\"end\"" : "") << ">" << xml_escape(m.label) << "</text>\n";
    } else {
      const double Y = ay.map(m.value, y0, y1);
      o << "<line class=\"mark\" x1=\"" << x0 << "\" y1=\"" << Y << "\" x2=\"" << x1 << "\" y2=\"" << Y
        << "\" stroke=\"#000\" stroke-dasharray=\"3,3\"/><text x=\"" << x0 + 4 << "\" y=\"" << Y - 4 << "\" font-size=\"11\">" << xml_escape(m.label)
        << "</text>\n";
    }
  }
  for (const auto& p : c.points) {
    if (!inside(p.x, p.y)) continue;
    const double X = ax.map(p.x, x0, x1), Y = ay.map(p.y, y0, y1);
    o << "<path class=\"point\" d=\"M" << X - 6 << " " << Y - 6 << " L" << X + 6 << " " << Y + 6 << " M" << X - 6 << " " << Y + 6 << " L"
      << X + 6 << " " << Y - 6 << "\" stroke=\"#000\" stroke-width=\"2\"/><text x=\"" << X + 8 << "\" y=\"" << Y - 8
      << "\" font-size=\"11\">" << xml_escape(p.label) << "</text>\n";
  }
  if (!any)
    o << "<text x=\"" << (x0 + x1) / 2 << "\" y=\"" << (y0 + y1) / 2 << "\" text-anchor=\"middle\" fill=\"#888\">no data</text>\n";
  o << "</g>\n";
}

}  // namespace

std::string svg_chart(const Chart& c) { return svg_charts({c}, 1); }

std::string svg_charts(const std::vector<Chart>& charts, int per_row) {
  per_row = std::max(1, per_row);
  const int n = static_cast<int>(charts.size());
  const int rows = (n + per_row - 1) / per_row;
  int W = 0, H = 0;
  for (const auto& c : charts) {
    W = std::max(W, c.width);
    H = std::max(H, c.height);
  }
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W * std::min(n, per_row) << "\" height=\"" << H * std::max(rows, 1)
    << "\" viewBox=\"0 0 " << W * std::min(n, per_row) << " " << H * std::max(rows, 1) << "\">\n";
  for (int i = 0; i < n; ++i) chart_body(o, charts[static_cast<std::size_t>(i)], (i % per_row) * W, (i / per_row) * H);
  o << "</svg>\n";
  return o.str();
}

}  // namespace antservo::report

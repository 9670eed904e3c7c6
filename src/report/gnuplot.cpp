#include "report/gnuplot.hpp"

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/output_file.hpp"

namespace antservo::report {

namespace {
bool ends_with(const std::string& s, const std::string& e) {
  return s.size() >= e.size() && s.compare(s.size() - e.size(), e.size(), e) == 0;
}
// A gnuplot single-quoted string: '' stands for ', and no substitution (backquotes,
// macros, escapes) happens inside single quotes; a newline or other control
// character would end the command and start another (a line starting with '!' is
// a shell command), so every one becomes a space. File names with control
// characters are refused before they get here (plot_option, the loaders).
std::string quote(const std::string& s) {
  std::string o = "'";
  for (char c : s) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7F) o += ' ';
    else if (c == '\'') o += "''";
    else o += c;
  }
  return o + "'";
}
// A file name for gnuplot: a name whose first character is '|' (set output) or '<'
// (a data file) is a command to gnuplot, whatever the quoting. An absolute path
// starts with '/', so gnuplot only ever sees a path, never a pipe.
std::string quote_path(const std::string& path) {
  std::error_code ec;
  const std::filesystem::path a = std::filesystem::absolute(path, ec);
  std::string s = ec ? std::string() : a.lexically_normal().string();
  if (s.empty() || s[0] != '/') s = "./" + path;  // never reached on POSIX: absolute() starts with '/'
  return quote(s);
}
}  // namespace

namespace {
const std::vector<std::string> kColors = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf"};
}  // namespace

void BodeSeries::append(double w, std::complex<double> y) {
  omega.push_back(w);
  const double mag = std::abs(y);
  magnitude_db.push_back(mag > 0.0 ? 20.0 * std::log10(mag) : -400.0);
  double ph = std::arg(y) * (180.0 / M_PI);
  if (!phase_deg.empty()) ph += 360.0 * std::round((phase_deg.back() - ph) / 360.0);
  phase_deg.push_back(ph);
}

std::string terminal_for(const std::string& path, int width, int height) {
  std::ostringstream os;
  if (ends_with(path, ".svg")) os << "set terminal svg size " << width << "," << height << " dynamic background rgb 'white'";
  else if (ends_with(path, ".png")) os << "set terminal pngcairo size " << width << "," << height;
  else throw PlotError("plot file '" + path + "': expected a name ending in .svg or .png");
  return os.str();
}

namespace {
std::string g_last_messages;

void run_gnuplot(const std::string& script, const std::vector<std::string>& paths) {
  const std::string path = paths.empty() ? std::string() : paths.front();
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0)
    throw PlotError("gnuplot is not installed (scripts/install-deps.sh installs gnuplot-nox); no plot written to " + path);
  // The output files must be writable before gnuplot runs (gnuplot would otherwise
  // write the plot to its standard output); creating them here also says why not.
  for (const auto& p : paths) {
    try {
      io::OutputFile probe(p);
      probe.close();
    } catch (const io::WriteError& e) {
      throw PlotError(e.what());
    }
  }
  // gnuplot's messages go to a private temporary file: shown with the error when it
  // fails, and said as a warning (never raw) when it succeeds with messages.
  char log_name[] = "/tmp/antservo-gnuplot-XXXXXX";
  const int log_fd = mkstemp(log_name);
  if (log_fd < 0) throw PlotError("cannot create a temporary file for gnuplot's messages");
  ::close(log_fd);
  const std::string command = std::string("gnuplot >") + log_name + " 2>&1";
  FILE* p = popen(command.c_str(), "w");
  if (!p) {
    std::remove(log_name);
    throw PlotError("cannot start gnuplot");
  }
  std::fwrite(script.data(), 1, script.size(), p);
  const int status = pclose(p);
  std::string messages;
  {
    std::ifstream in(log_name);
    std::string line;
    while (std::getline(in, line) && messages.size() < 600) {
      if (line.find_first_not_of(" ^") == std::string::npos) continue;
      messages += (messages.empty() ? "" : " | ") + line;
    }
  }
  std::remove(log_name);
  const int rc = status == -1 ? -1 : (WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status));
  if (rc != 0) throw PlotError("gnuplot failed writing " + path + " (exit " + std::to_string(rc) + ")" + (messages.empty() ? "" : ": " + messages));
  for (const auto& q : paths) {
    struct stat st {};
    if (::stat(q.c_str(), &st) != 0 || st.st_size == 0)
      throw PlotError("gnuplot wrote nothing to " + q + (messages.empty() ? "" : ": " + messages));
  }
  g_last_messages = messages;
  if (!messages.empty()) std::fprintf(stderr, "antservo: gnuplot warning writing %s: %s\n", path.c_str(), messages.c_str());
}

void run_gnuplot(const std::string& script, const std::string& path) { run_gnuplot(script, std::vector<std::string>{path}); }

/// For each 1-based column of `csv` asked for, whether any data row has a finite value there.
std::vector<bool> columns_with_data(const std::string& csv, const std::vector<int>& columns) {
  std::vector<bool> found(columns.size(), false);
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);  // header
  std::size_t left = columns.size();
  while (left > 0 && std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
    for (std::size_t k = 0; k < columns.size(); ++k) {
      if (found[k] || columns[k] < 1 || static_cast<std::size_t>(columns[k]) > cells.size()) continue;
      const std::string& c = cells[static_cast<std::size_t>(columns[k] - 1)];
      char* end = nullptr;
      const double v = std::strtod(c.c_str(), &end);
      if (end != c.c_str() && std::isfinite(v)) {
        found[k] = true;
        --left;
      }
    }
  }
  return found;
}
}  // namespace

const std::string& last_gnuplot_messages() { return g_last_messages; }

namespace {
std::string timeseries_script(const TimeseriesPlot& p, const std::string& csv) {
  const auto& panels = p.panels;
  const auto& x = p.x;
  std::ostringstream s;
  s << terminal_for(p.path, 1000, 260 * static_cast<int>(panels.size()) + 60) << "\nset output " << quote_path(p.path) << "\n"
    << "reset\nset termoption noenhanced\nset datafile separator ','\nset datafile missing 'NaN'\nset grid\n"
    << "set key outside right top vertical Left reverse\nset lmargin 12\nset rmargin 30\n"
    << (x.log ? "set logscale x\n" : "unset logscale x\n");
  if (x.from < x.to) s << "set xrange [" << x.from << ":" << x.to << "]\n";
  static const char* const kEventColours[] = {"#e08000", "#707070", "#1060c0", "#a00060"};
  for (std::size_t e = 0; e < p.events.size() && e < 40; ++e)
    s << "set arrow from " << p.events[e].x << ", graph 0 to " << p.events[e].x << ", graph 1 nohead lw 1 dt 3 lc rgb '"
      << kEventColours[static_cast<std::size_t>(p.events[e].kind) % 4] << "'\n";
  s << "set multiplot layout " << panels.size() << ",1 title " << quote(p.title) << "\n";
  for (std::size_t i = 0; i < panels.size(); ++i) {
    // A column with no finite value (e.g. no backlash opening in any run) is drawn
    // as an empty legend entry: gnuplot refuses a plot whose points are all undefined.
    std::vector<int> cols;
    for (const auto& c : panels[i].columns) cols.push_back(c.first);
    const std::vector<bool> has = columns_with_data(csv, cols);
    bool any = false;
    for (bool h : has) any = any || h;
    s << "set ylabel " << quote(panels[i].ylabel) << "\n" << (any ? "set autoscale y\n" : "set yrange [0:1]\n");
    s << (i + 1 == panels.size() ? "set xlabel " + quote(x.label) + "\n" : std::string("unset xlabel\n"));
    s << "plot ";
    for (std::size_t k = 0; k < panels[i].columns.size(); ++k) {
      s << (k ? ", " : "");
      // colour and dash type by series: identical traces (encoder under
      // autocollimator, mesh 1 under mesh 2) stay distinguishable
      const std::string style = " lw 1.5 lc " + std::to_string(k + 1) + " dt " + std::to_string(k + 1);
      if (has[k])
        s << quote_path(csv) << " using 1:" << panels[i].columns[k].first << " with " << (x.points ? "linespoints pt 7 ps 0.8" : "lines")
          << style << " title " << quote(panels[i].columns[k].second);
      else
        s << "NaN with lines" << style << " title " << quote(panels[i].columns[k].second + " (no data)");
    }
    for (const auto& l : panels[i].limits)
      s << ", " << l.value << " with lines lw 1 lc rgb 'black' dt 3 title " << quote(l.label);
    if (i == 0)  // the event kinds' legend entries, once
      for (std::size_t k = 0; k < p.event_kinds.size(); ++k) {
        bool used = false;
        for (const auto& e : p.events) used = used || e.kind == static_cast<int>(k);
        if (used) s << ", NaN with lines lw 1 dt 3 lc rgb '" << kEventColours[k % 4] << "' title " << quote(p.event_kinds[k]);
      }
    s << "\n";
  }
  s << "unset multiplot\nset output\n";
  return s.str();
}
}  // namespace

void write_timeseries_plots(const std::string& csv, const std::vector<TimeseriesPlot>& plots) {
  std::string script;
  std::vector<std::string> paths;
  for (const auto& p : plots) {
    script += timeseries_script(p, csv);
    paths.push_back(p.path);
  }
  run_gnuplot(script, paths);
}

void write_timeseries_plot(const std::string& path, const std::string& title, const std::string& csv,
                           const std::vector<Panel>& panels, const ColumnAxis& x) {
  write_timeseries_plots(csv, {TimeseriesPlot{path, title, panels, x, {}, {}}});
}

void write_bode_plot(const std::string& path, const std::string& title, const std::vector<BodeSeries>& series) {
  std::ostringstream s;
  s << terminal_for(path, 1150, 700) << "\nset output " << quote_path(path) << "\n";
  for (std::size_t k = 0; k < series.size(); ++k) {
    s << "$d" << k << " << EOD\n";
    const auto& b = series[k];
    for (std::size_t i = 0; i < b.omega.size(); ++i) s << b.omega[i] << ' ' << b.magnitude_db[i] << ' ' << b.phase_deg[i] << '\n';
    s << "EOD\n";
  }
  s << "set multiplot layout 2,1 title " << quote(title) << "\n"
    << "set logscale x\nset grid xtics mxtics ytics\nset format x '10^{%T}'\n"
    // the legend right of the plot area, never over the resonances
    << "set key outside right top vertical Left reverse box\nset rmargin 34\n"
    << "set ylabel 'amplitude, dB'\nset lmargin 12\nunset xlabel\n";
  if (!series.empty() && series.front().omega.size() >= 2)
    s << "set xrange [" << series.front().omega.front() << ":" << series.front().omega.back() << "]\n";
  auto plot = [&](int column) {
    s << "plot ";
    for (std::size_t k = 0; k < series.size(); ++k)
      // a reference dashed; otherwise a dash type per series, so that identical traces
      // (encoder under autocollimator) stay apart
      s << (k ? ", " : "") << "$d" << k << " using 1:" << column << " with lines lw "
        << (series[k].dashed ? std::string("2.5 dt 2") : "1.5 dt " + std::to_string(k % 5 == 1 ? 4 : k % 5 + 1))
        << " lc rgb '" << kColors[static_cast<std::size_t>(series[k].color > 0 ? series[k].color - 1 : static_cast<int>(k)) % kColors.size()]
        << "' title " << quote(series[k].name);
    s << "\n";
  };
  plot(2);
  s << "set ylabel 'phase, deg'\nset xlabel 'frequency, rad/s'\nset key off\nset rmargin 34\n";
  plot(3);
  s << "unset multiplot\nset output\n";

  run_gnuplot(s.str(), path);
}

void write_pole_zero_map(const std::string& path, const std::string& title, const std::vector<RootSeries>& series) {
  std::ostringstream s;
  s.precision(12);
  s << terminal_for(path, 1200, 700) << "\nset output " << quote_path(path) << "\nset termoption noenhanced\n";
  bool any_polar = false;
  for (std::size_t k = 0; k < series.size(); ++k) {
    s << "$s" << k << " << EOD\n";
    for (const auto& r : series[k].roots) s << r.real() << ' ' << r.imag() << '\n';
    if (series[k].roots.empty()) s << "NaN NaN\n";
    s << "EOD\n$w" << k << " << EOD\n";
    bool any = false;
    for (const auto& r : series[k].roots) {
      const double w = std::abs(r);
      if (w > 1e-9 && r.imag() >= 0.0) {
        // damping ratio on a log axis (the structure's modes sit at 1e-3 to 1e-2); an
        // undamped or unstable root is drawn at the axis' floor, 1e-5
        s << std::max(-r.real() / w, 1e-5) << ' ' << w << '\n';
        any = any_polar = true;
      }
    }
    if (!any) s << "NaN NaN\n";
    s << "EOD\n";
  }
  auto plot = [&](const char* block) {
    s << "plot ";
    for (std::size_t k = 0; k < series.size(); ++k)
      s << (k ? ", " : "") << block << k << " using 1:2 with points pt " << (series[k].zeros ? 6 : 2) << " ps 1.3 lw 1.5 lc rgb '"
        << kColors[k % kColors.size()] << "' title " << quote(series[k].name);
    s << "\n";
  };
  s << "set multiplot title " << quote(title) << "\n"
    << "set grid\nunset key\nset xlabel 'real part, 1/s'\nset ylabel 'imaginary part, rad/s'\n"
    << "set xzeroaxis lt -1\nset yzeroaxis lt -1\nset size 0.5,0.74\nset origin 0,0.2\n";
  plot("$s");
  s << "set xlabel 'damping ratio -Re(s)/|s| (log; 1e-5: undamped or unstable)'\nset ylabel 'natural frequency |s|, rad/s'\nset logscale y\n"
    << "set logscale x\nset xrange [5e-6:1.5]\nunset xzeroaxis\nunset yzeroaxis\n"
    << "set key at screen 0.5,0.02 center bottom box\nset size 0.5,0.74\nset origin 0.5,0.2\n";
  if (any_polar) plot("$w");
  else s << "plot NaN notitle\n";
  s << "unset multiplot\nset output\n";
  run_gnuplot(s.str(), path);
}

}  // namespace antservo::report

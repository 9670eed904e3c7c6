#include "report/gnuplot.hpp"

#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace antservo::report {

namespace {
bool ends_with(const std::string& s, const std::string& e) {
  return s.size() >= e.size() && s.compare(s.size() - e.size(), e.size(), e) == 0;
}
std::string quote(const std::string& s) {
  std::string o = "'";
  for (char c : s) o += (c == '\'') ? std::string("''") : std::string(1, c);
  return o + "'";
}
}  // namespace

std::string terminal_for(const std::string& path, int width, int height) {
  std::ostringstream os;
  if (ends_with(path, ".svg")) os << "set terminal svg size " << width << "," << height << " dynamic background rgb 'white'";
  else if (ends_with(path, ".png")) os << "set terminal pngcairo size " << width << "," << height;
  else throw PlotError("plot file '" + path + "': expected a name ending in .svg or .png");
  return os.str();
}

namespace {
void run_gnuplot(const std::string& script, const std::string& path) {
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0)
    throw PlotError("gnuplot is not installed (scripts/install-deps.sh installs gnuplot-nox); no plot written to " + path);
  FILE* p = popen("gnuplot 1>&2", "w");
  if (!p) throw PlotError("cannot start gnuplot");
  std::fwrite(script.data(), 1, script.size(), p);
  const int rc = pclose(p);
  if (rc != 0) throw PlotError("gnuplot failed writing " + path + " (exit " + std::to_string(rc) + ")");
}
}  // namespace

void write_timeseries_plot(const std::string& path, const std::string& title, const std::string& csv,
                           const std::vector<Panel>& panels) {
  std::ostringstream s;
  s << terminal_for(path, 900, 260 * static_cast<int>(panels.size()) + 60) << "\nset output " << quote(path) << "\n"
    << "set datafile separator ','\nset grid\nset key top right\nset lmargin 12\n"
    << "set multiplot layout " << panels.size() << ",1 title " << quote(title) << "\n";
  for (std::size_t i = 0; i < panels.size(); ++i) {
    s << "set ylabel " << quote(panels[i].ylabel) << "\n";
    s << (i + 1 == panels.size() ? "set xlabel 'time, s'\n" : "unset xlabel\n");
    s << "plot ";
    for (std::size_t k = 0; k < panels[i].columns.size(); ++k)
      s << (k ? ", " : "") << quote(csv) << " using 1:" << panels[i].columns[k].first << " with lines lw 1.5 title "
        << quote(panels[i].columns[k].second);
    s << "\n";
  }
  s << "unset multiplot\nset output\n";
  run_gnuplot(s.str(), path);
}

void write_bode_plot(const std::string& path, const std::string& title, const std::vector<BodeSeries>& series) {
  std::ostringstream s;
  s << terminal_for(path, 900, 700) << "\nset output " << quote(path) << "\n";
  for (std::size_t k = 0; k < series.size(); ++k) {
    s << "$d" << k << " << EOD\n";
    const auto& b = series[k];
    for (std::size_t i = 0; i < b.omega.size(); ++i) s << b.omega[i] << ' ' << b.magnitude_db[i] << ' ' << b.phase_deg[i] << '\n';
    s << "EOD\n";
  }
  s << "set multiplot layout 2,1 title " << quote(title) << "\n"
    << "set logscale x\nset grid xtics mxtics ytics\nset key top right\nset format x '10^{%T}'\n"
    << "set ylabel 'amplitude, dB'\nset lmargin 12\nunset xlabel\n";
  if (!series.empty() && series.front().omega.size() >= 2)
    s << "set xrange [" << series.front().omega.front() << ":" << series.front().omega.back() << "]\n";
  auto plot = [&](int column) {
    s << "plot ";
    for (std::size_t k = 0; k < series.size(); ++k)
      s << (k ? ", " : "") << "$d" << k << " using 1:" << column << " with lines lw 1.5 title " << quote(series[k].name);
    s << "\n";
  };
  plot(2);
  s << "set ylabel 'phase, deg'\nset xlabel 'frequency, rad/s'\nset key off\n";
  plot(3);
  s << "unset multiplot\nset output\n";

  run_gnuplot(s.str(), path);
}

}  // namespace antservo::report

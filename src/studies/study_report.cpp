#include "studies/study_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include "io/input_file.hpp"
#include "io/output_file.hpp"
#include "io/text.hpp"
#include "report/json_writer.hpp"
#include "simulation/scenario.hpp"

namespace antservo::studies {

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const char* const kCtKey = "machine.countertorque_pressure";

/// A file of a study's folder: regular, bounded (io::read_input_file), an
/// InputError (exit 3) naming it when it cannot be used.
std::string read_text(const std::string& path) {
  return io::read_input_file(path, "study folder's file (not a study's folder?)", io::kMaxResultsFileBytes);
}

std::vector<std::string> split_csv(const std::string& line) { return io::split_csv_line(line); }

/// A string field of study.json ("kind": "grid").
std::string json_string(const std::string& js, const std::string& key) {
  const std::string k = "\"" + key + "\": \"";
  const std::size_t a = js.find(k);
  if (a == std::string::npos) return "";
  const std::size_t b = js.find('"', a + k.size());
  return js.substr(a + k.size(), b - a - k.size());
}

/// A legend's short name for a key (the last component, shortened for the usual ones).
std::string short_key(const std::string& k) {
  const std::string last = k.substr(k.rfind('.') + 1);
  static const std::map<std::string, std::string> names = {
      {"turbulence_intensity", "I"},        {"clearance_motor_rad", "clearance"}, {"countertorque_pressure", "P_ct"},
      {"anti_windup", "aw"},                {"rate_limit", "rate lim"},           {"accel_limit", "accel lim"},
      {"distance", "size"},                 {"mean", "mean"},                     {"damping", "zeta"}};
  const auto it = names.find(last);
  return it != names.end() ? it->second : last;
}

/// Groups of rows by the keys other than `x_key`, each sorted by x.
struct Group {
  std::string label;
  std::vector<std::size_t> rows;
};
std::vector<Group> groups_by(const StudyTable& t, const std::string& x_key) {
  std::map<std::string, Group> g;
  std::vector<std::string> order;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    std::string label;
    for (const auto& k : t.keys)
      if (k != x_key) {
        const int c = t.column(k);
        label += (label.empty() ? "" : ", ") + short_key(k) + " " + (c >= 0 ? t.rows[r][static_cast<std::size_t>(c)] : "");
      }
    if (!g.count(label)) order.push_back(label);
    g[label].label = label.empty() ? "all cases" : label;
    g[label].rows.push_back(r);
  }
  std::vector<Group> out;
  for (const auto& l : order) {
    Group gr = g[l];
    std::stable_sort(gr.rows.begin(), gr.rows.end(), [&](std::size_t a, std::size_t b) { return t.number(a, x_key) < t.number(b, x_key); });
    out.push_back(gr);
  }
  return out;
}

/// A varied key with its unit (the scenario files' units), for an axis label.
std::string key_label(const std::string& key) {
  const std::string u = simulation::scenario_key_unit(key);
  return u.empty() || u == "1" ? key : key + ", " + u;
}

report::Chart metric_chart(const StudyTable& t, const std::string& x_key, const std::string& metric, const std::string& title,
                           bool x_log = false) {
  report::Chart c;
  c.title = title;
  c.x_label = key_label(x_key);
  c.y_label = metric;
  c.x_log = x_log;
  int n = 0;
  for (const Group& g : groups_by(t, x_key)) {
    if (++n > 8) break;  // eight curves at most: the rest is in the table
    report::ChartSeries s;
    s.label = g.label;
    for (std::size_t r : g.rows) {
      s.x.push_back(t.number(r, x_key));
      s.y.push_back(t.number(r, metric));
    }
    c.series.push_back(s);
  }
  return c;
}

}  // namespace

int StudyTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return static_cast<int>(i);
  return -1;
}

double StudyTable::number(std::size_t row, const std::string& name) const {
  const int c = column(name);
  if (c < 0 || row >= rows.size() || static_cast<std::size_t>(c) >= rows[row].size()) return kNaN;
  const std::string& s = rows[row][static_cast<std::size_t>(c)];
  if (s.empty()) return kNaN;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  return end && *end == '\0' ? v : kNaN;
}

StudyTable read_study_table(const std::string& dir) {
  StudyTable t;
  t.dir = dir;
  t.study_json = read_text(dir + "/study.json");
  t.kind = json_string(t.study_json, "kind");
  const std::string csv = read_text(dir + "/results.csv");
  std::istringstream in(csv);
  std::string line;
  bool first = true;
  while (std::getline(in, line)) {
    if (first) {
      t.header = split_csv(line);
      first = false;
    } else if (!line.empty()) {
      t.rows.push_back(split_csv(line));
    }
  }
  if (t.header.empty() || t.header[0] != "case") throw std::runtime_error(dir + "/results.csv: not a study's results table");
  t.grid_rows = t.rows.size();
  // a countertorque study's bisection between the grid's points (its rows have the
  // table's columns; a search.csv of another header is refused)
  if (io::path_exists(dir + "/search.csv")) {
    std::istringstream sin(read_text(dir + "/search.csv"));
    std::string sline;
    bool head = true;
    while (std::getline(sin, sline)) {
      if (head) {
        if (split_csv(sline) != t.header) throw input::InputError(dir + "/search.csv", 1, "", "its header differs from results.csv's");
        head = false;
      } else if (!sline.empty()) {
        t.rows.push_back(split_csv(sline));
        if (t.rows.back().size() != t.header.size())
          throw input::InputError(dir + "/search.csv", static_cast<int>(t.rows.size() - t.grid_rows) + 1, "",
                                  "expected " + std::to_string(t.header.size()) + " fields as in the header");
      }
    }
  }
  for (std::size_t i = 1; i < t.header.size() && t.header[i] != "completed"; ++i) t.keys.push_back(t.header[i]);
  return t;
}

CountertorqueAnswer countertorque_answer(const StudyTable& t) {
  CountertorqueAnswer a;
  a.rule = "the smallest countertorque pressure from which no mesh opens (there and at every higher pressure run), bisected "
           "between the grid's points to max(5 psi, 1 % of P_ct) (search.csv), at every gust level and clearance studied";
  bool all = true;
  double worst = -1.0;
  for (const Group& g : groups_by(t, kCtKey)) {
    CountertorqueGroup cg;
    cg.label = g.label;
    // from the top down: the last pressure with every row above it closed
    std::optional<std::size_t> smallest;
    for (std::size_t i = g.rows.size(); i-- > 0;) {
      const double open = t.number(g.rows[i], "backlash_openings"), done = t.number(g.rows[i], "completed");
      if (!(open == 0.0 && done == 1.0)) break;
      smallest = g.rows[i];
    }
    double hand = kNaN;
    for (std::size_t r : g.rows) hand = std::isnan(hand) ? t.number(r, "countertorque.hand_pressure_psi") : std::max(hand, t.number(r, "countertorque.hand_pressure_psi"));
    if (!std::isnan(hand)) cg.hand_psi = hand;
    if (smallest) {
      cg.smallest_closed_psi = t.number(*smallest, kCtKey);
      for (std::size_t i = 0; i < g.rows.size(); ++i)
        if (g.rows[i] == *smallest && i > 0) cg.bracket_lo_psi = t.number(g.rows[i - 1], kCtKey);
      if (cg.hand_psi && *cg.hand_psi > 0.0) cg.ratio_to_hand = *cg.smallest_closed_psi / *cg.hand_psi;
      cg.heat_kW = t.number(*smallest, "power.heat_kW");
      cg.rf_rms_mdeg = t.number(*smallest, "pointing.rf_rms_mdeg");
      worst = std::max(worst, *cg.smallest_closed_psi);
    } else {
      all = false;
    }
    // the margin curve's zero: the last crossing from below zero to above it, going up in P_ct
    for (std::size_t i = 1; i < g.rows.size(); ++i) {
      const double m0 = t.number(g.rows[i - 1], "meshes.min_load_margin_Nm"), m1 = t.number(g.rows[i], "meshes.min_load_margin_Nm");
      const double p0 = t.number(g.rows[i - 1], kCtKey), p1 = t.number(g.rows[i], kCtKey);
      if (m0 <= 0.0 && m1 > 0.0 && p1 > p0) cg.margin_zero_psi = p0 + (p1 - p0) * (0.0 - m0) / (m1 - m0);
    }
    a.groups.push_back(cg);
  }
  if (all && worst >= 0.0) a.recommended_psi = worst;
  return a;
}

std::vector<report::Chart> study_charts(const StudyTable& t) {
  std::vector<report::Chart> c;
  if (t.keys.empty()) return c;
  if (t.kind == "countertorque" && t.column(kCtKey) >= 0) {
    const CountertorqueAnswer a = countertorque_answer(t);
    std::vector<report::Chart> charts = {
        metric_chart(t, kCtKey, "pointing.rf_rms_mdeg", "RF-axis rms pointing error, mdeg"),
        metric_chart(t, kCtKey, "pointing.encoder_rms_mdeg", "encoder rms error, mdeg"),
        metric_chart(t, kCtKey, "power.heat_kW", "heat into the oil, kW (the cost)"),
        metric_chart(t, kCtKey, "backlash_openings", "mesh openings"),
        metric_chart(t, kCtKey, "countertorque.regulator_flow_L_min", "countertorque regulator flow, L/min"),
        metric_chart(t, kCtKey, "countertorque.mean_mesh_load_Nm", "mean mesh load, N-m at the motor shaft"),
        metric_chart(t, kCtKey, "meshes.min_load_margin_Nm", "smallest mesh-load margin T_ct - |T_gear|/4, N-m at the motor shaft (0: a mesh opens)"),
    };
    for (auto& ch : charts) {
      ch.x_label = "countertorque pressure P_ct, psi over return";
      if (a.recommended_psi) ch.marks.push_back({true, *a.recommended_psi, "recommended " + report::JsonWriter::number(*a.recommended_psi) + " psi"});
    }
    return charts;
  }
  if (t.kind == "envelope" && !t.keys.empty()) {
    report::Chart ch;
    ch.title = "deviation from the linear model: max |machine - linear| / max |linear|";
    ch.x_label = t.keys[0] + " (the step's amplitude)";
    ch.y_label = "relative deviation";
    ch.x_log = ch.y_log = true;
    for (const char* o : {"tachometer", "encoder", "autocollimator"}) {
      report::ChartSeries se;
      se.label = o;
      for (std::size_t r = 0; r < t.rows.size(); ++r) {
        se.x.push_back(t.number(r, t.keys[0]));
        se.y.push_back(t.number(r, std::string(o) + "_max_relative"));
      }
      ch.series.push_back(se);
    }
    // the thresholds and the crossings from envelope.json
    try {
      std::string js = read_text(t.dir + "/envelope.json");
      js = js.substr(0, js.find("\"against_"));  // the study's own crossings, before the two references'
      std::size_t at = 0;
      std::vector<double> seen;
      while ((at = js.find("\"output\": \"", at)) != std::string::npos) {
        const std::size_t o0 = at + 11, o1 = js.find('"', o0);
        const std::string out = js.substr(o0, o1 - o0);
        const std::size_t th = js.find("\"threshold\": ", o1), am = js.find("\"amplitude\": ", o1);
        const double thv = std::strtod(js.c_str() + th + 13, nullptr);
        if (std::find(seen.begin(), seen.end(), thv) == seen.end()) {
          seen.push_back(thv);
          ch.marks.push_back({false, thv, report::JsonWriter::number(thv * 100.0) + " %"});
        }
        if (out == "tachometer" && js.compare(am + 13, 4, "null") != 0) {
          const double av = std::strtod(js.c_str() + am + 13, nullptr);
          char b[64];
          std::snprintf(b, sizeof b, "tach %g %%: %.3g", thv * 100.0, av);
          ch.marks.push_back({true, av, b});
        }
        at = o1;
      }
    } catch (const std::exception&) {
    }
    std::vector<report::Chart> charts = {ch};
    if (t.column("tachometer_vs_linearization_max_relative") >= 0 && t.column("tachometer_max_relative") >= 0) {
      // the amplitude nonlinearity alone: against the machine's own linearization
      report::Chart cl = ch;
      cl.title = "deviation from the machine's own linearization (the amplitude nonlinearity alone)";
      cl.marks.clear();
      for (const auto& m : ch.marks)
        if (!m.vertical) cl.marks.push_back(m);
      for (auto& se : cl.series) {
        se.y.clear();
        for (std::size_t r = 0; r < t.rows.size(); ++r) se.y.push_back(t.number(r, se.label + "_vs_linearization_max_relative"));
      }
      charts.push_back(cl);
    }
    return charts;
  }
  if (t.kind == "slew") {
    const std::string x = t.column("command.distance") >= 0 ? "command.distance" : t.keys[0];
    auto ch = [&](const std::string& m, const std::string& title) {
      report::Chart k = metric_chart(t, x, m, title);
      if (x == "command.distance") k.x_label = "slew size, deg";
      return k;
    };
    report::Chart p = ch("hydraulics.min_pressure_psia", "lowest line pressure, psia");
    p.marks.push_back({false, 0.0, "absolute zero"});
    return {ch("slew.overshoot_mdeg", "overshoot, mdeg"), ch("slew.settling_time_s", "settling to 1 mdeg after the command, s"),
            ch("slew.peak_accel_deg_s2", "peak acceleration, deg/s^2"), ch("time_in_saturation_s", "time in valve saturation, s"), p,
            ch("power.peak_supply_kW", "peak supply power, kW")};
  }
  const std::string x = t.keys[0];
  std::vector<report::Chart> charts = {
      metric_chart(t, x, "peak_encoder_error_mdeg", "peak encoder error, mdeg"),
      metric_chart(t, x, "peak_autocollimator_error_mdeg", "peak autocollimator error, mdeg"),
      metric_chart(t, x, "backlash_openings", "backlash openings"),
      metric_chart(t, x, "first_backlash_opening_s", "first backlash opening, s (none: no point)"),
      metric_chart(t, x, "power.heat_kW", "heat into the oil, kW")};
  return charts;
}

void write_study_outputs(const std::string& dir) {
  const StudyTable t = read_study_table(dir);
  io::OutputFile svg(dir + "/study.svg");
  svg << report::svg_charts(study_charts(t), 2);
  svg.close();
  if (t.kind == "countertorque") {
    const CountertorqueAnswer a = countertorque_answer(t);
    std::ostringstream js;
    report::JsonWriter w(js);
    w.begin_object().field("rule", a.rule);
    w.key("recommended_psi");
    if (a.recommended_psi) w.value(*a.recommended_psi);
    else w.null();
    w.key("groups").begin_array();
    auto opt = [&](const char* k, const std::optional<double>& v) {
      w.key(k);
      if (v) w.value(*v);
      else w.null();
    };
    for (const auto& g : a.groups) {
      w.begin_object().field("group", g.label);
      opt("smallest_closed_psi", g.smallest_closed_psi);
      w.key("smallest_closed_bracket_psi").begin_array();
      if (g.bracket_lo_psi) w.value(*g.bracket_lo_psi);
      else w.null();
      if (g.smallest_closed_psi) w.value(*g.smallest_closed_psi);
      else w.null();
      w.end_array();
      opt("hand_psi", g.hand_psi);
      opt("ratio_to_hand", g.ratio_to_hand);
      opt("margin_zero_psi", g.margin_zero_psi);
      opt("heat_kW", g.heat_kW);
      opt("rf_rms_mdeg", g.rf_rms_mdeg);
      w.end_object();
    }
    w.end_array().end_object();
    js << '\n';
    io::OutputFile f(dir + "/countertorque.json");
    f << js.str();
    f.close();
  }
}

std::string write_study_report(const std::string& dir) {
  const StudyTable t = read_study_table(dir);
  const std::vector<report::Chart> charts = study_charts(t);
  std::ostringstream h;
  const std::string title = "antservo study: " + json_string(t.study_json, "study_file");
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" << report::xml_escape(title) << "</title>\n"
    << "<style>body{font-family:sans-serif;margin:24px;max-width:1600px}table{border-collapse:collapse;font-size:12px}"
       "td,th{border:1px solid #ccc;padding:2px 6px;text-align:right}th{background:#f4f4f4}pre{background:#f8f8f8;padding:8px;"
       "overflow:auto}.fail{background:#fdd}</style></head><body>\n";
  h << "<h1>" << report::xml_escape(title) << "</h1>\n";
  h << "<p>kind <b>" << report::xml_escape(t.kind) << "</b>, " << t.grid_rows << " cases"
    << (t.rows.size() > t.grid_rows ? " and " + std::to_string(t.rows.size() - t.grid_rows) + " runs of the threshold search" : std::string())
    << " over " << t.keys.size() << " keys; tool "
    << report::xml_escape(json_string(t.study_json, "tool")) << " " << report::xml_escape(json_string(t.study_json, "tool_version")) << "; scenario "
    << report::xml_escape(json_string(t.study_json, "scenario_file")) << " (SHA-256 " << report::xml_escape(json_string(t.study_json, "scenario_sha256"))
    << "); model " << report::xml_escape(json_string(t.study_json, "model")) << " (SHA-256 " << report::xml_escape(json_string(t.study_json, "model_sha256"))
    << ")</p>\n";
  if (t.kind == "countertorque" && t.column(kCtKey) >= 0) {
    const CountertorqueAnswer a = countertorque_answer(t);
    h << "<h2>Recommended countertorque pressure</h2>\n<p>"
      << (a.recommended_psi ? "<b>" + report::JsonWriter::number(*a.recommended_psi) + " psi</b>" : std::string("<b>none on the grid</b>"))
      << ": " << report::xml_escape(a.rule) << ".</p>\n<table><tr><th>group</th><th>smallest closed P_ct, psi</th><th>bracket, psi</th>"
      << "<th>margin's zero, psi</th><th>hand value T_peak/(4 V_ct N), psi</th><th>ratio</th>"
      << "<th>heat there, kW</th><th>RF rms there, mdeg</th></tr>\n";
    auto cell = [](const std::optional<double>& v) {
      if (!v) return std::string("-");
      char b[32];
      std::snprintf(b, sizeof b, "%.4g", *v);
      return std::string(b);
    };
    for (const auto& g : a.groups)
      h << "<tr><td style=\"text-align:left\">" << report::xml_escape(g.label) << "</td><td>" << cell(g.smallest_closed_psi) << "</td><td>"
        << cell(g.bracket_lo_psi) << " to " << cell(g.smallest_closed_psi) << "</td><td>" << cell(g.margin_zero_psi) << "</td><td>"
        << cell(g.hand_psi) << "</td><td>" << cell(g.ratio_to_hand) << "</td><td>" << cell(g.heat_kW) << "</td><td>" << cell(g.rf_rms_mdeg)
        << "</td></tr>\n";
    h << "</table>\n";
  }
  h << "<h2>Charts</h2>\n";
  for (const auto& c : charts) h << "<div class=\"plot\">" << report::svg_chart(c) << "</div>\n";
  // the table: the keys, completed, and the metrics the charts show
  std::vector<std::string> cols = {"case"};
  cols.insert(cols.end(), t.keys.begin(), t.keys.end());
  cols.push_back("completed");
  for (const auto& c : charts)
    if (t.column(c.y_label) >= 0 && std::find(cols.begin(), cols.end(), c.y_label) == cols.end()) cols.push_back(c.y_label);
  if (t.kind == "envelope")
    for (const auto& h : t.header)
      if (h.find("_relative") != std::string::npos) cols.push_back(h);
  cols.push_back("reason");
  if (t.column("warnings") >= 0) cols.push_back("warnings");  // what a case's command asks that the machine cannot give
  h << "<h2>Cases</h2>\n<table><tr>";
  for (const auto& c : cols) h << "<th>" << report::xml_escape(c) << "</th>";
  h << "</tr>\n";
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const bool failed = t.number(r, "completed") != 1.0;
    h << "<tr" << (failed ? " class=\"fail\"" : "") << ">";
    for (const auto& c : cols) {
      const int k = t.column(c);
      std::string v = k >= 0 && static_cast<std::size_t>(k) < t.rows[r].size() ? t.rows[r][static_cast<std::size_t>(k)] : "";
      const double x = t.number(r, c);
      if (!std::isnan(x) && c != "case" && std::find(t.keys.begin(), t.keys.end(), c) == t.keys.end()) {
        char b[32];
        std::snprintf(b, sizeof b, "%.5g", x);
        v = b;
      }
      h << "<td>" << report::xml_escape(v) << "</td>";
    }
    h << "</tr>\n";
  }
  h << "</table>\n<h2>Study file</h2>\n<pre>";
  // the study text from study.json (JSON-escaped): unescape the common escapes
  const std::string k = "\"study\": \"";
  const std::size_t a = t.study_json.find(k);
  if (a != std::string::npos) {
    std::string s;
    for (std::size_t i = a + k.size(); i < t.study_json.size() && t.study_json[i] != '"'; ++i) {
      if (t.study_json[i] == '\\' && i + 1 < t.study_json.size()) {
        const char e = t.study_json[++i];
        s += e == 'n' ? '\n' : e == 't' ? '\t' : e;
      } else {
        s += t.study_json[i];
      }
    }
    h << report::xml_escape(s);
  }
  h << "</pre>\n<h2>study.json</h2>\n<pre>" << report::xml_escape(t.study_json) << "</pre>\n";
  // The page checks itself (read by the headless-browser test): every plot present
  // with a non-empty box and at least one drawn curve.
  h << "<script>\nwindow.addEventListener('load', function () {\n"
       "  var plots = document.querySelectorAll('div.plot svg'); var ok = plots.length > 0;\n"
       "  plots.forEach(function (p) { var b = p.getBoundingClientRect();\n"
       "    if (!(b.width > 0 && b.height > 0) || p.querySelectorAll('path.series').length === 0) ok = false; });\n"
       "  var m = document.createElement('p'); m.id = 'plot-check';\n"
       "  m.textContent = (ok ? 'plots-ok ' : 'plots-bad ') + plots.length; document.body.appendChild(m);\n"
       "});\n</script>\n</body></html>\n";
  const std::string path = dir + "/report.html";
  io::OutputFile f(path);
  f << h.str();
  f.close();
  return path;
}

}  // namespace antservo::studies

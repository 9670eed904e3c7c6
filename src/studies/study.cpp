#include "studies/study.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <cstdlib>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "io/input_file.hpp"
#include "io/output_file.hpp"
#include "io/sha256.hpp"
#include "io/text.hpp"
#include "model/embedded_files.hpp"
#include "report/json_writer.hpp"
#include "simulation/output_table.hpp"
#include "simulation/run_summary.hpp"
#include "simulation/drive_figures.hpp"
#include "simulation/scenario.hpp"
#include "simulation/simulate.hpp"
#include "studies/envelope.hpp"
#include "studies/pointing.hpp"

#ifndef ANTSERVO_VERSION
#define ANTSERVO_VERSION "unknown"
#endif

namespace antservo::studies {

namespace fs = std::filesystem;

namespace {

const std::vector<std::string> kKinds = {"grid", "countertorque", "slew"};

/// The integrator's counts after the summary's fields (summary.json's
/// integrator_statistics, the wall-clock ones apart).
const char* const kStatColumns[] = {"integrator_statistics.steps", "integrator_statistics.rhs_evaluations",
                                    "integrator_statistics.jacobian_evaluations", "integrator_statistics.error_test_failures",
                                    "integrator_statistics.nonlinear_iterations", "integrator_statistics.nonlinear_failures",
                                    "integrator_statistics.event_stops"};

std::string csv_field(const std::string& s) {
  std::string t = s;
  for (char& c : t)
    if (c == '\n' || c == '\r') c = ' ';
  if (t.find_first_of(",\"") == std::string::npos) return t;
  std::string q = "\"";
  for (char c : t) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + csv_field(v[i]);
  return s;
}

/// A generated grid value as written into the scenario and the table: rounded to 12
/// significant digits (a log grid's 0.01 is not 0.010000000000000004), shortest form.
std::string grid_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.12g", v);
  const double r = std::strtod(buf, nullptr);
  for (int p = 1; p <= 12; ++p) {
    std::snprintf(buf, sizeof buf, "%.*g", p, r);
    if (std::strtod(buf, nullptr) == r) break;
  }
  // the fixed form when it is no longer (200, not 2e+02)
  if (std::abs(r) < 1e15 && std::abs(r) >= 1e-5) {
    char fixed[48];
    for (int d = 0; d <= 12; ++d) {
      std::snprintf(fixed, sizeof fixed, "%.*f", d, r);
      if (std::strtod(fixed, nullptr) == r) break;
    }
    if (std::strlen(fixed) <= std::strlen(buf)) return fixed;
  }
  return buf;
}

/// Values of a grid key: a list of scalars, or {from, to, count, spacing}.
std::vector<std::string> grid_values(const input::Document& doc, const YAML::Node& n, const std::string& path) {
  std::vector<std::string> out;
  if (n.IsSequence()) {
    if (n.size() == 0) doc.fail(path, n, "expected at least one value");
    if (n.size() > static_cast<std::size_t>(kMaxStudyCases)) doc.fail(path, n, "expected at most 100000 values");
    for (std::size_t i = 0; i < n.size(); ++i) {
      if (!n[i].IsScalar()) doc.fail(path + "[" + std::to_string(i) + "]", n[i], "expected a value (a scalar)");
      out.push_back(n[i].Scalar());
    }
    return out;
  }
  if (n.IsMap()) {
    doc.reject_unknown_keys(n, path, {"from", "to", "count", "spacing"});
    const double from = doc.number(doc.required(n, path, "from"), path + ".from");
    const double to = doc.number(doc.required(n, path, "to"), path + ".to");
    const long count = doc.integer(doc.required(n, path, "count"), path + ".count", 1, 10000);
    bool log = false;
    if (YAML::Node s = n["spacing"]; s.IsDefined()) {
      const std::string v = doc.string(s, path + ".spacing");
      if (v != "linear" && v != "log") doc.fail(path + ".spacing", s, "expected linear or log, got '" + io::printable(v) + "'");
      log = v == "log";
    }
    if (log && !(from > 0.0 && to > 0.0)) doc.fail(path, n, "log spacing needs positive from and to");
    for (long k = 0; k < count; ++k) {
      const double f = count == 1 ? 0.0 : static_cast<double>(k) / static_cast<double>(count - 1);
      const double v = log ? std::exp(std::log(from) + f * (std::log(to) - std::log(from))) : from + f * (to - from);
      out.push_back(grid_number(k == count - 1 ? to : (k == 0 ? from : v)));
    }
    return out;
  }
  doc.fail(path, n, "expected a list of values or {from, to, count, spacing}");
}

/// summary.json's "drive" and "position_loop" settings of a scenario, by column name.
std::vector<std::pair<std::string, double>> settings(const simulation::Scenario& sc) {
  std::vector<std::pair<std::string, double>> out;
  const multibody::MachineParameters p = simulation::machine_parameters(sc);
  for (const auto& f : simulation::drive_figures(sc.drive, p)) out.push_back({"drive." + f.key, f.value});
  for (const auto& f : simulation::position_loop_figures(p)) out.push_back({"position_loop." + f.key, f.value});
  return out;
}
std::vector<std::string> setting_names(const simulation::Scenario& sc) {
  std::vector<std::string> n;
  try {
    for (const auto& [k, v] : settings(sc)) n.push_back(k);
  } catch (const std::exception&) {
    // a drive that does not calibrate: its cases fail with the reason, no setting columns
  }
  return n;
}

std::vector<input::Override> case_overrides(const StudySpec& spec, std::size_t k) {
  std::vector<input::Override> o = spec.base;
  for (std::size_t j = 0; j < spec.keys.size(); ++j) o.push_back({spec.keys[j], spec.cases[k][j]});
  return o;
}

std::string read_text(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

/// The model a scenario names, as text: a file beside it, or a built-in model.
std::string model_text(const std::string& scenario_path, std::string* name) {
  const YAML::Node root = YAML::Load(read_text(scenario_path));
  const std::string model = root["model"].IsDefined() ? root["model"].as<std::string>() : "";
  *name = model;
  auto ends = [&](const std::string& e) { return model.size() > e.size() && model.compare(model.size() - e.size(), e.size(), e) == 0; };
  if (ends(".yaml") || ends(".yml")) {
    const fs::path p = fs::path(scenario_path).parent_path() / model;
    return read_text(p.string());
  }
  for (const auto& f : embedded::files())
    if (std::string(f.path) == "models/" + model + ".yaml") return f.text;
  return "";
}

}  // namespace

std::string study_scenario(const input::Document& doc, const std::string& path) {
  const std::string scen = doc.string(doc.required(doc.root(), "", "scenario"), "scenario");
  const fs::path sp = fs::path(scen).is_absolute() ? fs::path(scen) : fs::path(path).parent_path() / scen;
  return sp.lexically_normal().string();
}

std::vector<input::Override> study_overrides(const input::Document& doc, const std::vector<input::Override>& overrides) {
  std::vector<input::Override> base;
  if (YAML::Node st = doc.root()["set"]; st.IsDefined()) {
    doc.require_map(st, "set");
    for (auto it = st.begin(); it != st.end(); ++it) {
      if (!it->second.IsScalar()) doc.fail("set." + it->first.as<std::string>(), it->second, "expected a value (a scalar)");
      base.push_back({it->first.as<std::string>(), it->second.Scalar()});
    }
  }
  for (const auto& o : overrides) base.push_back(o);
  return base;
}

StudySpec load_study(const std::string& path, const std::vector<input::Override>& overrides) {
  return parse_study(io::read_input_file(path, "study file"), path, overrides);
}

StudySpec parse_study(const std::string& text, const std::string& path, const std::vector<input::Override>& overrides) {
  const input::Document doc(text, path);
  const YAML::Node& root = doc.root();
  doc.require_map(root, "");
  doc.reject_unknown_keys(root, "", {"scenario", "kind", "grid", "cases", "set", "description"});
  StudySpec s;
  s.file = path;
  s.text = text;
  s.scenario = study_scenario(doc, path);
  if (YAML::Node k = root["kind"]; k.IsDefined()) {
    s.kind = doc.string(k, "kind");
    if (s.kind == "envelope")
      doc.fail("kind", k, "kind: envelope has its own block (studies/envelope.hpp: load_envelope), not grid or cases");
    if (std::find(kKinds.begin(), kKinds.end(), s.kind) == kKinds.end())
      doc.fail("kind", k, "expected grid, countertorque or slew, got '" + io::printable(s.kind) + "'");
  }
  const YAML::Node g = root["grid"], c = root["cases"];
  if (g.IsDefined() == c.IsDefined()) doc.fail(g.IsDefined() ? "cases" : "grid", root, "expected either grid or cases (one of them)");
  if (g.IsDefined()) {
    doc.require_map(g, "grid");
    if (g.size() == 0) doc.fail("grid", g, "expected at least one key");
    std::vector<std::vector<std::string>> values;
    long total = 1;
    for (auto it = g.begin(); it != g.end(); ++it) {
      const std::string key = it->first.as<std::string>();
      if (const std::string problem = io::text_problem(key); !problem.empty()) doc.fail("grid", g, "a key has " + problem);
      s.keys.push_back(key);
      values.push_back(grid_values(doc, it->second, "grid." + key));
      total *= static_cast<long>(values.back().size());
      if (total > kMaxStudyCases)
        doc.fail("grid." + key, it->second, "expected at most 100000 cases in all (the grid's product), got more");
    }
    // the product, the last key fastest
    std::vector<std::size_t> idx(values.size(), 0);
    for (long k = 0; k < total; ++k) {
      std::vector<std::string> row;
      for (std::size_t j = 0; j < values.size(); ++j) row.push_back(values[j][idx[j]]);
      s.cases.push_back(std::move(row));
      for (std::size_t j = values.size(); j-- > 0;) {
        if (++idx[j] < values[j].size()) break;
        idx[j] = 0;
      }
    }
  } else {
    if (!c.IsSequence() || c.size() == 0) doc.fail("cases", c, "expected a list of cases, each a map of key: value");
    if (c.size() > static_cast<std::size_t>(kMaxStudyCases)) doc.fail("cases", c, "expected at most 100000 cases");
    for (std::size_t i = 0; i < c.size(); ++i) {
      const std::string path_i = "cases[" + std::to_string(i) + "]";
      doc.require_map(c[i], path_i);
      if (i == 0)
        for (auto it = c[i].begin(); it != c[i].end(); ++it) s.keys.push_back(it->first.as<std::string>());
      if (c[i].size() != s.keys.size()) doc.fail(path_i, c[i], "expected the same keys in every case as in the first");
      std::vector<std::string> row;
      for (const std::string& key : s.keys) {
        YAML::Node v = c[i][key];
        if (!v.IsDefined()) doc.fail(path_i + "." + key, c[i], "missing key (every case sets the first case's keys)");
        if (!v.IsScalar()) doc.fail(path_i + "." + key, v, "expected a value (a scalar)");
        row.push_back(v.Scalar());
      }
      s.cases.push_back(std::move(row));
    }
  }
  s.base = study_overrides(doc, overrides);
  // The first case must load: a misspelt key or a bad value fails here, before any run.
  const simulation::Scenario first = simulation::load_scenario(s.scenario, case_overrides(s, 0));
  s.setting_columns = setting_names(first);
  return s;
}

std::vector<std::string> results_header(const StudySpec& spec) {
  std::vector<std::string> h = {"case"};
  for (const auto& k : spec.keys) h.push_back(k);
  h.push_back("completed");
  h.push_back("reason");
  h.push_back("end_time_s");
  for (const auto& f : simulation::summary_fields()) h.push_back(f.name);
  for (const auto& n : spec.setting_columns) h.push_back(n);
  for (const char* n : kStatColumns) h.push_back(n);
  h.push_back("wall_time_s");
  return h;
}

std::string study_json(const StudySpec& spec) {
  std::string model_name;
  const std::string model = model_text(spec.scenario, &model_name);
  std::ostringstream js;
  report::JsonWriter w(js);
  w.begin_object();
  w.field("tool", "antservo").field("tool_version", ANTSERVO_VERSION).field("kind", spec.kind);
  w.field("study_file", fs::path(spec.file).filename().string()).field("study", spec.text);
  w.field("study_sha256", io::sha256_hex(spec.text));
  w.field("scenario_file", fs::path(spec.scenario).filename().string()).field("scenario_sha256", io::sha256_hex(read_text(spec.scenario)));
  w.field("model", model_name).field("model_sha256", io::sha256_hex(model));
  w.key("keys").begin_array();
  for (const auto& k : spec.keys) w.value(k);
  w.end_array();
  w.key("set").begin_object();
  for (const auto& o : spec.base) w.field(o.key, o.value);
  w.end_object();
  w.field("cases", static_cast<long>(spec.cases.size()));
  w.end_object();
  js << '\n';
  return js.str();
}

namespace {

/// One case's row (without the trailing newline).
std::string run_case(const StudySpec& spec, std::size_t k, const std::atomic<bool>* stop, bool* completed) {
  std::vector<std::string> row = {std::to_string(k)};
  for (const auto& v : spec.cases[k]) row.push_back(v);
  const std::size_t n_scalars = 1 + simulation::summary_fields().size() + spec.setting_columns.size() + std::size(kStatColumns);
  try {
    const simulation::Scenario sc = simulation::load_scenario(spec.scenario, case_overrides(spec, k));
    const multibody::MachineParameters params = simulation::machine_parameters(sc);
    const multibody::AxisMachine machine(params, sc.inputs());
    simulation::RunSummarizer summarizer(sc, params);
    simulation::SimulationOptions so = sc.simulation;
    so.stop_request = stop;
    const bool step_input = sc.command.kind == simulation::Profile::Kind::Step || sc.wind.kind == simulation::Profile::Kind::Step;
    std::vector<multibody::MachineSample> kept;
    const simulation::SimulationResult res = simulation::simulate(machine, so, [&](const multibody::MachineSample& s) {
      summarizer.add(s);
      if (step_input && kept.size() <= 200000) kept.push_back(s);
    });
    simulation::RunSummary sum = summarizer.finish(res);
    add_linearity(sum, sc, params, kept, res.completed);
    simulation::add_spectral_pointing(sum, sc, params);
    *completed = sum.completed;
    row.push_back(sum.completed ? "1" : "0");
    row.push_back(sum.completed ? "" : res.stop_reason);
    row.push_back(report::JsonWriter::number(res.end_time));
    for (const auto& f : simulation::summary_fields()) {
      const std::optional<double> v = f.value(sum);
      if (!v) row.emplace_back();
      else if (f.kind == simulation::SummaryField::Kind::Integer || f.kind == simulation::SummaryField::Kind::Boolean)
        row.push_back(std::to_string(static_cast<long>(*v)));
      else row.push_back(report::JsonWriter::number(*v));
    }
    {
      // the settings by name (a case whose varied key removes one leaves it empty)
      const auto set = settings(sc);
      for (const auto& name : spec.setting_columns) {
        std::string cell;
        for (const auto& [k, v] : set)
          if (k == name) cell = report::JsonWriter::number(v);
        row.push_back(cell);
      }
    }
    for (long v : {res.stats.steps, res.stats.rhs_evaluations, res.stats.jacobian_evaluations, res.stats.error_test_failures,
                   res.stats.nonlinear_iterations, res.stats.nonlinear_failures, res.stats.root_stops})
      row.push_back(std::to_string(v));
    row.push_back(report::JsonWriter::number(res.stats.wall_seconds));
  } catch (const std::exception& e) {
    *completed = false;
    row.push_back("0");
    row.push_back(e.what());
    for (std::size_t i = 0; i < n_scalars + 1; ++i) row.emplace_back();
  }
  return join(row);
}

/// The complete lines of a results file (a line cut short by a kill is dropped).
std::vector<std::string> complete_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (true) {
    const std::size_t nl = text.find('\n', start);
    if (nl == std::string::npos) break;
    lines.push_back(text.substr(start, nl - start));
    start = nl + 1;
  }
  return lines;
}

long case_of(const std::string& line) {
  const std::size_t comma = line.find(',');
  const std::string head = line.substr(0, comma);
  if (head.empty() || head.find_first_not_of("0123456789") != std::string::npos || head.size() > 9)
    throw std::runtime_error("a results row that does not start with a case number: '" + io::printable(line.substr(0, 40)) + "'");
  return std::stol(head);
}

}  // namespace

StudyOutcome run_study(const StudySpec& spec, const StudyOptions& opt) {
  if (opt.shards < 1 || opt.shard < 1 || opt.shard > opt.shards) throw std::invalid_argument("shard K/N needs 1 <= K <= N");
  fs::create_directories(opt.out);
  const std::string header = join(results_header(spec));
  std::vector<std::size_t> todo;
  StudyOutcome out;
  std::set<long> in_shard;
  for (std::size_t k = 0; k < spec.cases.size(); ++k)
    if (static_cast<int>(k % static_cast<std::size_t>(opt.shards)) == opt.shard - 1) in_shard.insert(static_cast<long>(k));
  out.cases = static_cast<long>(in_shard.size());
  const std::string csv_path = opt.out + "/results.csv";
  std::set<long> done;
  std::string kept;
  if (opt.resume && fs::exists(csv_path)) {
    const std::vector<std::string> lines = complete_lines(read_text(csv_path));
    if (lines.empty() || lines[0] != header)
      throw std::runtime_error(csv_path + ": not the results of this study (its header differs): --resume needs the same study");
    kept = lines[0] + "\n";
    for (std::size_t i = 1; i < lines.size(); ++i) {
      const long k = case_of(lines[i]);
      if (!in_shard.count(k)) throw std::runtime_error(csv_path + ": case " + std::to_string(k) + " is not in this shard");
      if (!done.insert(k).second) throw std::runtime_error(csv_path + ": case " + std::to_string(k) + " twice");
      kept += lines[i] + "\n";
    }
  } else {
    kept = header + "\n";
  }
  for (long k : in_shard)
    if (!done.count(k)) todo.push_back(static_cast<std::size_t>(k));
  out.skipped = static_cast<long>(done.size());
  {
    io::OutputFile sj(opt.out + "/study.json");
    sj << study_json(spec);
    sj.close();
  }
  io::OutputFile csv(csv_path);  // rewritten: the kept rows, then each new row in case order
  csv << kept;
  csv.flush();
  // Workers take the next case; rows are written in case order as soon as every row
  // before them is done (the file is always a prefix of the table).
  std::vector<std::optional<std::string>> rows(todo.size());
  std::size_t next_write = 0;
  std::atomic<std::size_t> next_case{0};
  std::mutex mu;
  long finished = 0;
  std::exception_ptr write_error;
  auto worker = [&] {
    while (true) {
      if (opt.stop && opt.stop->load()) return;
      const std::size_t p = next_case.fetch_add(1);
      if (p >= todo.size()) return;
      bool completed = false;
      std::string row = run_case(spec, todo[p], opt.stop, &completed);
      std::lock_guard<std::mutex> lock(mu);
      rows[p] = std::move(row);
      ++finished;
      if (!completed) ++out.failed;
      try {
        while (next_write < rows.size() && rows[next_write]) {
          csv << *rows[next_write] << '\n';
          rows[next_write].reset();
          ++next_write;
        }
        csv.flush();
      } catch (...) {
        if (!write_error) write_error = std::current_exception();
      }
      if (opt.progress) opt.progress(finished, static_cast<long>(todo.size()), static_cast<long>(todo[p]), completed);
    }
  };
  const int jobs = std::max(1, std::min<int>(opt.jobs, static_cast<int>(std::max<std::size_t>(todo.size(), 1))));
  std::vector<std::thread> threads;
  for (int j = 1; j < jobs; ++j) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();
  if (write_error) std::rethrow_exception(write_error);
  csv.close();
  out.ran = finished;
  out.interrupted = next_write < rows.size();
  return out;
}

void merge_studies(const std::vector<std::string>& dirs, const std::string& out) {
  if (dirs.empty()) throw std::invalid_argument("study merge: no shard folders");
  std::string sjson, header;
  std::map<long, std::string> rows;
  for (const auto& d : dirs) {
    const std::string sj = d + "/study.json", rc = d + "/results.csv";
    if (!fs::exists(sj) || !fs::exists(rc)) throw std::runtime_error(d + ": no study.json and results.csv (not a study's folder)");
    const std::string j = read_text(sj);
    if (sjson.empty()) sjson = j;
    else if (j != sjson) throw std::runtime_error(d + "/study.json: a different study from " + dirs.front());
    const std::vector<std::string> lines = complete_lines(read_text(rc));
    if (lines.empty()) throw std::runtime_error(rc + ": empty");
    if (header.empty()) header = lines[0];
    else if (lines[0] != header) throw std::runtime_error(rc + ": its header differs from " + dirs.front() + "/results.csv");
    for (std::size_t i = 1; i < lines.size(); ++i) {
      const long k = case_of(lines[i]);
      if (!rows.emplace(k, lines[i]).second) throw std::runtime_error(rc + ": case " + std::to_string(k) + " is in two shards");
    }
  }
  // the case count from study.json ("cases": N)
  const std::size_t at = sjson.find("\"cases\":");
  const long cases = at == std::string::npos ? -1 : std::stol(sjson.substr(at + 8));
  std::vector<long> missing;
  for (long k = 0; k < cases; ++k)
    if (!rows.count(k)) missing.push_back(k);
  if (!missing.empty()) {
    std::string list;
    for (std::size_t i = 0; i < std::min<std::size_t>(missing.size(), 10); ++i) list += (i ? ", " : "") + std::to_string(missing[i]);
    throw std::runtime_error("study merge: " + std::to_string(missing.size()) + " of " + std::to_string(cases) +
                             " cases have no row (" + list + (missing.size() > 10 ? ", ..." : "") + "): a shard is missing or unfinished");
  }
  fs::create_directories(out);
  io::OutputFile sj(out + "/study.json");
  sj << sjson;
  sj.close();
  io::OutputFile csv(out + "/results.csv");
  csv << header << '\n';
  for (const auto& [k, line] : rows) csv << line << '\n';
  csv.close();
}

}  // namespace antservo::studies

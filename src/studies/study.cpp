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

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include "io/input_file.hpp"
#include "io/output_file.hpp"
#include "io/sha256.hpp"
#include "io/text.hpp"
#include "model/embedded_files.hpp"
#include "report/json_reader.hpp"
#include "report/json_writer.hpp"
#include "simulation/output_table.hpp"
#include "simulation/run_summary.hpp"
#include "simulation/drive_figures.hpp"
#include "simulation/scenario.hpp"
#include "simulation/simulate.hpp"
#include "studies/envelope.hpp"
#include "studies/pointing.hpp"
#include "studies/run.hpp"

#ifndef ANTSERVO_VERSION
#define ANTSERVO_VERSION "unknown"
#endif

namespace antservo::studies {

namespace fs = std::filesystem;

namespace {

const std::vector<std::string> kKinds = {"grid", "countertorque", "slew"};

/// The integrator's counts after the summary's fields (summary.json's
/// integrator_statistics, the wall-clock ones apart).
/// The text columns after the numbers: where the run started (summary.json's
/// initial.mode) and what the command asks that the machine cannot give (summary's
/// warnings, joined with "; ").
const char* const kTextColumns[] = {"initial.mode", "warnings"};
bool is_text_column(const std::string& name) {
  for (const char* c : kTextColumns)
    if (name == c) return true;
  return false;
}
const char* const kStatColumns[] = {"integrator_statistics.steps", "integrator_statistics.rhs_evaluations",
                                    "integrator_statistics.jacobian_evaluations", "integrator_statistics.error_test_failures",
                                    "integrator_statistics.nonlinear_iterations", "integrator_statistics.nonlinear_failures",
                                    "integrator_statistics.event_stops"};

std::string csv_field(const std::string& s) {
  std::string t = s;
  for (char& c : t)  // one line of text: any control character (a newline, a tab) becomes a space
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = ' ';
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

std::string read_text(const std::string& path, const char* what) { return io::read_input_file(path, what); }

/// The model a scenario names, as text: a file beside it, or a built-in model.
std::string model_text(const std::string& scenario_path, std::string* name) {
  const input::Document doc(read_text(scenario_path, "scenario file"), scenario_path);
  const YAML::Node m = doc.root().IsMap() ? doc.root()["model"] : YAML::Node();
  const std::string model = m.IsDefined() && m.IsScalar() ? m.Scalar() : "";
  *name = model;
  auto ends = [&](const std::string& e) { return model.size() > e.size() && model.compare(model.size() - e.size(), e.size(), e) == 0; };
  if (ends(".yaml") || ends(".yml")) {
    const fs::path p = fs::path(scenario_path).parent_path() / model;
    return read_text(p.string(), "model file");
  }
  for (const auto& f : embedded::files())
    if (std::string(f.path) == "models/" + model + ".yaml") return f.text;
  return "";
}

/// What defines a study's cases, each part by its SHA-256 (study.json's fields).
struct StudyIdentity {
  std::string model_name;
  std::vector<std::pair<std::string, std::string>> parts;  ///< {study.json field, SHA-256}
  std::string definition;                                  ///< SHA-256 over the parts
};

/// The parts, with the words a message uses for each.
const std::vector<std::pair<std::string, std::string>> kIdentityParts = {
    {"study_sha256", "the study file"},
    {"scenario_sha256", "the scenario file"},
    {"model_sha256", "the model file"},
    {"set_sha256", "the overrides (the study's set: and the command line's --set)"},
    {"cases_sha256", "the cases (kind, keys, grid values or case list)"},
    {"tables_sha256", "the scenario's table files"},
};

StudyIdentity identity(const StudySpec& spec) {
  StudyIdentity id;
  const std::string model = model_text(spec.scenario, &id.model_name);
  // unit and record separators between fields: no key or value holds them (text_problem)
  std::string set;
  for (const auto& o : spec.base) set += o.key + '\x1f' + o.value + '\x1e';
  std::string cases = spec.kind + '\x1e';
  for (const auto& k : spec.keys) cases += k + '\x1f';
  cases += '\x1e';
  for (const auto& c : spec.cases) {
    for (const auto& v : c) cases += v + '\x1f';
    cases += '\x1e';
  }
  const std::string values[] = {io::sha256_hex(spec.text), io::sha256_hex(read_text(spec.scenario, "scenario file")), io::sha256_hex(model),
                                io::sha256_hex(set), io::sha256_hex(cases), spec.tables_sha256};
  std::string all;
  for (std::size_t i = 0; i < kIdentityParts.size(); ++i) {
    id.parts.push_back({kIdentityParts[i].first, values[i]});
    all += values[i];
  }
  id.definition = io::sha256_hex(all);
  return id;
}

/// A study folder's study.json, its top-level fields (an InputError naming it when
/// it cannot be used).
std::map<std::string, report::JsonField> read_study_json(const std::string& path, std::string* text = nullptr) {
  const std::string t = io::read_input_file(path, "study.json of the study folder");
  try {
    auto fields = report::read_json_object(t);
    if (text) *text = t;
    return fields;
  } catch (const report::JsonSyntaxError& e) {
    throw input::InputError(path, e.line(), "", std::string("not a study.json (JSON): ") + e.what());
  }
}

std::string field_text(const std::map<std::string, report::JsonField>& f, const std::string& key) {
  const auto it = f.find(key);
  return it == f.end() ? std::string() : it->second.text;
}

/// Refuses (InputError) a folder whose study.json describes another study than `id`.
void check_same_study(const std::string& path, const StudyIdentity& id, const char* doing) {
  const auto old = read_study_json(path);
  const std::string def = field_text(old, "definition_sha256");
  if (def == id.definition) return;
  if (def.empty())
    throw input::InputError(path, 0, "definition_sha256",
                            std::string("missing (written by an older antservo, or edited): ") + doing +
                                " cannot tell that the folder's rows belong to this study; run without --resume to start again");
  std::string changed;
  for (const auto& [key, value] : id.parts) {
    if (field_text(old, key) == value) continue;
    for (const auto& [k, words] : kIdentityParts)
      if (k == key) changed += (changed.empty() ? "" : "; ") + words;
  }
  if (changed.empty()) changed = "the study (its definition digest)";
  throw input::InputError(path, old.at("definition_sha256").line, "definition_sha256",
                          std::string(doing) + " needs the same study, and it changed since these rows were written: " + changed +
                              " (run without --resume to start again, or give another --out)");
}

/// A lock on a study folder while a study or a merge writes into it.
class FolderLock {
 public:
  explicit FolderLock(const std::string& dir) {
    const std::string path = dir + "/.lock";
    fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC | O_NOCTTY, 0644);
    if (fd_ < 0) throw io::WriteError(path, std::strerror(errno));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      const int e = errno;
      ::close(fd_);
      fd_ = -1;
      if (e == EWOULDBLOCK)
        throw std::runtime_error(dir + ": another antservo study is writing into this folder (it holds " + path +
                                 "); give each run, and each shard, its own --out folder");
      throw io::WriteError(path, std::strerror(e));
    }
  }
  ~FolderLock() {
    if (fd_ >= 0) ::close(fd_);  // releases the lock
  }
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
};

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
  doc.reject_unknown_keys(root, "", {"scenario", "kind", "grid", "cases", "set", "description", "search"});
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
  if (s.kind == "countertorque" && std::find(s.keys.begin(), s.keys.end(), "machine.countertorque_pressure") == s.keys.end())
    doc.fail(g.IsDefined() ? "grid" : "cases", g.IsDefined() ? g : c,
             "a kind: countertorque study varies machine.countertorque_pressure (its answer is the smallest P_ct that keeps "
             "every mesh closed); add it to the " + std::string(g.IsDefined() ? "grid" : "cases"));
  if (YAML::Node sr = root["search"]; sr.IsDefined()) {
    if (s.kind != "slew") doc.fail("search", sr, "a search: block belongs to a kind: slew study (the largest slew rate with no valve saturation)");
    doc.require_map(sr, "search");
    doc.reject_unknown_keys(sr, "search", {"key", "units", "from", "to", "tolerance"});
    auto& q = s.search;
    q.enabled = true;
    if (YAML::Node n = sr["key"]; n.IsDefined()) {
      q.keys.clear();
      if (n.IsSequence()) {
        if (n.size() == 0 || n.size() > 4) doc.fail("search.key", n, "expected a key or a list of 1 to 4 keys set to the same value");
        for (std::size_t i = 0; i < n.size(); ++i) q.keys.push_back(doc.string(n[i], "search.key[" + std::to_string(i) + "]"));
      } else {
        q.keys.push_back(doc.string(n, "search.key"));
      }
    }
    if (YAML::Node n = sr["units"]; n.IsDefined()) q.units = doc.string(n, "search.units");
    for (const std::string& key : q.keys)
      if (std::find(s.keys.begin(), s.keys.end(), key) != s.keys.end())
        doc.fail("search.key", sr, "the searched key " + io::printable(key) + " is also a grid key: search it or grid it, not both");
    q.from = doc.number(doc.required(sr, "search", "from"), "search.from");
    q.to = doc.number(doc.required(sr, "search", "to"), "search.to");
    if (!(q.from > 0.0 && q.to > q.from && q.to / q.from <= 1e6))
      doc.fail("search.to", sr, "expected 0 < from < to <= 1e6 from (the rates searched, bisected in log space)");
    if (YAML::Node n = sr["tolerance"]; n.IsDefined()) {
      q.tolerance = doc.number(n, "search.tolerance");
      if (!(q.tolerance >= 1e-3 && q.tolerance <= 0.5)) doc.fail("search.tolerance", n, "expected a relative width in [0.001, 0.5]");
    }
  }
  s.base = study_overrides(doc, overrides);
  if (s.search.enabled) {
    // the searched key must be one the scenario takes, at both ends
    for (double v : {s.search.from, s.search.to}) {
      std::vector<input::Override> o = case_overrides(s, 0);
      for (const std::string& key : s.search.keys) o.push_back({key, report::JsonWriter::number(v)});
      try {
        (void)simulation::load_scenario(s.scenario, o);
      } catch (const input::InputError& e) {
        doc.fail("search.key", root["search"], std::string("the scenario does not take ") + io::printable(s.search.keys.front()) + " = " +
                                                   report::JsonWriter::number(v) + ": " + e.what());
      }
    }
  }
  // The first case must load: a misspelt key or a bad value fails here, before any run.
  const simulation::Scenario first = simulation::load_scenario(s.scenario, case_overrides(s, 0));
  s.setting_columns = setting_names(first);
  {
    std::string tables;
    for (const simulation::Profile* p : {&first.command, &first.wind})
      for (const std::vector<double>* v : {&p->t, &p->v}) {
        tables.append(reinterpret_cast<const char*>(v->data()), v->size() * sizeof(double));
        tables += '\x1e';
      }
    s.tables_sha256 = io::sha256_hex(tables);
  }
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
  for (const char* n : kTextColumns) h.push_back(n);
  h.push_back("wall_time_s");
  return h;
}

std::string study_json(const StudySpec& spec) {
  const StudyIdentity id = identity(spec);
  std::ostringstream js;
  report::JsonWriter w(js);
  w.begin_object();
  w.field("tool", "antservo").field("tool_version", ANTSERVO_VERSION).field("kind", spec.kind);
  w.field("study_file", fs::path(spec.file).filename().string()).field("study", spec.text);
  w.field("study_sha256", id.parts[0].second);
  w.field("scenario_file", fs::path(spec.scenario).filename().string()).field("scenario_sha256", id.parts[1].second);
  w.field("model", id.model_name).field("model_sha256", id.parts[2].second);
  w.key("keys").begin_array();
  for (const auto& k : spec.keys) w.value(k);
  w.end_array();
  w.key("set").begin_object();
  for (const auto& o : spec.base) w.field(o.key, o.value);
  w.end_object();
  w.field("cases", static_cast<long>(spec.cases.size()));
  for (std::size_t i = 3; i < id.parts.size(); ++i) w.field(id.parts[i].first, id.parts[i].second);
  w.field("definition_sha256", id.definition);
  w.end_object();
  js << '\n';
  return js.str();
}

namespace {

/// One case's row (without the trailing newline). `*interrupted` when the case was
/// stopped by `stop` before it completed: its row is not a result.
std::string run_values(const StudySpec& spec, const std::string& label, const std::vector<std::string>& values,
                       const std::atomic<bool>* stop, bool* completed, bool* interrupted);

std::string run_case(const StudySpec& spec, std::size_t k, const std::atomic<bool>* stop, bool* completed, bool* interrupted) {
  return run_values(spec, std::to_string(k), spec.cases[k], stop, completed, interrupted);
}

/// The row of a run of the study's scenario with `values` for its keys (`label` in
/// the case column).
std::string run_values(const StudySpec& spec, const std::string& label, const std::vector<std::string>& values,
                       const std::atomic<bool>* stop, bool* completed, bool* interrupted) {
  *interrupted = false;
  std::vector<std::string> row = {label};
  for (const auto& v : values) row.push_back(v);
  const std::size_t n_scalars = 1 + simulation::summary_fields().size() + spec.setting_columns.size() + std::size(kStatColumns);
  std::vector<input::Override> overrides = spec.base;
  for (std::size_t j = 0; j < spec.keys.size(); ++j) overrides.push_back({spec.keys[j], values[j]});
  try {
    const simulation::Scenario sc = simulation::load_scenario(spec.scenario, overrides);
    RunObserver observer;
    observer.stop = stop;
    const ScenarioRun run = run_scenario(sc, observer);
    const simulation::SimulationResult& res = run.result;
    const simulation::RunSummary& sum = run.summary;
    *completed = sum.completed;
    *interrupted = !sum.completed && stop && stop->load();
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
    row.push_back(res.initial_mode);
    std::string warnings;
    for (const auto& w : sum.warnings) warnings += (warnings.empty() ? "" : "; ") + w;
    row.push_back(warnings);
    row.push_back(report::JsonWriter::number(res.stats.wall_seconds));
  } catch (const std::exception& e) {
    *completed = false;
    *interrupted = stop && stop->load();
    row.push_back("0");
    row.push_back(e.what());
    for (std::size_t i = 0; i < n_scalars + 1 + std::size(kTextColumns); ++i) row.emplace_back();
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

struct TableRow {
  std::string line;
  int line_no = 0;
  bool completed = false;
};

/// The rows of a results table, by case, every one checked: the header (equal to
/// `expected_header` when given), the header's field count, a case number in
/// [0, cases) given once, completed 0 or 1, a number (or nothing) in every column
/// after the reason, and, with `spec`, the case's own values in the key columns.
/// A problem is an InputError naming the file, the line and the column.
std::map<long, TableRow> read_results(const std::string& path, const std::string& text, std::string* header,
                                      const std::string* expected_header, std::size_t n_keys, long cases, const StudySpec* spec) {
  if (text.find('\0') != std::string::npos) {
    const std::size_t at = text.find('\0');
    throw input::InputError(path, 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n')), "",
                            "a NUL byte: not a results table");
  }
  const std::vector<std::string> lines = complete_lines(text);
  if (lines.empty()) throw input::InputError(path, 1, "", "empty: no header line (not a study's results table)");
  if (expected_header && lines[0] != *expected_header)
    throw input::InputError(path, 1, "", "its header differs from this study's columns: not the results of this study, or written by another "
                            "version of antservo whose table has other columns (run the study again without --resume)");
  *header = lines[0];
  const std::vector<std::string> names = io::split_csv_line(lines[0]);
  if (names.size() < n_keys + 3 || names[0] != "case" || names[n_keys + 1] != "completed" || names[n_keys + 2] != "reason")
    throw input::InputError(path, 1, "", "expected the header case, the keys, completed, reason, ... (not a study's results table)");
  std::map<long, TableRow> rows;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const int ln = static_cast<int>(i) + 1;
    const std::vector<std::string> cells = io::split_csv_line(lines[i]);
    if (cells.size() != names.size())
      throw input::InputError(path, ln, "", "expected " + std::to_string(names.size()) + " fields as in the header, got " +
                                                std::to_string(cells.size()));
    long k = 0;
    try {
      k = static_cast<long>(io::parse_integer(cells[0], 0, cases - 1, "case"));
    } catch (const io::ParseError&) {
      throw input::InputError(path, ln, "case", "expected a case number from 0 to " + std::to_string(cases - 1) + " (digits only), got '" +
                                                    io::printable(cells[0], 20) + "'");
    }
    if (cells[0].size() > 1 && cells[0][0] == '0')
      throw input::InputError(path, ln, "case", "expected a case number without leading zeros, got '" + io::printable(cells[0], 20) + "'");
    if (cells[n_keys + 1] != "0" && cells[n_keys + 1] != "1")
      throw input::InputError(path, ln, "completed", "expected 0 or 1, got '" + io::printable(cells[n_keys + 1], 20) + "'");
    for (std::size_t j = n_keys + 3; j < cells.size(); ++j) {
      const std::string& c = cells[j];
      if (c.empty()) continue;
      if (is_text_column(names[j])) {
        if (const std::string problem = io::text_problem(c); !problem.empty())
          throw input::InputError(path, ln, names[j], "expected a line of text, got one with " + problem);
        continue;
      }
      char* end = nullptr;
      const double v = std::strtod(c.c_str(), &end);
      if (end != c.c_str() + c.size() || !std::isfinite(v) || std::isspace(static_cast<unsigned char>(c[0])))
        throw input::InputError(path, ln, names[j], "expected a finite number or nothing, got '" + io::printable(c, 30) + "'");
    }
    if (spec)
      for (std::size_t j = 0; j < n_keys; ++j)
        if (cells[1 + j] != spec->cases[static_cast<std::size_t>(k)][j])
          throw input::InputError(path, ln, names[1 + j],
                                  "case " + std::to_string(k) + " has " + names[1 + j] + " = '" + io::printable(cells[1 + j], 30) +
                                      "' where this study has '" + io::printable(spec->cases[static_cast<std::size_t>(k)][j], 30) + "'");
    const auto [it, fresh] = rows.emplace(k, TableRow{lines[i], ln, cells[n_keys + 1] == "1"});
    if (!fresh)
      throw input::InputError(path, ln, "case", "case " + std::to_string(k) + " twice (also at line " + std::to_string(it->second.line_no) + ")");
  }
  return rows;
}

}  // namespace

StudyOutcome run_study(const StudySpec& spec, const StudyOptions& opt) {
  if (opt.shards < 1 || opt.shard < 1 || opt.shard > opt.shards) throw std::invalid_argument("shard K/N needs 1 <= K <= N");
  io::make_directories(opt.out);
  const FolderLock lock(opt.out);
  const std::string header = join(results_header(spec));
  const long n_cases = static_cast<long>(spec.cases.size());
  StudyOutcome out;
  std::set<long> in_shard;
  for (long k = 0; k < n_cases; ++k)
    if (static_cast<int>(k % opt.shards) == opt.shard - 1) in_shard.insert(k);
  out.cases = static_cast<long>(in_shard.size());
  const std::string csv_path = opt.out + "/results.csv", json_path = opt.out + "/study.json";
  const StudyIdentity id = identity(spec);
  const std::string shard_words = "shard " + std::to_string(opt.shard) + "/" + std::to_string(opt.shards);
  std::map<long, TableRow> kept;
  std::string old_header;
  if (opt.resume && io::path_exists(csv_path)) {
    if (!io::path_exists(json_path))
      throw input::InputError(csv_path, 0, "", "no study.json beside it: --resume cannot tell which study these rows belong to "
                                               "(run without --resume to start again)");
    check_same_study(json_path, id, "--resume");
    kept = read_results(csv_path, io::read_input_file(csv_path, "results table", io::kMaxResultsFileBytes), &old_header, &header,
                        spec.keys.size(), n_cases, &spec);
    for (const auto& [k, row] : kept)
      if (!in_shard.count(k))
        throw input::InputError(csv_path, row.line_no, "case", "case " + std::to_string(k) + " is not in " + shard_words +
                                                                   " (the rows of another shard: give each shard its own --out folder)");
  } else if (io::path_exists(csv_path) && io::path_exists(json_path)) {
    // Without --resume the folder's table is replaced, unless it holds another
    // shard's rows of this same study (two shards sharing one folder).
    bool same = false;
    try {
      check_same_study(json_path, id, "--resume");
      same = true;
    } catch (const input::InputError&) {
    }
    if (same) {
      std::map<long, TableRow> old;
      try {
        old = read_results(csv_path, io::read_input_file(csv_path, "results table", io::kMaxResultsFileBytes), &old_header, &header,
                           spec.keys.size(), n_cases, &spec);
      } catch (const input::InputError&) {
      }
      for (const auto& [k, row] : old)
        if (!in_shard.count(k))
          throw std::runtime_error(csv_path + ": holds case " + std::to_string(k) + ", which is not in " + shard_words +
                                   ": another shard's rows of this study (give each shard its own --out folder, or remove the table)");
    }
  }
  // Kept: completed rows, and failed ones with keep_failed; the rest run again.
  std::vector<std::size_t> todo;
  long max_kept = -1;
  for (auto it = kept.begin(); it != kept.end();) {
    if (!it->second.completed && !opt.keep_failed) {
      it = kept.erase(it);
      continue;
    }
    if (!it->second.completed) ++out.kept_failed;
    max_kept = std::max(max_kept, it->first);
    ++it;
  }
  for (long k : in_shard)
    if (!kept.count(k)) todo.push_back(static_cast<std::size_t>(k));
  out.skipped = static_cast<long>(kept.size());
  out.failed = out.kept_failed;
  // The table stays in case order when every new case comes after every kept one;
  // otherwise (failed cases re-run) it is rewritten in case order at the end.
  const bool in_order = todo.empty() || static_cast<long>(todo.front()) > max_kept;
  std::map<long, std::string> table;
  if (!in_order)
    for (const auto& [k, row] : kept) table.emplace(k, row.line);
  io::write_file(json_path, study_json(spec));
  io::OutputFile csv(csv_path);  // a new file: the kept rows, published whole, then each new row in case order
  csv << header << '\n';
  for (const auto& [k, row] : kept) csv << row.line << '\n';
  csv.publish();
  // Workers take the next case; rows are written in case order as soon as every row
  // before them is done (the new rows are always a prefix of the cases to do).
  std::vector<std::optional<std::string>> rows(todo.size());
  std::size_t next_write = 0;
  std::atomic<std::size_t> next_case{0};
  std::atomic<bool> halt{false};  // set by the first failed write: no new case starts
  std::mutex mu;
  long finished = 0;
  std::exception_ptr write_error;
  auto worker = [&] {
    while (true) {
      if ((opt.stop && opt.stop->load()) || halt.load()) return;
      const std::size_t p = next_case.fetch_add(1);
      if (p >= todo.size()) return;
      bool completed = false, interrupted = false;
      std::string row = run_case(spec, todo[p], opt.stop, &completed, &interrupted);
      if (interrupted) return;  // no row: the case did not end by itself (a resume runs it)
      std::lock_guard<std::mutex> lock_rows(mu);
      rows[p] = std::move(row);
      ++finished;
      if (!completed) ++out.failed;
      if (!write_error) {
        try {
          while (next_write < rows.size() && rows[next_write]) {
            csv << *rows[next_write] << '\n';
            if (!in_order) table.emplace(static_cast<long>(todo[next_write]), std::move(*rows[next_write]));
            rows[next_write].reset();
            ++next_write;
          }
          csv.flush();
        } catch (...) {
          write_error = std::current_exception();
          halt = true;
        }
      }
      if (opt.progress) opt.progress(finished, static_cast<long>(todo.size()), static_cast<long>(todo[p]), completed);
    }
  };
  const int jobs = std::max(1, std::min<int>(opt.jobs, static_cast<int>(std::max<std::size_t>(todo.size(), 1))));
  std::vector<std::thread> threads;
  for (int j = 1; j < jobs; ++j) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();
  if (write_error) {
    try {
      std::rethrow_exception(write_error);
    } catch (const io::WriteError& e) {
      throw io::WriteError(e.path(), std::string(e.what()).substr(std::string("cannot write ").size() + e.path().size() + 2) +
                                         "; the study stopped there: results.csv holds the " + std::to_string(out.skipped) +
                                         " kept rows and up to " + std::to_string(next_write) + " new rows (a row cut short is dropped by --resume); " +
                                         std::to_string(todo.size() - next_write) + " of the " + std::to_string(todo.size()) +
                                         " cases to run have no row (--resume runs them)");
    }
  }
  csv.close();
  if (!in_order) {
    io::OutputFile sorted(csv_path);  // the same rows in case order, replacing the table whole
    sorted << header << '\n';
    for (const auto& [k, line] : table) sorted << line << '\n';
    sorted.close();
  }
  out.ran = finished;
  out.interrupted = next_write < rows.size();
  return out;
}

long search_countertorque_thresholds(const StudySpec& spec, const std::string& dir, const ThresholdSearchOptions& o) {
  const auto ct = std::find(spec.keys.begin(), spec.keys.end(), std::string(kCountertorqueKey));
  if (spec.kind != "countertorque" || ct == spec.keys.end()) return 0;
  const std::size_t ct_col = static_cast<std::size_t>(ct - spec.keys.begin());
  const std::string header = join(results_header(spec));
  const std::vector<std::string> names = io::split_csv_line(header);
  const auto col = [&](const char* name) {
    const auto it = std::find(names.begin(), names.end(), name);
    return static_cast<std::size_t>(it - names.begin());
  };
  const std::size_t open_col = col("backlash_openings"), done_col = col("completed");
  struct Point {
    double p;
    bool closed;  ///< completed, and no mesh opened
  };
  // the grid's points by group (the other keys' values)
  std::map<std::vector<std::string>, std::vector<Point>> groups;
  std::vector<std::vector<std::string>> order;
  {
    std::string h;
    const std::string path = dir + "/results.csv";
    const auto rows = read_results(path, io::read_input_file(path, "results table", io::kMaxResultsFileBytes), &h, &header,
                                   spec.keys.size(), static_cast<long>(spec.cases.size()), &spec);
    for (const auto& [k, row] : rows) {
      const std::vector<std::string> cells = io::split_csv_line(row.line);
      std::vector<std::string> g(cells.begin() + 1, cells.begin() + 1 + static_cast<long>(spec.keys.size()));
      const double p = std::strtod(g[ct_col].c_str(), nullptr);
      g[ct_col].clear();
      if (!groups.count(g)) order.push_back(g);
      groups[g].push_back({p, cells[done_col] == "1" && cells[open_col] == "0"});
    }
  }
  std::vector<std::string> found;  // the search's rows
  std::mutex mu;
  std::atomic<std::size_t> next{0};
  std::atomic<long> runs{0};
  auto worker = [&] {
    while (!(o.stop && o.stop->load())) {
      const std::size_t gi = next.fetch_add(1);
      if (gi >= order.size()) return;
      std::vector<Point> pts = groups[order[gi]];
      for (int run = 0; run < o.max_runs_per_group; ++run) {
        std::sort(pts.begin(), pts.end(), [](const Point& a, const Point& b) { return a.p < b.p; });
        // the smallest pressure from which every point up is closed, and the one below it
        std::optional<std::size_t> hi;
        for (std::size_t i = pts.size(); i-- > 0;) {
          if (!pts[i].closed) break;
          hi = i;
        }
        if (!hi || *hi == 0) break;  // nothing closed, or closed from the grid's lowest point on
        const double lo_p = pts[*hi - 1].p, hi_p = pts[*hi].p;
        if (hi_p - lo_p <= std::max(o.tolerance_psi, o.tolerance_fraction * hi_p)) break;
        std::vector<std::string> values = order[gi];
        values[ct_col] = grid_number(0.5 * (lo_p + hi_p));
        bool completed = false, interrupted = false;
        std::string row = run_values(spec, "search", values, o.stop, &completed, &interrupted);
        if (interrupted) return;
        ++runs;
        const std::vector<std::string> cells = io::split_csv_line(row);
        pts.push_back({std::strtod(values[ct_col].c_str(), nullptr), completed && cells[open_col] == "0"});
        std::lock_guard<std::mutex> lock(mu);
        found.push_back(std::move(row));
      }
    }
  };
  std::vector<std::thread> threads;
  for (int j = 1; j < std::max(1, std::min<int>(o.jobs, static_cast<int>(order.size()))); ++j) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();
  io::OutputFile f(dir + "/search.csv");
  f << header << '\n';
  for (const auto& r : found) f << r << '\n';
  f.close();
  return runs.load();
}

SlewSearchResult search_slew_rates(const StudySpec& spec, const std::string& dir, const ThresholdSearchOptions& o) {
  SlewSearchResult out;
  if (spec.kind != "slew" || !spec.search.enabled) return out;
  const auto& q = spec.search;
  StudySpec ss = spec;  // the study with the searched key as one more column
  for (const std::string& key : q.keys) ss.keys.push_back(key);
  const std::string header = join(results_header(ss));
  const std::vector<std::string> names = io::split_csv_line(header);
  const auto col = [&](const char* name) {
    const auto it = std::find(names.begin(), names.end(), name);
    return static_cast<std::size_t>(it - names.begin());
  };
  const std::size_t sat_col = col("time_in_saturation_s");
  std::vector<SlewRateAnswer> answers(spec.cases.size());
  struct FoundRow {
    std::size_t k;
    double v;
    std::string line;
  };
  std::vector<FoundRow> found;
  std::mutex mu;
  std::atomic<std::size_t> next{0};
  std::atomic<long> runs{0};
  std::atomic<bool> interrupted_any{false};
  enum class Outcome { Unsaturated, Saturated, Failed, Interrupted };
  // one case's search; false when a stop request interrupted it
  auto search = [&](std::size_t k, SlewRateAnswer& a) {
    auto run = [&](double v) {
      std::vector<std::string> values = spec.cases[k];
      for (std::size_t j = 0; j < q.keys.size(); ++j) values.push_back(grid_number(v));
      bool completed = false, interrupted = false;
      std::string row = run_values(ss, "search", values, o.stop, &completed, &interrupted);
      if (interrupted) return Outcome::Interrupted;
      ++runs;
      ++a.runs;
      const std::vector<std::string> cells = io::split_csv_line(row);
      const double sat = sat_col < cells.size() ? std::strtod(cells[sat_col].c_str(), nullptr) : 0.0;
      {
        std::lock_guard<std::mutex> lock(mu);
        found.push_back({k, v, std::move(row)});
      }
      if (!completed) return Outcome::Failed;  // neither saturated nor not: the search stops there and says so
      return sat > 0.0 ? Outcome::Saturated : Outcome::Unsaturated;
    };
    const Outcome at_to = run(q.to);
    if (at_to == Outcome::Interrupted) return false;
    if (at_to == Outcome::Unsaturated) {
      a.lo = q.to;
      a.status = "above_range";
      return true;
    }
    const Outcome at_from = run(q.from);
    if (at_from == Outcome::Interrupted) return false;
    if (at_from == Outcome::Saturated) {
      a.hi = q.from;
      a.status = "saturated_throughout";
      return true;
    }
    if (at_from == Outcome::Failed || at_to == Outcome::Failed) {
      if (at_from == Outcome::Unsaturated) a.lo = q.from;  // the largest unsaturated value seen
      a.failed_at = at_from == Outcome::Failed ? q.from : q.to;
      a.status = "failed";
      return true;
    }
    double lo = q.from, hi = q.to;
    while (hi / lo - 1.0 > q.tolerance && a.runs < 40) {
      const double m = std::sqrt(lo * hi);
      const Outcome r = run(m);
      if (r == Outcome::Interrupted) return false;
      if (r == Outcome::Failed) {
        a.lo = lo;
        a.failed_at = m;
        a.status = "failed";
        return true;
      }
      (r == Outcome::Unsaturated ? lo : hi) = m;
    }
    a.lo = lo;
    a.hi = hi;
    a.status = "bracketed";
    return true;
  };
  auto worker = [&] {
    while (!(o.stop && o.stop->load())) {
      const std::size_t k = next.fetch_add(1);
      if (k >= spec.cases.size()) return;
      if (!search(k, answers[k])) {
        answers[k].status = answers[k].runs > 0 ? "interrupted" : "";
        break;
      }
    }
    if (o.stop && o.stop->load()) interrupted_any = true;
  };
  std::vector<std::thread> threads;
  for (int j = 1; j < std::max(1, std::min<int>(o.jobs, static_cast<int>(spec.cases.size()))); ++j) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();
  {
    // by case, then by value: the same file for any number of jobs
    std::sort(found.begin(), found.end(), [](const FoundRow& a, const FoundRow& b) { return a.k != b.k ? a.k < b.k : a.v < b.v; });
    std::string text = header + '\n';
    for (const auto& r : found) text += r.line + '\n';
    io::write_file(dir + "/rate_search.csv", text);
  }
  std::ostringstream js;
  report::JsonWriter w(js);
  w.begin_object().key("keys").begin_array();
  for (const std::string& key : q.keys) w.value(key);
  w.end_array().field("units", q.units);
  w.field("criterion", "the largest value whose run completes with no time in valve saturation (time_in_saturation_s = 0)");
  w.field("from", q.from).field("to", q.to).field("tolerance", q.tolerance).field("interrupted", interrupted_any.load());
  w.key("cases").begin_array();
  for (std::size_t k = 0; k < spec.cases.size(); ++k) {
    const SlewRateAnswer& a = answers[k];
    w.begin_object().field("case", static_cast<long>(k));
    w.key("values").begin_object();
    for (std::size_t j = 0; j < spec.keys.size(); ++j) w.field(spec.keys[j], spec.cases[k][j]);
    w.end_object();
    w.key("largest_unsaturated");
    if (a.lo) w.value(*a.lo);
    else w.null();
    w.key("bracket");
    if (a.lo && a.hi) w.begin_array().value(*a.lo).value(*a.hi).end_array();
    else w.null();
    w.field("status", a.status.empty() ? std::string("not_run") : a.status).field("runs", static_cast<long>(a.runs));
    if (a.failed_at) w.field("failed_at", *a.failed_at);
    w.end_object();
  }
  w.end_array().end_object();
  js << '\n';
  io::write_file(dir + "/slew.json", js.str());
  out.runs = runs.load();
  out.interrupted = interrupted_any.load();
  out.answers = std::move(answers);
  return out;
}

std::size_t check_results_table(const std::string& path, const std::string& text, std::size_t n_keys, long cases) {
  std::string header;
  return read_results(path, text, &header, nullptr, n_keys, cases, nullptr).size();
}

void merge_studies(const std::vector<std::string>& dirs, const std::string& out) {
  if (dirs.empty()) throw std::invalid_argument("study merge: no shard folders");
  std::string sjson, header, first_header;
  long cases = 0;
  std::size_t n_keys = 0;
  std::map<long, std::pair<std::string, std::string>> rows;  // case -> {line, folder}
  for (const auto& d : dirs) {
    const std::string sj = d + "/study.json", rc = d + "/results.csv";
    if (!io::path_exists(sj) || !io::path_exists(rc))
      throw input::InputError(d, 0, "", "no study.json and results.csv (not a study's folder)");
    std::string j;
    const auto fields = read_study_json(sj, &j);
    if (sjson.empty()) {
      sjson = j;
      const auto c = fields.find("cases");
      long long n = 0;
      try {
        if (c == fields.end() || c->second.kind != report::JsonField::Kind::Number) throw io::ParseError("");
        n = io::parse_integer(c->second.text, 1, kMaxStudyCases, "cases");
      } catch (const io::ParseError&) {
        throw input::InputError(sj, c == fields.end() ? 0 : c->second.line, "cases",
                                "expected the study's case count, an integer from 1 to " + std::to_string(kMaxStudyCases) +
                                    (c == fields.end() ? std::string(", and there is none") : ", got '" + io::printable(c->second.text, 30) + "'"));
      }
      cases = static_cast<long>(n);
      const auto k = fields.find("keys");
      if (k == fields.end() || k->second.kind != report::JsonField::Kind::Array)
        throw input::InputError(sj, 0, "keys", "expected the list of the study's varied keys");
      n_keys = k->second.elements.size();
    } else if (j != sjson) {
      throw input::InputError(sj, 0, "", "a different study from " + dirs.front() + "/study.json");
    }
    const std::map<long, TableRow> got = read_results(rc, io::read_input_file(rc, "results table", io::kMaxResultsFileBytes), &header,
                                                      first_header.empty() ? nullptr : &first_header, n_keys, cases, nullptr);
    if (first_header.empty()) first_header = header;
    for (const auto& [k, row] : got) {
      const auto [it, fresh] = rows.emplace(k, std::make_pair(row.line, d));
      if (!fresh)
        throw input::InputError(rc, row.line_no, "case", "case " + std::to_string(k) + " is also in " + it->second.second + " (shards overlap)");
    }
  }
  std::vector<long> missing;
  for (long k = 0; k < cases && missing.size() <= 10; ++k)
    if (!rows.count(k)) missing.push_back(k);
  if (!missing.empty()) {
    const long n_missing = cases - static_cast<long>(rows.size());
    std::string list;
    for (std::size_t i = 0; i < std::min<std::size_t>(missing.size(), 10); ++i) list += (i ? ", " : "") + std::to_string(missing[i]);
    throw std::runtime_error("study merge: " + std::to_string(n_missing) + " of " + std::to_string(cases) + " cases have no row (" + list +
                             (n_missing > 10 ? ", ..." : "") + "): a shard is missing or unfinished");
  }
  io::make_directories(out);
  const FolderLock lock(out);
  io::write_file(out + "/study.json", sjson);
  io::OutputFile csv(out + "/results.csv");
  csv << first_header << '\n';
  for (const auto& [k, line] : rows) csv << line.first << '\n';
  csv.close();
}

}  // namespace antservo::studies

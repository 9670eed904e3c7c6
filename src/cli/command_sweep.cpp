// antservo sweep: a one-key study (studies/study.hpp) from the command line. The
// scenario over a range of one key's values (e.g. the countertorque pressure), or
// over the product of several (--vary once per key, the last fastest): the same
// results.csv, study.json and study.svg as `antservo study`, and the study file it
// ran (DIR/sweep-study.yaml), so that `antservo study` repeats it, shards it or
// sends it to Slurm.
#include <unistd.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <thread>

#include "cli/arguments.hpp"
#include "cli/machine_arguments.hpp"
#include "cli/commands.hpp"
#include "io/output_file.hpp"
#include "io/text.hpp"
#include "report/json_writer.hpp"
#include "simulation/scenario.hpp"
#include "studies/study.hpp"
#include "studies/study_report.hpp"

namespace antservo::cli {

namespace fs = std::filesystem;

namespace {
const char* const kHelp =
    "usage: antservo sweep SCENARIO.yaml --vary KEY=FROM:TO:COUNT [--vary ...] [--log] [--jobs N]\n"
    "                      [--set KEY=VALUE]... [--out DIR] [--integrator cvode|simbody-rkm|simbody-cpodes]\n\n"
    "A one-key study (see antservo study --help): runs the scenario COUNT times (2 to 1000)\n"
    "with KEY (any scenario key, dotted as for --set, in the scenario's units: e.g.\n"
    "machine.countertorque_pressure in psi) set to COUNT values from FROM to TO, evenly\n"
    "spaced (--log: logarithmically). Several --vary: the product of their values, the\n"
    "last fastest (at most 100000 cases). Writes to DIR (default out/<scenario name>-sweep):\n"
    "  sweep-study.yaml  the study file this sweep is (antservo study repeats it, shards\n"
    "                    it, or submits it to Slurm)\n"
    "  results.csv       one row per case: case, the key, completed, reason, every scalar\n"
    "                    of the run's summary (first_backlash_opening_s, backlash_openings,\n"
    "                    peak_encoder_error_mdeg, ...), wall_time_s\n"
    "  study.json        the study, the tool version, the model files' hashes\n"
    "  study.svg         each metric against the (first) key\n"
    "--jobs N runs N cases at once (default: the core count); the table is the same.\n"
    "A run that fails keeps its row (completed 0, with its reason) and the sweep goes on;\n"
    "exit 1 then.\n";

/// A YAML single-quoted scalar (a quote doubled).
std::string yaml_quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("''") : std::string(1, c);
  return q + "'";
}

/// Most runs of one --vary (each a whole simulation).
constexpr long kMaxSweepRuns = 1000;

/// One --vary as a study grid entry: `KEY: {from: F, to: T, count: N, spacing: S}`.
std::string grid_entry(const std::string& text, bool log) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) throw UsageError("--vary expects KEY=FROM:TO:COUNT, got '" + io::printable(text) + "'");
  const std::string key = text.substr(0, eq);
  if (const std::string problem = io::text_problem(key); !problem.empty()) throw UsageError("--vary: the key has " + problem);
  for (char c : key)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.'))
      throw UsageError("--vary: a key is letters, digits, _ and dots, got '" + io::printable(key) + "'");
  io::Range v;
  try {
    v = io::parse_range(text.substr(eq + 1), 2, kMaxSweepRuns, "--vary");
  } catch (const io::ParseError& e) {
    throw UsageError(e.what());
  }
  if (log && !(v.from > 0.0 && v.to > 0.0)) throw UsageError("--log needs positive FROM and TO");
  std::ostringstream o;
  o << "  " << key << ": {from: " << report::JsonWriter::number(v.from) << ", to: " << report::JsonWriter::number(v.to)
    << ", count: " << v.count << ", spacing: " << (log ? "log" : "linear") << "}\n";
  return o.str();
}
}  // namespace

int run_sweep(int argc, char** argv) {
  const Arguments args = parse(argc, argv, 2, {"--set", "--out", "--vary", "--integrator", "--jobs"}, {"--log"});
  if (args.help) {
    std::cout << kHelp;
    return kExitOk;
  }
  if (args.positional.size() != 1) throw UsageError("expected one SCENARIO.yaml");
  if (!args.has("--vary")) throw UsageError("--vary KEY=FROM:TO:COUNT is required");
  const bool log = args.flags.count("--log") > 0;
  std::string grid;
  for (const std::string& v : args.all("--vary")) grid += grid_entry(v, log);
  std::vector<input::Override> overrides = set_overrides(args);
  if (const std::optional<simulation::Integrator> integrator = integrator_option(args))
    overrides.push_back({"integrator", args.single("--integrator", "")});
  // The scenario as given first: a missing file or a bad key fails here, before any run.
  const std::string scenario = fs::absolute(args.positional[0]).lexically_normal().string();
  const simulation::Scenario sc = simulation::load_scenario(scenario, overrides);
  const std::string dir = output_path_option(args, "--out", "out/" + sc.name + "-sweep");
  make_directories(dir);
  std::ostringstream text;
  text << "# antservo sweep " << io::printable(args.positional[0]) << ": a one-key study (antservo study repeats it)\n"
       << "description: sweep of " << sc.name << "\n"
       << "scenario: " << yaml_quoted(scenario) << "\n"
       << "grid:\n" << grid;
  if (!overrides.empty()) {
    text << "set:\n";
    for (const auto& o : overrides) text << "  " << yaml_quoted(o.key) << ": " << yaml_quoted(o.value) << "\n";
  }
  const std::string study_file = dir + "/sweep-study.yaml";
  {
    io::OutputFile f(study_file);
    f << text.str();
    f.close();
  }
  const studies::StudySpec spec = studies::load_study(study_file);
  // The key's values load before any run: a value the scenario rejects fails here.
  for (const auto& row : spec.cases) {
    std::vector<input::Override> o = spec.base;
    for (std::size_t j = 0; j < spec.keys.size(); ++j) o.push_back({spec.keys[j], row[j]});
    (void)simulation::load_scenario(spec.scenario, o);
  }
  studies::StudyOptions opt;
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  opt.jobs = args.get_int("--jobs", cores, 1, 256);
  opt.out = dir;
  const InterruptGuard interrupt;  // Ctrl-C stops the runs in progress; the rows so far are kept
  opt.stop = interrupt.flag();
  const bool tty = isatty(fileno(stderr)) != 0;  // a progress line for a person watching, not for a log
  opt.progress = [&](long done, long total, long k, bool ok) {
    if (tty) std::fprintf(stderr, "\rrun %ld/%ld done (case %ld %s)   ", done, total, k, ok ? "ok" : "FAILED");
  };
  std::printf("%s: %zu runs over %s\n", sc.name.c_str(), spec.cases.size(), [&] {
    std::string k;
    for (const auto& key : spec.keys) k += (k.empty() ? "" : " x ") + key;
    return k;
  }().c_str());
  const studies::StudyOutcome r = studies::run_study(spec, opt);
  if (tty) std::fprintf(stderr, "\n");
  if (!r.interrupted) studies::write_study_outputs(dir);
  // The table a person reads: the key and the headline figures of each run.
  const studies::StudyTable t = studies::read_study_table(dir);
  std::printf("%-14s %9s %14s %9s %14s %14s %10s\n", "value", "completed", "first open, s", "openings", "peak enc mdeg",
              "peak ac mdeg", "peak psig");
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    auto num = [&](const char* name, const char* fmt) {
      char b[40];
      const double v = t.number(i, name);
      if (std::isnan(v)) return std::string("-");
      std::snprintf(b, sizeof b, fmt, v);
      return std::string(b);
    };
    std::printf("%-14s %9s %14s %9s %14s %14s %10s\n", t.rows[i][t.column(spec.keys[0])].c_str(),
                t.number(i, "completed") == 1.0 ? "yes" : "NO", num("first_backlash_opening_s", "%.3f").c_str(),
                num("backlash_openings", "%.0f").c_str(), num("peak_encoder_error_mdeg", "%.4g").c_str(),
                num("peak_autocollimator_error_mdeg", "%.4g").c_str(), num("peak_pressure_psig", "%.0f").c_str());
  }
  const std::string interrupted = r.interrupted ? " (interrupted: antservo study " + study_file + " --resume goes on)" : "";
  const std::string chart = r.interrupted ? "" : ", " + dir + "/study.svg";
  std::printf("%ld runs: %ld failed%s\nwritten: %s, %s/results.csv, %s/study.json%s\n", r.cases, r.failed, interrupted.c_str(),
              study_file.c_str(), dir.c_str(), dir.c_str(), chart.c_str());
  return r.failed > 0 || r.interrupted ? kExitFailure : kExitOk;
}

}  // namespace antservo::cli

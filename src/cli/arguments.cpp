#include "cli/arguments.hpp"

#include <sys/stat.h>

#include <cmath>
#include <csignal>
#include <cstdlib>
#include <iostream>

#include "io/output_file.hpp"
#include "io/text.hpp"
#include "model/model_loader.hpp"
#include "report/gnuplot.hpp"

namespace antservo::cli {

const char* const kModelOptionsHelp =
    "  MODEL.yaml           a model file, or a built-in model name: dsn64m-azimuth,\n"
    "                       dsn64m-elevation, dsn70m-azimuth, dsn70m-elevation\n"
    "  --modes N            structure modes to keep, 1..listed (default: all listed);\n"
    "                       dropped modal inertia goes to J_B, dropped a_i to a0\n"
    "  --damping Z          modal damping ratio (default: the file's structural_damping;\n"
    "                       the report ran 0, its best estimate is 0.003)\n"
    "  --set KEY=VALUE      override a model-file key before validation (repeatable);\n"
    "                       KEY is a top-level key or dotted (rate_loop.K_r), VALUE is\n"
    "                       YAML: --set mode_frequencies=[14.791,17.693,21.74,21.8,25.6]\n";

std::string Arguments::get(const std::string& opt, const std::string& fallback) const {
  auto range = options.equal_range(opt);
  if (range.first == range.second) return fallback;
  auto last = range.second;
  --last;
  return last->second;
}

std::vector<std::string> Arguments::all(const std::string& opt) const {
  std::vector<std::string> v;
  for (auto [it, end] = options.equal_range(opt); it != end; ++it) v.push_back(it->second);
  return v;
}

int Arguments::get_int(const std::string& opt, int fallback, int min, int max) const {
  if (!has(opt)) return fallback;
  try {
    return static_cast<int>(io::parse_integer(get(opt, ""), min, max, opt));
  } catch (const io::ParseError& e) {
    throw UsageError(e.what());
  }
}

double Arguments::get_double(const std::string& opt, double fallback) const {
  if (!has(opt)) return fallback;
  try {
    return io::parse_finite(get(opt, ""), opt);
  } catch (const io::ParseError& e) {
    throw UsageError(e.what());
  }
}

std::string Arguments::single(const std::string& opt, const std::string& fallback) const {
  if (options.count(opt) > 1) throw UsageError(opt + " given " + std::to_string(options.count(opt)) + " times; it takes one value");
  return get(opt, fallback);
}

std::string output_path_option(const Arguments& args, const std::string& flag, const std::string& fallback) {
  const std::string path = args.single(flag, fallback);
  if (path.empty()) throw UsageError(flag + " expects a path, got nothing");
  if (const std::string problem = io::text_problem(path); !problem.empty())
    throw UsageError(flag + ": the path has " + problem);
  return path;
}

Arguments parse(int argc, char** argv, int first, const std::set<std::string>& valued,
                const std::set<std::string>& flags) {
  Arguments a;
  for (int i = first; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") {
      a.help = true;
      continue;
    }
    if (arg.size() > 2 && arg.compare(0, 2, "--") == 0) {
      std::string name = arg, value;
      bool inline_value = false;
      if (auto eq = arg.find('='); eq != std::string::npos) {
        name = arg.substr(0, eq);
        value = arg.substr(eq + 1);
        inline_value = true;
      }
      if (flags.count(name)) {
        if (inline_value) throw UsageError(name + " takes no value");
        a.flags.insert(name);
      } else if (valued.count(name)) {
        if (!inline_value) {
          if (i + 1 >= argc) throw UsageError(name + " needs a value");
          value = argv[++i];
        }
        a.options.emplace(name, value);
      } else {
        throw UsageError("unknown option " + name);
      }
      continue;
    }
    a.positional.push_back(arg);
  }
  return a;
}

std::vector<input::Override> set_overrides(const Arguments& args) {
  std::vector<input::Override> overrides;
  for (const auto& s : args.all("--set")) {
    try {
      overrides.push_back(input::parse_override(s));
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what());
    }
  }
  return overrides;
}

ModelSelection select_model(const Arguments& args) {
  if (args.positional.empty()) throw UsageError("missing MODEL.yaml (a model file or a built-in model name)");
  if (args.positional.size() > 1) throw UsageError("unexpected argument '" + args.positional[1] + "'");
  const std::vector<input::Override> overrides = set_overrides(args);
  ModelSelection sel;
  sel.options.modes = args.get_int("--modes", -1, 1, model::kMaxModes);
  if (args.has("--damping")) {
    const double z = args.get_double("--damping", 0.0);
    if (z < 0.0 || z >= 1.0) throw UsageError("--damping expects a damping ratio in [0, 1), got " + args.get("--damping", ""));
    sel.options.damping = z;
  }
  model::LoadRequest req;
  req.modes = sel.options.modes;
  sel.model = model::load_model(args.positional[0], overrides, req);
  return sel;
}

namespace {
std::atomic<bool> g_interrupted{false};
// The first signal asks for a stop; a second one, while the stop is under way,
// takes the default action (the process ends).
extern "C" void on_interrupt(int sig) {
  if (g_interrupted.exchange(true)) {
    std::signal(sig, SIG_DFL);
    std::raise(sig);
  }
}
}  // namespace

InterruptGuard::InterruptGuard() {
  g_interrupted.store(false);
  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);
}
InterruptGuard::~InterruptGuard() {
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
}
const std::atomic<bool>* InterruptGuard::flag() const { return &g_interrupted; }

void make_directories(const std::string& dir) { io::make_directories(dir); }

std::string plot_option(const Arguments& args, const std::string& flag) {
  if (!args.has(flag)) return "";
  const std::string path = output_path_option(args, flag, "");
  try {
    report::terminal_for(path, 1, 1);
  } catch (const report::PlotError& e) {
    throw UsageError(flag + ": " + e.what());
  }
  return path;
}

int write_plot(const char* command, const char* what, const std::string& path, const std::function<void()>& write) {
  try {
    write();
  } catch (const report::PlotError& e) {
    std::cerr << "antservo " << command << ": " << e.what() << "\n";
    return kExitFailure;
  }
  std::cerr << "antservo " << command << ": " << what << " written to " << path << "\n";
  return kExitOk;
}

}  // namespace antservo::cli

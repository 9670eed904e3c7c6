#pragma once
// Command-line parsing shared by the antservo commands.
#include <atomic>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "linear/lumped_axis.hpp"
#include "model/axis_model.hpp"
#include "input/yaml_util.hpp"

namespace antservo::cli {

/// Exit codes of every command.
enum ExitCode : int {
  kExitOk = 0,
  kExitFailure = 1,  ///< the command ran and found a failure (validation failed, plot could not be written)
  kExitUsage = 2,    ///< bad command line
  kExitInput = 3,    ///< an input file is unusable (the message names file, line and key)
};

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Arguments {
  std::vector<std::string> positional;
  std::multimap<std::string, std::string> options;  ///< "--modes" -> "4"
  std::set<std::string> flags;
  bool help = false;

  bool has(const std::string& opt) const { return options.count(opt) > 0; }
  std::string get(const std::string& opt, const std::string& fallback) const;
  std::vector<std::string> all(const std::string& opt) const;
  /// The option as an integer in [min, max] (never wrapped); a UsageError otherwise.
  int get_int(const std::string& opt, int fallback, int min, int max) const;
  double get_double(const std::string& opt, double fallback) const;  ///< finite, or a UsageError
  /// The option's value when given at most once; twice is a UsageError (not the last silently).
  std::string single(const std::string& opt, const std::string& fallback) const;
};

/// Parses argv[first..]: "--opt value" or "--opt=value" for `valued`, bare `flags`,
/// "-h"/"--help". Throws UsageError for unknown options or missing values.
Arguments parse(int argc, char** argv, int first, const std::set<std::string>& valued,
                const std::set<std::string>& flags = {});

/// The `--set KEY=VALUE` options as overrides; a malformed one is a UsageError.
std::vector<input::Override> set_overrides(const Arguments& args);

/// The model options every model command takes: MODEL.yaml, --modes, --damping, --set.
struct ModelSelection {
  model::AxisModel model;
  linear::LumpedAxisOptions options;
};
ModelSelection select_model(const Arguments& args);
extern const char* const kModelOptionsHelp;

/// Creates `dir` and its missing parents (an existing one is fine); io::WriteError
/// when it cannot.
void make_directories(const std::string& dir);

/// An output path option (--out, --plot): given once, non-empty, without control
/// characters (they would reach the plot script); `fallback` when absent.
std::string output_path_option(const Arguments& args, const std::string& flag, const std::string& fallback);

/// A stop flag raised by SIGINT and SIGTERM while the guard lives (the default
/// handlers are restored after): long runs stop after the row in progress and still
/// write what they computed. A second signal ends the process at once.
class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;
  const std::atomic<bool>* flag() const;
};

/// The value of a plot option (--plot, --bode): empty when absent; a name not ending
/// in .svg or .png is a UsageError, raised before any work is done.
std::string plot_option(const Arguments& args, const std::string& flag);
/// Runs `write` (a report::write_*_plot call) and says on stderr what was written,
/// or why not: kExitOk, or kExitFailure when gnuplot is missing or fails.
int write_plot(const char* command, const char* what, const std::string& path, const std::function<void()>& write);

}  // namespace antservo::cli

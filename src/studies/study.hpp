#pragma once
// A study: one scenario run over a set of cases (a grid of any number of keys, or
// an explicit list), one row of results per case. `antservo study` runs it on the
// local cores (--jobs), a shard of it (--shard K/N, for a batch engine), resumes
// it, and merges shards (study merge); src/cli/command_study.cpp also submits it to
// Slurm. The results table is the same, byte for byte (wall-clock columns aside),
// however it was computed.
//
// Study file (YAML; paths relative to the study file):
//   scenario: ../scenarios/wind-ramp-70m-azimuth-ct1000psi.yaml
//   kind: grid                      # optional: grid (default), countertorque or slew (derived columns)
//   grid:                           # the cases are the product, the last key fastest
//     machine.countertorque_pressure: [250, 1000, 2000]
//     damping: {from: 0.001, to: 0.01, count: 3, spacing: log}   # or linear
//   # cases: [{machine.countertorque_pressure: 500, damping: 0.003}, ...]   instead of grid
//   set: {duration: 20}             # optional: overrides for every case
#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "input/yaml_util.hpp"

namespace antservo::studies {

/// Most cases of one study: a bounded table, whatever the grid says.
constexpr long kMaxStudyCases = 100000;

struct StudySpec {
  std::string file;      ///< the study file as given
  std::string text;      ///< its contents (copied into study.json)
  std::string scenario;  ///< the scenario file, resolved against the study file's folder
  std::string kind = "grid";
  std::vector<std::string> keys;                 ///< the varied keys, in column order
  std::vector<std::vector<std::string>> cases;   ///< per case, one YAML scalar per key
  std::vector<input::Override> base;             ///< the study's `set:` and the command line's --set
  /// The settings of summary.json's "drive" and "position_loop" blocks as columns
  /// ("drive.supply_pressure_psig", "position_loop.kp_1_s", ...): their values, from
  /// the first case's scenario (the sources stay in summary.json and --describe).
  std::vector<std::string> setting_columns;
  /// SHA-256 of the first case's tabulated profiles (kind: table command and wind,
  /// their times and values): a table file's contents define the cases too.
  std::string tables_sha256;
  /// kind: slew's `search:` block: per case, the largest value of `key` (the
  /// trajectory's slew rate by default) whose run never saturates the valve, found by
  /// bisection (search_slew_rates).
  struct RateSearch {
    bool enabled = false;
    /// the key searched, or keys set to the same value (the trajectory's rate and the
    /// loop's rate limit together: the rate the axis slews at)
    std::vector<std::string> keys{"command.max_rate"};
    std::string units = "deg/s";
    double from = 0.0, to = 0.0;  ///< the range searched, 0 < from < to
    double tolerance = 0.02;      ///< the bracket's relative width
  } search;
};

/// A study file's `scenario` key, resolved against the study file's folder.
std::string study_scenario(const input::Document& doc, const std::string& path);
/// A study file's `set:` block as overrides (scalars only), then `overrides` (--set).
std::vector<input::Override> study_overrides(const input::Document& doc, const std::vector<input::Override>& overrides);

/// Reads and checks a study file: every rejection an InputError with the file, line
/// and key. `overrides` (--set) are applied to every case after the study's own `set:`.
StudySpec load_study(const std::string& path, const std::vector<input::Override>& overrides = {});
/// The same from the study's text; `path` names it in messages and its folder is where
/// the scenario is looked for.
StudySpec parse_study(const std::string& text, const std::string& path, const std::vector<input::Override>& overrides = {});

struct StudyOptions {
  std::string out;          ///< the output folder (created)
  int jobs = 1;             ///< parallel threads
  int shard = 1, shards = 1;  ///< run the cases k with k % shards == shard - 1 (1-based shard)
  /// Keep the rows DIR/results.csv already holds (refused when DIR/study.json says
  /// they are of another study: another study file, scenario, model, set: or --set,
  /// grid or table): completed cases are kept, interrupted and failed ones re-run.
  bool resume = false;
  bool keep_failed = false;  ///< with resume: keep failed rows too (they count as failed)
  const std::atomic<bool>* stop = nullptr;  ///< set (e.g. by Ctrl-C): no new case starts, running ones stop
  /// Called after each case (from the worker thread, serialized): done, total, case index, completed.
  std::function<void(long, long, long, bool)> progress;
};

struct StudyOutcome {
  long cases = 0;    ///< in this shard
  long ran = 0, skipped = 0, failed = 0;  ///< failed: cases run now that failed, and failed rows kept
  long kept_failed = 0;                   ///< of the skipped, rows kept with completed 0 (keep_failed)
  bool interrupted = false;
};

/// The results table's header: case, the keys, completed, reason, then every scalar
/// of a run's summary (dotted names as in summary.json), the drive and position-loop
/// settings (setting_columns), the integrator's counts, wall-clock columns last.
std::vector<std::string> results_header(const StudySpec& spec);

/// Runs the cases of the shard and writes OUT/results.csv (rows in case order, each
/// flushed as soon as the ones before it are done; a resumed table is rewritten in
/// case order at the end) and OUT/study.json. A case that fails (its scenario
/// rejects the values, or the run stops) is a row with completed 0 and the reason;
/// the others run on. A case stopped by options.stop has no row (a resume runs it).
/// The folder is locked (OUT/.lock) while the study writes; a folder that holds
/// another shard's rows of the same study is refused. The first failed write stops
/// the study (WriteError, with what results.csv kept).
StudyOutcome run_study(const StudySpec& spec, const StudyOptions& options);

/// Joins the results of shards (folders of run_study) into OUT: the table a single
/// run gives, study.json as a single run writes it. Throws input::InputError (the
/// file and line) when a folder's study.json or results.csv is unusable, of another
/// study, or overlaps another shard, and std::runtime_error when cases are missing.
void merge_studies(const std::vector<std::string>& dirs, const std::string& out);

/// The key a kind: countertorque study varies.
constexpr const char* kCountertorqueKey = "machine.countertorque_pressure";

struct ThresholdSearchOptions {
  double tolerance_psi = 5.0;         ///< the bracket's width at most max(this, tolerance_fraction x P_ct)
  double tolerance_fraction = 0.01;
  int max_runs_per_group = 20;
  int jobs = 1;                       ///< groups searched at once
  const std::atomic<bool>* stop = nullptr;
};

/// The countertorque study's threshold found by search, not read off the grid
/// (issue 20): for each group (the other keys' values) of a whole study's
/// DIR/results.csv, the smallest P_ct from which no mesh opens is bracketed by the
/// grid and bisected (runs of the same scenario) until the bracket is at most
/// max(tolerance_psi, tolerance_fraction x P_ct) wide. The runs' rows (the results
/// table's columns, "search" in the case column) go to DIR/search.csv, which the
/// report reads with results.csv (countertorque.json's smallest_closed_psi and its
/// bracket). A group closed from the grid's lowest P_ct on, or never closed, is not
/// searched. Returns the runs made. Nothing for another kind.
long search_countertorque_thresholds(const StudySpec& spec, const std::string& dir, const ThresholdSearchOptions& options);

/// The slew study's rate answer (issue 20), found by search: for each case (its grid
/// values), the largest value of `spec.search.keys` in [from, to] whose run completes with no
/// time in valve saturation, bisected in log space until hi/lo - 1 <= tolerance.
/// Statuses: "bracketed" (lo unsaturated, hi saturated), "above_range" (unsaturated
/// at `to`), "saturated_throughout" (saturated at `from`), "failed" (a run that did
/// not complete, at an end or inside: the search stops there, `failed_at` names it and
/// largest_unsaturated is the largest unsaturated value seen), "interrupted". The runs' rows (the results columns with the search key
/// added, "search" in the case column) go to DIR/rate_search.csv and the answers to
/// DIR/slew.json ({"keys", "units", "criterion", "tolerance", "cases": [{"values",
/// "largest_unsaturated", "bracket", "status", "runs"}]}). Nothing without a search
/// block.
struct SlewRateAnswer {
  std::optional<double> lo, hi;  ///< the bracket: no saturation at lo, saturation at hi
  /// bracketed, above_range, saturated_throughout, failed (a run did not complete:
  /// lo is then the largest unsaturated value seen, hi unset), interrupted (partly
  /// searched); empty: not run
  std::string status;
  std::optional<double> failed_at;  ///< the value whose run did not complete
  int runs = 0;
};
struct SlewSearchResult {
  long runs = 0;
  bool interrupted = false;
  std::vector<SlewRateAnswer> answers;  ///< by case
};
SlewSearchResult search_slew_rates(const StudySpec& spec, const std::string& dir, const ThresholdSearchOptions& options);

/// Checks the text of a results table (`path` names it) as --resume and merge do:
/// the header's field count in every row, case numbers in [0, cases) once each,
/// completed 0 or 1, numbers where numbers go (after the `n_keys` key columns and
/// the reason). Returns the number of rows; a problem is an input::InputError
/// naming the file, the line and the column.
std::size_t check_results_table(const std::string& path, const std::string& text, std::size_t n_keys, long cases);

/// The study.json text of a study (the study, the tool version, the scenario's and
/// the model's SHA-256, the keys, the case count, and the SHA-256 of each part that
/// defines the cases with definition_sha256 over them all).
std::string study_json(const StudySpec& spec);

}  // namespace antservo::studies

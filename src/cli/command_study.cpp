// antservo study: one scenario over a grid or a list of cases, on the local cores,
// as a shard of a batch, resumed, merged, or submitted to Slurm (studies/study.hpp).
#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <cctype>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <thread>

#include "cli/arguments.hpp"
#include "cli/commands.hpp"
#include "cli/slurm_scripts.hpp"
#include "io/output_file.hpp"
#include "io/text.hpp"
#include "input/yaml_util.hpp"
#include "report/json_writer.hpp"
#include "studies/envelope.hpp"
#include "studies/study.hpp"
#include "studies/study_report.hpp"

extern char** environ;

namespace antservo::cli {

namespace fs = std::filesystem;

namespace {
const char* const kHelp =
    "usage: antservo study STUDY.yaml [--jobs N] [--shard K/N] [--resume] [--out DIR] [--set KEY=VALUE]...\n"
    "       antservo study STUDY.yaml --slurm [--shards N] [--partition P] [--wait] --out DIR\n"
    "       antservo study merge DIR... --out DIR\n\n"
    "Runs one scenario over the cases of a study file (config/studies/*.yaml): a grid\n"
    "of any number of keys (the product, the last key fastest; a list of values or\n"
    "{from, to, count, spacing: linear|log}) or an explicit list of cases, and writes\n"
    "to DIR (default out/<study file name>):\n"
    "  results.csv   one row per case in case order: case, each varied key, completed,\n"
    "                reason, end_time_s, every scalar of the run's summary.json (dotted\n"
    "                names), the integrator's counts, wall_time_s (the only column that\n"
    "                differs between runs: the rest is the same for any --jobs or sharding)\n"
    "  study.json    the study file, the tool version, the scenario's and the model's\n"
    "                SHA-256, the keys and the case count\n"
    "  study.svg     the study's charts (a whole study, not a shard): each metric against\n"
    "                the first key, a curve per combination of the others\n"
    "  countertorque.json  (kind: countertorque) the smallest P_ct that keeps every mesh\n"
    "                closed per gust level and clearance, the hand value, the recommendation\n"
    "antservo report DIR writes DIR/report.html from these.\n"
    "A failed case is a row with completed 0 and its reason, and the others run on\n"
    "(exit 1 then). Ctrl-C or SIGTERM (Slurm's time limit, scancel) stops the cases in\n"
    "progress: they get no row, the rows written are kept and --resume runs the rest.\n"
    "The folder is locked while a study writes into it (DIR/.lock); every file is\n"
    "written beside its name and renamed into place, never through a link.\n\n"
    "options:\n"
    "  --jobs N        parallel threads (default: the core count)\n"
    "  --shard K/N     run the cases k with k mod N = K-1 only (for a batch engine)\n"
    "  --resume        keep the completed rows DIR/results.csv holds and run the other\n"
    "                  cases (the interrupted and the failed); refused when DIR/study.json\n"
    "                  says the rows are of another study (study file, scenario, model,\n"
    "                  set:, --set, grid or table changed) or a row is damaged (exit 3)\n"
    "  --keep-failed   with --resume: keep failed rows too (the exit status stays 1)\n"
    "  --set KEY=VALUE override a scenario key in every case\n"
    "  --slurm         write and submit (sbatch from PATH) a job array whose tasks are the\n"
    "                  shards (DIR/shard-K) and a dependent job that merges them into\n"
    "                  DIR/results.csv; --shards N (default 4), --partition P, --wait to\n"
    "                  block until the merge has ended (exit 1 if any task failed)\n"
    "  merge DIR...    join shard folders into the table a single run gives\n";

/// The path of this executable (for the batch scripts).
std::string self_path() {
  char buf[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) throw std::runtime_error("cannot read /proc/self/exe (the path of antservo, for the batch scripts)");
  buf[n] = '\0';
  return buf;
}

/// Runs a program with `argv` (no shell: every argument is passed as it is) and
/// returns its standard output; its standard error goes to `*err`.
std::string run_capture(const std::vector<std::string>& argv, int* status, std::string* err) {
  int out_pipe[2], err_pipe[2];
  if (::pipe2(out_pipe, O_CLOEXEC) != 0) throw std::runtime_error("cannot run " + argv[0] + ": " + std::strerror(errno));
  if (::pipe2(err_pipe, O_CLOEXEC) != 0) {
    ::close(out_pipe[0]);
    ::close(out_pipe[1]);
    throw std::runtime_error("cannot run " + argv[0] + ": " + std::strerror(errno));
  }
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, out_pipe[1], 1);
  posix_spawn_file_actions_adddup2(&fa, err_pipe[1], 2);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, argv[0].c_str(), &fa, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  ::close(out_pipe[1]);
  ::close(err_pipe[1]);
  if (rc != 0) {
    ::close(out_pipe[0]);
    ::close(err_pipe[0]);
    throw std::runtime_error("cannot run " + argv[0] + " (is it on PATH?): " + std::strerror(rc));
  }
  // both pipes read together (poll), so neither fills while the other is read; bounded
  std::string out;
  err->clear();
  pollfd fds[2] = {{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}};
  int open_fds = 2;
  char buf[4096];
  while (open_fds > 0) {
    if (::poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      const ssize_t n = ::read(fds[i].fd, buf, sizeof buf);
      if (n > 0) {
        std::string& dst = i == 0 ? out : *err;
        if (dst.size() < (1u << 20)) dst.append(buf, static_cast<std::size_t>(n));
      } else if (n == 0 || errno != EINTR) {
        ::close(fds[i].fd);
        fds[i].fd = -1;
        --open_fds;
      }
    }
  }
  int wstatus = 0;
  while (::waitpid(pid, &wstatus, 0) < 0 && errno == EINTR) {
  }
  *status = WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : 128 + (WIFSIGNALED(wstatus) ? WTERMSIG(wstatus) : 0);
  return out;
}

int run_slurm(const Arguments& args, const studies::StudySpec& spec) {
  if (!args.has("--out")) throw UsageError("--slurm needs --out DIR (a folder every node sees)");
  const int shards = args.get_int("--shards", 4, 1, 10000);
  const std::string partition = args.single("--partition", "");
  if (args.has("--partition"))
    if (const std::string problem = partition_problem(partition); !problem.empty()) throw UsageError("--partition " + problem);
  const std::string dir = fs::absolute(output_path_option(args, "--out", "")).lexically_normal().string();
  make_directories(dir + "/slurm");
  SlurmScriptInputs in;
  in.dir = dir;
  in.exe = self_path();
  in.study = fs::absolute(spec.file).string();
  in.shards = shards;
  for (const auto& o : set_overrides(args)) in.sets.push_back(o.key + "=" + o.value);
  const SlurmScripts scripts = slurm_scripts(in);
  // Every value reaches sbatch as its own argument (no shell, no #SBATCH line to
  // split into words); the scripts hold only quoted values and fixed text.
  std::vector<std::string> common = {"sbatch", "--parsable"};
  if (!partition.empty()) common.push_back("--partition=" + partition);
  io::write_file(dir + "/slurm/task.sh", scripts.task);
  io::write_file(dir + "/slurm/merge.sh", scripts.merge);
  int status = 0;
  std::string err;
  std::vector<std::string> task_cmd = common;
  task_cmd.insert(task_cmd.end(), {"--job-name=antservo-study", "--array=1-" + std::to_string(shards),
                                   "--output=" + slurm_literal(dir) + "/slurm/task-%a.log", dir + "/slurm/task.sh"});
  const std::string array_out = run_capture(task_cmd, &status, &err);
  if (status != 0)
    throw std::runtime_error("sbatch of the task array failed (exit " + std::to_string(status) + "): " + io::printable(array_out + err, 400));
  const std::string array_id = parse_job_id(array_out, err, "task array");
  std::printf("%s: %zu cases in %d shards, task array job %s\n", spec.file.c_str(), spec.cases.size(), shards, array_id.c_str());
  const bool wait = args.flags.count("--wait") > 0;
  std::vector<std::string> merge_cmd = common;
  if (wait) merge_cmd.push_back("--wait");
  merge_cmd.insert(merge_cmd.end(), {"--job-name=antservo-merge", "--dependency=afterany:" + array_id,
                                     "--output=" + slurm_literal(dir) + "/slurm/merge.log", dir + "/slurm/merge.sh"});
  const std::string merge_out = run_capture(merge_cmd, &status, &err);
  if (!wait) {
    if (status != 0)
      throw std::runtime_error("sbatch of the merge job failed (exit " + std::to_string(status) + "): " + io::printable(merge_out + err, 400));
    const std::string merge_id = parse_job_id(merge_out, err, "merge job");
    std::printf("merge job %s (afterany:%s) writes %s/results.csv\n", merge_id.c_str(), array_id.c_str(), dir.c_str());
    return kExitOk;
  }
  if (status != 0) {
    std::fprintf(stderr, "antservo study: the merge job ended with exit %d (see %s/slurm/merge.log and task-*.log)\n", status,
                 dir.c_str());
    return kExitFailure;
  }
  std::printf("merged: %s/results.csv\n", dir.c_str());
  return kExitOk;
}

/// The default output folder's name, out/<the study file's stem>, made one safe
/// name (io::name_problem): a character outside A-Z a-z 0-9 . _ + - becomes '_', and
/// a name that would start with '.' or '-' ("...yaml", "..yaml") gets "study" before
/// it, so the folder is always one component inside out/.
std::string default_folder(const std::string& file) {
  std::string stem = fs::path(file).stem().string();
  for (char& c : stem)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '_' && c != '+' && c != '-') c = '_';
  if (stem.empty() || stem[0] == '.' || stem[0] == '-') stem = "study" + stem;
  if (stem.size() > io::kMaxNameLength) stem.resize(io::kMaxNameLength);
  return stem;
}

/// One line per crossing: the band within the threshold, its lower edge when the
/// smallest steps deviate too (friction).
void print_crossings(const std::vector<studies::EnvelopeCrossing>& crossings, const std::string& units) {
  for (const auto& c : crossings) {
    if (!c.amplitude) {
      std::printf("  %-14s %5.1f %%  not within at any amplitude searched\n", c.output.c_str(), 100.0 * c.threshold);
      continue;
    }
    char lower[64] = "";
    if (c.lower_amplitude) std::snprintf(lower, sizeof lower, " and down to %.4g", *c.lower_amplitude);
    std::printf("  %-14s %5.1f %%  within up to %.4g %s%s%s\n", c.output.c_str(), 100.0 * c.threshold, *c.amplitude, units.c_str(),
                c.above_range ? " (the top of the range searched)" : "", lower);
  }
}

int run_envelope_study(const Arguments& args) {
  if (args.has("--shard") || args.flags.count("--resume") || args.flags.count("--slurm"))
    throw UsageError("kind: envelope runs whole (its bisection needs every amplitude before it): no --shard, --resume or --slurm");
  const studies::EnvelopeSpec spec = studies::load_envelope(args.positional[0], set_overrides(args));
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int jobs = args.get_int("--jobs", cores, 1, 256);
  const std::string out = output_path_option(args, "--out", "out/" + default_folder(spec.file));
  make_directories(out);
  std::printf("%s: envelope of %s, %s %s from %g to %g (%d ladder points), %d jobs\n", spec.file.c_str(), spec.scenario.c_str(),
              spec.input.c_str(), spec.key.c_str(), spec.from, spec.to, spec.ladder, jobs);
  const studies::EnvelopeResult r = studies::run_envelope(spec, out, jobs);
  studies::write_study_outputs(out);
  long failed = 0;
  for (const auto& p : r.points) failed += p.completed ? 0 : 1;
  print_crossings(r.crossings, spec.units);
  {
    // the amplitude nonlinearity alone, and the small-amplitude floor by model form
    std::printf("  against the machine's own linearization (the amplitude nonlinearity alone):\n");
    print_crossings(r.by_reference[static_cast<std::size_t>(studies::Reference::Linearization)], spec.units);
    const bool wind = spec.input == "wind_step";
    const std::size_t ri = static_cast<std::size_t>(wind ? studies::Reference::Linearization : studies::Reference::ReportModel);
    const studies::EnvelopePoint* base = nullptr;
    for (const auto& p : r.points)
      if (p.amplitude == r.floor.amplitude) base = &p;
    if (base && base->completed) {
      std::printf("  floor at %g %s against the %s, and its change with each switch at the report's assumption (points of %%):\n",
                  r.floor.amplitude, spec.units.c_str(), wind ? "linearization" : "report's model");
      std::printf("    %-22s %12s %12s %12s   %s\n", "", "tachometer", "encoder", "autocollim.", "(that effect alone: tach, enc, ac)");
      std::printf("    %-22s %12.4f %12.4f %12.4f\n", "floor", 100.0 * base->max_relative[0], 100.0 * base->max_relative[1],
                  100.0 * base->max_relative[2]);
      for (const auto& sw : r.floor.switches) {
        if (!sw.completed) {
          std::printf("    %-22s failed: %s\n", sw.name.c_str(), sw.reason.c_str());
          continue;
        }
        char alone[96] = "(alone: failed)";
        if (sw.alone_completed)
          std::snprintf(alone, sizeof alone, "(%.4f, %.4f, %.4f)", 100.0 * sw.alone[ri][0], 100.0 * sw.alone[ri][1], 100.0 * sw.alone[ri][2]);
        std::printf("    %-22s %+12.4f %+12.4f %+12.4f   %s\n", sw.name.c_str(), 100.0 * sw.change[ri][0], 100.0 * sw.change[ri][1],
                    100.0 * sw.change[ri][2], alone);
      }
      if (r.floor.all_completed)
        std::printf("    %-22s %12.4f %12.4f %12.4f\n", "every switch at once", 100.0 * r.floor.all_report[ri][0],
                    100.0 * r.floor.all_report[ri][1], 100.0 * r.floor.all_report[ri][2]);
    }
  }
  std::printf("%zu amplitudes, %ld failed\nwritten: %s/envelope.json, %s/results.csv, %s/study.svg\n", r.points.size(), failed, out.c_str(),
              out.c_str(), out.c_str());
  return failed > 0 ? kExitFailure : kExitOk;
}

int run_merge(int argc, char** argv) {
  const Arguments args = parse(argc, argv, 3, {"--out"});
  if (args.help) {
    std::cout << kHelp;
    return kExitOk;
  }
  if (args.positional.empty()) throw UsageError("study merge: expected the shard folders");
  if (!args.has("--out")) throw UsageError("study merge: --out DIR is required");
  const std::string out = output_path_option(args, "--out", "");
  studies::merge_studies(args.positional, out);
  studies::write_study_outputs(out);
  std::printf("merged %zu folders: %s/results.csv, %s/study.svg\n", args.positional.size(), out.c_str(), out.c_str());
  return kExitOk;
}
}  // namespace

int run_study(int argc, char** argv) {
  if (argc >= 3 && std::string(argv[2]) == "merge") return run_merge(argc, argv);
  const Arguments args = parse(argc, argv, 2, {"--jobs", "--shard", "--out", "--set", "--shards", "--partition"},
                               {"--resume", "--keep-failed", "--slurm", "--wait"});
  if (args.help) {
    std::cout << kHelp;
    return kExitOk;
  }
  if (args.positional.size() != 1) throw UsageError("expected one STUDY.yaml (or: study merge DIR... --out DIR)");
  {
    const input::Document doc = input::Document::from_file(args.positional[0]);
    if (doc.root().IsMap() && doc.root()["kind"].IsDefined() && doc.root()["kind"].IsScalar() && doc.root()["kind"].Scalar() == "envelope")
      return run_envelope_study(args);
  }
  const studies::StudySpec spec = studies::load_study(args.positional[0], set_overrides(args));
  if (args.flags.count("--slurm")) {
    if (args.has("--shard") || args.has("--jobs")) throw UsageError("--slurm sets the shards itself: no --shard or --jobs");
    return run_slurm(args, spec);
  }
  if (args.has("--shards") || args.has("--partition") || args.flags.count("--wait"))
    throw UsageError("--shards, --partition and --wait go with --slurm");
  studies::StudyOptions opt;
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  opt.jobs = args.get_int("--jobs", cores, 1, 256);
  if (args.has("--shard")) {
    const std::string s = args.single("--shard", "");
    const auto slash = s.find('/');
    long long k = 0, n = 0;
    try {
      if (slash == std::string::npos) throw io::ParseError("no '/'");
      const std::string ks = s.substr(0, slash), ns = s.substr(slash + 1);
      // digits only: no sign, space, fraction or trailing text
      if (ks.empty() || ns.empty() || ks.find_first_not_of("0123456789") != std::string::npos ||
          ns.find_first_not_of("0123456789") != std::string::npos)
        throw io::ParseError("not digits");
      n = io::parse_integer(ns, 1, 100000, "--shard");
      k = io::parse_integer(ks, 1, n, "--shard");
    } catch (const io::ParseError&) {
      throw UsageError("--shard expects K/N with 1 <= K <= N <= 100000 (digits only), got '" + io::printable(s) + "'");
    }
    opt.shard = static_cast<int>(k);
    opt.shards = static_cast<int>(n);
  }
  opt.resume = args.flags.count("--resume") > 0;
  opt.keep_failed = args.flags.count("--keep-failed") > 0;
  if (opt.keep_failed && !opt.resume) throw UsageError("--keep-failed goes with --resume");
  opt.out = output_path_option(args, "--out", "out/" + default_folder(spec.file));
  make_directories(opt.out);
  const InterruptGuard interrupt;
  opt.stop = interrupt.flag();
  const bool tty = isatty(fileno(stderr)) != 0;
  opt.progress = [&](long done, long total, long k, bool ok) {
    if (tty) std::fprintf(stderr, "\rcase %ld/%ld done (case %ld %s)   ", done, total, k, ok ? "ok" : "FAILED");
  };
  std::printf("%s: %zu cases over %zu keys (%s); shard %d/%d, %d jobs\n", spec.file.c_str(), spec.cases.size(), spec.keys.size(),
              spec.kind.c_str(), opt.shard, opt.shards, opt.jobs);
  const studies::StudyOutcome r = studies::run_study(spec, opt);
  if (tty) std::fprintf(stderr, "\n");
  const bool whole = opt.shards == 1 && !r.interrupted;
  long searched = 0;
  bool search_interrupted = false;
  if (whole && spec.kind == "countertorque") {
    // the threshold by bisection between the grid's points (DIR/search.csv)
    studies::ThresholdSearchOptions so;
    so.jobs = opt.jobs;
    so.stop = opt.stop;
    searched = studies::search_countertorque_thresholds(spec, opt.out, so);
    std::printf("threshold search: %ld runs between the grid's points (to max(5 psi, 1 %% of P_ct)), written to %s/search.csv\n", searched,
                opt.out.c_str());
  }
  if (whole && spec.kind == "slew" && spec.search.enabled) {
    // the largest slew rate with no valve saturation, per case, by bisection
    studies::ThresholdSearchOptions so;
    so.jobs = opt.jobs;
    so.stop = opt.stop;
    const studies::SlewSearchResult sr = studies::search_slew_rates(spec, opt.out, so);
    searched += sr.runs;
    search_interrupted = sr.interrupted;
    std::string searched_keys;
    for (const auto& key : spec.search.keys) searched_keys += (searched_keys.empty() ? "" : " = ") + key;
    std::printf("largest %s with no valve saturation (%s, bisected to %g %%; %ld runs; %s/slew.json, %s/rate_search.csv):\n", searched_keys.c_str(),
                spec.search.units.c_str(), 100.0 * spec.search.tolerance, sr.runs, opt.out.c_str(), opt.out.c_str());
    for (std::size_t k = 0; k < sr.answers.size(); ++k) {
      const auto& a = sr.answers[k];
      std::string values;
      for (std::size_t j = 0; j < spec.keys.size(); ++j) values += (j ? " " : "") + spec.keys[j] + "=" + spec.cases[k][j];
      if (a.status == "bracketed")
        std::printf("  case %zu (%s): %.4g [%.4g, %.4g]\n", k, values.c_str(), *a.lo, *a.lo, *a.hi);
      else if (a.status == "above_range")
        std::printf("  case %zu (%s): above %g (no saturation at the top of the range)\n", k, values.c_str(), *a.lo);
      else if (a.status == "failed")
        std::printf("  case %zu (%s): a run failed at %g%s\n", k, values.c_str(), a.failed_at ? *a.failed_at : 0.0,
                    a.lo ? (" (largest unsaturated seen " + report::JsonWriter::number(*a.lo) + ")").c_str() : "");
      else
        std::printf("  case %zu (%s): %s\n", k, values.c_str(), a.status.empty() ? "not run (interrupted)" : a.status.c_str());
    }
  }
  if (whole) studies::write_study_outputs(opt.out);  // the summary chart (and the kind's answer) of a whole study
  const std::string chart = whole ? ", " + opt.out + "/study.svg" : "";
  const std::string kept_failed = r.kept_failed > 0 ? " (" + std::to_string(r.kept_failed) + " of them failed, kept by --keep-failed)" : "";
  std::printf("%ld cases in this shard: %ld run, %ld kept from before%s, %ld failed%s\nwritten: %s/results.csv, %s/study.json%s\n", r.cases,
              r.ran, r.skipped, kept_failed.c_str(), r.failed, r.interrupted ? " (interrupted: --resume goes on)" : "", opt.out.c_str(), opt.out.c_str(),
              chart.c_str());
  return r.failed > 0 || r.interrupted || search_interrupted ? kExitFailure : kExitOk;
}

}  // namespace antservo::cli

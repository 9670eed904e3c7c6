// The study engine's throughput (not a timed test): N cases of the 60 s saturating
// slew (config/scenarios/slew-70m-elevation-saturating.yaml, each case a different
// countertorque pressure so no two rows are alike) with --jobs 1 and --jobs 2: cases
// per second, the speed-up (goal >= 1.8x on two cores) and the wall time of the
// two-job run (goal <= 2 min for 1000 cases), and the peak resident memory after
// each run (flat in the number of cases: rows are flushed as they complete).
// Usage: bench_study [CASES]   (default 1000; docs/benchmarks.md quotes the measured figures)
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "studies/study.hpp"

using namespace antservo;

int main(int argc, char** argv) {
  const long cases = argc > 1 ? std::strtol(argv[1], nullptr, 10) : 1000;
  if (cases < 2 || cases > 100000) {
    std::fprintf(stderr, "bench_study: CASES in [2, 100000]\n");
    return 2;
  }
  const std::string dir = (std::filesystem::temp_directory_path() / "antservo-bench-study").string();
  std::filesystem::create_directories(dir);
  {
    std::ofstream f(dir + "/study.yaml");
    f << "scenario: " << ANTSERVO_SOURCE_DIR << "/config/scenarios/slew-70m-elevation-saturating.yaml\n"
      << "grid:\n  machine.countertorque_pressure: {from: 500, to: 1500, count: " << cases << "}\n";
  }
  const studies::StudySpec spec = studies::load_study(dir + "/study.yaml");
  double rate1 = 0.0;
  for (int jobs : {1, 2}) {
    studies::StudyOptions o;
    o.out = dir + "/jobs" + std::to_string(jobs);
    std::filesystem::remove_all(o.out);
    o.jobs = jobs;
    const auto t0 = std::chrono::steady_clock::now();
    const studies::StudyOutcome r = studies::run_study(spec, o);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    struct rusage ru {};
    getrusage(RUSAGE_SELF, &ru);
    const double rate = static_cast<double>(r.ran) / wall;
    if (jobs == 1) rate1 = rate;
    std::printf("--jobs %d: %ld cases (%ld failed) in %.1f s: %.2f cases/s%s; peak RSS %.0f MB\n", jobs, r.ran, r.failed, wall, rate,
                jobs == 2 ? (" (" + std::to_string(rate / rate1).substr(0, 4) + "x --jobs 1)").c_str() : "", ru.ru_maxrss / 1024.0);
  }
  return 0;
}

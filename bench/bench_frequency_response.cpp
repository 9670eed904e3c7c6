// Closed-loop frequency response of the 70-m elevation axis, 5 modes, damping
// 0.003 (21 states), at 100 000 log-spaced frequencies: the Hessenberg method of
// analysis/frequency_response.hpp beside a dense complex LU solve per frequency.
// Run: build/bench/bench_frequency_response (one core; the ratio is printed).
#include <benchmark/benchmark.h>

#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "analysis/frequency_response.hpp"
#include "linear/rate_loop_model.hpp"
#include "model/model_loader.hpp"
#include "report/shortest_double.hpp"

using namespace antservo;

namespace {

constexpr int kPoints = 100000;

struct Case {
  linear::StateSpace ss;
  Eigen::MatrixXd C;
  std::vector<double> omega;
  Case() {
    linear::LumpedAxisOptions opt;
    opt.damping = 0.003;
    ss = linear::build_closed_loop(linear::lump(model::load_model("dsn70m-elevation"), opt));
    C.resize(3, ss.states());
    for (int k = 0; k < 3; ++k) C.row(k) = ss.H[k];
    omega = analysis::log_space(0.01, 1000.0, kPoints);
  }
};

const Case& the_case() {
  static const Case c;
  return c;
}

void BM_Hessenberg(benchmark::State& state) {
  const Case& c = the_case();
  for (auto _ : state) {
    const analysis::FrequencyResponse fr(c.ss.F, c.ss.G, c.C);  // reduction included
    std::vector<std::complex<double>> y(c.omega.size() * 3);
    fr.evaluate_many(c.omega.data(), c.omega.size(), y.data());
    benchmark::DoNotOptimize(y.data());
  }
  state.counters["states"] = static_cast<double>(c.ss.states());
  state.counters["points"] = kPoints;
}
BENCHMARK(BM_Hessenberg)->Unit(benchmark::kMillisecond)->MinTime(1.0);

void BM_DenseLU(benchmark::State& state) {
  const Case& c = the_case();
  for (auto _ : state) {
    std::complex<double> acc = 0.0;
    for (double w : c.omega) acc += analysis::dense_frequency_response(c.ss.F, c.ss.G, c.C, {0.0, w})(0);
    benchmark::DoNotOptimize(acc);
  }
  state.counters["states"] = static_cast<double>(c.ss.states());
  state.counters["points"] = kPoints;
}
BENCHMARK(BM_DenseLU)->Unit(benchmark::kMillisecond)->Iterations(3);

// The numbers freqresp's CSV formats (magnitudes in dB and phases of the case), one
// shortest round-trip text each: report::write_shortest beside std::to_chars, which
// write the same bytes (tests/report/test_shortest_double.cpp).
const std::vector<double>& csv_numbers() {
  static const std::vector<double> v = [] {
    const Case& c = the_case();
    const analysis::FrequencyResponse fr(c.ss.F, c.ss.G, c.C);
    std::vector<std::complex<double>> y(c.omega.size() * 3);
    fr.evaluate_many(c.omega.data(), c.omega.size(), y.data());
    std::vector<double> out;
    for (const auto& z : y) {
      out.push_back(20.0 * std::log10(std::abs(z)));
      out.push_back(std::arg(z) * 57.29577951308232);
    }
    return out;
  }();
  return v;
}

void BM_FormatShortest(benchmark::State& state) {
  const auto& v = csv_numbers();
  char b[report::kShortestRoom];
  for (auto _ : state)
    for (double x : v) benchmark::DoNotOptimize(report::write_shortest(b, x));
  state.SetItemsProcessed(state.iterations() * static_cast<long>(v.size()));
}
BENCHMARK(BM_FormatShortest)->Unit(benchmark::kMillisecond);

void BM_FormatToChars(benchmark::State& state) {
  const auto& v = csv_numbers();
  char b[64];
  for (auto _ : state)
    for (double x : v) benchmark::DoNotOptimize(std::to_chars(b, b + sizeof b, x).ptr);
  state.SetItemsProcessed(state.iterations() * static_cast<long>(v.size()));
}
BENCHMARK(BM_FormatToChars)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  // The ratio, from one timed pass of each.
  const Case& c = the_case();
  using clock = std::chrono::steady_clock;
  auto t0 = clock::now();
  const analysis::FrequencyResponse fr(c.ss.F, c.ss.G, c.C);
  std::vector<std::complex<double>> y(c.omega.size() * 3);
  fr.evaluate_many(c.omega.data(), c.omega.size(), y.data());
  std::complex<double> acc = y[0];
  auto t1 = clock::now();
  for (double w : c.omega) acc += analysis::dense_frequency_response(c.ss.F, c.ss.G, c.C, {0.0, w})(0);
  auto t2 = clock::now();
  const double th = std::chrono::duration<double>(t1 - t0).count(), td = std::chrono::duration<double>(t2 - t1).count();
  std::printf("\n%d frequencies, %ld states: Hessenberg %.4f s, dense LU %.4f s, ratio %.1f (goal: < 0.05 s, ratio >= 20)%s\n",
              kPoints, static_cast<long>(c.ss.states()), th, td, td / th, std::abs(acc) < 0 ? "" : "");
  return 0;
}

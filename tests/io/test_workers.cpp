// io::Workers: every part runs exactly once per run, runs follow one another many
// times (freqresp's 98 stage switches for 1e5 frequencies), and an exception in any
// part reaches the caller instead of ending the process.
#include <gtest/gtest.h>

#include <atomic>
#include <numeric>
#include <stdexcept>
#include <thread>
#include <vector>

#include "io/workers.hpp"

using antservo::io::Workers;

TEST(Workers, EveryPartRunsOncePerRunOverManyRuns) {
  for (std::size_t parts : {1u, 2u, 3u, 8u}) {
    Workers w(parts);
    ASSERT_EQ(w.parts(), parts);
    std::vector<int> count(parts, 0);  // each part writes only its own entry
    std::vector<std::thread::id> who(parts);
    for (int run = 0; run < 2000; ++run)
      w.run([&](std::size_t p) {
        ++count[p];
        who[p] = std::this_thread::get_id();
      });
    for (std::size_t p = 0; p < parts; ++p) EXPECT_EQ(count[p], 2000) << "part " << p << " of " << parts;
    EXPECT_EQ(who[0], std::this_thread::get_id());  // part 0 is the caller
    for (std::size_t p = 1; p < parts; ++p) EXPECT_NE(who[p], who[0]);
  }
}

TEST(Workers, ARunSeesTheStateLeftByTheOneBefore) {
  // Stage k of part p reads what every part wrote in stage k - 1 (the serial/parallel
  // alternation of freqresp's CSV): the sums are the closed form sum_k parts^k.
  Workers w(4);
  std::vector<long> a(4, 1), b(4, 0);
  for (int k = 0; k < 10; ++k) {
    w.run([&](std::size_t p) { b[p] = std::accumulate(a.begin(), a.end(), 0L); });
    a.swap(b);
  }
  for (long v : a) EXPECT_EQ(v, 1048576L);  // 4^10
}

TEST(Workers, AnExceptionInAnyPartIsRethrownAfterAllFinish) {
  Workers w(3);
  for (std::size_t bad : {0u, 1u, 2u}) {
    std::atomic<int> finished{0};
    EXPECT_THROW(w.run([&](std::size_t p) {
                   if (p == bad) throw std::runtime_error("part failed");
                   ++finished;
                 }),
                 std::runtime_error);
    EXPECT_EQ(finished.load(), 2);
  }
  int ok = 0;  // and the workers still run afterwards
  w.run([&](std::size_t p) { if (p == 0) ok = 1; });
  EXPECT_EQ(ok, 1);
}

TEST(Workers, PartsAreCheckedAndBoundedByTheMachine) {
  EXPECT_THROW(Workers(0), std::invalid_argument);
  const std::size_t n = Workers::for_this_machine(8);
  EXPECT_GE(n, 1u);
  EXPECT_LE(n, 8u);
  EXPECT_EQ(Workers::for_this_machine(1), 1u);
}

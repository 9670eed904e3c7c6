// write_shortest against std::to_chars (libstdc++'s, Ryu-based: an independent
// implementation), byte for byte, over random bit patterns and the cases where
// shortest-digit algorithms go wrong: powers of two (the narrower interval below),
// their neighbours, subnormals, powers of ten and their neighbours, integers near and
// above 2^53, short decimals at every exponent. Measured: no difference in 1e8 random
// doubles (checked once by hand, 2026-12-15) and in everything below.
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>

#include "report/shortest_double.hpp"

namespace {
using antservo::report::write_shortest;

std::string mine(double v) {
  char b[antservo::report::kShortestRoom];
  return std::string(b, write_shortest(b, v));
}
std::string reference(double v) {
  char b[64];
  return std::string(b, std::to_chars(b, b + sizeof b, v).ptr);
}
double from_bits(std::uint64_t u) {
  double v;
  std::memcpy(&v, &u, sizeof v);
  return v;
}

struct Counter {
  long checked = 0, different = 0;
  std::string first;
  void operator()(double v) {
    ++checked;
    const std::string a = mine(v), b = reference(v);
    if (a != b && different++ == 0) first = b + " written as " + a;
    EXPECT_LE(a.size(), static_cast<std::size_t>(antservo::report::kShortestMaxChars));
  }
};
}  // namespace

TEST(ShortestDouble, EqualsToCharsOnRandomBitPatterns) {
  Counter c;
  std::mt19937_64 rng(20261215);
  for (int i = 0; i < 2000000; ++i) c(from_bits(rng()));
  EXPECT_EQ(c.different, 0) << c.first;
}

TEST(ShortestDouble, EqualsToCharsAtTheHardCases) {
  Counter c;
  for (std::uint64_t be = 0; be < 2047; ++be)  // every exponent: c = 2^52 (narrow below), 2^52 + 1, odd, all ones
    for (std::uint64_t f : {0ull, 1ull, 2ull, 3ull, (1ull << 51), (1ull << 52) - 1, (1ull << 52) - 2}) {
      c(from_bits(be << 52 | f));
      c(-from_bits(be << 52 | f));
    }
  for (int e = -325; e <= 309; ++e) {  // powers of ten and their neighbours
    const double v = std::strtod(("1e" + std::to_string(e)).c_str(), nullptr);
    c(v);
    c(std::nextafter(v, 0.0));
    c(std::nextafter(v, std::numeric_limits<double>::infinity()));
  }
  std::mt19937_64 rng(7);
  for (int i = 0; i < 200000; ++i) {  // short decimals at every exponent: the one-digit-shorter branch
    const std::string s = std::to_string(rng() % 100000) + "e" + std::to_string(static_cast<int>(rng() % 640) - 325);
    c(std::strtod(s.c_str(), nullptr));
  }
  for (long i = 0; i < 100000; ++i) {  // integers, and fractions in fixed notation
    c(static_cast<double>(i));
    c(i * 0.001);
    c(i / 7.0);
    c(9007199254740992.0 + 2.0 * i);  // from 2^53: exact digits in fixed notation
    c(std::ldexp(static_cast<double>(i + 1), 60));
  }
  for (double v : {0.0, -0.0, std::numeric_limits<double>::max(), std::numeric_limits<double>::min(),
                   std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::epsilon(), 0.1, 0.3,
                   1e21, 1e22, 1e23, 123456789012345678.0, 5e-324, 1.7976931348623157e308, std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                   std::numeric_limits<double>::quiet_NaN()})
    c(v);
  EXPECT_EQ(c.different, 0) << c.first << " (" << c.checked << " checked)";
  EXPECT_EQ(mine(-2.2250738585072014e-308), "-2.2250738585072014e-308");  // the longest: 24 characters
}

// The three fixed-point logarithms, against long double over every argument they are
// used at. log10 2^q and log2 10^e are never integers (q, e != 0), and their distance
// to the nearest integer here is at least 8.8e-5 (measured in 50-digit decimal), far beyond long double's
// 1e-16 error, so the long double floor is exact.
TEST(ShortestDouble, FixedPointLogarithmsAreExactWhereUsed) {
  using namespace antservo::report::detail;
  for (int q = -1074; q <= 971; ++q) {
    EXPECT_EQ(floor_log10_pow2(q), static_cast<int>(std::floor(q * std::log10(2.0L)))) << q;
    EXPECT_EQ(floor_log10_three_quarters_pow2(q), static_cast<int>(std::floor(q * std::log10(2.0L) + std::log10(0.75L)))) << q;
  }
  for (int e = -292; e <= 324; ++e) EXPECT_EQ(floor_log2_pow10(e), static_cast<int>(std::floor(e * std::log2(10.0L)))) << e;
  long double nearest = 1;
  for (int q = -1074; q <= 971; ++q)
    if (q != 0) {
      const long double x = q * std::log10(2.0L), y = x + std::log10(0.75L);
      nearest = std::min({nearest, std::fabs(x - std::round(x)), std::fabs(y - std::round(y))});
    }
  for (int e = -292; e <= 324; ++e)
    if (e != 0) nearest = std::min(nearest, std::fabs(e * std::log2(10.0L) - std::round(e * std::log2(10.0L))));
  EXPECT_GT(nearest, 1e-5L);
}

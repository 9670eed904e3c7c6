#include "report/shortest_double.hpp"

#include <charconv>
#include <cstdint>
#include <cstring>
#include <vector>

namespace antservo::report {

namespace {

using u64 = std::uint64_t;
using u128 = unsigned __int128;

constexpr int kMinPow10 = -292, kMaxPow10 = 324;  // the g needed: 10^e for these e

// ---- a little unsigned big integer (little-endian 32-bit words), for the table only
using Big = std::vector<std::uint32_t>;
void mul_small(Big& x, std::uint32_t m) {
  u64 carry = 0;
  for (auto& w : x) {
    const u64 t = static_cast<u64>(w) * m + carry;
    w = static_cast<std::uint32_t>(t);
    carry = t >> 32;
  }
  if (carry) x.push_back(static_cast<std::uint32_t>(carry));
}
void div_small(Big& x, std::uint32_t d) {  // x = floor(x / d)
  u64 rem = 0;
  for (std::size_t i = x.size(); i-- > 0;) {
    const u64 t = (rem << 32) | x[i];
    x[i] = static_cast<std::uint32_t>(t / d);
    rem = t % d;
  }
  while (!x.empty() && x.back() == 0) x.pop_back();
}
int bit_length(const Big& x) { return x.empty() ? 0 : 32 * static_cast<int>(x.size() - 1) + (32 - __builtin_clz(x.back())); }
bool bit(const Big& x, int i) { return i >= 0 && (x[static_cast<std::size_t>(i / 32)] >> (i % 32)) & 1u; }
/// The top 126 bits of x (x with 126 or more bits: floor(x / 2^(L - 126)); fewer: x 2^(126 - L)), plus 1.
u128 top126_plus_one(const Big& x) {
  const int L = bit_length(x);
  u128 g = 0;
  for (int i = 0; i < 126; ++i) g = (g << 1) | (bit(x, L - 1 - i) ? 1u : 0u);
  return g + 1;
}

struct Table {
  u128 g[kMaxPow10 - kMinPow10 + 1];  // g[e - kMinPow10] in [2^125, 2^126), just above 10^e 2^(125 - floor(log2 10^e))
  Table() {
    Big x{1};
    for (int e = 0; e <= kMaxPow10; ++e) {  // 10^e exactly
      g[e - kMinPow10] = top126_plus_one(x);
      mul_small(x, 10);
    }
    // 10^-m: floor(2^T / 10^m), T large enough to keep 126 bits at m = 292 (T - 970 > 126)
    constexpr int T = 1200;
    Big y(T / 32 + 1, 0);
    y.back() = 1u << (T % 32);
    for (int m = 1; m <= -kMinPow10; ++m) {
      div_small(y, 10);
      g[-m - kMinPow10] = top126_plus_one(y);
    }
  }
};

const Table& table() {
  static const Table t;
  return t;
}

/// g cp / 2^127 rounded to odd, the product's bits below 2^64 left out (g's
/// overestimate stays within them, so an exact value is seen as exact).
inline u64 round_to_odd(u128 g, u64 cp) {
  const u128 lo = static_cast<u128>(static_cast<u64>(g)) * cp;
  const u128 hi = static_cast<u128>(static_cast<u64>(g >> 64)) * cp;
  const u128 s = hi + (lo >> 64);  // floor(g cp / 2^64)
  return static_cast<u64>(s >> 63) | ((static_cast<u64>(s) & ((u64{1} << 63) - 1)) != 0 ? 1u : 0u);
}

constexpr char kDigitPairs[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

constexpr u64 kPow10[20] = {1ull, 10ull, 100ull, 1000ull, 10000ull, 100000ull, 1000000ull, 10000000ull,
                            100000000ull, 1000000000ull, 10000000000ull, 100000000000ull, 1000000000000ull,
                            10000000000000ull, 100000000000000ull, 1000000000000000ull, 10000000000000000ull,
                            100000000000000000ull, 1000000000000000000ull, 10000000000000000000ull};

/// The number of decimal digits of d > 0.
inline int digit_count(u64 d) {
  const int t = ((64 - __builtin_clzll(d)) * 1233) >> 12;  // floor(bits log10 2): n - 1 or n
  return t + (d >= kPow10[t] ? 1 : 0);
}

/// The 8 digits of v < 10^8, leading zeros included, at p (two independent halves).
inline __attribute__((always_inline)) void write8(char* p, std::uint32_t v) {
  const std::uint32_t a = v / 10000, b = v % 10000;
  std::memcpy(p, kDigitPairs + 2 * (a / 100), 2);
  std::memcpy(p + 2, kDigitPairs + 2 * (a % 100), 2);
  std::memcpy(p + 4, kDigitPairs + 2 * (b / 100), 2);
  std::memcpy(p + 6, kDigitPairs + 2 * (b % 100), 2);
}

/// The n digits of d (n = digit_count(d) <= 20) at p[0, n).
inline __attribute__((always_inline)) void write_digits(char* p, u64 d, int n) {
  char* end = p + n;
  while (d >= 100000000) {
    end -= 8;
    write8(end, static_cast<std::uint32_t>(d % 100000000));
    d /= 100000000;
  }
  auto v = static_cast<std::uint32_t>(d);
  while (v >= 100) {
    end -= 2;
    std::memcpy(end, kDigitPairs + 2 * (v % 100), 2);
    v /= 100;
  }
  if (v >= 10) std::memcpy(end - 2, kDigitPairs + 2 * v, 2);
  else end[-1] = static_cast<char>('0' + v);
}

}  // namespace

// floor(log10 2^q), floor(log10 (3/4) 2^q) and floor(log2 10^e) by fixed-point
// products: floor(log10 2 * 2^41) = 661971961083, floor(log10(3/4) * 2^41) =
// -274743187321, floor(log2 10 * 2^38) = 913124641741. The test checks all three over
// every q and e they are used at.
int detail::floor_log10_pow2(int q) { return static_cast<int>((static_cast<long long>(q) * 661971961083LL) >> 41); }
int detail::floor_log10_three_quarters_pow2(int q) {
  return static_cast<int>((static_cast<long long>(q) * 661971961083LL - 274743187321LL) >> 41);
}
int detail::floor_log2_pow10(int e) { return static_cast<int>((static_cast<long long>(e) * 913124641741LL) >> 38); }

char* write_shortest(char* p, double v) {
  u64 bits;
  std::memcpy(&bits, &v, sizeof bits);
  const int be = static_cast<int>((bits >> 52) & 0x7ff);
  const u64 f = bits & ((u64{1} << 52) - 1);
  if (be == 0x7ff) return std::to_chars(p, p + kShortestMaxChars, v).ptr;  // inf, nan
  if (bits >> 63) *p++ = '-';
  if (be == 0 && f == 0) {
    *p++ = '0';
    return p;
  }
  // v = c 2^q; "regular" when the neighbours below and above are equally far
  const u64 c = be == 0 ? f : f | (u64{1} << 52);
  const int q = be == 0 ? -1074 : be - 1075;
  const bool regular = f != 0 || be <= 1;
  const u64 out = c & 1;  // an odd c leaves the interval's ends out
  const u64 cb = c << 2, cbr = cb + 2, cbl = regular ? cb - 2 : cb - 1;
  const int k = regular ? detail::floor_log10_pow2(q) : detail::floor_log10_three_quarters_pow2(q);
  const int h = q + detail::floor_log2_pow10(-k) + 2;  // 2..6: cb << h stays below 2^62
  const u128 g = table().g[-k - kMinPow10];
  const u64 vb = round_to_odd(g, cb << h), vbl = round_to_odd(g, cbl << h), vbr = round_to_odd(g, cbr << h);
  const u64 s = vb >> 2;
  u64 d;
  int e10 = k;
  bool done = false;
  if (s >= 10) {  // one digit fewer: 10 s' or 10 (s' + 1)
    const u64 sp = 10 * (s / 10), tp = sp + 10;
    const bool u_in = vbl + out <= sp << 2, w_in = (tp << 2) + out <= vbr;
    if (u_in != w_in) {
      d = u_in ? sp : tp;
      done = true;
    }
  }
  if (!done) {
    const u64 t = s + 1;
    const bool u_in = vbl + out <= s << 2, w_in = (t << 2) + out <= vbr;
    if (u_in != w_in) {
      d = u_in ? s : t;
    } else {  // both: the closer, ties to the even one
      const long long cmp = static_cast<long long>(vb - ((s + t) << 1));
      d = cmp < 0 || (cmp == 0 && (s & 1) == 0) ? s : t;
    }
  }
  while (d % 10 == 0) {
    d /= 10;
    ++e10;
  }
  // v = d 10^e10 with n digits; x the scientific exponent. The digits go to buf, and
  // from there to p by copies of fixed size (inlined, no library call), which may write
  // past the text's end (up to 34 characters from where it began), within kShortestRoom.
  const int n = digit_count(d);
  char buf[48];  // (bytes past the digits are copied but never read as text)
  write_digits(buf, d, n);
  const int x = e10 + n - 1;
  const int ax = x < 0 ? -x : x;
  const int sci_len = n + (n > 1 ? 1 : 0) + 2 + (ax >= 100 ? 3 : 2);
  const int fixed_len = e10 >= 0 ? n + e10 : (x >= 0 ? n + 1 : n + 1 + ax);
  if (fixed_len <= sci_len) {  // (then e10 <= 5 and ax <= 5)
    if (e10 > 0 && q > 0) {  // an integer above 2^53 in fixed notation: std::to_chars writes its exact digits
      const u128 exact = static_cast<u128>(c) << q;  // below 10^22 here
      constexpr u64 k1e19 = 10000000000000000000ull;
      const u64 high = static_cast<u64>(exact / k1e19), low = static_cast<u64>(exact % k1e19);
      if (high == 0) {
        const int m = digit_count(low);
        write_digits(p, low, m);
        return p + m;
      }
      const int m = digit_count(high);
      write_digits(p, high, m);
      u64 rest = low;  // its 19 digits, leading zeros included
      write8(p + m + 11, static_cast<std::uint32_t>(rest % 100000000));
      rest /= 100000000;
      write8(p + m + 3, static_cast<std::uint32_t>(rest % 100000000));
      rest /= 100000000;  // < 1000
      p[m] = static_cast<char>('0' + rest / 100);
      std::memcpy(p + m + 1, kDigitPairs + 2 * (rest % 100), 2);
      return p + m + 19;
    }
    if (e10 >= 0) {  // ddd000
      std::memcpy(p, buf, 24);
      std::memcpy(p + n, "00000000", 8);
      return p + n + e10;
    }
    if (x >= 0) {  // ddd.ddd: x + 1 <= 16 digits before the point, n - x - 1 <= 16 after
      std::memcpy(p, buf, 16);
      p[x + 1] = '.';
      std::memcpy(p + x + 2, buf + x + 1, 16);
      return p + n + 1;
    }
    std::memcpy(p, "0.00000", 8);  // 0.000ddd: ax - 1 <= 4 zeros
    std::memcpy(p + 1 + ax, buf, 24);
    return p + n + 1 + ax;
  }
  p[0] = buf[0];
  if (n > 1) {
    p[1] = '.';
    std::memcpy(p + 2, buf + 1, 16);
    p += n + 1;
  } else {
    p += 1;
  }
  *p++ = 'e';
  *p++ = x < 0 ? '-' : '+';
  if (ax >= 100) {
    *p++ = static_cast<char>('0' + ax / 100);
    std::memcpy(p, kDigitPairs + 2 * (ax % 100), 2);
  } else {
    std::memcpy(p, kDigitPairs + 2 * ax, 2);
  }
  return p + 2;
}

}  // namespace antservo::report

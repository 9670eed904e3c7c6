#pragma once
// The shortest decimal text of a double, as std::to_chars(first, last, v) writes it,
// a fifth faster: on freqresp's numbers 30 ns against libstdc++'s (Ryu-based) 37.5 ns
// here (bench/bench_frequency_response, BM_Format*), on random doubles 37 against 45.
//
// Method: R. Giulietti, "The Schubfach way to render doubles" (2020; the algorithm of
// Java's Double.toString since JDK 19). For v = c 2^q, the rounding interval
// R_v = [c - 1/2, c + 1/2] 2^q (its lower half narrower at a power of two) is mapped by
// one multiplication with an overestimate g of 10^-k (126 bits, k = floor(log10 2^q))
// to 4 v 10^-k, rounded to odd so that exact values stay recognisable. Of the decimals
// s 10^k and (s + 1) 10^k, s = floor(v 10^-k), and of the one-digit-shorter 10 s'
// and 10 (s' + 1) around them, at most one shorter one lies in R_v; else the closer of
// s and s + 1 (ties to even) does. The interval's ends belong to it when c is even (a
// reader rounds ties to even). The table of g is computed at first use with exact
// integer arithmetic (no literal constants).
//
// Then the digits are written as std::to_chars does without a format: fixed when that is
// no longer than scientific ("123.45", "0.001", "1e+22", "1.5e-07"), an integer above
// 2^53 in fixed notation with its exact digits (as libstdc++ does); "-" for negatives;
// "0" and "-0" for zeros; "inf", "-inf", "nan", "-nan" as std::to_chars.
// tests/report/test_shortest_double.cpp checks it byte for byte against std::to_chars.

namespace antservo::report {

/// The longest text write_shortest writes ("-2.2250738585072014e-308").
constexpr int kShortestMaxChars = 24;
/// The room it needs at p: it copies in fixed-size pieces and may write past its end.
constexpr int kShortestRoom = 40;

/// Writes v at p (which must have kShortestRoom characters of room) and returns the end
/// of the text (at most kShortestMaxChars after p).
char* write_shortest(char* p, double v);

namespace detail {  // (for the tests)
int floor_log10_pow2(int q);                 ///< floor(log10 2^q), q in [-1074, 971]
int floor_log10_three_quarters_pow2(int q);  ///< floor(log10 (3/4) 2^q), the same q
int floor_log2_pow10(int e);                 ///< floor(log2 10^e), e in [-292, 324]
}  // namespace detail

}  // namespace antservo::report

// Gust generation (wind/gust.hpp) against its target spectrum: the spectra's own
// closed-form integrals, the generated series' variance, and a Welch PSD estimate of
// the series within 10 % of the target over the band that matters.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "wind/gust.hpp"

using namespace antservo::wind;

namespace {
constexpr double kPi = 3.14159265358979323846;

/// Welch's estimate (Hann window, half overlap) of a series' one-sided PSD at the
/// segment's FFT bins k / (nseg dt).
std::vector<double> welch(const std::vector<double>& x, double dt, std::size_t nseg) {
  std::vector<double> psd(nseg / 2 + 1, 0.0), w(nseg);
  double w2 = 0.0;
  for (std::size_t i = 0; i < nseg; ++i) {
    w[i] = 0.5 - 0.5 * std::cos(2.0 * kPi * static_cast<double>(i) / static_cast<double>(nseg));
    w2 += w[i] * w[i];
  }
  double mean = 0.0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(x.size());
  int segments = 0;
  for (std::size_t start = 0; start + nseg <= x.size(); start += nseg / 2, ++segments) {
    std::vector<double> re(nseg), im(nseg, 0.0);
    for (std::size_t i = 0; i < nseg; ++i) re[i] = (x[start + i] - mean) * w[i];
    fft(re, im, false);
    for (std::size_t k = 0; k <= nseg / 2; ++k) psd[k] += (re[k] * re[k] + im[k] * im[k]) * 2.0 * dt / w2;
  }
  for (double& p : psd) p /= segments;
  return psd;
}
}  // namespace

TEST(Gust, SpectraIntegrateToTheVariance) {
  // Each speed spectrum integrates to sigma_u^2 = (I U)^2 (closed forms: Davenport's
  // shape to 6 u*^2, Kaimal's to 1 in the IEC normalisation); by the trapezoid rule in
  // ln f from 1e-7 to 1e4 Hz.
  for (GustSpectrum sp : {GustSpectrum::Davenport, GustSpectrum::Kaimal}) {
    GustSpec g;
    g.spectrum = sp;
    g.turbulence_intensity = 0.15;
    g.mean_speed = 13.4;
    double sum = 0.0;
    const int n = 200000;
    const double a = std::log(1e-7), b = std::log(1e4), h = (b - a) / n;
    for (int i = 0; i <= n; ++i) {
      const double f = std::exp(a + i * h);
      sum += (i == 0 || i == n ? 0.5 : 1.0) * speed_spectrum(g, f) * f * h;
    }
    // measured: 2.5e-3 (Davenport's f^(-5/3) tail beyond 1e4 Hz is 2.3e-3 of it) and 1.4e-5
    EXPECT_NEAR(sum / std::pow(0.15 * 13.4, 2), 1.0, sp == GustSpectrum::Davenport ? 5e-3 : 1e-4) << static_cast<int>(sp);
  }
  GustSpec g;
  g.mean = 1e6;
  g.turbulence_intensity = 0.1;
  g.mean_speed = 10.0;
  EXPECT_DOUBLE_EQ(torque_spectrum(g, 0.1), std::pow(2.0 * 1e6 / 10.0, 2) * speed_spectrum(g, 0.1));
}

TEST(Gust, WelchPsdOfTheSeriesMatchesTheTargetWithinTenPercent) {
  // A 30 mph-class gust (U = 13.4 m/s, I = 0.15) on 1 MN-m, for 20 000 s up to 2 Hz
  // (one period of 26 214 s): Welch's estimate (segments of 2^13 samples at 25 ms,
  // 204.8 s, half overlap: 255 segments), in octave bands from 0.02 to 1.28 Hz (the position loop, the rate
  // loop and the lowest structural modes), against the mean of the target over each
  // band. A random-phase series is itself a sample: its estimate scatters by about
  // 1/sqrt(bins x segments) per band (4 % in the lowest).
  for (GustSpectrum sp : {GustSpectrum::Davenport, GustSpectrum::Kaimal}) {
    GustSpec g;
    g.spectrum = sp;
    g.mean = 1e6;
    g.turbulence_intensity = 0.15;
    g.mean_speed = 13.4;
    g.max_frequency = 2.0;
    g.seed = 7;
    const GustSeries s = gust_series(g, 20000.0);
    ASSERT_NEAR(s.dt, 0.025, 1e-15);
    // One block (2^15 samples, 819.2 s) is periodic, and over its period its variance
    // is exactly that of its components (sum S_T(f_k) df) and its mean T_mean.
    const GustSeries b = gust_block(g, 3, gust_block_samples(g));
    ASSERT_EQ(b.v.size(), 32768u);
    EXPECT_NEAR(b.df, s.df, 1e-15);
    double mean = 0.0, var = 0.0, target = 0.0;
    for (double v : b.v) mean += v;
    mean /= static_cast<double>(b.v.size());
    for (double v : b.v) var += (v - mean) * (v - mean);
    var /= static_cast<double>(b.v.size());
    for (double f = b.df; f <= g.max_frequency; f += b.df) target += torque_spectrum(g, f) * b.df;
    // measured: variance 5e-14 off the components' sum, mean 1e-8 N m off
    EXPECT_NEAR(var / target, 1.0, 1e-12) << static_cast<int>(sp);
    EXPECT_NEAR(mean, 1e6, 1e-12 * 2.0 * 0.15 * 1e6);
    EXPECT_NEAR(b.at(b.period() + 3.3), b.at(3.3), 1e-9 * 1e6);  // periodic
    // The run's series (25 blocks crossed over with cos/sin weights): its variance is
    // the components' in expectation; over 20 000 s one sample of it scatters by a few
    // percent (the lowest components re-drawn every 819 s).
    double smean = 0.0, svar = 0.0;
    for (double v : s.v) smean += v;
    smean /= static_cast<double>(s.v.size());
    for (double v : s.v) svar += (v - smean) * (v - smean);
    svar /= static_cast<double>(s.v.size());
    // measured: 1.0023 and 1.0057 of the components' variance (Davenport, Kaimal); the
    // rms 0.985 and 0.961 of 2 I T_mean (the spectrum outside [df, 2 Hz] is missing)
    EXPECT_NEAR(svar / target, 1.0, 0.05) << static_cast<int>(sp);
    EXPECT_NEAR(std::sqrt(svar) / (2.0 * 0.15 * 1e6), 1.0, 0.06) << static_cast<int>(sp);
    EXPECT_FALSE(s.periodic);
    const std::size_t nseg = 1u << 13;
    const std::vector<double> psd = welch(s.v, s.dt, nseg);
    const double fbin = 1.0 / (static_cast<double>(nseg) * s.dt);
    for (double lo = 0.02; lo < 1.0; lo *= 2.0) {
      const double hi = 2.0 * lo;
      double est = 0.0, want = 0.0;
      int n = 0;
      for (std::size_t k = 1; k < psd.size(); ++k) {
        const double f = static_cast<double>(k) * fbin;
        if (f < lo || f >= hi) continue;
        est += psd[k];
        want += torque_spectrum(g, f);
        ++n;
      }
      ASSERT_GT(n, 3) << lo;
      // measured: 0.998 to 1.005 in every band, for both spectra
      EXPECT_NEAR(est / want, 1.0, 0.10) << (sp == GustSpectrum::Davenport ? "Davenport" : "Kaimal") << " band " << lo << "-" << hi << " Hz";
    }
  }
}

TEST(Gust, SeededAndBounded) {
  GustSpec g;
  g.mean = 5.0;
  g.turbulence_intensity = 0.2;
  g.mean_speed = 10.0;
  g.seed = 3;
  const GustSeries a = gust_series(g, 100.0), b = gust_series(g, 100.0);
  EXPECT_EQ(a.v, b.v);  // the same seed, the same series
  g.seed = 4;
  EXPECT_NE(gust_series(g, 100.0).v, a.v);
  EXPECT_THROW(gust_series(g, 1e6, 1u << 22), std::invalid_argument);  // 1e8 samples: refused, not allocated
  // One seed, one realization (issue 20): the first 120 s of a 300 s series are those
  // of a 120 s series, bit for bit, and so are the first 1500 s of a 2500 s one
  // (which crosses into blocks 1 to 3).
  const GustSeries s120 = gust_series(g, 120.0), s300 = gust_series(g, 300.0);
  ASSERT_LT(s120.v.size(), s300.v.size());
  EXPECT_TRUE(std::equal(s120.v.begin(), s120.v.end() - 1, s300.v.begin()));
  const GustSeries s1500 = gust_series(g, 1500.0), s2500 = gust_series(g, 2500.0);
  EXPECT_TRUE(std::equal(s1500.v.begin(), s1500.v.end() - 1, s2500.v.begin()));
  for (double t = 0.0; t <= 120.0; t += 0.37) EXPECT_EQ(s120.at(t), s300.at(t)) << t;
  // past a block's end the series goes on (no repetition of block 0)
  const double P = static_cast<double>(gust_block_samples(g)) * s2500.dt;
  EXPECT_NE(s2500.at(P + 100.0), s2500.at(100.0));
  // the FFT against a direct sum on a small case
  std::vector<double> re = {1, 2, 0, -1, 3, 0.5, -2, 1}, im(8, 0.0);
  const std::vector<double> x = re;
  fft(re, im, false);
  for (int k = 0; k < 8; ++k) {
    double r = 0, i = 0;
    for (int j = 0; j < 8; ++j) {
      r += x[static_cast<std::size_t>(j)] * std::cos(-2 * kPi * k * j / 8.0);
      i += x[static_cast<std::size_t>(j)] * std::sin(-2 * kPi * k * j / 8.0);
    }
    EXPECT_NEAR(re[static_cast<std::size_t>(k)], r, 1e-12);
    EXPECT_NEAR(im[static_cast<std::size_t>(k)], i, 1e-12);
  }
}

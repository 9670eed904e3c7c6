#include "wind/gust.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace antservo::wind {

namespace {
constexpr double kPi = 3.14159265358979323846;
/// A uniform number in [0, 1) from the engine's 64 bits (the same on every platform,
/// unlike std::uniform_real_distribution).
double unit(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }
}  // namespace

double speed_spectrum(const GustSpec& g, double f) {
  if (!(f > 0.0)) return 0.0;
  const double sigma2 = std::pow(g.turbulence_intensity * g.mean_speed, 2);
  if (g.spectrum == GustSpectrum::Davenport) {
    const double x = 1200.0 * f / g.mean_speed;
    return sigma2 * (2.0 / 3.0) * x * x / (f * std::pow(1.0 + x * x, 4.0 / 3.0));
  }
  const double a = g.length_scale / g.mean_speed;
  return sigma2 * 4.0 * a / std::pow(1.0 + 6.0 * f * a, 5.0 / 3.0);
}

double torque_spectrum(const GustSpec& g, double f) {
  const double k = 2.0 * g.mean / g.mean_speed;
  return k * k * speed_spectrum(g, f);
}

void fft(std::vector<double>& re, std::vector<double>& im, bool inverse) {
  const std::size_t n = re.size();
  for (std::size_t i = 1, j = 0; i < n; ++i) {  // bit reversal
    std::size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) {
      std::swap(re[i], re[j]);
      std::swap(im[i], im[j]);
    }
  }
  for (std::size_t len = 2; len <= n; len <<= 1) {
    const double ang = (inverse ? 2.0 : -2.0) * kPi / static_cast<double>(len);
    for (std::size_t i = 0; i < n; i += len)
      for (std::size_t k = 0; k < len / 2; ++k) {
        const double c = std::cos(ang * static_cast<double>(k)), s = std::sin(ang * static_cast<double>(k));
        const std::size_t a = i + k, b = i + k + len / 2;
        const double xr = re[b] * c - im[b] * s, xi = re[b] * s + im[b] * c;
        re[b] = re[a] - xr;
        im[b] = im[a] - xi;
        re[a] += xr;
        im[a] += xi;
      }
  }
}

namespace {
/// The seed of block j: the user's seed and j mixed by SplitMix64's finalizer, so
/// blocks are independent streams and block 0 is not the raw seed's neighbour's.
std::uint64_t block_seed(std::uint64_t seed, long j) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * static_cast<std::uint64_t>(j + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}
double sample_step(const GustSpec& g) { return 1.0 / (20.0 * g.max_frequency); }
}  // namespace

std::size_t gust_block_samples(const GustSpec& g) {
  const double needed = kGustBlockSeconds / sample_step(g);
  std::size_t n = 16;
  while (static_cast<double>(n) < needed) n <<= 1;
  return n;
}

GustSeries gust_block(const GustSpec& g, long j, std::size_t n) {
  GustSeries out;
  out.dt = sample_step(g);
  out.periodic = true;
  out.df = 1.0 / (static_cast<double>(n) * out.dt);
  std::vector<double> re(n, 0.0), im(n, 0.0);
  std::mt19937_64 rng(block_seed(g.seed, j));
  // x(t_j) = sum_k A_k cos(2 pi f_k t_j + phi_k) = Re sum_k A_k e^{i phi_k} e^{2 pi i k j / n}
  for (std::size_t k = 1; k < n / 2; ++k) {
    const double f = static_cast<double>(k) * out.df;
    const double phi = 2.0 * kPi * unit(rng);  // drawn for every k, so a lower max_frequency keeps the phases
    if (f > g.max_frequency) continue;
    const double A = std::sqrt(2.0 * torque_spectrum(g, f) * out.df);
    re[k] = A * std::cos(phi);
    im[k] = A * std::sin(phi);
  }
  fft(re, im, true);
  out.v.resize(n);
  for (std::size_t i = 0; i < n; ++i) out.v[i] = g.mean + re[i];
  return out;
}

GustSeries gust_series(const GustSpec& g, double duration, std::size_t max_points) {
  const double dt = sample_step(g);
  const double needed = duration / dt + 2.0;
  const std::size_t L = gust_block_samples(g);
  if (!(needed <= static_cast<double>(max_points)) || L > max_points)
    throw std::invalid_argument("a gust of " + std::to_string(duration) + " s up to " + std::to_string(g.max_frequency) + " Hz needs " +
                                std::to_string(std::max(needed, static_cast<double>(L))) + " samples, more than " +
                                std::to_string(max_points));
  const std::size_t n = static_cast<std::size_t>(std::ceil(needed));
  const std::size_t c = std::min(L / 4, static_cast<std::size_t>(std::ceil(kGustCrossoverSeconds / dt)));  // crossover samples
  GustSeries out;
  out.dt = dt;
  out.df = 1.0 / (static_cast<double>(L) * dt);
  out.v.assign(n, 0.0);
  // sample i lies in block j = i / L; within the last c samples of a block it crosses
  // over to block j + 1
  GustSeries cur = gust_block(g, 0, L), next;
  long cur_j = 0, next_j = -1;
  for (std::size_t i = 0; i < n; ++i) {
    const long j = static_cast<long>(i / L);
    if (j != cur_j) {
      cur = next_j == j ? std::move(next) : gust_block(g, j, L);
      cur_j = j;
    }
    const std::size_t s = i % L;
    if (s + c < L) {
      out.v[i] = cur.v[s];
      continue;
    }
    if (next_j != j + 1) {
      next = gust_block(g, j + 1, L);
      next_j = j + 1;
    }
    const double theta = 0.5 * kPi * (static_cast<double>(s + c - L) + 0.5) / static_cast<double>(c);
    // the random parts cross over; the mean stays
    out.v[i] = g.mean + std::cos(theta) * (cur.v[s] - g.mean) + std::sin(theta) * (next.v[s] - g.mean);
  }
  return out;
}

double GustSeries::at(double t) const {
  if (v.empty() || !(dt > 0.0)) return 0.0;
  double x = t;
  if (periodic) {
    const double P = period();
    x = std::fmod(t, P);
    if (x < 0.0) x += P;
  } else if (!(x > 0.0)) {
    return v.front();
  }
  const double k = x / dt;
  if (!periodic && k >= static_cast<double>(v.size() - 1)) return v.back();
  std::size_t j = static_cast<std::size_t>(k);
  if (j >= v.size()) j = v.size() - 1;
  const double a = k - static_cast<double>(j);
  return v[j] + a * (v[(j + 1) % v.size()] - v[j]);
}

double GustSeries::rate(double t) const {
  if (v.size() < 2 || !(dt > 0.0)) return 0.0;
  double x = t;
  if (periodic) {
    const double P = period();
    x = std::fmod(t, P);
    if (x < 0.0) x += P;
  } else if (!(x >= 0.0) || x / dt >= static_cast<double>(v.size() - 1)) {
    return 0.0;
  }
  std::size_t j = static_cast<std::size_t>(x / dt);
  if (j >= v.size()) j = v.size() - 1;
  return (v[(j + 1) % v.size()] - v[j]) / dt;
}

}  // namespace antservo::wind

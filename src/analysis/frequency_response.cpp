#include "analysis/frequency_response.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace antservo::analysis {

using cd = std::complex<double>;

namespace {
// Diagonal similarity scaling D^-1 F D by powers of two so that each row and
// column pair has comparable norms (Parlett & Reinsch 1969; LAPACK dgebal, scaling
// step only). It changes no eigenvalue or transfer function, and keeps the
// orthogonal Hessenberg reduction from mixing states of very different size
// (K_G/J_A1 ~ 1e4 beside unit couplings), which otherwise costs small outputs
// several digits.
Eigen::VectorXd balance(Eigen::MatrixXd& F) {
  const Eigen::Index n = F.rows();
  Eigen::VectorXd d = Eigen::VectorXd::Ones(n);
  bool converged = false;
  for (int sweep = 0; sweep < 100 && !converged; ++sweep) {
    converged = true;
    for (Eigen::Index i = 0; i < n; ++i) {
      double c = 0.0, r = 0.0;
      for (Eigen::Index j = 0; j < n; ++j)
        if (j != i) {
          c += std::abs(F(j, i));
          r += std::abs(F(i, j));
        }
      if (c == 0.0 || r == 0.0 || !std::isfinite(c) || !std::isfinite(r)) continue;  // (inf would never balance)
      double f = 1.0;
      const double s = c + r;
      while (c < r / 2.0) { c *= 2.0; r /= 2.0; f *= 2.0; }
      while (c >= r * 2.0) { c /= 2.0; r *= 2.0; f /= 2.0; }
      if ((c + r) < 0.95 * s) {
        converged = false;
        d(i) *= f;
        F.col(i) *= f;
        F.row(i) /= f;
      }
    }
  }
  return d;
}
}  // namespace

FrequencyResponse::FrequencyResponse(const Eigen::MatrixXd& F, const Eigen::VectorXd& g,
                                     const Eigen::MatrixXd& outputs)
    : n_(F.rows()), m_(outputs.rows()) {
  if (F.cols() != n_ || g.size() != n_ || outputs.cols() != n_)
    throw std::invalid_argument("FrequencyResponse: F, g and output rows disagree in size");
  if (!F.allFinite() || !g.allFinite() || !outputs.allFinite())
    throw std::invalid_argument("FrequencyResponse: the state matrices have a non-finite entry (a model value out of range?)");
  using MatrixXld = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
  using VectorXld = Eigen::Matrix<long double, Eigen::Dynamic, 1>;
  Eigen::MatrixXd Fb = F;
  const Eigen::VectorXd d = balance(Fb);  // Fb = D^-1 F D
  const VectorXld gb = g.cwiseQuotient(d).cast<long double>();
  // Controller-Hessenberg form, computed once in extended precision: a reflector
  // P0 takes D^-1 g to beta e1, then the Hessenberg reduction of P0 Fb P0 (which
  // leaves e1 fixed) gives T = Q^T D^-1 F D Q with Q^T D^-1 g = beta e1.
  MatrixXld Q = MatrixXld::Identity(n_, n_);
  long double beta = gb.norm();
  if (n_ > 0 && beta > 0) {
    VectorXld v = gb;
    const long double rho = v(0) >= 0 ? -beta : beta;
    v(0) -= rho;
    const long double vv = v.squaredNorm();
    if (vv > 0) Q -= (2.0L / vv) * v * v.transpose();
    beta = rho;  // P0 gb = rho e1
  }
  MatrixXld A = Q.transpose() * Fb.cast<long double>() * Q;
  MatrixXld T = A;
  if (n_ > 2) {
    Eigen::HessenbergDecomposition<MatrixXld> hd(A);
    T = hd.matrixH();
    Q = Q * MatrixXld(hd.matrixQ());
  }
  beta_ = static_cast<double>(beta);
  // States past the first negligible subdiagonal are not reachable from the
  // input: the response is that of the leading block.
  const long double scale = T.norm();
  reach_ = n_;
  for (Eigen::Index i = 1; i < n_; ++i)
    if (std::abs(T(i, i - 1)) <= 64.0L * std::numeric_limits<double>::epsilon() * scale) {
      reach_ = i;
      break;
    }
  T_.assign(static_cast<std::size_t>(n_ * n_), 0.0);
  for (Eigen::Index i = 0; i < n_; ++i)
    for (Eigen::Index j = std::max<Eigen::Index>(0, i - 1); j < n_; ++j) T_[i * n_ + j] = static_cast<double>(T(i, j));
  inv_sub_.assign(static_cast<std::size_t>(n_), 0.0);
  for (Eigen::Index i = 1; i < reach_; ++i) inv_sub_[i] = static_cast<double>(1.0L / T(i, i - 1));
  const MatrixXld Cq = (outputs.cast<long double>() * d.cast<long double>().asDiagonal()) * Q;
  C_.resize(static_cast<std::size_t>(m_ * n_));
  for (Eigen::Index k = 0; k < m_; ++k)
    for (Eigen::Index j = 0; j < n_; ++j) C_[k * n_ + j] = static_cast<double>(Cq(k, j));
  work_.resize(static_cast<std::size_t>(2 * n_ * kLanes));
}

void FrequencyResponse::evaluate(double omega, cd* y) const { evaluate(cd(0.0, omega), y); }

cd FrequencyResponse::at(double omega, Eigen::Index output) const {
  std::vector<cd> y(static_cast<std::size_t>(m_));
  evaluate(omega, y.data());
  return y[static_cast<std::size_t>(output)];
}

constexpr int kLanes = FrequencyResponse::kLanes;

void solve_hessenberg_block(Eigen::Index n, Eigen::Index reach, Eigen::Index m, const double* T, const double* inv_sub,
                            double beta, const double* C, const double* sr, const double* si, double* work, cd* y,
                            int count);

void FrequencyResponse::evaluate(cd s, cd* y) const {
  const double sr = s.real(), si = s.imag();
  evaluate_points(&sr, &si, 1, y);
}

void FrequencyResponse::evaluate_many(const double* omega, std::size_t count, cd* y) const {
  const std::vector<double> zero(count, 0.0);
  evaluate_points(zero.data(), omega, count, y);
}

void FrequencyResponse::evaluate_points(const double* sr, const double* si, std::size_t count, cd* y) const {
  if (n_ == 0 || beta_ == 0.0) {
    for (std::size_t i = 0; i < count * static_cast<std::size_t>(m_); ++i) y[i] = 0.0;
    return;
  }
  double lr[kLanes], li[kLanes];
  for (std::size_t first = 0; first < count; first += kLanes) {
    const int used = static_cast<int>(std::min<std::size_t>(kLanes, count - first));
    for (int l = 0; l < kLanes; ++l) {  // unused lanes repeat the last point
      const std::size_t i = first + static_cast<std::size_t>(std::min(l, used - 1));
      lr[l] = sr[i];
      li[l] = si[i];
    }
    solve_hessenberg_block(n_, reach_, m_, T_.data(), inv_sub_.data(), beta_, C_.data(), lr, li, work_.data(),
                           y + first * static_cast<std::size_t>(m_), used);
  }
}

// Solves (s I - T) z = beta e1 for kLanes points at once, T upper Hessenberg with
// nonzero subdiagonal (controller-Hessenberg form), by the recurrence of Hyman's
// method: rows 2..r of (sI - T) z = 0 give z_(i-1) from z_i..z_r, starting from
// z_r = 1; row 1 then fixes the scale, z = z beta / ((sI - T) z)_1. That is
// n^2/2 real-by-complex products per point and one complex division, with no
// pivoting (the divisors are the fixed real subdiagonal entries). The points are
// held in one vector of four (a GCC vector type: the compiler left the row loop
// scalar, with stack spills, when it was written over plain arrays; 19.5 -> 11.3 ms
// for 1e5 frequencies), and the row-to-row dependency is hidden. No Eigen code, so
// the x86-64-v3 (AVX2, FMA) clone, picked at load time where the processor has it,
// compiles nothing twice.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("arch=x86-64-v3", "default")))
#endif
void solve_hessenberg_block(Eigen::Index n, Eigen::Index r, Eigen::Index m, const double* T, const double* inv_sub,
                            double beta, const double* C, const double* sr, const double* si, double* work, cd* y,
                            int count) {
  // one vector holds the kLanes points (GCC vector extension: AVX2 in the x86-64-v3
  // clone, SSE2 pairs in the default one); each lane's arithmetic is the scalar one
  static_assert(kLanes == 4, "the vector type holds four lanes");
  typedef double V __attribute__((vector_size(4 * sizeof(double)), aligned(sizeof(double))));
  V* __restrict zr = reinterpret_cast<V*>(work);  // z_j of the four points at zr[j]
  V* __restrict zi = reinterpret_cast<V*>(work + n * kLanes);
  V s_re, s_im;
  for (int l = 0; l < kLanes; ++l) {
    s_re[l] = sr[l];
    s_im[l] = si[l];
  }
  const V one = {1.0, 1.0, 1.0, 1.0}, zero = {0.0, 0.0, 0.0, 0.0};
  zr[r - 1] = one;
  zi[r - 1] = zero;
  for (Eigen::Index i = r - 1; i >= 1; --i) {
    // row i: -t(i,i-1) z_(i-1) + (s - t(i,i)) z_i - sum_(j>i) t(i,j) z_j = 0
    const double* t = T + i * n;
    const V xr = zr[i], xi = zi[i], d = s_re - t[i];
    V ar = d * xr - s_im * xi;
    V ai = d * xi + s_im * xr;
    for (Eigen::Index j = i + 1; j < r; ++j) {
      ar -= t[j] * zr[j];
      ai -= t[j] * zi[j];
    }
    zr[i - 1] = ar * inv_sub[i];
    zi[i - 1] = ai * inv_sub[i];
    // The recurrence grows like prod |s - t_ii| / |t_(i,i-1)|; rescale a lane
    // before it could overflow (the scale cancels in z beta / alpha).
    for (int l = 0; l < kLanes; ++l)
      if (std::abs(zr[i - 1][l]) + std::abs(zi[i - 1][l]) > 1e150)
        for (Eigen::Index j = i - 1; j < r; ++j) {
          zr[j][l] *= 1e-150;
          zi[j][l] *= 1e-150;
        }
  }
  // Row 1: alpha = ((sI - T) z)_1; the solution is z beta / alpha.
  const V d0 = s_re - T[0];
  V alr = d0 * zr[0] - s_im * zi[0];
  V ali = d0 * zi[0] + s_im * zr[0];
  for (Eigen::Index j = 1; j < r; ++j) {
    alr -= T[j] * zr[j];
    ali -= T[j] * zi[j];
  }
  const V inv = beta / (alr * alr + ali * ali);
  const V fr = alr * inv, fi = -ali * inv;  // beta / alpha
  for (Eigen::Index k = 0; k < m; ++k) {
    const double* c = C + k * n;
    V ar = zero, ai = zero;
    for (Eigen::Index j = 0; j < r; ++j) {
      ar += c[j] * zr[j];
      ai += c[j] * zi[j];
    }
    const V yr = ar * fr - ai * fi, yi = ar * fi + ai * fr;
    for (int l = 0; l < count; ++l) y[static_cast<Eigen::Index>(l) * m + k] = cd(yr[l], yi[l]);
  }
}

Eigen::VectorXcd dense_frequency_response(const Eigen::MatrixXd& F, const Eigen::VectorXd& g,
                                          const Eigen::MatrixXd& outputs, cd s) {
  Eigen::MatrixXcd A = -F.cast<cd>();
  A.diagonal().array() += s;
  const Eigen::VectorXcd x = A.partialPivLu().solve(g.cast<cd>());
  return outputs.cast<cd>() * x;
}

std::vector<double> log_space(double from, double to, int count) {
  if (!(from > 0.0 && to > from && count >= 2))
    throw std::invalid_argument("frequency range needs 0 < FROM < TO and COUNT >= 2");
  std::vector<double> w(static_cast<std::size_t>(count));
  const double a = std::log10(from), b = std::log10(to);
  for (int i = 0; i < count; ++i) w[static_cast<std::size_t>(i)] = std::pow(10.0, a + (b - a) * i / (count - 1));
  w.back() = to;
  w.front() = from;
  return w;
}

}  // namespace antservo::analysis

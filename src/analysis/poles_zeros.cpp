#include "analysis/poles_zeros.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace antservo::analysis {

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

// Householder reflector P (symmetric, orthogonal) with P v = rho e_last.
Eigen::MatrixXd reflector_to_last(const Eigen::VectorXd& v, double& rho) {
  const Eigen::Index m = v.size();
  const double nv = v.norm();
  Eigen::MatrixXd P = Eigen::MatrixXd::Identity(m, m);
  if (nv == 0.0) {
    rho = 0.0;
    return P;
  }
  rho = v(m - 1) >= 0.0 ? -nv : nv;
  Eigen::VectorXd u = v;
  u(m - 1) -= rho;
  const double uu = u.squaredNorm();
  if (uu > 0.0) P.noalias() -= (2.0 / uu) * u * u.transpose();
  return P;
}

Roots to_roots(const Eigen::VectorXcd& v) {
  Roots r(v.data(), v.data() + v.size());
  sort_roots(r);
  return r;
}

}  // namespace

void sort_roots(Roots& r) {
  std::sort(r.begin(), r.end(), [](const Complex& a, const Complex& b) {
    const double ma = std::abs(a), mb = std::abs(b);
    const double scale = std::max({ma, mb, 1e-300});
    if (std::abs(ma - mb) > 1e-9 * scale) return ma < mb;
    if (a.imag() != b.imag()) return a.imag() > b.imag();
    return a.real() < b.real();
  });
}

Roots poles(const Eigen::MatrixXd& F) {
  if (F.rows() == 0) return {};
  Eigen::EigenSolver<Eigen::MatrixXd> es(F, false);
  if (es.info() != Eigen::Success) throw std::runtime_error("eigenvalue computation did not converge");
  return to_roots(es.eigenvalues());
}

ZeroResult transmission_zeros(const Eigen::MatrixXd& F, const Eigen::VectorXd& g,
                              const Eigen::RowVectorXd& h) {
  const Eigen::Index n0 = F.rows();
  if (F.cols() != n0 || g.size() != n0 || h.size() != n0)
    throw std::invalid_argument("transmission_zeros: F, g, h sizes disagree");
  const double normF = F.norm();
  Eigen::MatrixXd A = F;
  Eigen::VectorXd b = g;
  Eigen::RowVectorXd c = h;
  double d = 0.0;
  ZeroResult out;
  double rotated_b_norm = g.norm();  // |b| of the last deflation step
  const double n_eps = 100.0 * kEps * static_cast<double>(n0 + 1);
  while (true) {
    const Eigen::Index n = A.rows();
    const double nb = b.norm(), nc = c.norm();
    // Numerical rank decision on the feedthrough d = c_prev . b_prev/|b_prev|:
    // what roundoff in the rotations so far could have produced (error in c
    // ~ eps |[c d]|, in the direction of b ~ eps |F| / |b|).
    const double tol = n_eps * std::hypot(nc, d) * (1.0 + normF / std::max(rotated_b_norm, std::numeric_limits<double>::min()));
    if (std::abs(d) > tol) break;
    // b is g at the first step and a column of the rotated F afterwards.
    const double b_scale = out.relative_degree == 0 ? g.norm() : normF;
    if (n == 0 || nb <= n_eps * b_scale || nc <= n_eps * h.norm())
      throw std::domain_error("the transfer function is identically zero (output not reachable from the input)");
    rotated_b_norm = nb;
    // Deflate one infinite zero: rotate b onto the last state; that state's equation
    // only fixes the input, so drop it and the input column. The last state becomes
    // the new input, entering through column n of the rotated F.
    double gamma = 0.0;
    const Eigen::MatrixXd P = reflector_to_last(b, gamma);
    const Eigen::MatrixXd At = P * A * P;
    const Eigen::RowVectorXd ct = c * P;
    A = At.topLeftCorner(n - 1, n - 1);
    b = At.col(n - 1).head(n - 1);
    c = ct.head(n - 1);
    d = ct(n - 1);
    ++out.relative_degree;
  }
  const Eigen::Index n = A.rows();
  if (n > 0) {
    // Regular pencil S - s E with S = [[A, b], [c, d]], E = diag(I, 0), d != 0.
    // Compress the last row onto its last column: S W = [[*, *], [0, rho]]; the
    // finite eigenvalues are those of the leading blocks (S W)_11, (E W)_11, and
    // (E W)_11 is nonsingular because d != 0.
    Eigen::MatrixXd S(n + 1, n + 1);
    S << A, b, c, d;
    Eigen::VectorXd last = S.row(n).transpose();
    double rho = 0.0;
    const Eigen::MatrixXd W = reflector_to_last(last, rho);
    const Eigen::MatrixXd SW = S * W;
    Eigen::MatrixXd EW = W;
    EW.row(n).setZero();
    Eigen::GeneralizedEigenSolver<Eigen::MatrixXd> qz(SW.topLeftCorner(n, n), EW.topLeftCorner(n, n), false);
    if (qz.info() != Eigen::Success) throw std::runtime_error("QZ iteration did not converge for the zeros");
    const Eigen::VectorXcd alpha = qz.alphas();
    const Eigen::VectorXd beta = qz.betas();
    for (Eigen::Index i = 0; i < n; ++i) {
      if (beta(i) == 0.0) throw std::runtime_error("zero pencil has an unexpected infinite eigenvalue");
      out.zeros.push_back(alpha(i) / beta(i));
    }
  }
  sort_roots(out.zeros);
  // Leading Markov parameter h F^(r-1) g.
  Eigen::VectorXd v = g;
  for (int k = 1; k < out.relative_degree; ++k) v = F * v;
  out.gain = h.dot(v);
  return out;
}

int relative_degree(const Eigen::MatrixXd& F, const Eigen::VectorXd& g, const Eigen::RowVectorXd& h) {
  const Eigen::Index n = F.rows();
  Eigen::VectorXd v = g;
  for (Eigen::Index k = 0; k < n; ++k) {
    const double m = h.dot(v);
    if (std::abs(m) > 1e3 * kEps * static_cast<double>(n) * h.norm() * v.norm()) return static_cast<int>(k + 1);
    v = F * v;
  }
  throw std::domain_error("the transfer function is identically zero (all Markov parameters vanish)");
}

Roots high_gain_zeros(const Eigen::MatrixXd& F, const Eigen::VectorXd& g, const Eigen::RowVectorXd& h) {
  const Eigen::Index n = F.rows();
  const int r = relative_degree(F, g, h);
  Eigen::MatrixXd O(r, n);
  Eigen::RowVectorXd c = h;
  for (int k = 0; k < r; ++k) {
    O.row(k) = c;
    if (k + 1 < r) c = c * F;
  }
  // c = h F^(r-1); the zero dynamics live in ker O, invariant under A* below.
  const Eigen::MatrixXd Astar = F - g * ((c * F) / c.dot(g));
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(O.transpose());
  const Eigen::MatrixXd Q = qr.householderQ() * Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd N = Q.rightCols(n - r);
  return poles(N.transpose() * Astar * N);
}

Roots partition_zeros(const Eigen::MatrixXd& F, const std::vector<int>& deleted) {
  std::vector<int> keep;
  for (int i = 0; i < F.rows(); ++i)
    if (std::find(deleted.begin(), deleted.end(), i) == deleted.end()) keep.push_back(i);
  Eigen::MatrixXd sub(keep.size(), keep.size());
  for (std::size_t i = 0; i < keep.size(); ++i)
    for (std::size_t j = 0; j < keep.size(); ++j) sub(i, j) = F(keep[i], keep[j]);
  return poles(sub);
}

Complex FactoredTransferFunction::evaluate(Complex s) const {
  Complex v = gain;
  if (origin_cancelled) v *= (s - cancelled_zero) / (s - cancelled_pole);
  for (const auto& z : zeros) v *= (s - z);
  for (const auto& p : poles) v /= (s - p);
  return v;
}

FactoredTransferFunction factor(const Eigen::MatrixXd& F, const Eigen::VectorXd& g,
                                const Eigen::RowVectorXd& h, const Roots& all_poles) {
  const ZeroResult zr = transmission_zeros(F, g, h);
  FactoredTransferFunction tf;
  tf.gain = zr.gain;
  tf.relative_degree = zr.relative_degree;
  tf.zeros = zr.zeros;
  tf.poles = all_poles;
  const double tol = 1e-9 * std::max(1.0, F.lpNorm<Eigen::Infinity>());
  auto nearest_origin = [](const Roots& r) {
    return std::min_element(r.begin(), r.end(), [](const Complex& a, const Complex& b) { return std::abs(a) < std::abs(b); });
  };
  if (!tf.poles.empty() && !tf.zeros.empty()) {
    auto p = nearest_origin(tf.poles);
    auto z = nearest_origin(tf.zeros);
    if (std::abs(*p) <= tol && std::abs(*z) <= tol) {
      tf.origin_cancelled = true;
      tf.cancelled_pole = *p;
      tf.cancelled_zero = *z;
      tf.poles.erase(p);
      tf.zeros.erase(z);
    }
  }
  return tf;
}

}  // namespace antservo::analysis

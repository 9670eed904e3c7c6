#include "analysis/frequency_response.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>

namespace antservo::analysis {

using cd = std::complex<double>;

FrequencyResponse::FrequencyResponse(const Eigen::MatrixXd& F, const Eigen::VectorXd& g,
                                     const Eigen::MatrixXd& outputs)
    : n_(F.rows()), m_(outputs.rows()) {
  if (F.cols() != n_ || g.size() != n_ || outputs.cols() != n_)
    throw std::invalid_argument("FrequencyResponse: F, g and output rows disagree in size");
  Eigen::MatrixXd T = F, Q = Eigen::MatrixXd::Identity(n_, n_);
  if (n_ > 2) {
    Eigen::HessenbergDecomposition<Eigen::MatrixXd> hd(F);
    T = hd.matrixH();
    Q = hd.matrixQ();
  }
  T_.assign(static_cast<std::size_t>(n_ * n_), 0.0);
  for (Eigen::Index i = 0; i < n_; ++i)
    for (Eigen::Index j = std::max<Eigen::Index>(0, i - 1); j < n_; ++j) T_[i * n_ + j] = T(i, j);
  const Eigen::VectorXd b = Q.transpose() * g;
  b_.assign(b.data(), b.data() + n_);
  const Eigen::MatrixXd C = outputs * Q;
  C_.resize(static_cast<std::size_t>(m_ * n_));
  for (Eigen::Index k = 0; k < m_; ++k)
    for (Eigen::Index j = 0; j < n_; ++j) C_[k * n_ + j] = C(k, j);
  work_.resize(static_cast<std::size_t>(n_ * n_ + 2 * n_));
}

void FrequencyResponse::evaluate(double omega, cd* y) const { evaluate(cd(0.0, omega), y); }

cd FrequencyResponse::evaluate(double omega, Eigen::Index output) const {
  std::vector<cd> y(static_cast<std::size_t>(m_));
  evaluate(omega, y.data());
  return y[static_cast<std::size_t>(output)];
}

void FrequencyResponse::evaluate(cd s, cd* y) const {
  const Eigen::Index n = n_;
  if (n == 0) {
    for (Eigen::Index k = 0; k < m_; ++k) y[k] = 0.0;
    return;
  }
  // U holds the rows of the triangular factor, row i in U[i*n + i .. i*n + n-1].
  cd* U = work_.data();
  cd* z = U + n * n;    // right-hand side, then solution
  cd* cur = z + n;      // the row being carried down (columns k..n-1 live in cur[k..])
  // Row 0 of (sI - T) is the first carried row.
  for (Eigen::Index j = 0; j < n; ++j) cur[j] = -T_[j];
  cur[0] += s;
  cd rhs_cur = b_[0];
  for (Eigen::Index k = 0; k + 1 < n; ++k) {
    // Next original row k+1 of (sI - T): nonzeros in columns k..n-1.
    const double* t = &T_[(k + 1) * n];
    const double sub = -t[k];  // entry (k+1, k)
    cd* u = U + k * n;
    const double rhs_next = b_[k + 1];
    if (std::abs(cur[k]) >= std::abs(sub)) {
      // Pivot is the carried row: it becomes U row k; the new carried row is
      // row k+1 minus l times it.
      const cd l = sub / cur[k];
      for (Eigen::Index j = k; j < n; ++j) u[j] = cur[j];
      for (Eigen::Index j = k + 1; j < n; ++j) cur[j] = -t[j] - l * u[j];
      cur[k + 1] += s;
      z[k] = rhs_cur;
      rhs_cur = rhs_next - l * rhs_cur;
    } else {
      // Pivot is row k+1 (real except its diagonal): swap roles.
      const cd l = cur[k] / sub;
      u[k] = sub;
      for (Eigen::Index j = k + 1; j < n; ++j) u[j] = -t[j];
      u[k + 1] += s;
      for (Eigen::Index j = k + 1; j < n; ++j) cur[j] -= l * u[j];
      z[k] = rhs_next;
      rhs_cur = rhs_cur - l * rhs_next;
    }
  }
  {
    cd* u = U + (n - 1) * n;
    u[n - 1] = cur[n - 1];
    z[n - 1] = rhs_cur;
  }
  // Back substitution.
  for (Eigen::Index i = n - 1; i >= 0; --i) {
    const cd* u = U + i * n;
    cd acc = z[i];
    for (Eigen::Index j = i + 1; j < n; ++j) acc -= u[j] * z[j];
    z[i] = acc / u[i];
  }
  for (Eigen::Index k = 0; k < m_; ++k) {
    const double* c = &C_[k * n];
    cd acc = 0.0;
    for (Eigen::Index j = 0; j < n; ++j) acc += c[j] * z[j];
    y[k] = acc;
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

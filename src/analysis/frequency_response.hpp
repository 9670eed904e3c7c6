#pragma once
// Frequency response y_k(j w) / u(j w) = h_k (j w I - F)^-1 g of a state model.
// Once: F is balanced by a diagonal similarity D (powers of two), then brought to
// controller-Hessenberg form T = Q^T D^-1 F D Q, upper Hessenberg with
// Q^T D^-1 g = beta e1 (orthogonal Q, computed in extended precision).
// Per frequency: (j w I - T) z = beta e1 is solved by Hyman's recurrence in
// O(n^2) (see frequency_response.cpp) and y_k = (h_k D Q) z. Never through
// polynomial coefficients (they lose about 7 digits at 21 states).
#include <Eigen/Dense>
#include <complex>
#include <vector>

namespace antservo::analysis {

class FrequencyResponse {
 public:
  /// `outputs`: one row per output (m x n).
  FrequencyResponse(const Eigen::MatrixXd& F, const Eigen::VectorXd& g, const Eigen::MatrixXd& outputs);

  Eigen::Index states() const { return n_; }
  Eigen::Index outputs() const { return m_; }

  /// Points solved together by the kernel (see frequency_response.cpp).
  static constexpr int kLanes = 4;

  /// Responses of every output at s = j omega (omega in rad/s) into `y` (size outputs()).
  void evaluate(double omega, std::complex<double>* y) const;
  /// At a general complex point s.
  void evaluate(std::complex<double> s, std::complex<double>* y) const;
  /// One output at s = j omega.
  std::complex<double> at(double omega, Eigen::Index output) const;
  /// At s = j omega[i], i < count, into y[i * outputs() + k]: the fast path for sweeps.
  void evaluate_many(const double* omega, std::size_t count, std::complex<double>* y) const;
  /// At s = re[i] + j im[i].
  void evaluate_points(const double* re, const double* im, std::size_t count, std::complex<double>* y) const;

 private:
  Eigen::Index n_, m_;
  std::vector<double> T_;        // row-major upper Hessenberg, n x n
  std::vector<double> inv_sub_;  // 1 / T(i, i-1)
  double beta_ = 0.0;            // Q^T D^-1 g = beta e1
  Eigen::Index reach_ = 0;       // leading block reachable from the input
  std::vector<double> C_;   // row-major m x n, outputs * Q
  mutable std::vector<double> work_;  // z of kLanes points; not thread-safe
};

/// Reference: dense complex LU solve of (s I - F) x = g, y = outputs * x. O(n^3).
Eigen::VectorXcd dense_frequency_response(const Eigen::MatrixXd& F, const Eigen::VectorXd& g,
                                          const Eigen::MatrixXd& outputs, std::complex<double> s);

/// n log-spaced frequencies from `from` to `to` (inclusive), rad/s.
std::vector<double> log_space(double from, double to, int count);

}  // namespace antservo::analysis

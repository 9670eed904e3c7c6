#pragma once
// Frequency response y_k(j w) / u(j w) = h_k (j w I - F)^-1 g of a state model.
// F is reduced once to upper Hessenberg form T = Q^T F Q (orthogonal Q); at each
// frequency (j w I - T) z = Q^T g is solved by Gaussian elimination with partial
// pivoting between neighbouring rows, O(n^2), and y_k = (h_k Q) z. Never through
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

  /// Responses of every output at s = j omega (omega in rad/s) into `y` (size outputs()).
  void evaluate(double omega, std::complex<double>* y) const;
  /// At a general complex point s.
  void evaluate(std::complex<double> s, std::complex<double>* y) const;
  std::complex<double> evaluate(double omega, Eigen::Index output) const;

 private:
  Eigen::Index n_, m_;
  std::vector<double> T_;   // row-major upper Hessenberg, n x n
  std::vector<double> b_;   // Q^T g
  std::vector<double> C_;   // row-major m x n, outputs * Q
  mutable std::vector<std::complex<double>> work_;  // (n+1) * n upper-triangular rows + rhs
};

/// Reference: dense complex LU solve of (s I - F) x = g, y = outputs * x. O(n^3).
Eigen::VectorXcd dense_frequency_response(const Eigen::MatrixXd& F, const Eigen::VectorXd& g,
                                          const Eigen::MatrixXd& outputs, std::complex<double> s);

/// n log-spaced frequencies from `from` to `to` (inclusive), rad/s.
std::vector<double> log_space(double from, double to, int count);

}  // namespace antservo::analysis

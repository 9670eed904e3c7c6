#pragma once
// Poles, transmission zeros and factored transfer functions of a single-input,
// single-output model y = h (sI - F)^-1 g (no feedthrough).
#include <Eigen/Dense>
#include <complex>
#include <vector>

namespace antservo::analysis {

using Complex = std::complex<double>;
using Roots = std::vector<Complex>;

/// Eigenvalues of F, sorted (descending imaginary part within ascending |s|).
Roots poles(const Eigen::MatrixXd& F);

struct ZeroResult {
  Roots zeros;              ///< finite transmission zeros, n - relative_degree of them
  int relative_degree = 0;  ///< r: number of infinite zeros deflated
  double gain = 0.0;        ///< leading Markov parameter h F^(r-1) g: H(s) ~ gain / s^r at high s
};

/// Finite zeros of the system pencil [[F, g], [h, 0]] - s [[I, 0], [0, 0]].
/// Infinite zeros are deflated one at a time by orthogonal transformations
/// (Emami-Naeini & Van Dooren, Automatica 18, 1982, reduced to one input and one
/// output): rotate g onto the last state, drop that state's row and the input
/// column, and continue with the new feedthrough; the rank decision "feedthrough
/// is zero" is made relative to the size of the data, not on eigenvalue sizes.
/// The remaining regular pencil (with nonsingular E after a column compression)
/// is solved by QZ. Works with damping (non-symmetric F) and any relative degree.
/// Throws std::domain_error when the transfer function is identically zero.
ZeroResult transmission_zeros(const Eigen::MatrixXd& F, const Eigen::VectorXd& g,
                              const Eigen::RowVectorXd& h);

/// Independent exact method: the high-gain limit. With c = h F^(r-1), the zeros are
/// the eigenvalues of (I - g c / (c g)) F restricted to its invariant subspace
/// ker[h; hF; ...; h F^(r-1)] (orthonormal basis by QR). r from the Markov parameters.
Roots high_gain_zeros(const Eigen::MatrixXd& F, const Eigen::VectorXd& g, const Eigen::RowVectorXd& h);

/// Relative degree from the Markov parameters h F^k g (first one not negligible).
int relative_degree(const Eigen::MatrixXd& F, const Eigen::VectorXd& g, const Eigen::RowVectorXd& h);

/// The report's Mason-rule partition: eigenvalues of F with the listed (0-based)
/// rows and columns deleted (tachometer: {2, 3}; bullgear rate x1: {0, 1, 2, 3}).
Roots partition_zeros(const Eigen::MatrixXd& F, const std::vector<int>& deleted);

/// k prod(s - z) / prod(s - p), with the origin pole/zero pair of the rate
/// formulation identified (not hidden): when both a pole and a zero lie within
/// `origin_tolerance` of s = 0 they are taken out of the lists and reported.
struct FactoredTransferFunction {
  double gain = 0.0;
  Roots zeros;  ///< without the cancelled origin zero
  Roots poles;  ///< without the cancelled origin pole
  bool origin_cancelled = false;
  Complex cancelled_pole{0.0, 0.0};  ///< the computed values of the cancelled pair
  Complex cancelled_zero{0.0, 0.0};
  int relative_degree = 0;
  Complex evaluate(Complex s) const;
};
FactoredTransferFunction factor(const Eigen::MatrixXd& F, const Eigen::VectorXd& g,
                                const Eigen::RowVectorXd& h, const Roots& all_poles);

/// Sorting used for every printed root list: by |s|, then imaginary part descending.
void sort_roots(Roots& r);

}  // namespace antservo::analysis

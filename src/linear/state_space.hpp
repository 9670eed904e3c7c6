#pragma once
// A single-input linear state model x' = F x + G u with the three measured rates
// y_k = H_k x of the antenna axis (no direct feedthrough).
#include <Eigen/Dense>
#include <array>
#include <string>
#include <vector>

namespace antservo::linear {

enum class Output { Tachometer = 0, Encoder = 1, Autocollimator = 2 };
constexpr std::array<Output, 3> kAllOutputs = {Output::Tachometer, Output::Encoder, Output::Autocollimator};
const char* to_string(Output o);
/// Parses "tachometer", "encoder", "autocollimator"; throws std::invalid_argument otherwise.
Output parse_output(const std::string& s);

enum class Loop { Open, Closed };
const char* to_string(Loop l);

struct StateSpace {
  Loop loop = Loop::Open;
  Eigen::MatrixXd F;                  ///< n x n, 1/s (rates) and mixed units per state
  Eigen::VectorXd G;                  ///< n, input matrix for u (open: Q/V in motor rad/s; closed: rate command r)
  std::array<Eigen::RowVectorXd, 3> H;  ///< output rows, indexed by Output; motor-shaft rad/s
  std::vector<std::string> state_names; ///< e.g. "x1 bullgear rate"
  std::string input_name;

  Eigen::Index states() const { return F.rows(); }
  const Eigen::RowVectorXd& h(Output o) const { return H[static_cast<int>(o)]; }
};

}  // namespace antservo::linear

#pragma once
// Reproduction of Table 6a-6c of Hill (1987) from the built-in models: each set's
// poles and zeros recomputed and paired with the printed ones (see
// validation/table6.yaml for the data, the accuracy measure and the thresholds).
#include <string>
#include <vector>

#include "analysis/root_matching.hpp"
#include "linear/state_space.hpp"

namespace antservo::analysis {

struct Table6Set {
  std::string model;   ///< built-in model name
  int modes = 0;
  linear::Loop loop = linear::Loop::Closed;
  linear::Output output = linear::Output::Tachometer;
  std::string source;
  double pole_tolerance = 0.0, zero_tolerance = 0.0;
  bool zeros_exact = true;  ///< false: the report's superposition approximation
  bool complete = true;
  Roots poles, zeros;
};

struct Table6Result {
  Table6Set set;
  RootMatch poles, zeros;
  double exact_crosscheck = 0.0;  ///< worst relative gap, pencil zeros vs high-gain zeros
  double exact_tolerance = 0.0;
  bool poles_pass = false, zeros_pass = false, crosscheck_pass = false;
  bool pass() const { return poles_pass && zeros_pass && crosscheck_pass; }
  std::string label() const;
};

/// Reads the validation file (text; `file` names it in messages). Throws input::InputError.
std::vector<Table6Set> read_table6(const std::string& text, const std::string& file, double& exact_tolerance);
std::vector<Table6Result> run_table6(const std::vector<Table6Set>& sets, double exact_tolerance);

}  // namespace antservo::analysis

#pragma once
// The report's analysis of one axis: for each requested loop, the state model,
// its poles, and for each output the exact zeros and the factored transfer function.
// A function of (model, options), kept apart from the loader and from the writers.
#include <array>
#include <vector>

#include "analysis/poles_zeros.hpp"
#include "linear/lumped_axis.hpp"
#include "linear/state_space.hpp"
#include "model/axis_model.hpp"

namespace antservo::analysis {

struct LoopAnalysis {
  linear::StateSpace system;
  Roots poles;  ///< all eigenvalues of F, the origin pole included
  std::array<FactoredTransferFunction, 3> outputs;  ///< indexed by linear::Output
  const FactoredTransferFunction& tf(linear::Output o) const { return outputs[static_cast<int>(o)]; }
};

struct LinearAnalysis {
  model::AxisModel model;
  linear::LumpedAxis axis;
  std::vector<LoopAnalysis> loops;  ///< in the order requested
};

LinearAnalysis analyze_linear(const model::AxisModel& model, const linear::LumpedAxisOptions& options,
                              const std::vector<linear::Loop>& loops);

}  // namespace antservo::analysis

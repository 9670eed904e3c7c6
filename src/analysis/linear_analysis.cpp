#include "analysis/linear_analysis.hpp"

#include "linear/rate_loop_model.hpp"

namespace antservo::analysis {

LinearAnalysis analyze_linear(const model::AxisModel& model, const linear::LumpedAxisOptions& options,
                              const std::vector<linear::Loop>& loops) {
  LinearAnalysis a;
  a.model = model;
  a.axis = linear::lump(model, options);
  for (linear::Loop loop : loops) {
    LoopAnalysis la;
    la.system = linear::build(a.axis, loop);
    la.poles = poles(la.system.F);
    for (linear::Output o : linear::kAllOutputs)
      la.outputs[static_cast<int>(o)] = factor(la.system.F, la.system.G, la.system.h(o), la.poles);
    a.loops.push_back(std::move(la));
  }
  return a;
}

}  // namespace antservo::analysis

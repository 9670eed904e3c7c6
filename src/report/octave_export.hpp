#pragma once
// Octave/MATLAB script defining the state matrices, poles, zeros and gains of a
// linear analysis, and ss/zpk objects when the control package/toolbox is loaded.
#include <ostream>

#include "analysis/linear_analysis.hpp"

namespace antservo::report {

void write_linear_octave(std::ostream& os, const analysis::LinearAnalysis& a);

}  // namespace antservo::report

#pragma once
// Octave/MATLAB script defining the state matrices, poles, zeros and gains of a
// linear analysis, and ss/zpk objects when the control package/toolbox is loaded.
#include <ostream>
#include <string>

#include "analysis/linear_analysis.hpp"

namespace antservo::report {

void write_linear_octave(std::ostream& os, const analysis::LinearAnalysis& a);

/// One Octave/MATLAB assignment `name = [...];` of a matrix (a vector is a column).
void write_octave_matrix(std::ostream& os, const std::string& name, const Eigen::MatrixXd& M);

}  // namespace antservo::report

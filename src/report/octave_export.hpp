#pragma once
// Octave/MATLAB script defining the state matrices, poles, zeros and gains of a
// linear analysis, and ss/zpk objects when the control package/toolbox is loaded.
#include <ostream>
#include <string>
#include <vector>

#include "analysis/linear_analysis.hpp"

namespace antservo::report {

void write_linear_octave(std::ostream& os, const analysis::LinearAnalysis& a);

/// One Octave/MATLAB assignment `name = [...];` of a matrix (a vector is a column).
void write_octave_matrix(std::ostream& os, const std::string& name, const Eigen::MatrixXd& M);

/// `name = {'a', 'b', ...};` (a row cell array of quoted strings).
void write_octave_names(std::ostream& os, const std::string& name, const std::vector<std::string>& names);

/// The guard that is true when ss/zpk exist, in MATLAB (exist answers 2, 5 or 8 for
/// the Control System Toolbox's ss, a class) and in Octave (control package loaded).
extern const char* const kOctaveSsGuard;

/// `var.A, var.B, var.C, var.D`, `var.StateName`, `var.InputName`, `var.OutputName` and,
/// inside kOctaveSsGuard, `var.sys = ss(A, B, C, D, 'StateName', ..., 'InputName', ...,
/// 'OutputName', ...)`.
void write_octave_ss(std::ostream& os, const std::string& var, const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                     const Eigen::MatrixXd& C, const Eigen::MatrixXd& D, const std::vector<std::string>& state_names,
                     const std::vector<std::string>& input_names, const std::vector<std::string>& output_names);

}  // namespace antservo::report

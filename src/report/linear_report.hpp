#pragma once
// Writers for the linear analysis: a table laid out like Table 6 of Hill (1987),
// JSON and CSV for users' scripts, and an Octave/MATLAB script (octave_export.hpp).
#include <ostream>

#include "analysis/linear_analysis.hpp"

namespace antservo::report {

/// Header with the inertias used, then poles beside the zeros of each output.
void write_linear_table(std::ostream& os, const analysis::LinearAnalysis& a);
/// {"model", "axis", "modes", "loops": {"open"|"closed": {"states", "F", "G", "H", "poles", "outputs"}}}
void write_linear_json(std::ostream& os, const analysis::LinearAnalysis& a);
/// loop,output,kind,index,real,imag rows (kind: pole, zero, gain, cancelled_pole, cancelled_zero).
void write_linear_csv(std::ostream& os, const analysis::LinearAnalysis& a);

}  // namespace antservo::report

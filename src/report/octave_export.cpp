#include "report/octave_export.hpp"

#include <cstdio>
#include <string>

#include "report/json_writer.hpp"

namespace antservo::report {

namespace {
std::string num(double v) { return JsonWriter::number(v); }

void roots(std::ostream& os, const std::string& name, const analysis::Roots& r) {
  os << name << " = [";
  for (std::size_t i = 0; i < r.size(); ++i)
    os << (i ? "; " : "") << num(r[i].real()) << (r[i].imag() < 0 ? " - " : " + ") << num(std::abs(r[i].imag())) << "i";
  os << "];\n";
}
void matrix(std::ostream& os, const std::string& name, const Eigen::MatrixXd& M) { write_octave_matrix(os, name, M); }
}  // namespace

void write_octave_matrix(std::ostream& os, const std::string& name, const Eigen::MatrixXd& M) {
  os << name << " = [";
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    if (i) os << ";\n    ";
    for (Eigen::Index j = 0; j < M.cols(); ++j) os << (j ? " " : "") << num(M(i, j));
  }
  os << "];\n";
}

void write_linear_octave(std::ostream& os, const analysis::LinearAnalysis& a) {
  const auto& ax = a.axis;
  os << "% antservo linear model of " << a.model.name << " (" << model::to_string(a.model.axis) << "), " << ax.modes
     << " modes, structural damping " << num(ax.damping) << ".\n"
     << "% Model: R. E. Hill, JPL TDA Progress Report 42-91 (1987). Rates in motor-shaft rad/s,\n"
     << "% time in s. Outputs (rows of H): tachometer, encoder, autocollimator.\n"
     << "% Zeros include the s = 0 zero that cancels the s = 0 pole of the rate formulation.\n"
     << "% Run in Octave (pkg load control) or MATLAB (Control System Toolbox) to get ss/zpk objects.\n";
  os << "antservo_model = '" << a.model.name << "';\n";
  os << "output_names = {'tachometer', 'encoder', 'autocollimator'};\n";
  for (const auto& loop : a.loops) {
    const auto& ss = loop.system;
    const std::string p = std::string(linear::to_string(ss.loop)) + "_loop";
    os << "\n% " << p << ": input " << ss.input_name << "\n";
    os << p << " = struct();\n";
    matrix(os, p + ".F", ss.F);
    matrix(os, p + ".G", ss.G);
    Eigen::MatrixXd H(3, ss.states());
    for (int k = 0; k < 3; ++k) H.row(k) = ss.H[k];
    matrix(os, p + ".H", H);
    roots(os, p + ".poles", loop.poles);
    for (linear::Output o : linear::kAllOutputs) {
      const auto& tf = loop.tf(o);
      analysis::Roots z = tf.zeros;
      if (tf.origin_cancelled) z.push_back(tf.cancelled_zero);
      roots(os, p + ".zeros." + linear::to_string(o), z);
      os << p << ".gain." << linear::to_string(o) << " = " << num(tf.gain) << ";\n";
    }
    os << "if exist('ss') == 2 || exist('ss') == 5\n"
       << "  " << p << ".sys = ss(" << p << ".F, " << p << ".G, " << p << ".H, zeros(3, 1));\n"
       << "  " << p << ".zpk_tachometer = zpk(" << p << ".zeros.tachometer, " << p << ".poles, " << p << ".gain.tachometer);\n"
       << "end\n";
  }
}

}  // namespace antservo::report

#include "report/octave_export.hpp"

#include <cmath>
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

const char* const kOctaveSsGuard = "any(exist('ss') == [2 5 8]) || ~isempty(which('ss'))";

namespace {
std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("''") : std::string(1, c);
  return q + "'";
}
}  // namespace

void write_octave_names(std::ostream& os, const std::string& name, const std::vector<std::string>& names) {
  os << name << " = {";
  for (std::size_t i = 0; i < names.size(); ++i) os << (i ? ", " : "") << quoted(names[i]);
  os << "};\n";
}

void write_octave_ss(std::ostream& os, const std::string& var, const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                     const Eigen::MatrixXd& C, const Eigen::MatrixXd& D, const std::vector<std::string>& state_names,
                     const std::vector<std::string>& input_names, const std::vector<std::string>& output_names) {
  matrix(os, var + ".A", A);
  matrix(os, var + ".B", B);
  matrix(os, var + ".C", C);
  matrix(os, var + ".D", D);
  write_octave_names(os, var + ".StateName", state_names);
  write_octave_names(os, var + ".InputName", input_names);
  write_octave_names(os, var + ".OutputName", output_names);
  os << "if " << kOctaveSsGuard << "\n"
     << "  " << var << ".sys = ss(" << var << ".A, " << var << ".B, " << var << ".C, " << var << ".D, 'StateName', " << var
     << ".StateName, 'InputName', " << var << ".InputName, 'OutputName', " << var << ".OutputName);\n"
     << "end\n";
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
    if (ss.loop == linear::Loop::Closed) {
      // the one input scaling of docs/linear-model.md ("Input scaling")
      const double B0 = ax.rate_loop.input_scale_B0();
      os << "% Input scaling: r is the rate loop's command in tachometer units (motor rad/s), entering\n"
         << "% before the forward network, as in the report. Its DC gain to the tachometer is 1/B(0) =\n"
         << "% P1/Z1 = " << num(1.0 / B0) << " (" << num(-20.0 * std::log10(B0)) << " dB) times L(0)/(1 + L(0)), L(0) the valve loop's DC\n"
         << "% gain (antservo loop), as antservo freqresp --loop closed shows. A commanded axis rate (motor\n"
         << "% rad/s) enters as r = B(0) times it (DC gain L(0)/(1 + L(0)), close to 1): the input of antservo\n"
         << "% linearize, step --input axis-rate and the position loop. " << p << ".input_scale_B0 is B(0).\n";
    }
    os << p << " = struct();\n";
    if (ss.loop == linear::Loop::Closed)
      os << p << ".input_scale_B0 = " << num(ax.rate_loop.input_scale_B0()) << ";\n";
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
    // the same model as an ss object with names, and a zpk per output
    std::vector<std::string> states = ss.state_names;
    if (states.size() != static_cast<std::size_t>(ss.states())) states.assign(ss.states(), "");
    write_octave_names(os, p + ".StateName", states);
    write_octave_names(os, p + ".InputName", {ss.input_name});
    write_octave_names(os, p + ".OutputName", {"tachometer", "encoder", "autocollimator"});
    os << "if " << kOctaveSsGuard << "\n"
       << "  " << p << ".sys = ss(" << p << ".F, " << p << ".G, " << p << ".H, zeros(3, 1), 'StateName', " << p << ".StateName, 'InputName', "
       << p << ".InputName, 'OutputName', " << p << ".OutputName);\n";
    for (linear::Output o : linear::kAllOutputs) {
      const std::string on = linear::to_string(o);
      os << "  " << p << ".zpk_" << on << " = zpk(" << p << ".zeros." << on << ", " << p << ".poles, " << p << ".gain." << on
         << ", 'InputName', " << p << ".InputName, 'OutputName', {'" << on << "'});\n";
    }
    os << "end\n";
  }
}

}  // namespace antservo::report

#include "report/linear_report.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <string>

#include "model/units.hpp"
#include "report/json_writer.hpp"

namespace antservo::report {

using analysis::Complex;
using analysis::Roots;
using linear::Output;

namespace {

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

std::string pad(const std::string& s, std::size_t width) {
  return s.size() >= width ? s : s + std::string(width - s.size(), ' ');
}

std::string upper(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

std::string inertia(double kgm2) {
  return fmt("%.4f", kgm2 / units::kFtLbS2ToKgM2) + " (" + fmt("%.4f", kgm2) + ")";
}

// A component below 1e-11 of the root's size is roundoff, far below the 5 printed
// digits: shown as 0, as the report does (JSON and CSV keep the computed value).
double shown(double component, const Complex& z) {
  return std::abs(component) <= 1e-11 * std::abs(z) ? 0.0 : component;
}

// The report lists roots from the highest frequency down.
Roots report_order(Roots r) {
  analysis::sort_roots(r);
  std::reverse(r.begin(), r.end());
  // keep conjugates as (+imag, -imag)
  for (std::size_t i = 0; i + 1 < r.size(); ++i)
    if (r[i].imag() < 0 && std::abs(r[i] - std::conj(r[i + 1])) <= 1e-12 * std::abs(r[i])) std::swap(r[i], r[i + 1]);
  return r;
}

void write_header(std::ostream& os, const analysis::LinearAnalysis& a, const analysis::LoopAnalysis& loop) {
  const auto& ax = a.axis;
  os << upper(a.model.name) << "   " << upper(linear::to_string(loop.system.loop)) << " "
     << (loop.system.loop == linear::Loop::Closed ? "RATE LOOP" : "LOOP (VALVE FLOW TO RATES)") << "   "
     << ax.modes << " MODES   STRUCTURAL DAMPING " << fmt("%g", ax.damping) << "   " << loop.system.states()
     << " STATES\n";
  os << "INERTIAS USED, ft-lb-s^2 (kg-m^2) at the motor shaft:\n";
  os << "  RESIDUAL J_B " << inertia(ax.J_B);
  if (ax.modes < ax.listed_modes) os << "  [listed " << inertia(ax.J_B_listed) << " + " << (ax.listed_modes - ax.modes) << " dropped mode(s)]";
  os << "\n  MOTOR J_m " << inertia(ax.J_m) << "\n";
  for (int i = 0; i < ax.modes; ++i)
    os << "  MODE " << (i + 1) << "  J_" << (i + 1) << " " << inertia(ax.J[i]) << "  omega " << fmt("%.4f", ax.omega[i])
       << " rad/s  a_" << (i + 1) << " " << fmt("%.4f", ax.a[i]) << "\n";
  os << "  a0 " << fmt("%.4f", ax.a0) << "   K_G " << fmt("%.6g", ax.K_G) << " N-m/rad   omega_m " << fmt("%.4f", ax.omega_m)
     << " rad/s   D/C " << fmt("%.4f", ax.D_over_C) << " 1/s\n";
  if (ax.has_alidade)
    os << "  ALIDADE J_A1 " << inertia(ax.J_A1) << "  J_A2 " << inertia(ax.J_A2) << "\n";
  if (loop.system.loop == linear::Loop::Closed)
    os << "  RATE LOOP K_r " << fmt("%.6g", ax.K_r) << " 1/s^2 (K_r/omega_m^2 = " << fmt("%.6g", ax.rate_loop.gain_over_omega_m2)
       << "), forward (s+" << fmt("%g", ax.rate_loop.forward_zero) << ")/(s+" << fmt("%g", ax.rate_loop.forward_pole)
       << "), feedback (s+" << fmt("%g", ax.rate_loop.feedback_zero) << ")/(s+" << fmt("%g", ax.rate_loop.feedback_pole) << ")\n";
}

void json_roots(JsonWriter& w, const Roots& r) {
  w.begin_array();
  for (const auto& z : r) w.begin_array().value(z.real()).value(z.imag()).end_array();
  w.end_array();
}

void json_complex(JsonWriter& w, const Complex& z) { w.begin_array().value(z.real()).value(z.imag()).end_array(); }

}  // namespace

void write_linear_table(std::ostream& os, const analysis::LinearAnalysis& a) {
  for (const auto& loop : a.loops) {
    write_header(os, a, loop);
    std::vector<Roots> cols;
    const auto& tf0 = loop.tf(Output::Tachometer);
    cols.push_back(report_order(tf0.poles));
    for (Output o : linear::kAllOutputs) cols.push_back(report_order(loop.tf(o).zeros));
    os << "\n" << pad("          POLES", 27);
    for (Output o : linear::kAllOutputs) os << pad("      " + upper(linear::to_string(o)) + " ZEROS", 27);
    os << "\n";
    for (int c = 0; c < 4; ++c) os << "      REAL         IMAG    ";
    os << "\n";
    std::size_t rows = 0;
    for (const auto& c : cols) rows = std::max(rows, c.size());
    for (std::size_t i = 0; i < rows; ++i) {
      for (const auto& c : cols) {
        if (i < c.size()) os << fmt(" %12.4E", shown(c[i].real(), c[i])) << fmt(" %12.4E ", shown(c[i].imag(), c[i]));
        else os << std::string(27, ' ');
      }
      os << "\n";
    }
    os << std::string(27, ' ');
    for (Output o : linear::kAllOutputs)
      os << pad("  GAIN " + fmt("%.6E", loop.tf(o).gain) + "  r=" + std::to_string(loop.tf(o).relative_degree), 27);
    os << "\n";
    bool all_cancel = true;
    for (Output o : linear::kAllOutputs) all_cancel = all_cancel && loop.tf(o).origin_cancelled;
    if (all_cancel) {
      os << "The pole at s = 0 of the rate formulation (computed " << fmt("%.3g", tf0.cancelled_pole.real())
         << ") cancels a zero at s = 0 in every output (computed";
      for (Output o : linear::kAllOutputs) os << " " << fmt("%.3g", loop.tf(o).cancelled_zero.real());
      os << "); the pair is left out above, as in the report.\n";
    } else {
      for (Output o : linear::kAllOutputs)
        if (!loop.tf(o).origin_cancelled)
          os << "Note: " << linear::to_string(o) << " has no cancelling pole/zero pair at s = 0.\n";
    }
    os << "Components below 1e-11 of a root's modulus are printed as 0 (roundoff; JSON/CSV keep them).\n";
    os << "Transfer function y/u = GAIN * prod(s - zero) / prod(s - pole), rad/s; rates at the motor shaft.\n\n";
  }
}

void write_linear_json(std::ostream& os, const analysis::LinearAnalysis& a) {
  JsonWriter w(os);
  const auto& ax = a.axis;
  w.begin_object();
  w.field("model", a.model.name).field("axis", model::to_string(a.model.axis)).field("modes", ax.modes);
  w.field("structural_damping", ax.damping);
  w.field("units", "rad/s at the motor shaft; inertias kg-m^2; stiffness N-m/rad");
  w.key("inertias_used").begin_object();
  w.field("J_B", ax.J_B).field("J_B_listed", ax.J_B_listed).field("J_m", ax.J_m);
  w.key("J_modes").begin_array();
  for (double j : ax.J) w.value(j);
  w.end_array();
  if (ax.has_alidade) w.field("J_A1", ax.J_A1).field("J_A2", ax.J_A2);
  w.end_object();
  w.field("a0", ax.a0).field("K_G", ax.K_G).field("K_r", ax.K_r);
  w.key("loops").begin_object();
  for (const auto& loop : a.loops) {
    const auto& ss = loop.system;
    w.key(linear::to_string(ss.loop)).begin_object();
    w.field("states", static_cast<int>(ss.states())).field("input", ss.input_name);
    // the one input scaling (docs/linear-model.md): a commanded axis rate is r = B(0) times it
    if (ss.loop == linear::Loop::Closed) w.field("input_scale_B0", ax.rate_loop.input_scale_B0());
    w.key("state_names").begin_array();
    for (const auto& n : ss.state_names) w.value(n);
    w.end_array();
    w.key("F").begin_array();
    for (Eigen::Index i = 0; i < ss.F.rows(); ++i) {
      w.begin_array();
      for (Eigen::Index j = 0; j < ss.F.cols(); ++j) w.value(ss.F(i, j));
      w.end_array();
    }
    w.end_array();
    w.key("G").begin_array();
    for (Eigen::Index i = 0; i < ss.G.size(); ++i) w.value(ss.G(i));
    w.end_array();
    w.key("H").begin_object();
    for (Output o : linear::kAllOutputs) {
      w.key(linear::to_string(o)).begin_array();
      for (Eigen::Index j = 0; j < ss.h(o).size(); ++j) w.value(ss.h(o)(j));
      w.end_array();
    }
    w.end_object();
    w.key("poles");
    json_roots(w, loop.poles);
    w.key("outputs").begin_object();
    for (Output o : linear::kAllOutputs) {
      const auto& tf = loop.tf(o);
      w.key(linear::to_string(o)).begin_object();
      Roots zeros = tf.zeros;
      if (tf.origin_cancelled) zeros.push_back(tf.cancelled_zero);
      analysis::sort_roots(zeros);
      w.key("zeros");
      json_roots(w, zeros);
      w.field("gain", tf.gain).field("relative_degree", tf.relative_degree);
      w.key("origin_cancellation");
      if (tf.origin_cancelled) {
        w.begin_object().key("pole");
        json_complex(w, tf.cancelled_pole);
        w.key("zero");
        json_complex(w, tf.cancelled_zero);
        w.end_object();
      } else {
        w.null();
      }
      w.end_object();
    }
    w.end_object();
    w.end_object();
  }
  w.end_object();
  w.end_object();
}

void write_linear_csv(std::ostream& os, const analysis::LinearAnalysis& a) {
  os << "loop,output,kind,index,real,imag\n";
  auto row = [&](const char* loop, const std::string& out, const char* kind, std::size_t i, Complex z) {
    os << loop << ',' << out << ',' << kind << ',' << i << ',' << JsonWriter::number(z.real()) << ','
       << JsonWriter::number(z.imag()) << '\n';
  };
  for (const auto& loop : a.loops) {
    const char* l = linear::to_string(loop.system.loop);
    for (std::size_t i = 0; i < loop.poles.size(); ++i) row(l, "all", "pole", i + 1, loop.poles[i]);
    for (Output o : linear::kAllOutputs) {
      const auto& tf = loop.tf(o);
      for (std::size_t i = 0; i < tf.zeros.size(); ++i) row(l, linear::to_string(o), "zero", i + 1, tf.zeros[i]);
      row(l, linear::to_string(o), "gain", 1, tf.gain);
      if (tf.origin_cancelled) {
        row(l, linear::to_string(o), "cancelled_pole", 1, tf.cancelled_pole);
        row(l, linear::to_string(o), "cancelled_zero", 1, tf.cancelled_zero);
      }
    }
  }
}

}  // namespace antservo::report

#include "analysis/table6_validation.hpp"

#include <algorithm>
#include <cmath>

#include "linear/lumped_axis.hpp"
#include "linear/rate_loop_model.hpp"
#include "model/model_loader.hpp"
#include "input/yaml_util.hpp"

namespace antservo::analysis {

namespace {

Roots read_roots(const input::Document& doc, const YAML::Node& n, const std::string& path) {
  if (!n.IsSequence()) doc.fail(path, n, "expected a list of [real, imag] pairs");
  Roots out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const auto v = doc.number_list(n[i], path + "[" + std::to_string(i) + "]");
    if (v.size() != 2) doc.fail(path + "[" + std::to_string(i) + "]", n[i], "expected [real, imag]");
    out.emplace_back(v[0], v[1]);
  }
  return out;
}

// Removes the root nearest the origin when it is an origin root of the rate formulation.
Roots without_origin(Roots r, double scale) {
  auto it = std::min_element(r.begin(), r.end(), [](const Complex& a, const Complex& b) { return std::abs(a) < std::abs(b); });
  if (it != r.end() && std::abs(*it) <= 1e-9 * std::max(1.0, scale)) r.erase(it);
  return r;
}

}  // namespace

std::string Table6Result::label() const {
  return set.model + ", " + std::to_string(set.modes) + " modes, " + linear::to_string(set.loop) + " loop, " +
         linear::to_string(set.output) + " (" + set.source.substr(0, set.source.find(';')) + ")";
}

std::vector<Table6Set> read_table6(const std::string& text, const std::string& file, double& exact_tolerance) {
  input::Document doc(text, file);
  doc.reject_unknown_keys(doc.root(), "", {"exact_tolerance", "tables"});
  exact_tolerance = doc.number(doc.required(doc.root(), "", "exact_tolerance"), "exact_tolerance");
  const YAML::Node tables = doc.required(doc.root(), "", "tables");
  if (!tables.IsSequence()) doc.fail("tables", tables, "expected a list of sets");
  std::vector<Table6Set> sets;
  for (std::size_t i = 0; i < tables.size(); ++i) {
    const std::string p = "tables[" + std::to_string(i) + "]";
    const YAML::Node t = tables[i];
    doc.require_map(t, p);
    doc.reject_unknown_keys(t, p, {"model", "modes", "loop", "output", "source", "tolerance", "zeros_method",
                                   "complete", "poles", "zeros"});
    Table6Set s;
    s.model = doc.string(doc.required(t, p, "model"), p + ".model");
    s.modes = static_cast<int>(doc.integer(doc.required(t, p, "modes"), p + ".modes", 1, model::kMaxModes));
    const YAML::Node loop = doc.required(t, p, "loop");
    const std::string l = doc.string(loop, p + ".loop");
    if (l != "open" && l != "closed") doc.fail(p + ".loop", loop, "expected open or closed");
    s.loop = l == "open" ? linear::Loop::Open : linear::Loop::Closed;
    const YAML::Node out = doc.required(t, p, "output");
    try {
      s.output = linear::parse_output(doc.string(out, p + ".output"));
    } catch (const std::invalid_argument& e) {
      doc.fail(p + ".output", out, e.what());
    }
    s.source = doc.string(doc.required(t, p, "source"), p + ".source");
    const YAML::Node tol = doc.required(t, p, "tolerance");
    doc.require_map(tol, p + ".tolerance");
    s.pole_tolerance = doc.number(doc.required(tol, p + ".tolerance", "poles"), p + ".tolerance.poles");
    s.zero_tolerance = doc.number(doc.required(tol, p + ".tolerance", "zeros"), p + ".tolerance.zeros");
    const YAML::Node zm = doc.required(t, p, "zeros_method");
    const std::string m = doc.string(zm, p + ".zeros_method");
    if (m != "exact" && m != "report-superposition") doc.fail(p + ".zeros_method", zm, "expected exact or report-superposition");
    s.zeros_exact = m == "exact";
    s.complete = doc.boolean(doc.required(t, p, "complete"), p + ".complete");
    s.poles = read_roots(doc, doc.required(t, p, "poles"), p + ".poles");
    s.zeros = read_roots(doc, doc.required(t, p, "zeros"), p + ".zeros");
    sets.push_back(std::move(s));
  }
  return sets;
}

std::vector<Table6Result> run_table6(const std::vector<Table6Set>& sets, double exact_tolerance) {
  std::vector<Table6Result> results;
  for (const auto& s : sets) {
    const model::AxisModel m = model::load_model(s.model);
    linear::LumpedAxisOptions opt;
    opt.modes = s.modes;
    opt.damping = 0.0;  // the report ran undamped
    const linear::StateSpace ss = linear::build(linear::lump(m, opt), s.loop);
    const double scale = ss.F.lpNorm<Eigen::Infinity>();
    const Roots p = without_origin(poles(ss.F), scale);
    const ZeroResult zr = transmission_zeros(ss.F, ss.G, ss.h(s.output));
    const Roots z = without_origin(zr.zeros, scale);
    Table6Result r;
    r.set = s;
    r.exact_tolerance = exact_tolerance;
    r.poles = match_roots(s.poles, p);
    r.zeros = match_roots(s.zeros, z);
    const Roots hg = without_origin(high_gain_zeros(ss.F, ss.G, ss.h(s.output)), scale);
    const RootMatch cross = match_roots(z, hg);
    r.exact_crosscheck = cross.worst_relative_error();
    r.crosscheck_pass = cross.unmatched_reference == 0 && cross.unmatched_computed.empty() &&
                        r.exact_crosscheck <= exact_tolerance;
    auto counts_ok = [&](const RootMatch& mm) {
      return mm.unmatched_reference == 0 && (!s.complete || mm.unmatched_computed.empty());
    };
    r.poles_pass = counts_ok(r.poles) && r.poles.worst_relative_error() <= s.pole_tolerance;
    r.zeros_pass = s.zeros_exact ? counts_ok(r.zeros) && r.zeros.worst_relative_error() <= s.zero_tolerance
                                 : r.zeros.unmatched_reference == 0;  // approximate: shown, tested by the cross-check
    results.push_back(std::move(r));
  }
  return results;
}

}  // namespace antservo::analysis

#include "model/model_loader.hpp"

#include "io/input_file.hpp"
#include "io/text.hpp"

#include "model/embedded_files.hpp"
#include "model/units.hpp"

namespace antservo::model {

using input::Document;

namespace {

const std::vector<std::string> kTopKeys = {
    "name", "axis", "units", "J_B", "inertia_ratios", "J_m", "omega_G", "mode_frequencies",
    "omega_m", "D_over_C", "a", "J_A1", "J_A2", "omega_A1", "omega_A2", "gear_ratio",
    "structural_damping", "rate_loop", "mode_overrides"};
const std::vector<std::string> kAlidadeKeys = {"J_A1", "J_A2", "omega_A1", "omega_A2"};

struct Units {
  double inertia = 1.0;
  double frequency = 1.0;
};

Units read_units(const Document& doc) {
  const YAML::Node& root = doc.root();
  YAML::Node u = doc.required(root, "", "units");
  doc.require_map(u, "units");
  doc.reject_unknown_keys(u, "units", {"inertia", "frequency", "D_over_C"});
  Units out;
  YAML::Node in = doc.required(u, "units", "inertia");
  try {
    out.inertia = units::inertia_to_si(doc.string(in, "units.inertia"));
  } catch (const std::invalid_argument& e) {
    doc.fail("units.inertia", in, std::string(e.what()) + ", got '" + in.Scalar() + "'");
  }
  YAML::Node fr = doc.required(u, "units", "frequency");
  try {
    out.frequency = units::frequency_to_si(doc.string(fr, "units.frequency"));
  } catch (const std::invalid_argument& e) {
    doc.fail("units.frequency", fr, std::string(e.what()) + ", got '" + fr.Scalar() + "'");
  }
  YAML::Node dc = doc.required(u, "units", "D_over_C");
  if (doc.string(dc, "units.D_over_C") != "1/s")
    doc.fail("units.D_over_C", dc, "expected 1/s, got '" + dc.Scalar() + "'");
  return out;
}

// Reads a required scalar and checks it is positive (inertia, frequency, ratio).
double positive_number(const Document& doc, const YAML::Node& map, const std::string& key,
                       const char* what) {
  YAML::Node n = doc.required(map, "", key);
  const double v = doc.number(n, key);
  if (!(v > 0.0)) doc.fail(key, n, std::string("expected a positive ") + what + ", got " + n.Scalar());
  return v;
}

void read_rate_loop(const Document& doc, AxisModel& m) {
  const std::string path = "rate_loop";
  YAML::Node rl = doc.required(doc.root(), "", path);
  doc.require_map(rl, path);
  doc.reject_unknown_keys(rl, path, {"K_r", "K_r_at_omega_m", "K_r_over_omega_m2", "forward_zero",
                                     "forward_pole", "feedback_zero", "feedback_pole"});
  auto corner = [&](const char* key) {
    YAML::Node n = doc.required(rl, path, key);
    const std::string full = path + "." + key;
    const double v = doc.number(n, full);
    if (!(v > 0.0)) doc.fail(full, n, "expected a positive corner frequency in rad/s, got " + n.Scalar());
    return v;
  };
  m.rate_loop.forward_zero = corner("forward_zero");
  m.rate_loop.forward_pole = corner("forward_pole");
  m.rate_loop.feedback_zero = corner("feedback_zero");
  m.rate_loop.feedback_pole = corner("feedback_pole");
  const bool has_pair = rl["K_r"].IsDefined() || rl["K_r_at_omega_m"].IsDefined();
  const bool has_ratio = rl["K_r_over_omega_m2"].IsDefined();
  if (has_pair && has_ratio)
    doc.fail(path + ".K_r_over_omega_m2", rl["K_r_over_omega_m2"],
             "give the loop gain either as K_r with K_r_at_omega_m, or as K_r_over_omega_m2, not both");
  if (has_ratio) {
    YAML::Node n = rl["K_r_over_omega_m2"];
    const double g = doc.number(n, path + ".K_r_over_omega_m2");
    if (g < 0.0) doc.fail(path + ".K_r_over_omega_m2", n, "expected a non-negative loop gain, got " + n.Scalar());
    m.rate_loop.gain_over_omega_m2 = g;
    return;
  }
  if (!has_pair)
    doc.fail(path + ".K_r", rl, "missing key: the loop gain, as K_r (1/s^2) with K_r_at_omega_m (rad/s), or as K_r_over_omega_m2");
  YAML::Node kn = doc.required(rl, path, "K_r");
  YAML::Node wn = doc.required(rl, path, "K_r_at_omega_m");
  const double k = doc.number(kn, path + ".K_r");
  const double w = doc.number(wn, path + ".K_r_at_omega_m");
  if (k < 0.0) doc.fail(path + ".K_r", kn, "expected a non-negative gain in 1/s^2, got " + kn.Scalar());
  if (!(w >= ModelLimits::kFrequencyMin && w <= ModelLimits::kFrequencyMax))
    doc.fail(path + ".K_r_at_omega_m", wn, "expected a frequency in rad/s within [" + value_text(ModelLimits::kFrequencyMin) + ", " +
                                               value_text(ModelLimits::kFrequencyMax) + "], got " + wn.Scalar());
  m.rate_loop.gain_over_omega_m2 = k / (w * w);
}

}  // namespace

AxisModel parse_model(const std::string& text, const std::string& file,
                      const std::vector<input::Override>& overrides, const LoadRequest& request) {
  Document doc(text, file, overrides);
  const YAML::Node& root = doc.root();
  doc.reject_unknown_keys(root, "", kTopKeys);
  AxisModel m;
  {
    YAML::Node nn = doc.required(root, "", "name");
    m.name = doc.string(nn, "name");
    if (const std::string problem = io::name_problem(m.name); !problem.empty())
      doc.fail("name", nn, "expected a name of letters, digits and . _ + - (it titles plots and names folders), got " + problem);
  }
  {
    YAML::Node ax = doc.required(root, "", "axis");
    const std::string a = doc.string(ax, "axis");
    if (a == "azimuth") m.axis = Axis::Azimuth;
    else if (a == "elevation") m.axis = Axis::Elevation;
    else doc.fail("axis", ax, "expected azimuth or elevation, got '" + a + "'");
  }
  const Units u = read_units(doc);

  m.J_B = positive_number(doc, root, "J_B", "inertia") * u.inertia;
  m.J_m = positive_number(doc, root, "J_m", "inertia") * u.inertia;
  m.omega_G = positive_number(doc, root, "omega_G", "frequency") * u.frequency;
  m.omega_m = positive_number(doc, root, "omega_m", "frequency") * u.frequency;
  {
    YAML::Node n = doc.required(root, "", "D_over_C");
    m.D_over_C = doc.number(n, "D_over_C");
    if (m.D_over_C < 0.0) doc.fail("D_over_C", n, "expected a non-negative rate in 1/s, got " + n.Scalar());
  }
  m.gear_ratio = positive_number(doc, root, "gear_ratio", "gear ratio");
  if (YAML::Node z = root["structural_damping"]; z.IsDefined()) {
    m.structural_damping = doc.number(z, "structural_damping");
    if (m.structural_damping < 0.0 || m.structural_damping >= 1.0)
      doc.fail("structural_damping", z, "expected a damping ratio in [0, 1), got " + z.Scalar());
  }

  // Structural modes: three parallel lists of equal length.
  YAML::Node rn = doc.required(root, "", "inertia_ratios");
  YAML::Node fn = doc.required(root, "", "mode_frequencies");
  YAML::Node an = doc.required(root, "", "a");
  const auto ratios = doc.number_list(rn, "inertia_ratios");
  const auto freqs = doc.number_list(fn, "mode_frequencies");
  const auto weights = doc.number_list(an, "a");
  if (freqs.empty()) doc.fail("mode_frequencies", fn, "expected at least one structural mode");
  if (freqs.size() > static_cast<std::size_t>(kMaxModes))
    doc.fail("mode_frequencies", fn, "expected at most " + std::to_string(kMaxModes) + " structural modes, got " +
                                         std::to_string(freqs.size()));
  if (ratios.size() != freqs.size())
    doc.fail("inertia_ratios", rn, "expected " + std::to_string(freqs.size()) +
             " entries (one per entry of mode_frequencies), got " + std::to_string(ratios.size()));
  if (weights.size() != freqs.size())
    doc.fail("a", an, "expected " + std::to_string(freqs.size()) +
             " entries (one per entry of mode_frequencies), got " + std::to_string(weights.size()));
  for (std::size_t i = 0; i < freqs.size(); ++i) {
    const std::string idx = "[" + std::to_string(i) + "]";
    if (!(ratios[i] > 0.0))
      doc.fail("inertia_ratios" + idx, rn[i], "expected a positive inertia ratio J_i/J_B, got " + rn[i].Scalar());
    if (!(freqs[i] > 0.0))
      doc.fail("mode_frequencies" + idx, fn[i], "expected a positive frequency, got " + fn[i].Scalar());
    m.modes.push_back({ratios[i], freqs[i] * u.frequency, weights[i]});
  }

  if (request.modes == 0 || request.modes < -1)
    doc.fail("mode_frequencies", fn, "--modes " + std::to_string(request.modes) + ": expected at least 1 mode");
  if (request.modes > static_cast<int>(freqs.size()))
    doc.fail("mode_frequencies", fn, "--modes " + std::to_string(request.modes) + " asks for more modes than the file lists (" +
             std::to_string(freqs.size()) + ")");

  // Composite-mode overrides: explicit replacement of a listed mode's data.
  if (YAML::Node ov = root["mode_overrides"]; ov.IsDefined()) {
    if (!ov.IsSequence()) doc.fail("mode_overrides", ov, "expected a list of {mode, inertia_ratio, frequency, a}");
    for (std::size_t k = 0; k < ov.size(); ++k) {
      const std::string p = "mode_overrides[" + std::to_string(k) + "]";
      YAML::Node e = ov[k];
      doc.require_map(e, p);
      doc.reject_unknown_keys(e, p, {"mode", "inertia_ratio", "frequency", "a"});
      YAML::Node mn = doc.required(e, p, "mode");
      const long idx = doc.integer(mn, p + ".mode");
      if (idx < 1 || idx > static_cast<long>(m.modes.size()))
        doc.fail(p + ".mode", mn, "expected a mode number from 1 to " + std::to_string(m.modes.size()) + ", got " + mn.Scalar());
      StructureMode& mode = m.modes[static_cast<std::size_t>(idx - 1)];
      if (e.size() < 2) doc.fail(p, e, "expected at least one of inertia_ratio, frequency, a to override");
      if (YAML::Node r = e["inertia_ratio"]; r.IsDefined()) {
        mode.inertia_ratio = doc.number(r, p + ".inertia_ratio");
        if (!(mode.inertia_ratio > 0.0)) doc.fail(p + ".inertia_ratio", r, "expected a positive inertia ratio, got " + r.Scalar());
      }
      if (YAML::Node f = e["frequency"]; f.IsDefined()) {
        const double v = doc.number(f, p + ".frequency");
        if (!(v > 0.0)) doc.fail(p + ".frequency", f, "expected a positive frequency, got " + f.Scalar());
        mode.frequency = v * u.frequency;
      }
      if (YAML::Node w = e["a"]; w.IsDefined()) mode.a = doc.number(w, p + ".a");
    }
  }
  double sum_a = 0.0;
  for (const auto& mode : m.modes) sum_a += mode.a;
  if (sum_a > 1.0 + 1e-12)
    doc.fail("a", an, "expected autocollimator weights summing to at most 1 (a0 = 1 - sum(a_i)), got a sum of " +
             std::to_string(sum_a));

  // Alidade: required for elevation, refused for azimuth.
  bool any_alidade = false;
  for (const auto& k : kAlidadeKeys) any_alidade = any_alidade || root[k].IsDefined();
  if (m.axis == Axis::Azimuth && any_alidade) {
    for (const auto& k : kAlidadeKeys)
      if (root[k].IsDefined())
        doc.fail(k, root[k], "alidade data belongs to an elevation axis; an azimuth axis has a rigid pedestal");
  }
  if (m.axis == Axis::Elevation) {
    for (const auto& k : kAlidadeKeys)
      if (!root[k].IsDefined())
        doc.fail(k, root, "missing key: an elevation axis needs the alidade data J_A1, J_A2, omega_A1, omega_A2");
    Alidade al;
    al.J_A1 = positive_number(doc, root, "J_A1", "inertia") * u.inertia;
    al.J_A2 = positive_number(doc, root, "J_A2", "inertia") * u.inertia;
    al.omega_A1 = positive_number(doc, root, "omega_A1", "frequency") * u.frequency;
    al.omega_A2 = positive_number(doc, root, "omega_A2", "frequency") * u.frequency;
    m.alidade = al;
  }
  read_rate_loop(doc, m);

  // Belt and braces: the struct's own rules (also used for models built in code).
  const auto issues = m.validate();
  if (!issues.empty()) {
    const auto& i = issues.front();
    doc.fail_issue(i.field, i.value, i.rule);
  }
  return m;
}

std::vector<std::string> builtin_model_names() {
  std::vector<std::string> names;
  for (const auto& f : embedded::files()) {
    std::string p = f.path;
    if (p.rfind("models/", 0) == 0) names.push_back(p.substr(7, p.size() - 7 - 5));
  }
  return names;
}

const char* builtin_file(const std::string& path) {
  for (const auto& f : embedded::files())
    if (path == f.path) return f.text;
  throw std::invalid_argument("no built-in file " + path);
}

AxisModel load_model(const std::string& path_or_name, const std::vector<input::Override>& overrides,
                     const LoadRequest& request) {
  if (io::path_exists(path_or_name))
    return parse_model(io::read_input_file(path_or_name, "model file"), path_or_name, overrides, request);
  for (const auto& name : builtin_model_names())
    if (name == path_or_name) {
      const std::string path = "models/" + name + ".yaml";
      return parse_model(builtin_file(path), path + " (built-in)", overrides, request);
    }
  std::string list;
  for (const auto& n : builtin_model_names()) list += " " + n;
  throw input::InputError(path_or_name, 0, "", "no such file, and not a built-in model (built-in:" + list + ")");
}

const std::vector<std::string>& model_file_keys() { return kTopKeys; }

}  // namespace antservo::model

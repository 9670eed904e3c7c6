#include "simulation/scenario.hpp"

#include "hydraulics/countertorque_circuit.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "io/input_file.hpp"
#include "io/text.hpp"
#include "model/model_loader.hpp"
#include "model/units.hpp"

namespace antservo::simulation {

using input::Document;

namespace {

/// The slowest mean wind a gust spectrum is generated for, m/s: below it the
/// spectrum's length-over-speed scale leaves double's range (1e-300 m/s gave a
/// non-finite state matrix).
constexpr double kMinGustSpeed = 0.1;
/// machine.position_loop: {type, sensor, kp, ki, anti_windup, tracking_gain,
/// rate_limit (deg/s at the axis), accel_limit (deg/s^2), accel_tracking_rate (1/s),
/// slew_threshold and track_threshold (deg)}; `to_motor` turns axis deg into motor rad.
void read_position_loop(const Document& doc, const YAML::Node& pn, control::PositionLoopSettings& pl, double to_motor) {
  const std::string path = "machine.position_loop";
  doc.require_map(pn, path);
  doc.reject_unknown_keys(pn, path, {"type", "sensor", "kp", "ki", "anti_windup", "tracking_gain", "rate_limit", "accel_limit",
                                     "accel_tracking_rate", "slew_threshold", "track_threshold"});
  using S = control::PositionLoopSettings;
  auto choice = [&](const char* key, const std::vector<std::string>& names) -> int {
    YAML::Node n = pn[key];
    if (!n.IsDefined()) return -1;
    const std::string v = doc.string(n, path + "." + key);
    for (std::size_t i = 0; i < names.size(); ++i)
      if (v == names[i]) return static_cast<int>(i);
    std::string list;
    for (std::size_t i = 0; i < names.size(); ++i) list += (i ? (i + 1 == names.size() ? " or " : ", ") : "") + names[i];
    doc.fail(path + "." + key, n, "expected " + list + ", got '" + io::printable(v) + "'");
  };
  if (int c = choice("type", {"p", "pi"}); c >= 0) pl.type = c == 0 ? S::Type::P : S::Type::PI;
  if (int c = choice("sensor", {"encoder", "autocollimator"}); c >= 0) pl.sensor = c == 0 ? S::Sensor::Encoder : S::Sensor::Autocollimator;
  if (int c = choice("anti_windup", {"none", "clamping", "back_calculation"}); c >= 0)
    pl.anti_windup = c == 0 ? S::AntiWindup::None : c == 1 ? S::AntiWindup::Clamping : S::AntiWindup::BackCalculation;
  auto nonneg = [&](const char* key, double& out, double factor, const char* unit) {
    if (YAML::Node n = pn[key]; n.IsDefined()) {
      const double v = doc.number(n, path + "." + key);
      if (!(v >= 0.0)) doc.fail(path + "." + key, n, std::string("expected a non-negative number (") + unit + "), got " + n.Scalar());
      out = v * factor;
    }
  };
  nonneg("kp", pl.kp, 1.0, "1/s");
  nonneg("ki", pl.ki, 1.0, "1/s^2");
  nonneg("tracking_gain", pl.tracking_gain, 1.0, "1/s");
  nonneg("rate_limit", pl.rate_limit, to_motor, "deg/s at the axis");
  nonneg("accel_limit", pl.accel_limit, to_motor, "deg/s^2 at the axis");
  nonneg("slew_threshold", pl.slew_threshold, to_motor, "deg at the axis");
  nonneg("track_threshold", pl.track_threshold, to_motor, "deg at the axis");
  if (YAML::Node n = pn["accel_tracking_rate"]; n.IsDefined()) {
    pl.accel_tracking_rate = doc.number(n, path + ".accel_tracking_rate");
    if (!(pl.accel_tracking_rate > 0.0)) doc.fail(path + ".accel_tracking_rate", n, "expected a positive rate in 1/s, got " + n.Scalar());
  }
  if (pl.type == S::Type::PI && !pn["ki"].IsDefined())
    doc.fail(path + ".ki", pn, "a PI loop needs its integral gain ki (1/s^2)");
  if (pn["tracking_gain"].IsDefined() && pl.anti_windup != S::AntiWindup::BackCalculation)
    doc.fail(path + ".tracking_gain", pn["tracking_gain"], "tracking_gain is the back-calculation gain: it needs anti_windup: back_calculation");
  // The loop's own rules (PositionLoopSettings::validate), at the offending key.
  for (const auto& issue : pl.validate()) {
    const std::string key = path + "." + issue.field;
    YAML::Node at = pn[issue.field];
    doc.fail(key, at.IsDefined() ? at : pn, "expected " + issue.rule + ", got " + issue.value + " (SI at the motor shaft)");
  }
}

/// The trapezoidal (or, when max_rate is not reached, triangular) move of a slew
/// profile: acceleration time, acceleration distance, peak rate, cruise time.
struct SlewShape {
  double ta, da, vpk, tc;
};
SlewShape slew_shape(double d, double max_rate, double max_accel) {
  SlewShape sh{max_rate / max_accel, 0.0, max_rate, 0.0};
  sh.da = 0.5 * max_accel * sh.ta * sh.ta;
  if (2 * sh.da > d) {
    sh.ta = std::sqrt(d / max_accel);
    sh.da = 0.5 * d;
    sh.vpk = max_accel * sh.ta;
  }
  sh.tc = (d - 2 * sh.da) / sh.vpk;
  return sh;
}
}  // namespace

void Profile::build_gust(double duration) { gust_series = wind::gust_series(gust, duration); }

double Profile::operator()(double x) const {
  switch (kind) {
    case Kind::None: return 0.0;
    case Kind::Constant: return value;
    case Kind::Step: return x < time ? initial : value;
    case Kind::Ramp: {
      const double v = x < time ? 0.0 : rate * (x - time);
      return max > 0.0 ? std::min(v, max) : v;
    }
    case Kind::Sine: return x < time ? mean : mean + amplitude * std::sin(2.0 * units::kPi * frequency * (x - time));
    case Kind::Table: {
      if (t.empty()) return 0.0;
      if (x <= t.front()) return v.front();
      if (x >= t.back()) return v.back();
      const auto it = std::upper_bound(t.begin(), t.end(), x);
      const std::size_t j = static_cast<std::size_t>(it - t.begin());
      const double a = (x - t[j - 1]) / (t[j] - t[j - 1]);
      return v[j - 1] + a * (v[j] - v[j - 1]);
    }
    case Kind::Gust: return gust_series.v.empty() ? gust.mean : gust_series.at(x);
    case Kind::Slew: {
      // Trapezoidal (or triangular) move of `distance` from rest at `time`.
      const double d = std::abs(distance), sgn = distance < 0 ? -1.0 : 1.0;
      const SlewShape sh = slew_shape(d, max_rate, max_accel);
      const double s = x - time;
      if (s <= 0) return 0.0;
      if (s < sh.ta) return sgn * 0.5 * max_accel * s * s;
      if (s < sh.ta + sh.tc) return sgn * (sh.da + sh.vpk * (s - sh.ta));
      if (s < 2 * sh.ta + sh.tc) {
        const double r = 2 * sh.ta + sh.tc - s;
        return sgn * (d - 0.5 * max_accel * r * r);
      }
      return distance;
    }
  }
  return 0.0;
}

double Profile::derivative(double x) const {
  switch (kind) {
    case Kind::None:
    case Kind::Constant:
    case Kind::Step: return 0.0;  // a step's impulse is not fed forward
    case Kind::Ramp: return x < time || (max > 0.0 && rate * (x - time) >= max) ? 0.0 : rate;
    case Kind::Sine: {
      const double w = 2.0 * units::kPi * frequency;
      return x < time ? 0.0 : amplitude * w * std::cos(w * (x - time));
    }
    case Kind::Table: {
      if (t.size() < 2 || x < t.front() || x >= t.back()) return 0.0;
      const auto it = std::upper_bound(t.begin(), t.end(), x);
      const std::size_t j = static_cast<std::size_t>(it - t.begin());
      return (v[j] - v[j - 1]) / (t[j] - t[j - 1]);
    }
    case Kind::Gust: return gust_series.rate(x);
    case Kind::Slew: {
      const double d = std::abs(distance), sgn = distance < 0 ? -1.0 : 1.0;
      const SlewShape sh = slew_shape(d, max_rate, max_accel);
      const double s = x - time;
      if (s <= 0) return 0.0;
      if (s < sh.ta) return sgn * max_accel * s;
      if (s < sh.ta + sh.tc) return sgn * sh.vpk;
      if (s < 2 * sh.ta + sh.tc) return sgn * max_accel * (2 * sh.ta + sh.tc - s);
      return 0.0;
    }
  }
  return 0.0;
}

multibody::MachineInputs Scenario::inputs() const {
  const double N = model.gear_ratio;
  const double deg = units::kPi / 180.0;
  multibody::MachineInputs in;
  const Profile c = command, w = wind;
  if (position_command) {
    in.position_command = [c, N, deg](double t) { return c(t) * deg * N; };
    in.position_rate = [c, N, deg](double t) { return c.derivative(t) * deg * N; };
  } else {
    in.rate_command = [c, N, deg](double t) { return c(t) * deg * N; };
  }
  in.wind_torque = [w, N](double t) { return w(t) / N; };
  return in;
}

namespace {

/// Why a table name from a scenario cannot be read, or empty: it must end in .csv
/// and lie in the scenario's folder or below it (relative, no '..' component), so a
/// shared scenario file cannot make the tool read files elsewhere.
std::string table_path_problem(const std::string& name) {
  if (name.empty()) return "expected a CSV file name, got nothing";
  if (name[0] == '/') return "expected a path relative to the scenario's folder, got the absolute path '" + io::printable(name) + "'";
  std::size_t i = 0;
  while (i <= name.size()) {
    std::size_t j = name.find('/', i);
    if (j == std::string::npos) j = name.size();
    if (name.compare(i, j - i, "..") == 0 && j - i == 2)
      return "expected a path inside the scenario's folder (no '..' component), got '" + io::printable(name) + "'";
    i = j + 1;
  }
  if (name.size() < 4 || name.compare(name.size() - 4, 4, ".csv") != 0)
    return "expected a file name ending in .csv, got '" + io::printable(name) + "'";
  return "";
}

Profile read_profile(const Document& doc, const YAML::Node& n, const std::string& path, bool position,
                     const std::string& base_dir) {
  doc.require_map(n, path);
  Profile p;
  YAML::Node kn = doc.required(n, path, "kind");
  const std::string kind_name = doc.string(kn, path + ".kind");
  auto num = [&](const char* key) { return doc.number(doc.required(n, path, key), path + "." + key); };
  auto positive = [&](const char* key) {
    YAML::Node v = doc.required(n, path, key);
    const double x = doc.number(v, path + "." + key);
    if (!(x > 0.0)) doc.fail(path + "." + key, v, "expected a positive number, got " + v.Scalar());
    return x;
  };
  std::vector<std::string> keys{"kind"};
  if (kind_name == "none") {
    p.kind = Profile::Kind::None;
  } else if (kind_name == "constant") {
    p.kind = Profile::Kind::Constant;
    p.value = num("value");
    keys = {"kind", "value"};
  } else if (kind_name == "step") {
    p.kind = Profile::Kind::Step;
    p.time = num("time");
    p.value = num("value");
    if (n["initial"].IsDefined()) p.initial = num("initial");
    keys = {"kind", "time", "value", "initial"};
  } else if (kind_name == "ramp") {
    p.kind = Profile::Kind::Ramp;
    p.time = num("time");
    p.rate = num("rate");
    if (n["max"].IsDefined()) p.max = num("max");
    keys = {"kind", "time", "rate", "max"};
  } else if (kind_name == "sine") {
    p.kind = Profile::Kind::Sine;
    p.amplitude = num("amplitude");
    p.frequency = positive("frequency");
    if (n["mean"].IsDefined()) p.mean = num("mean");
    if (n["time"].IsDefined()) p.time = num("time");
    keys = {"kind", "amplitude", "frequency", "mean", "time"};
  } else if (kind_name == "slew" && position) {
    p.kind = Profile::Kind::Slew;
    p.time = num("time");
    p.distance = num("distance");
    p.max_rate = positive("max_rate");
    p.max_accel = positive("max_accel");
    keys = {"kind", "time", "distance", "max_rate", "max_accel"};
  } else if (kind_name == "gust" && path == "wind") {
    // {mean, turbulence_intensity, mean_speed, spectrum: davenport | kaimal, seed,
    //  length_scale (m, kaimal), max_frequency_hz}: the series is generated once the
    // duration is known (Profile::build_gust)
    p.kind = Profile::Kind::Gust;
    p.gust.mean = num("mean");
    p.gust.turbulence_intensity = num("turbulence_intensity");
    if (!(p.gust.turbulence_intensity >= 0.0 && p.gust.turbulence_intensity <= 1.0))
      doc.fail(path + ".turbulence_intensity", n["turbulence_intensity"], "expected an intensity in [0, 1], got " + n["turbulence_intensity"].Scalar());
    p.gust.mean_speed = positive("mean_speed");
    if (!(p.gust.mean_speed >= kMinGustSpeed && p.gust.mean_speed <= 100.0))
      doc.fail(path + ".mean_speed", n["mean_speed"], "expected a mean wind speed in [0.1, 100] m/s");
    if (YAML::Node sp = n["spectrum"]; sp.IsDefined()) {
      const std::string v = doc.string(sp, path + ".spectrum");
      if (v != "davenport" && v != "kaimal") doc.fail(path + ".spectrum", sp, "expected davenport or kaimal, got '" + v + "'");
      p.gust.spectrum = v == "davenport" ? wind::GustSpectrum::Davenport : wind::GustSpectrum::Kaimal;
    }
    if (YAML::Node sd = n["seed"]; sd.IsDefined()) p.gust.seed = static_cast<std::uint64_t>(doc.integer(sd, path + ".seed", 0, 4000000000L));
    if (n["length_scale"].IsDefined()) {
      p.gust.length_scale = positive("length_scale");
      if (p.gust.length_scale > 1e4) doc.fail(path + ".length_scale", n["length_scale"], "expected an integral length in (0, 1e4] m");
    }
    if (n["max_frequency_hz"].IsDefined()) {
      p.gust.max_frequency = positive("max_frequency_hz");
      if (p.gust.max_frequency > 100.0) doc.fail(path + ".max_frequency_hz", n["max_frequency_hz"], "expected a frequency in (0, 100] Hz");
    }
    keys = {"kind", "mean", "turbulence_intensity", "mean_speed", "spectrum", "seed", "length_scale", "max_frequency_hz"};
  } else if (kind_name == "table") {
    p.kind = Profile::Kind::Table;
    YAML::Node f = doc.required(n, path, "file");
    const std::string name = doc.string(f, path + ".file");
    if (const std::string problem = table_path_problem(name); !problem.empty()) doc.fail(path + ".file", f, problem);
    const std::string file = base_dir + name;
    {
      // inside the scenario's folder also after links are followed
      std::error_code e1, e2;
      const std::filesystem::path real = std::filesystem::canonical(file, e1),
                                  folder = std::filesystem::canonical(base_dir.empty() ? "." : base_dir, e2);
      if (!e1 && !e2) {
        const std::string r = real.string(), d = folder.string() == "/" ? "/" : folder.string() + "/";
        if (r.compare(0, d.size(), d) != 0)
          doc.fail(path + ".file", f, "expected a file inside the scenario's folder: '" + io::printable(name) +
                                          "' is a link to a file outside it");
      }
    }
    std::string text;
    try {
      text = io::read_input_file(file, "CSV table");
    } catch (const input::InputError& e) {
      doc.fail(path + ".file", f, e.what());
    }
    io::TimeValueTable table = io::parse_time_value_table(text, file, kMaxTableRows);
    p.t = std::move(table.t);
    p.v = std::move(table.v);
    if (p.t.empty()) doc.fail(path + ".file", f, "the CSV table '" + file + "' has no rows");
    keys = {"kind", "file"};
  } else {
    doc.fail(path + ".kind", kn, std::string("expected one of none, constant, step, ramp, sine, table") +
                                     (position ? ", slew" : "") + (path == "wind" ? ", gust" : "") + ", got '" + kind_name + "'");
  }
  if (path == "command" && n["position"].IsDefined()) keys.push_back("position");  // {kind: table, position: true, ...}
  if (path == "wind") keys.push_back("distribution");  // read by the scenario loader
  doc.reject_unknown_keys(n, path, keys);
  return p;
}

}  // namespace

Scenario load_scenario(const std::string& path, const std::vector<input::Override>& overrides) {
  return parse_scenario(io::read_input_file(path, "scenario file"), path, overrides);
}

Scenario parse_scenario(const std::string& text, const std::string& path, const std::vector<input::Override>& all_overrides) {
  // An override of a model-file key (rate_loop.K_r, mode_frequencies, or any of them
  // behind model., e.g. model.rate_loop.K_r) goes to the scenario's model; the rest
  // to the scenario.
  std::vector<input::Override> overrides, model_overrides;
  static const std::vector<std::string> scenario_keys = {"name", "model", "modes", "damping", "units", "machine", "drive", "command",
                                                         "wind", "duration", "output_interval", "tolerance", "integrator", "derivative",
                                                         "pointing", "metrics", "initial", "max_steps_per_second"};
  for (const auto& o : all_overrides) {
    const std::string head = o.key.substr(0, o.key.find('.'));
    const auto& mk = model::model_file_keys();
    if (o.key.rfind("model.", 0) == 0 && o.key.size() > 6) {
      model_overrides.push_back({o.key.substr(6), o.value});
    } else if (std::find(scenario_keys.begin(), scenario_keys.end(), head) == scenario_keys.end() &&
               std::find(mk.begin(), mk.end(), head) != mk.end()) {
      model_overrides.push_back(o);
    } else {
      overrides.push_back(o);
    }
  }
  Document doc(text, path, overrides);
  const YAML::Node& root = doc.root();
  doc.reject_unknown_keys(root, "", {"name", "model", "modes", "damping", "units", "machine", "drive", "command",
                                     "wind", "duration", "output_interval", "tolerance", "integrator", "derivative", "pointing",
                                     "metrics", "initial", "max_steps_per_second"});
  Scenario s;
  s.file = path;
  const std::string base = path.find('/') == std::string::npos ? "" : path.substr(0, path.rfind('/') + 1);
  {
    YAML::Node nn = doc.required(root, "", "name");
    s.name = doc.string(nn, "name");
    if (const std::string problem = io::name_problem(s.name); !problem.empty())
      doc.fail("name", nn, "expected a name of letters, digits and . _ + - (it names the output folder out/<name> and titles "
                           "the plots), got " + problem);
  }
  {
    YAML::Node u = doc.required(root, "", "units");
    doc.require_map(u, "units");
    doc.reject_unknown_keys(u, "units", {"angle", "rate", "torque", "pressure", "time"});
    const std::pair<const char*, const char*> expected[] = {
        {"angle", "deg"}, {"rate", "deg/s"}, {"torque", "N-m"}, {"pressure", "psi"}, {"time", "s"}};
    for (const auto& [k, v] : expected) {
      YAML::Node n = doc.required(u, "units", k);
      if (doc.string(n, std::string("units.") + k) != v)
        doc.fail(std::string("units.") + k, n, std::string("expected ") + v + " (axis units of scenario files), got '" + n.Scalar() + "'");
    }
  }
  YAML::Node mn = doc.required(root, "", "model");
  std::string model_path = doc.string(mn, "model");
  {
    bool builtin = false;
    for (const auto& b : model::builtin_model_names()) builtin = builtin || b == model_path;
    const auto ends = [&](const char* e) {
      const std::size_t n = std::char_traits<char>::length(e);
      return model_path.size() >= n && model_path.compare(model_path.size() - n, n, e) == 0;
    };
    if (!builtin && !ends(".yaml") && !ends(".yml"))
      doc.fail("model", mn, "expected a built-in model name or a model file ending in .yaml or .yml, got '" + model_path + "'");
    if (!builtin && model_path[0] != '/') model_path = base + model_path;
  }
  model::LoadRequest req;
  if (YAML::Node m = root["modes"]; m.IsDefined()) {
    s.lump.modes = static_cast<int>(doc.integer(m, "modes", 1, model::kMaxModes));
    req.modes = s.lump.modes;
  }
  s.model = model::load_model(model_path, model_overrides, req);
  if (YAML::Node d = root["damping"]; d.IsDefined()) {
    const double z = doc.number(d, "damping");
    if (z < 0.0 || z >= 1.0) doc.fail("damping", d, "expected a damping ratio in [0, 1), got " + d.Scalar());
    s.lump.damping = z;
  }
  const double psi = units::kPsiToPa, deg = units::kPi / 180.0, N = s.model.gear_ratio;
  if (YAML::Node m = root["machine"]; m.IsDefined()) {
    doc.require_map(m, "machine");
    // The position loop's keys moved into machine.position_loop (issue 10): an old
    // flat key is an error that names its new place.
    for (const auto& [old_key, new_key] : {std::pair<const char*, const char*>{"position_gain", "kp"}, {"position_sensor", "sensor"},
                                           {"rate_limit", "rate_limit"}, {"accel_limit", "accel_limit"},
                                           {"accel_tracking_rate", "accel_tracking_rate"}})
      if (YAML::Node n = m[old_key]; n.IsDefined())
        doc.fail(std::string("machine.") + old_key, n,
                 std::string("machine.") + old_key + " is now machine.position_loop." + new_key +
                     " (the position loop's keys are in one block: machine.position_loop: {type: p|pi, sensor, kp, ki, "
                     "anti_windup, tracking_gain, rate_limit, accel_limit})");
    doc.reject_unknown_keys(m, "machine", {"orifice", "backlash", "clearance_motor_rad", "leakage", "contact_damping_ratio",
                                           "countertorque_pressure", "countertorque_displacement", "position_loop", "contact_law",
                                           "valve_bandwidth_hz", "torque_bias", "control_motor_mesh",
                                           "housing_acceleration", "countertorque_model", "countertorque_regulator_time_constant",
                                           "countertorque_regulator_max_flow", "friction", "motor_friction", "bearing_friction"});
    auto& o = s.machine;
    if (YAML::Node n = m["orifice"]; n.IsDefined()) {
      const std::string v = doc.string(n, "machine.orifice");
      if (v != "linearized" && v != "sqrt") doc.fail("machine.orifice", n, "expected linearized or sqrt, got '" + v + "'");
      o.linearized_orifice = v == "linearized";
    }
    if (YAML::Node pn = m["position_loop"]; pn.IsDefined()) read_position_loop(doc, pn, o.position_loop, deg * N);
    if (YAML::Node n = m["backlash"]; n.IsDefined()) o.backlash = doc.boolean(n, "machine.backlash");
    if (YAML::Node n = m["contact_law"]; n.IsDefined()) {
      const std::string v = doc.string(n, "machine.contact_law");
      if (v != "linear_damper" && v != "hunt_crossley")
        doc.fail("machine.contact_law", n, "expected linear_damper or hunt_crossley, got '" + v + "'");
      o.hunt_crossley_contact = v == "hunt_crossley";
    }
    if (YAML::Node n = m["leakage"]; n.IsDefined()) o.leakage = doc.boolean(n, "machine.leakage");
    if (YAML::Node n = m["friction"]; n.IsDefined()) o.friction = doc.boolean(n, "machine.friction");
    // {coulomb, breakaway, stribeck_rate, viscous}: the motors at the motor shaft, the
    // bearing at the axis.
    auto friction = [&](const char* key, drivetrain::FrictionParameters& f, const std::array<const char*, 4>& names,
                        const std::array<double, 4>& factors) {
      YAML::Node fn = m[key];
      if (!fn.IsDefined()) return;
      const std::string path = std::string("machine.") + key;
      doc.require_map(fn, path);
      doc.reject_unknown_keys(fn, path, {names[0], names[1], names[2], names[3]});
      std::array<double*, 4> out = {&f.coulomb, &f.breakaway, &f.stribeck_rate, &f.viscous};
      for (std::size_t i = 0; i < 4; ++i)
        if (YAML::Node v = fn[names[i]]; v.IsDefined()) {
          const double x = doc.number(v, path + "." + names[i]);
          if (!(x >= 0.0) || (i == 2 && !(x > 0.0)))
            doc.fail(path + "." + names[i], v, std::string("expected a ") + (i == 2 ? "positive" : "non-negative") + " number, got " + v.Scalar());
          *out[i] = x * factors[i];
        }
      if (f.breakaway < f.coulomb) doc.fail(path + "." + names[1], fn, "expected a breakaway torque at least the Coulomb torque");
    };
    friction("motor_friction", o.motor_friction, {"coulomb_Nm", "breakaway_Nm", "stribeck_rate_rad_s", "viscous_Nm_s_rad"}, {1.0, 1.0, 1.0, 1.0});
    friction("bearing_friction", o.bearing_friction, {"coulomb_axis_Nm", "breakaway_axis_Nm", "stribeck_rate_deg_s", "viscous_axis_Nm_s_deg"},
             {1.0, 1.0, deg, 1.0 / deg});
    if (YAML::Node n = m["countertorque_model"]; n.IsDefined()) {
      const std::string v = doc.string(n, "machine.countertorque_model");
      if (v != "ideal" && v != "hydraulic") doc.fail("machine.countertorque_model", n, "expected ideal or hydraulic, got '" + v + "'");
      o.countertorque_model = v == "ideal" ? multibody::MachineOptions::CountertorqueModel::Ideal
                                           : multibody::MachineOptions::CountertorqueModel::Hydraulic;
    }
    if (YAML::Node n = m["housing_acceleration"]; n.IsDefined()) o.housing_acceleration = doc.boolean(n, "machine.housing_acceleration");
    auto nonneg = [&](const char* key, double& out, double factor) {
      if (YAML::Node n = m[key]; n.IsDefined()) {
        const double v = doc.number(n, std::string("machine.") + key);
        if (v < 0.0) doc.fail(std::string("machine.") + key, n, "expected a non-negative number, got " + n.Scalar());
        out = v * factor;
      }
    };
    nonneg("clearance_motor_rad", o.clearance, 1.0);
    nonneg("contact_damping_ratio", o.contact_damping_ratio, 1.0);
    nonneg("countertorque_pressure", o.countertorque_pressure, psi);
    nonneg("countertorque_displacement", o.countertorque_displacement, 1.0);
    nonneg("countertorque_regulator_max_flow", o.countertorque_regulator_max_flow, 1.0);
    if (YAML::Node n = m["countertorque_regulator_time_constant"]; n.IsDefined()) {
      o.countertorque_regulator_time_constant = doc.number(n, "machine.countertorque_regulator_time_constant");
      if (!(o.countertorque_regulator_time_constant >= 1e-5 && o.countertorque_regulator_time_constant <= 10.0))
        doc.fail("machine.countertorque_regulator_time_constant", n, "expected a time constant in [1e-5, 10] s, got " + n.Scalar());
    }
    nonneg("valve_bandwidth_hz", o.valve_bandwidth_hz, 1.0);
    if (YAML::Node cm = m["control_motor_mesh"]; cm.IsDefined()) {
      // {inertia_fraction, stiffness (N-m/rad at the motor shaft), clearance_motor_rad}
      const std::string path = "machine.control_motor_mesh";
      doc.require_map(cm, path);
      doc.reject_unknown_keys(cm, path, {"inertia_fraction", "stiffness", "clearance_motor_rad"});
      YAML::Node fn = doc.required(cm, path, "inertia_fraction");
      o.control_motor_inertia_fraction = doc.number(fn, path + ".inertia_fraction");
      if (!(o.control_motor_inertia_fraction > 0.0 && o.control_motor_inertia_fraction < 1.0))
        doc.fail(path + ".inertia_fraction", fn, "expected a fraction of J_m/4 in (0, 1), got " + fn.Scalar());
      YAML::Node kn = doc.required(cm, path, "stiffness");
      o.control_motor_stiffness = doc.number(kn, path + ".stiffness");
      if (!(o.control_motor_stiffness > 0.0)) doc.fail(path + ".stiffness", kn, "expected a positive stiffness in N-m/rad, got " + kn.Scalar());
      YAML::Node cn2 = doc.required(cm, path, "clearance_motor_rad");
      o.control_motor_clearance = doc.number(cn2, path + ".clearance_motor_rad");
      if (o.control_motor_clearance < 0.0) doc.fail(path + ".clearance_motor_rad", cn2, "expected a non-negative clearance, got " + cn2.Scalar());
      o.control_motor_mesh = true;
    }
    if (YAML::Node tb = m["torque_bias"]; tb.IsDefined()) {
      // {min_motor_Nm, gain, max_motor_Nm}: per reducer, at the motor shaft
      doc.require_map(tb, "machine.torque_bias");
      doc.reject_unknown_keys(tb, "machine.torque_bias", {"min_motor_Nm", "gain", "max_motor_Nm"});
      auto get = [&](const char* key) {
        YAML::Node n = doc.required(tb, "machine.torque_bias", key);
        const double v = doc.number(n, std::string("machine.torque_bias.") + key);
        if (v < 0.0) doc.fail(std::string("machine.torque_bias.") + key, n, "expected a non-negative number, got " + n.Scalar());
        return v;
      };
      o.torque_bias = true;
      o.torque_bias_profile = {get("min_motor_Nm"), get("gain"), get("max_motor_Nm")};
      if (o.torque_bias_profile.T_max < o.torque_bias_profile.T_min)
        doc.fail("machine.torque_bias.max_motor_Nm", tb["max_motor_Nm"], "expected max_motor_Nm >= min_motor_Nm");
    }
    if (o.backlash && !(o.clearance > 0.0))
      doc.fail("machine.clearance_motor_rad", m, "backlash: true needs a positive clearance_motor_rad");
  }
  if (YAML::Node d = root["drive"]; d.IsDefined()) {
    doc.require_map(d, "drive");
    doc.reject_unknown_keys(d, "drive", {"supply_pressure", "return_pressure", "bulk_modulus", "displacement", "max_rate",
                                         "rated_current", "operating_rate", "valve_damping_share", "relief_pressure",
                                         "cross_relief_pressure", "makeup_cracking_pressure", "air_fraction", "polytropic_index",
                                         "makeup_valves", "supply_check_valve"});
    auto pos = [&](const char* key, double& out, double factor) {
      if (YAML::Node n = d[key]; n.IsDefined()) {
        const double v = doc.number(n, std::string("drive.") + key);
        if (!(v > 0.0)) doc.fail(std::string("drive.") + key, n, "expected a positive number, got " + n.Scalar());
        out = v * factor;
      }
    };
    auto& dd = s.drive;
    pos("supply_pressure", dd.P_S, psi);
    pos("return_pressure", dd.P_R, psi);
    pos("bulk_modulus", dd.bulk_modulus, psi);
    pos("displacement", dd.displacement, 1.0);
    pos("max_rate", dd.max_motor_rate, deg * N);
    pos("rated_current", dd.rated_current, 1.0);
    pos("operating_rate", dd.operating_motor_rate, deg * N);
    if (YAML::Node n = d["valve_damping_share"]; n.IsDefined()) {
      if (d["operating_rate"].IsDefined())
        doc.fail("drive.valve_damping_share", n, "give the calibration point either as operating_rate or as valve_damping_share, not both");
      pos("valve_damping_share", dd.valve_damping_share, 1.0);
    }
    if (d["relief_pressure"].IsDefined()) {
      pos("relief_pressure", dd.relief_pressure, psi);
      dd.relief_conductance = 1e-9;  // m^3/s per Pa above the setting (a stiff relief)
    }
    if (YAML::Node n = d["cross_relief_pressure"]; n.IsDefined()) {  // 0: no cross-port relief valves
      const double v = doc.number(n, "drive.cross_relief_pressure");
      if (!(v >= 0.0)) doc.fail("drive.cross_relief_pressure", n, "expected a differential setting in psi (0: none), got " + n.Scalar());
      dd.cross_relief_pressure = v * psi;
    }
    if (YAML::Node n = d["supply_check_valve"]; n.IsDefined()) dd.supply_check_valve = doc.boolean(n, "drive.supply_check_valve");
    if (YAML::Node n = d["air_fraction"]; n.IsDefined()) dd.air_fraction = doc.number(n, "drive.air_fraction");
    if (YAML::Node n = d["polytropic_index"]; n.IsDefined()) dd.polytropic_index = doc.number(n, "drive.polytropic_index");
    if (YAML::Node n = d["makeup_cracking_pressure"]; n.IsDefined()) {
      dd.makeup_cracking_pressure = doc.number(n, "drive.makeup_cracking_pressure") * psi;
      if (dd.makeup_cracking_pressure < 0.0) doc.fail("drive.makeup_cracking_pressure", n, "expected a non-negative cracking pressure in psi");
    }
    if (YAML::Node n = d["makeup_valves"]; n.IsDefined() && !doc.boolean(n, "drive.makeup_valves")) {
      if (d["makeup_cracking_pressure"].IsDefined())
        doc.fail("drive.makeup_valves", n, "makeup_valves: false leaves no make-up valve for makeup_cracking_pressure");
      dd.makeup_cracking_pressure = -1.0;
    }
    if (!(dd.P_S > dd.P_R)) doc.fail("drive.supply_pressure", d, "supply pressure must exceed return pressure");
  }
  if (const std::string problem = hydraulics::countertorque_pressure_problem(s.machine.countertorque_pressure, s.drive.P_S, s.drive.P_R);
      !problem.empty())
    doc.fail("machine.countertorque_pressure", root["machine"]["countertorque_pressure"], problem);
  YAML::Node cn = doc.required(root, "", "command");
  doc.require_map(cn, "command");
  {
    const std::string kind = cn["kind"].IsDefined() ? cn["kind"].Scalar() : "";
    s.position_command = kind == "slew" || (kind == "table" && cn["position"].IsDefined());
    if (cn["position"].IsDefined()) s.position_command = doc.boolean(cn["position"], "command.position");
    s.command = read_profile(doc, cn, "command", s.position_command || kind == "slew", base);
    if (s.position_command && !(s.machine.position_loop.kp > 0.0))
      doc.fail("machine.position_loop.kp", root["machine"].IsDefined() ? root["machine"] : root,
               "a position command needs a position loop: machine.position_loop: {type: p|pi, kp: > 0 (1/s), ...}");
  }
  if (YAML::Node w = root["wind"]; w.IsDefined()) {
    s.wind = read_profile(doc, w, "wind", false, base);
    // how the torque spreads over the structure: bullgear | inertia | [residual, mode 1, ..., mode N]
    if (YAML::Node d = w["distribution"]; d.IsDefined()) {
      using WD = multibody::MachineOptions::WindDistribution;
      if (d.IsSequence()) {
        s.machine.wind_distribution = WD::Shares;
        s.machine.wind_shares.clear();
        const std::size_t want = 1 + static_cast<std::size_t>(linear::lump(s.model, s.lump).modes);
        if (d.size() != want)
          doc.fail("wind.distribution", d, "expected " + std::to_string(want) + " shares [residual, mode 1, ..., mode " +
                                               std::to_string(want - 1) + "], got " + std::to_string(d.size()));
        double sum = 0.0;
        for (std::size_t i = 0; i < d.size(); ++i) {
          const double v = doc.number(d[i], "wind.distribution[" + std::to_string(i) + "]");
          if (!(v >= 0.0 && v <= 1.0)) doc.fail("wind.distribution", d[i], "expected a share in [0, 1], got " + d[i].Scalar());
          s.machine.wind_shares.push_back(v);
          sum += v;
        }
        if (!(std::abs(sum - 1.0) <= 1e-9)) doc.fail("wind.distribution", d, "expected shares that sum to 1, got " + model::value_text(sum));
      } else {
        const std::string v = doc.string(d, "wind.distribution");
        if (v != "bullgear" && v != "inertia")
          doc.fail("wind.distribution", d, "expected bullgear, inertia or a list of shares [residual, mode 1, ..., mode N], got '" + v + "'");
        s.machine.wind_distribution = v == "bullgear" ? WD::Bullgear : WD::Inertia;
      }
    }
  }
  {
    YAML::Node d = doc.required(root, "", "duration");
    s.simulation.duration = doc.number(d, "duration");
    if (!(s.simulation.duration > 0.0)) doc.fail("duration", d, "expected a positive duration in s, got " + d.Scalar());
  }
  if (YAML::Node n = root["output_interval"]; n.IsDefined()) {
    s.simulation.output_interval = doc.number(n, "output_interval");
    if (!(s.simulation.output_interval > 0.0)) doc.fail("output_interval", n, "expected a positive interval in s");
  }
  if (YAML::Node n = root["tolerance"]; n.IsDefined()) {
    s.simulation.tolerance = doc.number(n, "tolerance");
    if (!(s.simulation.tolerance > 0.0 && s.simulation.tolerance < 1e-2)) doc.fail("tolerance", n, "expected a relative tolerance in (0, 1e-2)");
  }
  if (YAML::Node n = root["max_steps_per_second"]; n.IsDefined())
    s.simulation.max_steps_per_second = doc.number(n, "max_steps_per_second");
  if (YAML::Node n = root["integrator"]; n.IsDefined()) {
    try {
      s.simulation.integrator = parse_integrator(doc.string(n, "integrator"));
    } catch (const std::invalid_argument& e) {
      doc.fail("integrator", n, e.what());
    }
  }
  if (YAML::Node n = root["derivative"]; n.IsDefined()) {
    try {
      s.simulation.derivative = parse_derivative_path(doc.string(n, "derivative"));
    } catch (const std::invalid_argument& e) {
      doc.fail("derivative", n, e.what());
    }
  }
  // The structs' own rules (the same ones a library caller meets), at the key's line.
  for (const auto& issue : s.validate()) doc.fail_issue(issue.field, issue.value, issue.rule);
  if (YAML::Node pn = root["pointing"]; pn.IsDefined()) {
    doc.require_map(pn, "pointing");
    doc.reject_unknown_keys(pn, "pointing", {"settle_time_s"});
    YAML::Node t = doc.required(pn, "pointing", "settle_time_s");
    s.pointing_settle_time = doc.number(t, "pointing.settle_time_s");
    if (!(s.pointing_settle_time >= 0.0 && s.pointing_settle_time < s.simulation.duration))
      doc.fail("pointing.settle_time_s", t, "expected a time in [0, duration) s, got " + t.Scalar());
  }
  if (YAML::Node in = root["initial"]; in.IsDefined()) {  // trim (default) | rest, or {mode: trim | rest}
    YAML::Node mode = in;
    std::string path = "initial";
    if (in.IsMap()) {
      doc.reject_unknown_keys(in, "initial", {"mode"});
      mode = doc.required(in, "initial", "mode");
      path = "initial.mode";
    }
    const std::string v = doc.string(mode, path);
    if (v != "trim" && v != "rest")
      doc.fail(path, mode, "expected trim (the steady state of the inputs at t = 0) or rest (the preloaded rest state: a start-up "
                           "transient), got '" + io::printable(v) + "'");
    s.simulation.initial = v == "trim" ? SimulationOptions::Initial::Trim : SimulationOptions::Initial::Rest;
  }
  if (YAML::Node mn = root["metrics"]; mn.IsDefined()) {  // {settle_time_s}: the mesh metrics count from here
    doc.require_map(mn, "metrics");
    doc.reject_unknown_keys(mn, "metrics", {"settle_time_s"});
    YAML::Node t = doc.required(mn, "metrics", "settle_time_s");
    s.metrics_settle_time = doc.number(t, "metrics.settle_time_s");
    if (!(s.metrics_settle_time >= 0.0 && s.metrics_settle_time < s.simulation.duration))
      doc.fail("metrics.settle_time_s", t, "expected a time in [0, duration) s, got " + t.Scalar());
  }
  if (s.wind.kind == Profile::Kind::Gust) {  // now that the duration is known (and bounded)
    try {
      s.wind.build_gust(s.simulation.duration);
    } catch (const std::invalid_argument& e) {
      doc.fail("wind.max_frequency_hz", root["wind"], e.what());
    }
  }
  return s;
}

model::ValidationIssues Profile::validate(const std::string& path, const ProfileLimits& limits) const {
  using model::check_range;
  model::ValidationIssues out;
  const double vmax = limits.value;
  const std::string u = limits.unit;
  auto time_ok = [&](const char* key, double v) { check_range(out, path + "." + key, v, 0.0, SimulationLimits::kMaxDuration, "time in s"); };
  auto value_ok = [&](const char* key, double v) { check_range(out, path + "." + key, v, -vmax, vmax, "value in " + u); };
  switch (kind) {
    case Kind::None: break;
    case Kind::Constant: value_ok("value", value); break;
    case Kind::Step: time_ok("time", time); value_ok("value", value); value_ok("initial", initial); break;
    case Kind::Gust:
      value_ok("mean", gust.mean);
      check_range(out, path + ".turbulence_intensity", gust.turbulence_intensity, 0.0, 1.0, "turbulence intensity");
      check_range(out, path + ".mean_speed", gust.mean_speed, kMinGustSpeed, 100.0, "mean wind speed in m/s");
      check_range(out, path + ".length_scale", gust.length_scale, 0.0, 1e4, "integral length in m", true);
      check_range(out, path + ".max_frequency_hz", gust.max_frequency, 0.0, 100.0, "frequency in Hz", true);
      break;
    case Kind::Ramp:
      time_ok("time", time);
      check_range(out, path + ".rate", rate, -vmax * 1e3, vmax * 1e3, "rate in " + u + " per s");
      check_range(out, path + ".max", max, 0.0, vmax, "limit in " + u + " (0: none)");
      break;
    case Kind::Sine:
      time_ok("time", time);
      value_ok("amplitude", amplitude);
      value_ok("mean", mean);
      check_range(out, path + ".frequency", frequency, 0.0, 1e4, "frequency in Hz", true);
      break;
    case Kind::Slew:
      time_ok("time", time);
      value_ok("distance", distance);
      check_range(out, path + ".max_rate", max_rate, 0.0, 1e3, "rate in deg/s", true);
      check_range(out, path + ".max_accel", max_accel, 0.0, 1e4, "acceleration in deg/s^2", true);
      break;
    case Kind::Table:
      if (t.empty() || t.size() != v.size()) out.push_back({path + ".file", std::to_string(t.size()) + " rows", "a table of at least one row"});
      if (t.size() > kMaxTableRows) out.push_back({path + ".file", std::to_string(t.size()) + " rows", "at most " + std::to_string(kMaxTableRows) + " rows"});
      for (std::size_t i = 0; i < t.size() && i < v.size(); ++i) {
        if (!(std::isfinite(t[i]) && std::abs(t[i]) <= SimulationLimits::kMaxDuration) || (i > 0 && !(t[i] > t[i - 1])))
          out.push_back({path + ".file", "row " + std::to_string(i + 1) + " time " + model::value_text(t[i]), "increasing finite times within 1e6 s"});
        if (!(std::isfinite(v[i]) && std::abs(v[i]) <= vmax))
          out.push_back({path + ".file", "row " + std::to_string(i + 1) + " value " + model::value_text(v[i]), "values within +-" + model::value_text(vmax) + " " + u});
        if (out.size() > 0) break;
      }
      break;
  }
  return out;
}

model::ValidationIssues Scenario::validate() const {
  model::ValidationIssues out;
  if (const std::string problem = io::name_problem(name); !problem.empty())
    out.push_back({"name", io::printable(name), "a name of letters, digits and . _ + - (not " + problem + ")"});
  for (auto& i : model.validate()) out.push_back(i);
  if (lump.modes != -1 && (lump.modes < 1 || lump.modes > static_cast<int>(model.modes.size())))
    out.push_back({"modes", std::to_string(lump.modes), "1 to the " + std::to_string(model.modes.size()) + " modes the model lists"});
  if (lump.damping && !(std::isfinite(*lump.damping) && *lump.damping >= 0.0 && *lump.damping < 1.0))
    out.push_back({"damping", model::value_text(*lump.damping), "a damping ratio in [0, 1)"});
  for (auto& i : model::prefixed(drive.validate(), "drive")) out.push_back(i);
  for (auto& i : model::prefixed(machine.validate(), "machine")) out.push_back(i);
  if (const std::string problem = hydraulics::countertorque_pressure_problem(machine.countertorque_pressure, drive.P_S, drive.P_R);
      !problem.empty())
    out.push_back({"machine.countertorque_pressure", model::value_text(machine.countertorque_pressure / units::kPsiToPa) + " psi", problem});
  if (position_command && !(machine.position_loop.kp > 0.0))
    out.push_back({"machine.position_loop.kp", model::value_text(machine.position_loop.kp), "a position gain > 0 (1/s) for a position command"});
  for (auto& i : command.validate("command", position_command ? ProfileLimits{1e4, "deg"} : ProfileLimits{10.0, "deg/s"})) out.push_back(i);
  // 1e9 N-m at the axis: 100 m/s on a 70-m dish gives C_T q A D = 0.1 * 6000 Pa * 3850 m^2 * 70 m,
  // about 1.6e8 N-m; beyond 1e9 the drive's figures leave double's range
  for (auto& i : wind.validate("wind", ProfileLimits{1e9, "N-m"})) out.push_back(i);
  for (auto& i : simulation.validate()) out.push_back(i);
  return out;
}

multibody::MachineParameters machine_parameters(const Scenario& sc) {
  try {
    return multibody::machine_parameters(sc.model, sc.lump, sc.drive, sc.machine);
  } catch (const hydraulics::CalibrationError& e) {
    throw input::InputError(sc.file, 0, "drive", std::string("calibration: ") + e.what());
  }
}

std::string scenario_key_unit(const std::string& key) {
  auto ends = [&](const char* suffix) {
    const std::string x(suffix);
    return key.size() >= x.size() && key.compare(key.size() - x.size(), x.size(), x) == 0;
  };
  static const std::pair<const char*, const char*> exact[] = {
      {"damping", "1"}, {"modes", "count"}, {"duration", "s"}, {"output_interval", "s"}, {"tolerance", "1"},
      {"drive.bulk_modulus", "psi"}, {"drive.displacement", "m^3/rad"}, {"drive.max_rate", "deg/s"},
      {"drive.rated_current", "A"}, {"drive.operating_rate", "deg/s"}, {"drive.polytropic_index", "1"},
      {"machine.countertorque_displacement", "m^3/rad"}, {"machine.countertorque_regulator_time_constant", "s"},
      {"machine.countertorque_regulator_max_flow", "m^3/s"}, {"machine.position_loop.kp", "1/s"},
      {"machine.position_loop.ki", "1/s^2"}, {"machine.position_loop.tracking_gain", "1/s"},
      {"machine.position_loop.rate_limit", "deg/s"}, {"machine.position_loop.accel_limit", "deg/s^2"},
      {"machine.position_loop.accel_tracking_rate", "1/s"}, {"machine.position_loop.slew_threshold", "deg"},
      {"machine.position_loop.track_threshold", "deg"}, {"command.distance", "deg"}, {"command.max_rate", "deg/s"},
      {"command.max_accel", "deg/s^2"}, {"wind.rate", "N-m/s at the axis"}, {"wind.mean_speed", "m/s"},
      {"wind.length_scale", "m"}, {"wind.turbulence_intensity", "1"}, {"pointing.settle_time_s", "s"}, {"metrics.settle_time_s", "s"}};
  for (const auto& [k, u] : exact)
    if (key == k) return u;
  if (ends("_pressure")) return "psi";
  if (ends("_hz")) return "Hz";
  if (ends("_motor_rad")) return "rad at the motor";
  if (ends("_Nm")) return "N-m";
  if (ends("_ratio") || ends("_fraction") || ends("_share")) return "1";
  if (ends(".time")) return "s";
  if (ends(".frequency")) return "Hz";
  if (key.rfind("wind.", 0) == 0 && (ends(".value") || ends(".mean") || ends(".amplitude") || ends(".initial") || ends(".max")))
    return "N-m at the axis";
  return "";
}

}  // namespace antservo::simulation

#include "studies/envelope.hpp"

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "analysis/poles_zeros.hpp"
#include "hydraulics/calibration.hpp"
#include "io/input_file.hpp"
#include "io/output_file.hpp"
#include "io/text.hpp"
#include "report/json_writer.hpp"
#include "report/svg_chart.hpp"
#include "simulation/scenario.hpp"
#include "simulation/simulate.hpp"
#include "studies/linearize.hpp"
#include "studies/study.hpp"

namespace antservo::studies {

namespace fs = std::filesystem;

namespace {
const char* const kOutputs[] = {"tachometer", "encoder", "autocollimator"};

/// x' = F x + G u with u piecewise constant: exact steps (Phi, Gamma from the
/// exponential of [[F, G], [0, 0]] tau).
struct Discrete {
  Eigen::MatrixXd Phi;
  Eigen::VectorXd Gamma;
};
Discrete discretize(const Eigen::MatrixXd& F, const Eigen::VectorXd& G, double tau) {
  const Eigen::Index n = F.rows();
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + 1, n + 1);
  M.topLeftCorner(n, n) = F * tau;
  M.topRightCorner(n, 1) = G * tau;
  const Eigen::MatrixXd E = M.exp();
  return {E.topLeftCorner(n, n), E.topRightCorner(n, 1)};
}
}  // namespace

EnvelopeSpec load_envelope(const std::string& path, const std::vector<input::Override>& overrides) {
  return parse_envelope(io::read_input_file(path, "study file"), path, overrides);
}

EnvelopeSpec parse_envelope(const std::string& text, const std::string& path, const std::vector<input::Override>& overrides) {
  const input::Document doc(text, path);
  const YAML::Node& root = doc.root();
  doc.require_map(root, "");
  doc.reject_unknown_keys(root, "", {"scenario", "kind", "envelope", "set", "description"});
  EnvelopeSpec s;
  s.file = path;
  s.text = text;
  s.scenario = study_scenario(doc, path);
  const YAML::Node e = doc.required(root, "", "envelope");
  doc.require_map(e, "envelope");
  doc.reject_unknown_keys(e, "envelope", {"input", "key", "units", "from", "to", "ladder", "thresholds", "tolerance"});
  s.input = doc.string(doc.required(e, "envelope", "input"), "envelope.input");
  if (s.input != "rate_step" && s.input != "position_step" && s.input != "wind_step")
    doc.fail("envelope.input", e["input"], "expected rate_step, position_step or wind_step, got '" + io::printable(s.input) + "'");
  s.key = doc.string(doc.required(e, "envelope", "key"), "envelope.key");
  if (YAML::Node u = e["units"]; u.IsDefined()) s.units = doc.string(u, "envelope.units");
  s.from = doc.number(doc.required(e, "envelope", "from"), "envelope.from");
  s.to = doc.number(doc.required(e, "envelope", "to"), "envelope.to");
  if (!(s.from > 0.0 && s.to > s.from && s.to / s.from <= 1e8))
    doc.fail("envelope.to", e, "expected 0 < from < to <= 1e8 from (amplitudes on a log ladder)");
  if (YAML::Node l = e["ladder"]; l.IsDefined()) s.ladder = static_cast<int>(doc.integer(l, "envelope.ladder", 3, 40));
  if (YAML::Node t = e["tolerance"]; t.IsDefined()) {
    s.tolerance = doc.number(t, "envelope.tolerance");
    if (!(s.tolerance >= 1e-4 && s.tolerance <= 0.5)) doc.fail("envelope.tolerance", t, "expected a relative width in [1e-4, 0.5]");
  }
  if (YAML::Node t = e["thresholds"]; t.IsDefined()) {
    s.thresholds = doc.number_list(t, "envelope.thresholds");
    if (s.thresholds.empty() || s.thresholds.size() > 10) doc.fail("envelope.thresholds", t, "expected 1 to 10 thresholds");
    for (double v : s.thresholds)
      if (!(v >= 1e-6 && v < 10.0))  // below 1e-6 the deviation is the integrator's tolerance, not the machine's
        doc.fail("envelope.thresholds", t, "expected thresholds in [1e-6, 10) (relative deviations), got " + report::JsonWriter::number(v));
  }
  s.base = study_overrides(doc, overrides);
  // the scenario with the smallest amplitude must load and have the step the input names
  std::vector<input::Override> o = s.base;
  o.push_back({s.key, report::JsonWriter::number(s.from)});
  const simulation::Scenario sc = simulation::load_scenario(s.scenario, o);
  const bool wind = s.input == "wind_step";
  const simulation::Profile& p = wind ? sc.wind : sc.command;
  if (p.kind != simulation::Profile::Kind::Step)
    doc.fail("envelope.input", e["input"], std::string("the scenario's ") + (wind ? "wind" : "command") + " must be a step (kind: step) for " + s.input);
  if (s.input == "position_step" && !sc.position_command)
    doc.fail("envelope.input", e["input"], "position_step needs a position command (command: {kind: step, position: ...} through the position loop)");
  if (s.input == "rate_step" && sc.position_command) doc.fail("envelope.input", e["input"], "rate_step needs a rate command");
  return s;
}

namespace {
/// x' = F x + G u, y = H x: the linear model a run is set against, u its input.
struct LinearModel {
  Eigen::MatrixXd F, H;
  Eigen::VectorXd G;
  std::function<double(double)> u;
};

LinearModel reference_model(const multibody::MachineParameters& params, const multibody::MachineInputs& in, const std::string& input,
                            Reference reference, const simulation::SimulationOptions& options) {
  LinearModel m;
  const bool wind = input == "wind_step", pos = input == "position_step";
  if (reference == Reference::Linearization) {
    // the machine without friction (a stuck joint has no derivative), linearized at
    // the state its run starts from (the trim of the inputs at t = 0)
    multibody::MachineParameters lp = params;
    lp.options.friction = false;
    const multibody::AxisMachine lm(lp, in);
    simulation::SimulationOptions so = options;
    so.integrator = simulation::Integrator::Cvode;
    so.inputs = nullptr;
    const std::vector<double> y0 = simulation::initial_state_vector(lm, so);
    const studies::MachineLinearization lin = studies::linearize_machine(lm, 0.0, y0);
    if (!wind && lin.position_input != pos)
      throw std::invalid_argument(std::string("the machine's command is a ") + (lin.position_input ? "position" : "rate") + " command, not the " + input + "'s");
    m.F = lin.A;
    m.G = wind ? lin.B_wind : lin.B;
    m.H = lin.C;
    m.u = wind ? in.wind_torque : pos ? in.position_command : in.rate_command;
    return m;
  }
  if (wind) throw std::invalid_argument("the report's model has no wind input");
  const linear::StateSpace ss = studies::analytic_reference(params, pos);
  m.F = ss.F;
  m.G = ss.G;
  m.H.resize(3, ss.states());
  for (int k = 0; k < 3; ++k) m.H.row(k) = ss.h(static_cast<linear::Output>(k));
  m.u = pos ? in.position_command : in.rate_command;
  return m;
}

void deviation_from(const LinearModel& m, double t_step, const std::vector<multibody::MachineSample>& samples,
                    std::array<double, 3>& max_relative, std::array<double, 3>& rms_relative) {
  const Eigen::MatrixXd& F = m.F;
  const Eigen::VectorXd& G = m.G;
  const Eigen::MatrixXd& H = m.H;
  const std::function<double(double)>& u = m.u;
  if (samples.size() < 2) throw std::runtime_error("fewer than two samples");
  const double dt = samples[1].time - samples[0].time;
  const Discrete whole = discretize(F, G, dt);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(F.rows());
  std::array<double, 3> peak{}, worst{}, sum2{};
  const multibody::MachineSample& s0 = samples.front();
  const std::array<double, 3> y0 = {s0.tachometer, s0.encoder_rate, s0.autocollimator_rate};
  const double u0 = u ? u(s0.time) : 0.0;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    if (k > 0) {
      const double ta = samples[k - 1].time, tb = samples[k].time;
      const double ua = (u ? u(ta) : 0.0) - u0, ub = (u ? u(tb) : 0.0) - u0;
      if (std::abs(tb - ta - dt) > 1e-9 * dt) {  // a short last interval
        const Discrete d = discretize(F, G, tb - ta);
        x = d.Phi * x + d.Gamma * ua;
      } else if (t_step > ta && t_step < tb) {  // the step's instant inside the interval: split there
        const Discrete d1 = discretize(F, G, t_step - ta), d2 = discretize(F, G, tb - t_step);
        x = d1.Phi * x + d1.Gamma * ua;
        x = d2.Phi * x + d2.Gamma * ub;
      } else {
        x = whole.Phi * x + whole.Gamma * (t_step <= ta ? ub : ua);
      }
    }
    const Eigen::Vector3d yl = H * x;
    const multibody::MachineSample& s = samples[k];
    const std::array<double, 3> ym = {s.tachometer - y0[0], s.encoder_rate - y0[1], s.autocollimator_rate - y0[2]};
    for (int j = 0; j < 3; ++j) {
      peak[j] = std::max(peak[j], std::abs(yl(j)));
      worst[j] = std::max(worst[j], std::abs(ym[j] - yl(j)));
      sum2[j] += (ym[j] - yl(j)) * (ym[j] - yl(j));
    }
  }
  for (int j = 0; j < 3; ++j) {
    max_relative[static_cast<std::size_t>(j)] = peak[j] > 0.0 ? worst[j] / peak[j] : 0.0;
    rms_relative[static_cast<std::size_t>(j)] = peak[j] > 0.0 ? std::sqrt(sum2[j] / static_cast<double>(samples.size())) / peak[j] : 0.0;
  }
}

}  // namespace

Deviation linear_deviation(const multibody::MachineParameters& params, const multibody::MachineInputs& in, const std::string& input,
                           double t_step, const std::vector<multibody::MachineSample>& samples, Reference reference,
                           const simulation::SimulationOptions& options) {
  Deviation d;
  deviation_from(reference_model(params, in, input, reference, options), t_step, samples, d.max_relative, d.rms_relative);
  d.available = true;
  return d;
}

void add_linearity(simulation::RunSummary& summary, const simulation::Scenario& sc, const multibody::MachineParameters& params,
                   const std::vector<multibody::MachineSample>& samples, bool completed) {
  using K = simulation::Profile::Kind;
  if (!completed || samples.size() < 2 || samples.size() > 200000) return;
  std::string input;
  double t_step = 0.0;
  const bool no_wind = sc.wind.kind == K::None || (sc.wind.kind == K::Constant && sc.wind.value == 0.0);
  if (sc.command.kind == K::Step && no_wind) {
    input = sc.position_command ? "position_step" : "rate_step";
    t_step = sc.command.time;
  } else if (sc.wind.kind == K::Step && (sc.command.kind == K::None || (sc.command.kind == K::Constant && sc.command.value == 0.0))) {
    input = "wind_step";
    t_step = sc.wind.time;
  } else {
    return;
  }
  if (input == "position_step" && !(params.options.position_loop.kp > 0.0)) return;
  std::array<double, 3> mx{}, rms{};
  try {
    const Deviation d = linear_deviation(params, sc.inputs(), input, t_step, samples,
                                         input == "wind_step" ? Reference::Linearization : Reference::ReportModel, sc.simulation);
    mx = d.max_relative;
    rms = d.rms_relative;
  } catch (const std::exception&) {
    return;
  }
  summary.linear_deviation_tachometer = mx[0];
  summary.linear_deviation_encoder = mx[1];
  summary.linear_deviation_autocollimator = mx[2];
  summary.stayed_linear = std::max({mx[0], mx[1], mx[2]}) <= summary.linearity_threshold;
}

namespace {
EnvelopePoint evaluate_point(const EnvelopeSpec& spec, double amplitude, const std::vector<input::Override>& extra) {
  EnvelopePoint pt;
  pt.amplitude = amplitude;
  try {
    std::vector<input::Override> o = spec.base;
    o.insert(o.end(), extra.begin(), extra.end());
    o.push_back({spec.key, report::JsonWriter::number(amplitude)});
    const simulation::Scenario sc = simulation::load_scenario(spec.scenario, o);
    const multibody::MachineParameters params = simulation::machine_parameters(sc);
    const multibody::MachineInputs in = sc.inputs();
    const multibody::AxisMachine machine(params, in);
    std::vector<multibody::MachineSample> samples;
    const simulation::SimulationResult res = simulation::simulate(machine, sc.simulation, [&](const multibody::MachineSample& s) { samples.push_back(s); });
    if (!res.completed) {
      pt.reason = res.stop_reason;
      return pt;
    }
    const bool wind = spec.input == "wind_step";
    const double t_step = wind ? sc.wind.time : sc.command.time;
    // each reference on its own: the other's failure (a linearization that does not
    // solve, an unstable one) leaves this one standing; the point is completed when
    // the study's own reference is
    const Reference own_ref = wind ? Reference::Linearization : Reference::ReportModel;
    for (Reference r : {Reference::ReportModel, Reference::Linearization}) {
      if (wind && r == Reference::ReportModel) continue;  // the report's model has no wind input
      Deviation& d = pt.by_reference[static_cast<std::size_t>(r)];
      try {
        d = linear_deviation(params, in, spec.input, t_step, samples, r, sc.simulation);
        for (std::size_t j = 0; j < 3; ++j)
          if (!std::isfinite(d.max_relative[j]) || !std::isfinite(d.rms_relative[j]))
            throw std::runtime_error(std::string("the deviation from ") + reference_name(r) + " is not finite (an unstable linear model)");
      } catch (const std::exception& e) {
        d = Deviation{};
        if (r == own_ref) throw;
        pt.reference_problem = e.what();
      }
    }
    const Deviation& own = pt.by_reference[static_cast<std::size_t>(own_ref)];
    pt.max_relative = own.max_relative;
    pt.rms_relative = own.rms_relative;
    pt.completed = true;
  } catch (const std::exception& e) {
    pt.reason = e.what();
  }
  return pt;
}
}  // namespace

EnvelopePoint envelope_point(const EnvelopeSpec& spec, double amplitude) { return evaluate_point(spec, amplitude, {}); }

std::vector<FloorSwitch> model_form_switches(const std::string& input) {
  auto sw = [](const char* name, const char* key, const char* value) {
    FloorSwitch f;
    f.name = name;
    f.key = key;
    f.value = value;
    return f;
  };
  std::vector<FloorSwitch> v = {
      sw("contact_damping", "machine.contact_damping_ratio", "0"),
      sw("countertorque_circuit", "machine.countertorque_model", "ideal"),
      sw("valve_null_slope", "machine.orifice", "linearized"),
      sw("air", "drive.air_fraction", "0"),
      sw("friction", "machine.friction", "false"),
      sw("backlash", "machine.backlash", "false"),
      sw("housing_acceleration", "machine.housing_acceleration", "false"),
      sw("valve_lag", "machine.valve_bandwidth_hz", "0"),
  };
  if (input == "wind_step") v.push_back(sw("wind_distribution", "wind.distribution", "bullgear"));
  return v;
}

EnvelopeResult run_envelope(const EnvelopeSpec& spec, const std::string& dir, int jobs) {
  fs::create_directories(dir);
  EnvelopeResult out;
  {
    std::vector<input::Override> o = spec.base;
    o.push_back({spec.key, report::JsonWriter::number(spec.from)});
    const simulation::Scenario sc = simulation::load_scenario(spec.scenario, o);
    out.model = sc.model.name;
    out.axis = sc.model.name.find("azimuth") != std::string::npos ? "azimuth" : sc.model.name.find("elevation") != std::string::npos ? "elevation" : sc.model.name;
  }
  std::map<double, EnvelopePoint> cache;
  std::mutex mu;
  // body(i) for i < n on `jobs` threads, each taking the next i
  auto parallel = [jobs](std::size_t n, const std::function<void(std::size_t)>& body) {
    std::atomic<std::size_t> next{0};
    auto worker = [&] {
      for (std::size_t i; (i = next.fetch_add(1)) < n;) body(i);
    };
    std::vector<std::thread> ts;
    for (int j = 1; j < std::max(1, jobs); ++j) ts.emplace_back(worker);
    worker();
    for (auto& t : ts) t.join();
  };
  auto eval_many = [&](const std::vector<double>& as) {
    parallel(as.size(), [&](std::size_t i) {
      {
        std::lock_guard<std::mutex> l(mu);
        if (cache.count(as[i])) return;
      }
      EnvelopePoint p = envelope_point(spec, as[i]);
      std::lock_guard<std::mutex> l(mu);
      cache[as[i]] = p;
    });
  };
  std::vector<double> ladder;
  for (int k = 0; k < spec.ladder; ++k)
    ladder.push_back(k == spec.ladder - 1 ? spec.to : spec.from * std::pow(spec.to / spec.from, static_cast<double>(k) / (spec.ladder - 1)));
  eval_many(ladder);
  const bool wind = spec.input == "wind_step";
  for (Reference ref : {Reference::ReportModel, Reference::Linearization}) {
    if (wind && ref == Reference::ReportModel) continue;
    const std::size_t ri = static_cast<std::size_t>(ref);
    auto dev = [&](double a, int j) {
      const EnvelopePoint& p = cache.at(a);
      return p.completed && p.by_reference[ri].available ? p.by_reference[ri].max_relative[static_cast<std::size_t>(j)]
                                                          : std::numeric_limits<double>::infinity();
    };
    for (int j = 0; j < 3; ++j)
      for (double th : spec.thresholds) {
        EnvelopeCrossing c;
        c.output = kOutputs[j];
        c.threshold = th;
        c.reference = ref;
        // the best ladder point, and the band within the threshold around it
        std::size_t best = 0;
        for (std::size_t i = 1; i < ladder.size(); ++i)
          if (dev(ladder[i], j) < dev(ladder[best], j)) best = i;
        if (dev(ladder[best], j) <= th) {
          std::size_t hi = best, lo = best;
          while (hi + 1 < ladder.size() && dev(ladder[hi + 1], j) <= th) ++hi;
          while (lo > 0 && dev(ladder[lo - 1], j) <= th) --lo;
          auto bisect = [&](double in_a, double out_a) {
            while (std::abs(std::log(out_a / in_a)) > std::log1p(spec.tolerance)) {
              const double m = std::sqrt(in_a * out_a);
              eval_many({m});
              (dev(m, j) <= th ? in_a : out_a) = m;
            }
            return in_a;
          };
          if (hi + 1 < ladder.size()) c.amplitude = bisect(ladder[hi], ladder[hi + 1]);
          else {
            c.amplitude = ladder[hi];
            c.above_range = true;
          }
          if (lo > 0) c.lower_amplitude = bisect(ladder[lo], ladder[lo - 1]);
        }
        out.by_reference[ri].push_back(c);
      }
  }
  out.crossings = out.by_reference[static_cast<std::size_t>(wind ? Reference::Linearization : Reference::ReportModel)];
  // The floor at the smallest amplitude and its attribution: each model-form switch
  // alone at the report's assumption, then all of them (in `jobs` threads)
  {
    out.floor.amplitude = spec.from;
    out.floor.switches = model_form_switches(spec.input);
    const std::size_t n = out.floor.switches.size();
    // runs [0, n): switch i at the report's; n: all of them; n + 1 + i: all but i
    std::vector<EnvelopePoint> runs(2 * n + 1);
    parallel(runs.size(), [&](std::size_t i) {
      std::vector<input::Override> extra;
      if (i < n) extra.push_back({out.floor.switches[i].key, out.floor.switches[i].value});
      else
        for (std::size_t k = 0; k < n; ++k)
          if (i == n || k != i - n - 1) extra.push_back({out.floor.switches[k].key, out.floor.switches[k].value});
      runs[i] = evaluate_point(spec, spec.from, extra);
    });
    const EnvelopePoint& base = cache.at(spec.from);
    for (std::size_t i = 0; i < n; ++i) {
      FloorSwitch& sw = out.floor.switches[i];
      sw.completed = runs[i].completed && base.completed;
      sw.reason = runs[i].completed ? base.reason : runs[i].reason;
      if (sw.completed)
        for (std::size_t r = 0; r < 2; ++r)
          for (std::size_t j = 0; j < 3; ++j)
            sw.change[r][j] = runs[i].by_reference[r].available && base.by_reference[r].available
                                  ? runs[i].by_reference[r].max_relative[j] - base.by_reference[r].max_relative[j]
                                  : std::numeric_limits<double>::quiet_NaN();
      const EnvelopePoint& alone = runs[n + 1 + i];
      sw.alone_completed = alone.completed;
      if (alone.completed)
        for (std::size_t r = 0; r < 2; ++r)
          for (std::size_t j = 0; j < 3; ++j)
            sw.alone[r][j] = alone.by_reference[r].available ? alone.by_reference[r].max_relative[j] : std::numeric_limits<double>::quiet_NaN();
    }
    out.floor.all_completed = runs[n].completed;
    if (runs[n].completed)
      for (std::size_t r = 0; r < 2; ++r)
        for (std::size_t j = 0; j < 3; ++j)
          out.floor.all_report[r][j] =
              runs[n].by_reference[r].available ? runs[n].by_reference[r].max_relative[j] : std::numeric_limits<double>::quiet_NaN();
  }
  for (const auto& [a, p] : cache) out.points.push_back(p);
  // The operating-point view: the drive and the loop at a ladder of constant rates.
  {
    std::vector<input::Override> o = spec.base;
    o.push_back({spec.key, report::JsonWriter::number(spec.from)});
    const simulation::Scenario sc = simulation::load_scenario(spec.scenario, o);
    multibody::MachineParameters params = simulation::machine_parameters(sc);
    params.options.friction = false;  // a steady slew's linearization: no stuck joint
    const double N = params.gear_ratio, deg = 3.14159265358979323846 / 180.0;
    const linear::StateSpace ref = studies::analytic_reference(params, false);
    const auto analytic = analysis::poles(ref.F);
    std::size_t dom = analytic.size();
    for (std::size_t i = 0; i < analytic.size(); ++i) {
      const double z = std::abs(analytic[i]) > 0.0 ? -analytic[i].real() / std::abs(analytic[i]) : 0.0;
      if (analytic[i].imag() > 1e-9 && z >= 0.2 && (dom == analytic.size() || std::abs(analytic[i]) < std::abs(analytic[dom]))) dom = i;
    }
    for (double r : {0.004, 0.01, 0.03, 0.1, 0.2}) {
      OperatingPoint op;
      op.rate_deg_s = r;
      const double w = r * deg * N;  // motor rad/s
      try {
        const hydraulics::LinearizedDrive ld = hydraulics::linearize(params.drive, w);
        op.D_over_C = ld.D_over_C;
        op.flow_gain = ld.K_q;
        if (spec.input == "rate_step" && dom < analytic.size()) {
          multibody::MachineInputs in;
          in.rate_command = [w](double) { return w; };
          const multibody::AxisMachine m(params, in);
          simulation::SimulationOptions so = sc.simulation;
          so.duration = 20.0;
          so.output_interval = 1.0;
          const simulation::SimulationResult run = simulation::simulate(m, so, [](const multibody::MachineSample&) {});
          if (run.completed) {
            const studies::MachineLinearization lin = studies::linearize_machine(m, run.end_time, run.final_y);
            const studies::ModeIdentification id = studies::identify_modes(lin.eigenvalues, analytic);
            op.dominant_pole = id.matched_machine[dom];
            op.analytic_dominant_pole = analytic[dom];
          }
        }
      } catch (const std::exception&) {
      }
      out.operating_points.push_back(op);
    }
  }
  // results.csv: one row per amplitude evaluated
  {
    io::OutputFile csv(dir + "/results.csv");
    csv << "case," << spec.key << ",completed,reason";
    for (const char* o : kOutputs) csv << ',' << o << "_max_relative," << o << "_rms_relative";
    for (const char* o : kOutputs) csv << ',' << o << "_vs_linearization_max_relative";
    csv << '\n';
    long k = 0;
    for (const auto& p : out.points) {
      std::string reason = p.reason;
      std::replace(reason.begin(), reason.end(), ',', ';');
      std::replace(reason.begin(), reason.end(), '\n', ' ');
      csv << k++ << ',' << report::JsonWriter::number(p.amplitude) << ',' << (p.completed ? 1 : 0) << ',' << reason;
      for (int j = 0; j < 3; ++j)
        csv << ',' << (p.completed ? report::JsonWriter::number(p.max_relative[static_cast<std::size_t>(j)]) : "") << ','
            << (p.completed ? report::JsonWriter::number(p.rms_relative[static_cast<std::size_t>(j)]) : "");
      const Deviation& lin = p.by_reference[static_cast<std::size_t>(Reference::Linearization)];
      for (int j = 0; j < 3; ++j)
        csv << ',' << (p.completed && lin.available ? report::JsonWriter::number(lin.max_relative[static_cast<std::size_t>(j)]) : "");
      csv << '\n';
    }
    csv.close();
  }
  {
    std::ostringstream js;
    report::JsonWriter w(js);
    w.begin_object().field("axis", out.axis).field("model", out.model).field("input", spec.input).field("key", spec.key);
    w.field("units", spec.units).field("deviation", "max over the run of |machine - linear| / max |linear|");
    auto crossings = [&](const std::vector<EnvelopeCrossing>& cs) {
      w.begin_array();
      for (const auto& c : cs) {
        w.begin_object().field("axis", out.axis).field("input", spec.input).field("output", c.output).field("threshold", c.threshold);
        w.key("amplitude");
        if (c.amplitude) w.value(*c.amplitude);
        else w.null();
        w.field("units", spec.units).field("above_range", c.above_range);
        w.key("lower_amplitude");
        if (c.lower_amplitude) w.value(*c.lower_amplitude);
        else w.null();
        w.end_object();
      }
      w.end_array();
    };
    w.key("crossings");
    crossings(out.crossings);
    // the two references, each with its crossings and its small-amplitude floor
    for (Reference ref : {Reference::Linearization, Reference::ReportModel}) {
      const std::size_t ri = static_cast<std::size_t>(ref);
      w.key(reference_name(ref)).begin_object();
      w.field("reference", ref == Reference::Linearization
                               ? "the machine linearized at its starting state, friction off: the amplitude nonlinearity alone"
                               : "the report's linear model (Hill 1987): the amplitude nonlinearity and the model form");
      if (wind && ref == Reference::ReportModel) {
        w.field("available", false).field("note", "the report's model has no wind input");
        w.key("crossings").begin_array().end_array();
        w.key("floor").null();
        w.end_object();
        continue;
      }
      w.field("available", true);
      w.key("crossings");
      crossings(out.by_reference[ri]);
      w.key("floor").begin_object();
      const EnvelopePoint& base = cache.at(spec.from);
      for (std::size_t j = 0; j < 3; ++j) {
        w.key(kOutputs[j]).begin_object().field("amplitude", out.floor.amplitude).field("units", spec.units);
        w.key("deviation");
        if (base.completed && base.by_reference[ri].available) w.value(base.by_reference[ri].max_relative[j]);
        else w.null();
        w.key("attribution").begin_object();
        for (const auto& sw : out.floor.switches) {
          w.key(sw.name);
          if (sw.completed && std::isfinite(sw.change[ri][j])) w.value(sw.change[ri][j]);
          else w.null();
        }
        w.end_object();
        w.key("alone").begin_object();  // the deviation with each effect alone, the others at the report's
        for (const auto& sw : out.floor.switches) {
          w.key(sw.name);
          if (sw.alone_completed && std::isfinite(sw.alone[ri][j])) w.value(sw.alone[ri][j]);
          else w.null();
        }
        w.end_object();
        w.key("with_every_report_assumption");
        if (out.floor.all_completed && std::isfinite(out.floor.all_report[ri][j])) w.value(out.floor.all_report[ri][j]);
        else w.null();
        w.end_object();
      }
      w.end_object();
      w.end_object();
    }
    w.key("floor_switches").begin_array();
    for (const auto& sw : out.floor.switches) {
      w.begin_object().field("switch", sw.name).field("key", sw.key).field("report_value", sw.value).field("completed", sw.completed);
      if (!sw.completed) w.field("reason", sw.reason);
      w.end_object();
    }
    w.end_array();
    w.key("operating_points").begin_array();
    for (const auto& op : out.operating_points) {
      w.begin_object().field("rate_deg_s", op.rate_deg_s).field("D_over_C_1_s", op.D_over_C).field("valve_flow_gain_m3_s_A", op.flow_gain);
      w.key("dominant_pole_1_s");
      if (op.dominant_pole) w.begin_array().value(op.dominant_pole->real()).value(op.dominant_pole->imag()).end_array();
      else w.null();
      w.key("analytic_dominant_pole_1_s");
      if (op.analytic_dominant_pole) w.begin_array().value(op.analytic_dominant_pole->real()).value(op.analytic_dominant_pole->imag()).end_array();
      else w.null();
      w.end_object();
    }
    w.end_array().end_object();
    js << '\n';
    io::OutputFile f(dir + "/envelope.json");
    f << js.str();
    f.close();
  }
  {
    StudySpec ss;
    ss.file = spec.file;
    ss.text = spec.text;
    ss.scenario = spec.scenario;
    ss.kind = "envelope";
    ss.keys = {spec.key};
    ss.base = spec.base;
    for (const auto& p : out.points) ss.cases.push_back({report::JsonWriter::number(p.amplitude)});
    io::OutputFile f(dir + "/study.json");
    f << study_json(ss);
    f.close();
  }
  return out;
}

}  // namespace antservo::studies

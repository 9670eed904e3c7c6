#include "simulation/simulate.hpp"

#include "simulation/trim.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "io/output_file.hpp"
#include "model/units.hpp"
#include "input/yaml_util.hpp"
#include "simulation/cvode_integrator.hpp"

namespace antservo::simulation {

const char* to_string(Integrator i) {
  switch (i) {
    case Integrator::Cvode: return "cvode";
    case Integrator::SimbodyRKM: return "simbody-rkm";
    case Integrator::SimbodyCPodes: return "simbody-cpodes";
  }
  return "?";
}

Integrator parse_integrator(const std::string& s) {
  if (s == "cvode") return Integrator::Cvode;
  if (s == "simbody-rkm") return Integrator::SimbodyRKM;
  if (s == "simbody-cpodes") return Integrator::SimbodyCPodes;
  throw std::invalid_argument("unknown integrator '" + s + "' (expected cvode, simbody-rkm or simbody-cpodes)");
}

const char* to_string(DerivativePath d) { return d == DerivativePath::Direct ? "direct" : "simbody-realize"; }

DerivativePath parse_derivative_path(const std::string& s) {
  if (s == "direct") return DerivativePath::Direct;
  if (s == "simbody-realize") return DerivativePath::SimbodyRealize;
  throw std::invalid_argument("unknown derivative path '" + s + "' (expected direct or simbody-realize)");
}

namespace {

/// The Simbody system as y' = f(t, y) for CVODE.
class MachineOde : public OdeSystem {
 public:
  MachineOde(const multibody::AxisMachine& m, DerivativePath path, const multibody::MachineInputs& in)
      : m_(m), in_(in), s_(m.initial_state(in)), path_(path) {}
  int size() const override { return s_.getNY(); }
  int derivative(double t, const double* y, double* ydot) override {
    const int n = size();
    if (path_ == DerivativePath::Direct) {
      try {
        m_.derivative(t, y, ydot, in_);
      } catch (const std::exception& e) {
        problem_ = std::string("the derivative failed at t = ") + std::to_string(t) + " s: " + e.what();
        return -1;
      }
    } else {
      load(t, y);
      try {
        m_.system().realize(s_, SimTK::Stage::Acceleration);
      } catch (const std::exception&) {
        return 1;  // let CVODE retry with a smaller step
      }
      const SimTK::Vector& yd = s_.getYDot();
      for (int i = 0; i < n; ++i) ydot[i] = yd[i];
    }
    for (int i = 0; i < n; ++i) {
      if (!std::isfinite(ydot[i])) {
        // A non-finite derivative (a broken input, an overflow) cannot be cured by a
        // smaller step: stop at once and say so.
        problem_ = "the derivative of state " + std::to_string(i) + " is not finite at t = " + std::to_string(t) + " s";
        return -1;
      }
    }
    return 0;
  }
  int root_count() const override { return m_.root_count(); }
  int roots(double t, const double* y, double* g) override {
    m_.roots(t, y, g, in_);
    return 0;
  }
  SimTK::State& state() { return s_; }
  const std::string& problem() const { return problem_; }
  void load(double t, const double* y) {
    s_.updTime() = t;
    SimTK::Vector& Y = s_.updY();
    for (int i = 0; i < Y.size(); ++i) Y[i] = y[i];
  }

 private:
  const multibody::AxisMachine& m_;
  const multibody::MachineInputs& in_;
  SimTK::State s_;
  DerivativePath path_;
  std::string problem_;
};

bool stop_requested(const SimulationOptions& o) { return o.stop_request && o.stop_request->load(); }

constexpr long kStepsPerCall = 5000;  ///< CVODE steps between budget and stop checks
/// Steps allowed by simulated time t (SimulationOptions::max_steps_per_second).
double step_budget(const SimulationOptions& o, double t) {
  return static_cast<double>(o.min_step_budget) + o.max_steps_per_second * std::max(0.0, t);
}
std::string describe_state(const multibody::MachineSample& s, double gear_ratio);
std::string over_budget(const SimulationOptions& o, long steps, const multibody::MachineSample& s, double gear_ratio) {
  std::ostringstream os;
  os << "work budget exceeded at " << describe_state(s, gear_ratio) << ": " << steps << " integrator steps, more than " << o.min_step_budget
     << " + " << o.max_steps_per_second << " per simulated second (scenario key max_steps_per_second); the machine is too stiff "
     << "for this input or the input drives it to a singular state (the rows up to here are kept)";
  return os.str();
}

std::string interrupted(const multibody::MachineSample& s, double gear_ratio) {
  return "interrupted at " + describe_state(s, gear_ratio) + " (a stop was requested; the rows up to here are kept)";
}

/// The state in the units of timeseries.csv (tachometer_deg_s at the axis, P_A_psia,
/// valve_current_mA), so that a stop message reads against the table.
std::string describe_state(const multibody::MachineSample& s, double gear_ratio) {
  std::ostringstream os;
  const double psi = units::kPsiToPa;
  os << "t = " << s.time << " s, tachometer " << s.tachometer / gear_ratio * 180.0 / M_PI << " deg/s at the axis, P_A "
     << s.P_A / psi << " psia, P_B " << s.P_B / psi << " psia, valve " << 1000.0 * s.valve_current << " mA";
  return os.str();
}

}  // namespace

model::ValidationIssues SimulationOptions::validate() const {
  using L = SimulationLimits;
  model::ValidationIssues out;
  model::check_range(out, "duration", duration, 0.0, L::kMaxDuration, "duration in s", true);
  model::check_range(out, "output_interval", output_interval, L::kMinOutputInterval, L::kMaxDuration, "output interval in s");
  if (out.empty()) {
    if (output_interval > duration)
      out.push_back({"output_interval", model::value_text(output_interval) + " s", "an interval at most the duration " + model::value_text(duration) + " s"});
    else if (duration / output_interval > static_cast<double>(L::kMaxOutputRows))
      out.push_back({"output_interval", model::value_text(output_interval) + " s",
                     "at most " + std::to_string(L::kMaxOutputRows) + " output rows (duration / output_interval = " +
                         model::value_text(duration / output_interval) + ")"});
  }
  model::check_range(out, "tolerance", tolerance, 1e-12, 1e-2, "relative tolerance");
  if (tolerance == 1e-2) out.push_back({"tolerance", model::value_text(tolerance), "a relative tolerance below 1e-2"});
  if (jacobian_interval < 1 || jacobian_interval > 1000000)
    out.push_back({"jacobian_interval", std::to_string(jacobian_interval), "a step count in [1, 1000000]"});
  model::check_range(out, "max_steps_per_second", max_steps_per_second, 1.0, L::kMaxStepsPerSecond, "work budget in steps per simulated second");
  if (min_step_budget < 1 || min_step_budget > 1000000000)
    out.push_back({"min_step_budget", std::to_string(min_step_budget), "a step count in [1, 1e9]"});
  return out;
}

long SimulationOptions::output_rows() const {
  return 1 + std::max(1L, static_cast<long>(std::ceil(duration / output_interval - 1e-9)));
}

/// The state at t = 0 (SimulationResult::initial_mode and the trim's fields in
/// `res`): the trim when options ask for it, then every stuck friction joint that
/// needs more than its breakaway released.
static void start_state(const multibody::AxisMachine& machine, const SimulationOptions& o, const multibody::MachineInputs& in,
                        std::vector<double>& y, SimulationResult& res) {
  if (o.initial == SimulationOptions::Initial::Trim) {
    // the steady state of the inputs at t = 0 (simulation/trim.hpp): first with the
    // friction joints stuck where they can hold (the rest state of a run with no load,
    // or a load below every breakaway), else without friction
    TrimResult tr;
    {
      bool held = false;
      if (machine.parameters().options.friction) {
        const TrimResult ts = trim(machine, in, y, true);
        if (ts.converged) {
          const auto& table = machine.root_table();
          std::vector<double> g(table.size());
          machine.roots(0.0, ts.y.data(), g.data(), in);
          held = true;
          for (std::size_t j = 0; j < table.size(); ++j)
            if (table[j].kind == multibody::RootInfo::Kind::Friction && g[j] > 0.0) held = false;  // a stuck joint past breakaway
          if (held) tr = ts;
        }
      }
      if (!held) tr = trim(machine, in, y);
    }
    res.initial_mode = "trim";
    res.trim_converged = tr.converged;
    res.trim_residual_relative = tr.residual_relative;
    res.trim_iterations = tr.iterations;
    res.trim_problem = tr.problem;
    y = tr.y;
    // a trimmed motion slips the friction joints: in a steady motion every joint (the
    // motors on their housings, the bearing) turns with the bullgear, the same way
    const auto& states = machine.state_table();
    double u_bull = 0.0;
    for (std::size_t i = 0; i < states.size(); ++i)
      if (states[i].name == "u bullgear") u_bull = y[i];
    std::vector<std::size_t> joints;
    for (std::size_t i = 0; i < states.size(); ++i)
      if (states[i].name.rfind("friction mode", 0) == 0) joints.push_back(i);
    if (!joints.empty()) {
      const bool slipping = std::abs(u_bull) > 1e-9;
      for (std::size_t i : joints) y[i] = slipping ? (u_bull > 0.0 ? 1.0 : -1.0) : 0.0;
      if (slipping && tr.converged) {
        // the friction of the slipping joints changes the equilibrium: solve again on
        // the machine itself, the joints in their modes
        const TrimResult tf = trim(machine, in, y, true);
        if (tf.converged) {
          y = tf.y;
          res.trim_residual_relative = tf.residual_relative;
          res.trim_iterations += tf.iterations;
        }
      }
    }
  }
  {
    // a stuck friction joint that needs more than its breakaway torque at t = 0 slips
    // now (its root |lambda| - T_s starts positive and would never cross zero)
    const auto& table = machine.root_table();
    std::vector<double> g(table.size());
    machine.roots(0.0, y.data(), g.data(), in);
    std::vector<int> fired(table.size(), 0);
    bool any = false;
    for (std::size_t j = 0; j < table.size(); ++j)
      if (table[j].kind == multibody::RootInfo::Kind::Friction && g[j] > 0.0) {
        fired[j] = 1;
        any = true;
      }
    if (any) {
      if (machine.handle_events(0.0, y.data(), fired, in))
        for (std::size_t j = 0; j < table.size(); ++j) res.breakaways_at_start += fired[j];
    }
  }
}

/// The machine's preloaded rest state (its initial_state) as y = (q, u, z).
static std::vector<double> rest_state(MachineOde& ode) {
  const SimTK::Vector& Y0 = ode.state().getY();
  std::vector<double> y(static_cast<std::size_t>(ode.size()));
  for (int i = 0; i < ode.size(); ++i) y[static_cast<std::size_t>(i)] = Y0[i];
  return y;
}

std::vector<double> initial_state_vector(const multibody::AxisMachine& machine, const SimulationOptions& o, SimulationResult* info) {
  model::throw_if_invalid(o.validate(), "SimulationOptions");
  const multibody::MachineInputs& in = o.inputs ? *o.inputs : machine.inputs();
  MachineOde ode(machine, DerivativePath::Direct, in);
  std::vector<double> y = rest_state(ode);
  SimulationResult r;
  start_state(machine, o, in, y, r);
  if (info) *info = r;
  return y;
}

SimulationResult simulate(const multibody::AxisMachine& machine, const SimulationOptions& o,
                          const std::function<void(const multibody::MachineSample&)>& on_sample,
                          const std::function<void(double)>& on_progress) {
  model::throw_if_invalid(o.validate(), "SimulationOptions");
  const auto wall0 = std::chrono::steady_clock::now();
  SimulationResult res;
  const long n_out = o.output_rows() - 1;
  auto out_time = [&](long k) { return std::min(o.duration, k * o.output_interval); };

  if (o.inputs && (o.integrator != Integrator::Cvode || o.derivative != DerivativePath::Direct))
    throw input::InputError("SimulationOptions", 0, "inputs",
                            "a run's own inputs need CVODE on the direct derivative path (the Simbody paths read the machine's)");
  const multibody::MachineInputs& in = o.inputs ? *o.inputs : machine.inputs();
  if (machine.has_discrete_states() && o.integrator != Integrator::Cvode)
    throw input::InputError("SimulationOptions", 0, "integrator",
                            "friction's stick and slip modes switch at located events, which only CVODE handles here: use "
                            "integrator cvode, or machine.friction: false");
  if (o.integrator == Integrator::Cvode) {
    MachineOde ode(machine, o.derivative, in);
    std::vector<double> y = rest_state(ode);
    start_state(machine, o, in, y, res);
    ode.load(0.0, y.data());
    CvodeOptions co;
    co.relative_tolerance = o.tolerance;
    co.absolute_tolerance = machine.absolute_tolerances(o.tolerance / 1e-7);
    co.max_step = o.output_interval;
    co.jacobian_interval = o.jacobian_interval;
    co.dense_solver = o.dense_solver;
    co.max_steps_per_call = kStepsPerCall;  // back here every so often: work budget and stop requests
    CvodeIntegrator cv(ode, 0.0, y.data(), co);
    res.stats.events_located = true;
    double t = 0.0;
    on_sample(machine.sample(ode.state().getTime(), &ode.state().getY()[0], in));
    for (long k = 1; k <= n_out; ++k) {
      const double target = out_time(k);
      while (true) {
        const auto status = cv.advance(target, t, y.data());
        if (status == CvodeIntegrator::Status::Failed) {
          ode.load(t, y.data());
          res.end_time = t;
          res.stop_reason = "CVODE failed at " + describe_state(machine.sample(ode.state().getTime(), &ode.state().getY()[0], in), machine.parameters().gear_ratio) + ": " +
                            (ode.problem().empty() ? cv.last_error() : ode.problem() + " (" + cv.last_error() + ")");
          goto done;
        }
        if (status == CvodeIntegrator::Status::Reached) break;
        if (status == CvodeIntegrator::Status::StepLimit) {
          const long steps = cv.statistics().steps;
          if (steps > step_budget(o, t)) {
            ode.load(t, y.data());
            res.end_time = t;
            res.stop_reason = over_budget(o, steps, machine.sample(t, y.data(), in), machine.parameters().gear_ratio);
            goto done;
          }
          if (stop_requested(o)) {
            res.end_time = t;
            res.stop_reason = interrupted(machine.sample(t, y.data(), in), machine.parameters().gear_ratio);
            goto done;
          }
          continue;
        }
        // A contact change, saturation or relief switch: count it; restart the
        // multistep history if asked.
        ++res.stats.root_stops;
        if (const long steps = cv.statistics().steps; steps > step_budget(o, t)) {
          res.end_time = t;
          res.stop_reason = over_budget(o, steps, machine.sample(t, y.data(), in), machine.parameters().gear_ratio);
          goto done;
        }
        const auto& r = cv.roots_found();
        const auto& table = machine.root_table();  // what each root means
        for (std::size_t j = 0; j < table.size(); ++j) {
          if (table[j].kind == multibody::RootInfo::Kind::MeshContact) {
            if (r[j] < 0) {
              ++res.stats.backlash_openings;
              if (res.stats.first_backlash_opening < 0) res.stats.first_backlash_opening = t;
            }
            if (r[j] > 0) ++res.stats.backlash_closings;
            if (r[j] != 0 && res.stats.mesh_events.size() < SimulationStatistics::kMaxMeshEvents)
              res.stats.mesh_events.push_back({t, table[j].index, r[j] < 0});
          } else if (table[j].kind == multibody::RootInfo::Kind::ControlMeshContact) {
            if (r[j] < 0) ++res.stats.control_mesh_openings;
            if (r[j] > 0) ++res.stats.control_mesh_closings;
          } else if (table[j].kind == multibody::RootInfo::Kind::ValveSaturation && r[j] > 0) {
            ++res.stats.saturation_entries;
          }
        }
        // Discrete states (the friction modes): switched here, then CVODE restarts
        // from the new state.
        if (std::getenv("ANTSERVO_DEBUG_ROOTS")) {
          std::vector<double> g(table.size());
          machine.roots(t, y.data(), g.data(), in);
          std::fprintf(stderr, "t=%.9g fired:", t);
          for (std::size_t j = 0; j < table.size(); ++j) if (r[j]) std::fprintf(stderr, " %s(%d)", table[j].name.c_str(), r[j]);
          std::fprintf(stderr, "\n");
        }
        if (machine.handle_events(t, y.data(), r, in)) {
          ode.load(t, y.data());
          cv.reinitialize(t, y.data());
        } else if (o.restart_at_events) {
          cv.reinitialize(t, y.data());
        }
        if (t >= target) break;
      }
      on_sample(machine.sample(t, y.data(), in));
      if (on_progress) on_progress(t / o.duration);
      if (const long steps = cv.statistics().steps; steps > step_budget(o, t) && k < n_out) {
        res.end_time = t;
        res.stop_reason = over_budget(o, steps, machine.sample(t, y.data(), in), machine.parameters().gear_ratio);
        goto done;
      }
      if (stop_requested(o) && k < n_out) {
        res.end_time = t;
        res.stop_reason = interrupted(machine.sample(t, y.data(), in), machine.parameters().gear_ratio);
        goto done;
      }
    }
    res.completed = true;
    res.end_time = t;
  done:
    res.final_y = y;
    const CvodeStatistics st = cv.statistics();
    res.stats.steps = st.steps;
    res.stats.rhs_evaluations = st.rhs_evaluations;
    res.stats.jacobian_evaluations = st.jacobian_evaluations;
    res.stats.error_test_failures = st.error_test_failures;
    res.stats.nonlinear_iterations = st.nonlinear_iterations;
    res.stats.nonlinear_failures = st.nonlinear_failures;
  } else {
    SimTK::State s = machine.initial_state();
    std::unique_ptr<SimTK::Integrator> integ;
    if (o.integrator == Integrator::SimbodyRKM)
      integ = std::make_unique<SimTK::RungeKuttaMersonIntegrator>(machine.system());
    else
      integ = std::make_unique<SimTK::CPodesIntegrator>(machine.system(), SimTK::CPodes::BDF, SimTK::CPodes::Newton);
    integ->setAccuracy(o.tolerance);
    integ->setMaximumStepSize(o.output_interval);
    integ->setInternalStepLimit(static_cast<int>(kStepsPerCall));
    integ->setReturnEveryInternalStep(false);
    SimTK::TimeStepper ts(machine.system(), *integ);
    ts.setReportAllSignificantStates(true);
    ts.initialize(s);
    // No event location: count contact changes and saturation entries between samples.
    multibody::MachineSample prev = machine.sample(ts.getState());
    on_sample(prev);
    auto count_events = [&](const multibody::MachineSample& now) {
      for (std::size_t j = 0; j < now.mesh_contact.size(); ++j) {
        const int a = prev.mesh_contact[j], b = now.mesh_contact[j];
        if (a == b) continue;
        if (a != 0) {  // left a flank: an opening (and, straight onto the other flank, a closing)
          ++res.stats.backlash_openings;
          if (res.stats.first_backlash_opening < 0) res.stats.first_backlash_opening = now.time;
        }
        if (b != 0) ++res.stats.backlash_closings;
      }
      for (std::size_t j = 0; j < now.control_mesh_contact.size(); ++j) {
        const int a = prev.control_mesh_contact[j], b = now.control_mesh_contact[j];
        if (a == b) continue;
        if (a != 0) ++res.stats.control_mesh_openings;
        if (b != 0) ++res.stats.control_mesh_closings;
      }
      if (now.saturated && !prev.saturated) ++res.stats.saturation_entries;
      prev = now;
    };
    try {
      for (long k = 1; k <= n_out; ++k) {
        // Back here every kStepsPerCall internal steps: work budget and stop requests.
        bool over = false;
        while (ts.getTime() < out_time(k)) {
          ts.stepTo(out_time(k));
          const long steps = integ->getNumStepsTaken();
          if (steps > step_budget(o, ts.getTime())) {
            res.stop_reason = over_budget(o, steps, machine.sample(ts.getState()), machine.parameters().gear_ratio);
            over = true;
            break;
          }
          if (stop_requested(o)) break;
        }
        if (over) break;
        const multibody::MachineSample now = machine.sample(ts.getState());
        count_events(now);
        on_sample(now);
        if (on_progress) on_progress(ts.getTime() / o.duration);
        if (stop_requested(o) && k < n_out) {
          res.stop_reason = interrupted(now, machine.parameters().gear_ratio);
          break;
        }
      }
      res.completed = res.stop_reason.empty();
    } catch (const io::WriteError&) {
      throw;  // an output file failed: the caller reports it, not as an integrator failure
    } catch (const std::exception& e) {
      res.stop_reason = std::string("Simbody integrator failed at ") + describe_state(machine.sample(integ->getState()), machine.parameters().gear_ratio) + ": " + e.what();
    }
    res.end_time = ts.getTime();
    const SimTK::Vector& Yf = ts.getState().getY();
    res.final_y.assign(&Yf[0], &Yf[0] + Yf.size());
    res.stats.steps = integ->getNumStepsTaken();
    res.stats.rhs_evaluations = integ->getNumRealizations();
    res.stats.error_test_failures = integ->getNumErrorTestFailures();
  }
  res.stats.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return res;
}

}  // namespace antservo::simulation

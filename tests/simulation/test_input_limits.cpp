// Options structs validate themselves: the constructors and analyses a library
// caller uses reject what the loaders reject, as InputError naming the field, its
// value and the rule; and every run has a work budget.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "hydraulics/calibration.hpp"
#include "model/model_loader.hpp"
#include "multibody/axis_machine.hpp"
#include "simulation/run_summary.hpp"
#include "simulation/scenario.hpp"
#include "simulation/simulate.hpp"

using namespace antservo;
using input::InputError;

namespace {
multibody::MachineParameters params_with(const multibody::MachineOptions& o) {
  return multibody::machine_parameters(model::load_model("dsn70m-azimuth"), {}, hydraulics::DriveDesign{}, o);
}
template <typename F>
InputError error_of(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError";
  return InputError("", 0, "", "");
}
}  // namespace

TEST(InputLimits, MachineConstructorRejectsWhatTheLoaderRejects) {
  multibody::MachineOptions o = multibody::MachineOptions::report();
  o.position_loop.rate_limit = -1.0;
  InputError e = error_of([&] { multibody::AxisMachine m(params_with(o), {}); });
  EXPECT_EQ(e.file(), "MachineOptions");
  EXPECT_EQ(e.key(), "position_loop.rate_limit");
  EXPECT_NE(std::string(e.what()).find("got -1"), std::string::npos) << e.what();
  // A countertorque pressure 60 times the supply: the struct alone allows up to
  // 1e8 Pa, the machine checks it against its drive's supply.
  o = {};
  o.countertorque_pressure = 60.0 * hydraulics::DriveDesign{}.P_S;
  e = error_of([&] { multibody::AxisMachine m(params_with(o), {}); });
  EXPECT_EQ(e.key(), "countertorque_pressure");
  o = {};
  o.countertorque_pressure = 5.0 * hydraulics::DriveDesign{}.P_S;  // 7.9e7 Pa: within the struct's range
  o.countertorque_displacement = 1.7e-6;
  e = error_of([&] { multibody::AxisMachine m(params_with(o), {}); });
  EXPECT_NE(std::string(e.what()).find("at most the supply over return"), std::string::npos) << e.what();
  o = {};
  o.backlash = true;  // without a clearance
  EXPECT_EQ(error_of([&] { multibody::AxisMachine m(params_with(o), {}); }).key(), "clearance_motor_rad");
  o = {};
  o.contact_damping_ratio = 9.2e18;  // ground inside the first output interval for 20 minutes
  EXPECT_EQ(error_of([&] { multibody::AxisMachine m(params_with(o), {}); }).key(), "contact_damping_ratio");
  o = {};
  o.control_motor_mesh = true;
  o.control_motor_stiffness = 500.0;
  o.control_motor_inertia_fraction = 1.5;
  EXPECT_EQ(error_of([&] { multibody::AxisMachine m(params_with(o), {}); }).key(), "control_motor_mesh.inertia_fraction");
}

TEST(InputLimits, DriveDesignValidatesInCalibrate) {
  const model::AxisModel m = model::load_model("dsn70m-azimuth");
  struct Case {
    void (*set)(hydraulics::DriveDesign&);
    const char* key;
  };
  const Case cases[] = {
      {[](hydraulics::DriveDesign& d) { d.P_S = -1.0; }, "supply_pressure"},
      {[](hydraulics::DriveDesign& d) { d.P_R = d.P_S; }, "supply_pressure"},
      {[](hydraulics::DriveDesign& d) { d.bulk_modulus = 1e300; }, "bulk_modulus"},
      {[](hydraulics::DriveDesign& d) { d.displacement = std::nan(""); }, "displacement"},
      {[](hydraulics::DriveDesign& d) { d.operating_motor_rate = 2.0 * d.max_motor_rate; }, "operating_rate"},
      {[](hydraulics::DriveDesign& d) { d.relief_pressure = 1.0; }, "relief_pressure"},
  };
  for (const auto& c : cases) {
    hydraulics::DriveDesign d;
    c.set(d);
    ASSERT_FALSE(d.validate().empty()) << c.key;
    const InputError e = error_of([&] { hydraulics::calibrate(m.J_m, m.omega_m, m.D_over_C, d); });
    EXPECT_EQ(e.key(), c.key) << e.what();
    EXPECT_EQ(e.file(), "DriveDesign");
  }
  EXPECT_TRUE(hydraulics::DriveDesign{}.validate().empty());
}

TEST(InputLimits, SimulationOptionsBoundTimeAndRows) {
  const multibody::AxisMachine machine(params_with({}), {});
  struct Case {
    double duration, interval;
    const char* key;
  };
  for (const Case& c : {Case{1e30, 0.01, "duration"}, Case{1e15, 1e9, "duration"}, Case{1.0, 1e9, "output_interval"},
                        Case{1e6, 1e-3, "output_interval"}, Case{1.0, 0.0, "output_interval"}, Case{std::nan(""), 0.01, "duration"}}) {
    simulation::SimulationOptions so;
    so.duration = c.duration;
    so.output_interval = c.interval;
    const InputError e = error_of([&] { simulation::simulate(machine, so, [](const multibody::MachineSample&) {}); });
    EXPECT_EQ(e.key(), c.key) << e.what();
  }
  simulation::SimulationOptions so;
  so.duration = 1.0;
  so.output_interval = 0.3;  // 4 rows after the first: ceil(1/0.3)
  EXPECT_EQ(so.output_rows(), 5);
  so.output_interval = 1.0;
  EXPECT_EQ(so.output_rows(), 2);
}

TEST(InputLimits, AWorkBudgetStopsARunOnEveryIntegrator) {
  multibody::MachineInputs in;
  in.rate_command = [](double t) { return t < 0.1 ? 0.0 : 2.0; };
  const multibody::AxisMachine machine(params_with(multibody::MachineOptions::report()), in);  // no friction: Simbody's integrators too
  for (auto integ : {simulation::Integrator::Cvode, simulation::Integrator::SimbodyRKM}) {
    simulation::SimulationOptions so;
    so.duration = 5.0;
    so.output_interval = 0.01;
    so.integrator = integ;
    // The full run takes about 2000 CVODE steps; allow 100 + 10 per simulated second.
    so.min_step_budget = 100;
    so.max_steps_per_second = 10.0;
    long rows = 0;
    const auto res = simulation::simulate(machine, so, [&](const multibody::MachineSample&) { ++rows; });
    EXPECT_FALSE(res.completed) << simulation::to_string(integ);
    EXPECT_NE(res.stop_reason.find("work budget exceeded at t = "), std::string::npos) << res.stop_reason;
    EXPECT_NE(res.stop_reason.find("more than 100 + 10 per simulated second"), std::string::npos) << res.stop_reason;
    EXPECT_GT(res.stats.steps, 100 + 10 * res.end_time);
    EXPECT_LT(res.end_time, 5.0);
    EXPECT_GE(rows, 1);  // what it computed is kept
    // It stops within one output row (or one check of 5000 steps) of the budget.
    EXPECT_LT(res.stats.steps, 100 + 10 * res.end_time + 5000) << simulation::to_string(integ);
  }
}

TEST(InputLimits, ProfilesAndScenariosBuiltInCode) {
  simulation::Profile p;
  p.kind = simulation::Profile::Kind::Sine;
  p.amplitude = 1.0;
  p.frequency = 0.0;
  auto issues = p.validate("wind", {1e10, "N-m"});
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].field, "wind.frequency");
  p.kind = simulation::Profile::Kind::Table;
  p.t = {0.0, 2.0, 1.0};
  p.v = {0.0, 1.0, 2.0};
  issues = p.validate("command", {10.0, "deg/s"});
  ASSERT_FALSE(issues.empty());
  EXPECT_EQ(issues[0].field, "command.file");
  p.kind = simulation::Profile::Kind::Constant;
  p.value = 11.0;  // deg/s: beyond any axis
  EXPECT_EQ(p.validate("command", {10.0, "deg/s"}).size(), 1u);
  simulation::Scenario s = simulation::load_scenario(std::string(ANTSERVO_SOURCE_DIR) + "/config/scenarios/linear-rate-step-70m-elevation.yaml");
  EXPECT_TRUE(s.validate().empty());
  s.name = "../x";
  s.simulation.duration = -1.0;
  issues = s.validate();
  ASSERT_EQ(issues.size(), 2u);
  EXPECT_EQ(issues[0].field, "name");
  EXPECT_EQ(issues[1].field, "duration");
}

TEST(ContractTables, StatesAndRootsAreNamedOncePerEntry) {
  // For the option sets that change the layout: alidade or not, rotors, relief,
  // acceleration limit. Each table has exactly one entry per state / root function.
  struct Case {
    const char* model;
    multibody::MachineOptions o;
    hydraulics::DriveDesign d;
    int roots;
  };
  multibody::MachineOptions plain = multibody::MachineOptions::report(), full = plain, real;
  full.backlash = true;
  full.clearance = 0.02;
  full.control_motor_mesh = true;
  full.control_motor_stiffness = 500.0;
  full.control_motor_clearance = 0.05;
  full.position_loop.accel_limit = 10.0;
  full.linearized_orifice = false;  // the sqrt valve: its supply check valve has two roots
  hydraulics::DriveDesign relief;
  relief.relief_pressure = 2000.0 * 6894.757293168361;
  relief.relief_conductance = 1e-9;
  for (const Case& c : {Case{"dsn70m-azimuth", plain, hydraulics::DriveDesign::report(), 1},
                      Case{"dsn70m-azimuth", plain, {}, 1 + 1 + 2},  // the default drive: cross-port relief, two make-up valves
                      Case{"dsn70m-azimuth", real, {}, 1 + 1 + 2 + 5},  // and the default friction: four motors and the bearing
                      Case{"dsn70m-elevation", full, relief, 4 + 1 + 2 + 4 + 1 + 1 + 2 + 2}}) {
    const multibody::AxisMachine m(multibody::machine_parameters(model::load_model(c.model), {}, c.d, c.o), {});
    const auto& st = m.state_table();
    ASSERT_EQ(static_cast<int>(st.size()), m.state_size()) << c.model;
    std::set<std::string> names;
    for (const auto& e : st) {
      EXPECT_TRUE(names.insert(e.name).second) << "twice: " << e.name;
      EXPECT_GT(e.scale, 0.0) << e.name;
      EXPECT_FALSE(e.unit.empty()) << e.name;
    }
    EXPECT_EQ(st.front().name, "q bullgear");
    // Y = (q, u, z): the first Z state, P_A, follows the q and u entries of every pin.
    std::size_t pins = 0;  // one q entry per pin, from the table itself
    for (const auto& e : st) pins += e.name.rfind("q ", 0) == 0 ? 1 : 0;
    ASSERT_GT(pins, 0u);
    EXPECT_EQ(st[2 * pins].name, "P_A");
    EXPECT_EQ(st[pins].name, "u bullgear");
    EXPECT_EQ(m.root_count(), c.roots) << c.model;
    ASSERT_EQ(m.root_table().size(), static_cast<std::size_t>(c.roots));
    std::set<std::string> roots;
    for (const auto& r : m.root_table()) EXPECT_TRUE(roots.insert(r.name).second) << r.name;
  }
}

TEST(ContractTables, OneMachineRunsWithTheInputsOfEachRun) {
  // The constant part built once: a run with its own inputs (SimulationOptions::inputs)
  // equals, to the byte, a run of a machine built with those inputs.
  const auto params = params_with({});
  multibody::MachineInputs a, b;
  a.rate_command = [](double t) { return t < 0.1 ? 0.0 : 2.0; };
  b.rate_command = [](double t) { return t < 0.2 ? 0.0 : -1.0; };
  b.wind_torque = [](double t) { return t < 0.3 ? 0.0 : 20.0; };
  const multibody::AxisMachine shared(params, a);
  auto run = [](const multibody::AxisMachine& m, const multibody::MachineInputs* in) {
    simulation::SimulationOptions so;
    so.duration = 1.0;
    so.output_interval = 0.05;
    so.inputs = in;
    std::vector<double> tach;
    const auto res = simulation::simulate(m, so, [&](const multibody::MachineSample& s) { tach.push_back(s.tachometer); });
    EXPECT_TRUE(res.completed) << res.stop_reason;
    return tach;
  };
  const multibody::AxisMachine own_b(params, b);
  EXPECT_EQ(run(shared, &b), run(own_b, nullptr));
  EXPECT_NE(run(shared, &b), run(shared, nullptr));
  simulation::SimulationOptions rkm;
  rkm.integrator = simulation::Integrator::SimbodyRKM;
  rkm.inputs = &b;
  EXPECT_THROW(simulation::simulate(shared, rkm, [](const multibody::MachineSample&) {}), InputError);
}

TEST(PressurePhysics, MakeUpValvesKeepTheSaturatedSlewsLinesAboveTheirClosedFormFloor) {
  // The shipped 10 deg saturating slew drives line A to -268 psig (below absolute
  // zero) with the report's drive. With the default drive's make-up valves (cracking
  // 5 psi below the 50 psig return), a line can fall below the opening pressure P_mk
  // only by the flow they pass over their conductance: P >= P_mk - V max|w| / K_mk
  // (w the motor rate). Measured: 54.3 psia minimum against a floor of about 33 psia.
  const double psi = 6894.757293168361, atm = 101325.0;
  const std::string file = std::string(ANTSERVO_SOURCE_DIR) + "/config/scenarios/slew-70m-elevation-saturating.yaml";
  simulation::Scenario sc = simulation::load_scenario(file);
  const auto params = simulation::machine_parameters(sc);
  const multibody::AxisMachine machine(params, sc.inputs());
  double min_p = 1e30, max_w = 0.0, min_p_off = 1e30;
  simulation::RunSummarizer summary(sc, params);
  const auto res = simulation::simulate(machine, sc.simulation, [&](const multibody::MachineSample& s) {
    summary.add(s);
    min_p = std::min({min_p, s.P_A, s.P_B});
    max_w = std::max(max_w, std::abs(s.tachometer));
  });
  ASSERT_TRUE(res.completed) << res.stop_reason;
  const simulation::RunSummary sum = summary.finish(res);
  EXPECT_NEAR(sum.min_pressure_psia, min_p / psi, 1e-9);  // absolute inside
  EXPECT_EQ(sum.cavitation_time_s, 0.0);
  EXPECT_GT(sum.check_valve_flow_time_s, 0.0);
  const double P_mk = params.drive.line.makeup_pressure;
  EXPECT_NEAR(P_mk, 45 * psi + atm, 1e-9 * psi);
  EXPECT_GE(min_p, P_mk - params.drive.displacement * max_w / params.drive.line.makeup_conductance);
  EXPECT_LT(min_p, P_mk);  // the valves did open
  // The report's drive (no air, no valves): below absolute zero, and the summary says so.
  simulation::Scenario off = simulation::load_scenario(
      file, {{"drive.makeup_valves", "false"}, {"drive.cross_relief_pressure", "0"}, {"drive.air_fraction", "0"}, {"drive.supply_check_valve", "false"}});
  const auto p_off = simulation::machine_parameters(off);
  const multibody::AxisMachine m_off(p_off, off.inputs());
  simulation::RunSummarizer summary_off(off, p_off);
  const auto res_off = simulation::simulate(m_off, off.simulation, [&](const multibody::MachineSample& s) {
    summary_off.add(s);
    min_p_off = std::min({min_p_off, s.P_A, s.P_B});
  });
  EXPECT_LT(min_p_off, atm - 250 * psi);  // measured -268 psig, -253 psia (hydraulic countertorque on V/4, friction)
  const simulation::RunSummary so = summary_off.finish(res_off);
  EXPECT_LT(so.min_pressure_psia, 0.0);
  EXPECT_GT(so.cavitation_time_s, 0.1);  // measured 0.22 s within 1 psi of vapour pressure or below
  EXPECT_EQ(so.check_valve_flow_time_s, 0.0);
}

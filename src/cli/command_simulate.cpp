// antservo simulate: the nonlinear machine over a scenario, written as it goes.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "cli/arguments.hpp"
#include "cli/commands.hpp"
#include "io/output_file.hpp"
#include "model/units.hpp"
#include "report/gnuplot.hpp"
#include "report/json_writer.hpp"
#include "simulation/run_summary.hpp"
#include "simulation/scenario.hpp"

namespace antservo::cli {

namespace {
const char* const kHelp =
    "usage: antservo simulate SCENARIO.yaml [--set KEY=VALUE]... [--out DIR]\n"
    "                         [--integrator cvode|simbody-rkm|simbody-cpodes]\n"
    "                         [--derivative direct|simbody-realize]\n\n"
    "Runs the nonlinear machine (Simbody bodies, hydraulic and gear-mesh force elements,\n"
    "integrated by SUNDIALS CVODE with event location, or by a Simbody integrator) over\n"
    "a scenario (config/scenarios/*.yaml) and writes to DIR (default out/<scenario name>):\n"
    "  timeseries.csv   time; commanded and measured rates (axis deg/s); encoder and\n"
    "                   autocollimator position error (mdeg); P_A, P_B (psi); valve current\n"
    "                   (mA) and saturation flag; mesh deflections (motor mrad), contact\n"
    "                   states and torques; countertorques; wind; energy residual\n"
    "  summary.json     peak and rms errors, settling time, peak pressure, time in\n"
    "                   saturation, backlash openings, energy residual, integrator statistics\n"
    "  rates.svg, errors.svg, hydraulics.svg, meshes.svg   gnuplot plots\n"
    "The CSV is written as the run goes: a failed run keeps what it computed, and the\n"
    "summary says where and why it stopped (exit 1).\n\n"
    "options:\n"
    "  --set KEY=VALUE      override a scenario key (dotted, VALUE as YAML)\n"
    "  --out DIR            output folder\n"
    "  --integrator I       override the scenario's integrator\n"
    "  --derivative D       CVODE's right-hand side: direct (default: the force code with\n"
    "                       Simbody's constant M^-1) or simbody-realize (a Simbody\n"
    "                       realization per evaluation); the two agree to rounding\n";

}  // namespace

int run_simulate(int argc, char** argv) {
  const Arguments args = parse(argc, argv, 2, {"--set", "--out", "--integrator", "--derivative"});
  if (args.help) {
    std::cout << kHelp;
    return kExitOk;
  }
  if (args.positional.size() != 1) throw UsageError("expected one SCENARIO.yaml");
  simulation::Scenario sc = simulation::load_scenario(args.positional[0], set_overrides(args));
  if (const auto integ = integrator_option(args)) sc.simulation.integrator = *integ;
  if (args.has("--derivative")) {
    try {
      sc.simulation.derivative = simulation::parse_derivative_path(args.get("--derivative", ""));
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--derivative: ") + e.what());
    }
  }
  const multibody::MachineParameters params = simulation::machine_parameters(sc);
  const multibody::AxisMachine machine(params, sc.inputs());
  // The default folder is one safe path component under out/ (the loader checks the name).
  const std::string dir = output_path_option(args, "--out", "out/" + sc.name);
  make_directories(dir);
  const std::string csv_path = dir + "/timeseries.csv";
  io::OutputFile csv(csv_path);
  csv << "time_s,rate_command_deg_s,tachometer_deg_s,encoder_rate_deg_s,autocollimator_rate_deg_s,position_command_deg,"
         "encoder_error_mdeg,autocollimator_error_mdeg,P_A_psi,P_B_psi,valve_current_mA,valve_saturated";
  for (int k = 1; k <= 4; ++k) csv << ",mesh" << k << "_deflection_mrad";
  for (int k = 1; k <= 4; ++k) csv << ",mesh" << k << "_contact";
  for (int k = 1; k <= 4; ++k) csv << ",mesh" << k << "_torque_Nm";
  for (int k = 1; k <= 4; ++k) csv << ",countertorque" << k << "_Nm";
  for (int k = 1; k <= 4; ++k) csv << ",control_mesh" << k << "_deflection_mrad";
  csv << ",wind_torque_axis_Nm,energy_residual_J\n";

  const double N = params.gear_ratio, to_deg = units::kRadToDeg / N;
  const double psi = units::kPsiToPa;
  simulation::RunSummarizer summarizer(sc, params);
  long rows = 0;
  const auto wall0 = std::chrono::steady_clock::now();
  bool progress_shown = false;
  auto on_sample = [&](const multibody::MachineSample& s) {
    summarizer.add(s);
    csv << s.time << ',' << s.rate_command * to_deg << ',' << s.tachometer * to_deg << ',' << s.encoder_rate * to_deg << ','
        << s.autocollimator_rate * to_deg << ',' << s.position_command * units::kRadToDeg / N << ','
        << summarizer.encoder_error_mdeg(s) << ',' << summarizer.autocollimator_error_mdeg(s) << ',' << s.P_A / psi << ','
        << s.P_B / psi << ',' << s.valve_current * 1e3 << ',' << (s.saturated ? 1 : 0);
    for (double d : s.mesh_deflection) csv << ',' << d * 1e3;
    for (int c : s.mesh_contact) csv << ',' << c;
    for (double t : s.mesh_torque) csv << ',' << t;
    for (double t : s.countertorque) csv << ',' << t;
    for (double d : s.control_mesh_deflection) csv << ',' << d * 1e3;
    csv << ',' << s.wind_torque * N << ',' << summarizer.energy_residual(s) << '\n';
    if (++rows % 100 == 0) csv.flush();
  };
  double last_shown = -1.0;
  auto on_progress = [&](double f) {
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    if (wall < 1.0 || (f < 1.0 && wall - last_shown < 0.2)) return;  // runs over a second, 5 updates a second
    last_shown = wall;
    progress_shown = true;
    const int w = 40, filled = static_cast<int>(f * w + 0.5);
    std::fprintf(stderr, "\r[%s%s] %5.1f%%  t = %.2f s  %.1f s", std::string(filled, '#').c_str(),
                 std::string(w - filled, ' ').c_str(), 100.0 * f, f * sc.simulation.duration, wall);
  };
  double last_time = 0.0;
  const simulation::SimulationResult res = [&] {
    const InterruptGuard interrupt;  // Ctrl-C stops after the row in progress; everything so far is written
    simulation::SimulationOptions so = sc.simulation;
    so.stop_request = interrupt.flag();
    try {
      return simulation::simulate(
          machine, so,
          [&](const multibody::MachineSample& s) {
            on_sample(s);
            last_time = s.time;
          },
          on_progress);
    } catch (const io::WriteError&) {
      if (progress_shown) std::fprintf(stderr, "\n");
      std::fprintf(stderr, "antservo simulate: the run stopped at t = %.6g s: its time series could not be written\n", last_time);
      throw;
    }
  }();
  if (progress_shown) std::fprintf(stderr, "\n");
  csv.close();  // checked: "completed" is said only when every row is on disk

  const simulation::RunSummary sum = summarizer.finish(res);
  const std::string json_path = dir + "/summary.json";
  {
    std::ostringstream js;
    report::JsonWriter w(js);
    w.begin_object().field("scenario", sc.name).field("file", sc.file).field("model", sc.model.name);
    w.field("integrator", simulation::to_string(sc.simulation.integrator))
        .field("derivative", sc.simulation.integrator == simulation::Integrator::Cvode
                                 ? simulation::to_string(sc.simulation.derivative)
                                 : "simbody-realize")
        .field("completed", res.completed);
    w.field("end_time_s", res.end_time).field("duration_s", sc.simulation.duration);
    if (!res.completed) w.field("stop_reason", res.stop_reason);
    w.field("units", "angles mdeg at the axis, pressure psi, current mA, energy J");
    w.field("peak_encoder_error_mdeg", sum.peak_encoder_error_mdeg).field("rms_encoder_error_mdeg", sum.rms_encoder_error_mdeg);
    w.field("peak_autocollimator_error_mdeg", sum.peak_autocollimator_error_mdeg)
        .field("rms_autocollimator_error_mdeg", sum.rms_autocollimator_error_mdeg);
    if (sum.rate_settling_time_s) w.field("rate_settling_time_s", *sum.rate_settling_time_s);
    else w.key("rate_settling_time_s").null();  // no rate asked (e.g. holding against wind): nothing to settle to
    w.field("peak_pressure_psi", sum.peak_pressure_psi).field("peak_load_pressure_psi", sum.peak_load_pressure_psi);
    w.field("peak_valve_current_mA", sum.peak_valve_current_mA).field("valve_current_limit_mA", sum.valve_current_limit_mA);
    w.field("time_in_saturation_s", sum.time_in_saturation_s).field("saturation_entries", sum.saturation_entries);
    w.field("backlash_openings", sum.backlash_openings).field("backlash_closings", sum.backlash_closings);
    w.field("events_located", sum.events_located);
    if (sum.first_backlash_opening_s) w.field("first_backlash_opening_s", *sum.first_backlash_opening_s);
    else w.key("first_backlash_opening_s").null();
    w.field("stayed_linear", sum.stayed_linear);
    w.field("energy_residual_J", sum.energy_residual_J).field("energy_throughput_J", sum.energy_throughput_J);
    w.field("energy_residual_relative", sum.energy_residual_relative);
    w.key("integrator_statistics").begin_object();
    w.field("steps", res.stats.steps).field("rhs_evaluations", res.stats.rhs_evaluations);
    w.field("jacobian_evaluations", res.stats.jacobian_evaluations).field("error_test_failures", res.stats.error_test_failures);
    w.field("nonlinear_iterations", res.stats.nonlinear_iterations).field("nonlinear_failures", res.stats.nonlinear_failures);
    w.field("event_stops", res.stats.root_stops).field("wall_time_s", res.stats.wall_seconds);
    w.field("real_time_factor", res.stats.wall_seconds > 0 ? res.end_time / res.stats.wall_seconds : 0.0);
    w.end_object();
    w.end_object();
    io::write_file(json_path, js.str());
  }
  int rc = res.completed ? kExitOk : kExitFailure;
  try {
    const std::string title = sc.name + " (" + sc.model.name + ")";
    report::write_timeseries_plot(dir + "/rates.svg", title, csv_path,
                                  {{"rate, axis deg/s", {{2, "command"}, {3, "tachometer"}, {4, "encoder"}}}});
    report::write_timeseries_plot(dir + "/errors.svg", title, csv_path,
                                  {{"position error, mdeg", {{7, "encoder"}, {8, "autocollimator"}}}});
    report::write_timeseries_plot(dir + "/hydraulics.svg", title, csv_path,
                                  {{"pressure, psi", {{9, "P_A"}, {10, "P_B"}}}, {"valve current, mA", {{11, "current"}}}});
    report::write_timeseries_plot(dir + "/meshes.svg", title, csv_path,
                                  {{"mesh deflection, motor mrad", {{13, "mesh 1"}, {14, "mesh 2"}, {15, "mesh 3"}, {16, "mesh 4"}}},
                                   {"mesh torque, N-m", {{21, "mesh 1"}, {22, "mesh 2"}, {23, "mesh 3"}, {24, "mesh 4"}}}});
  } catch (const report::PlotError& e) {
    std::cerr << "antservo simulate: " << e.what() << "\n";
    rc = rc == kExitOk ? kExitFailure : rc;
  }
  std::printf("%s: %s at t = %.3f s (%s); peak encoder error %.4g mdeg, peak pressure %.0f psi, %.3f s in saturation, "
              "%d backlash openings; %ld steps, %.3f s wall\n",
              sc.name.c_str(), res.completed ? "completed" : "STOPPED", res.end_time, simulation::to_string(sc.simulation.integrator),
              sum.peak_encoder_error_mdeg, sum.peak_pressure_psi, sum.time_in_saturation_s, sum.backlash_openings, res.stats.steps,
              res.stats.wall_seconds);
  if (!res.completed) std::fprintf(stderr, "antservo simulate: %s\n", res.stop_reason.c_str());
  std::printf("written: %s, %s, plots in %s\n", csv_path.c_str(), json_path.c_str(), dir.c_str());
  return rc;
}

}  // namespace antservo::cli

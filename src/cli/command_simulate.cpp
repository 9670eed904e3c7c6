// antservo simulate: the nonlinear machine over a scenario, written as it goes.
#include <unistd.h>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>

#include "cli/arguments.hpp"
#include "cli/machine_arguments.hpp"
#include "cli/commands.hpp"
#include "io/output_file.hpp"
#include "io/text.hpp"
#include "studies/envelope.hpp"
#include "studies/pointing.hpp"
#include "studies/run.hpp"
#include "model/units.hpp"
#include "report/gnuplot.hpp"
#include "report/json_writer.hpp"
#include "simulation/drive_figures.hpp"
#include "simulation/output_table.hpp"
#include "simulation/run_summary.hpp"
#include "simulation/scenario.hpp"

namespace antservo::cli {

namespace {
const char* const kHelp =
    "usage: antservo simulate SCENARIO.yaml [--set KEY=VALUE]... [--out DIR]\n"
    "                         [--integrator cvode|simbody-rkm|simbody-cpodes]\n"
    "                         [--derivative direct|simbody-realize] [--describe]\n\n"
    "Runs the nonlinear machine (Simbody bodies, hydraulic and gear-mesh force elements,\n"
    "integrated by SUNDIALS CVODE with event location, or by a Simbody integrator) over\n"
    "a scenario (config/scenarios/*.yaml) and writes to DIR (default out/<scenario name>):\n"
    "  timeseries.csv   time; commanded and measured rates (axis deg/s); encoder and\n"
    "                   autocollimator position error (mdeg); P_A, P_B (psia); valve current\n"
    "                   (mA) and saturation flag; mesh deflections (motor mrad), contact\n"
    "                   states and torques; countertorques; wind; energy residual;\n"
    "                   valve current demand before the limit (mA); countertorque line\n"
    "                   pressures (psia); supply power and heat (kW); stuck friction\n"
    "                   joints; hydraulic energy residual (J); the position loop's\n"
    "                   integrator (deg/s) and mode (1 track, 0 slew)\n"
    "  summary.json     peak and rms errors, settling time, peak pressure, time in\n"
    "                   saturation, backlash openings, energy residual; hydraulics (psia,\n"
    "                   valve times), energy (supply, shaft work, losses, stored change,\n"
    "                   residuals), power (kW), tracking (error oscillation), pointing\n"
    "                   (rms and peak after the settling time, and the linear model's\n"
    "                   spectral rms under a gust), slew (overshoot, settling time to\n"
    "                   1 mdeg, peak acceleration, time in slew mode); the drive's and the\n"
    "                   position loop's numbers with their sources; integrator statistics\n"
    "  rates.svg, errors.svg, hydraulics.svg, meshes.svg   gnuplot plots, rendered from the\n"
    "              CSV after the run in one gnuplot process (not with --no-plot); limits drawn:\n"
    "              supply, relief and absolute-zero pressure, rated current, the mesh flanks\n"
    "  gust_spectrum.csv  with a gust wind: its target torque (axis N-m^2/Hz) and speed spectra\n"
    "The CSV is written as the run goes: a failed run keeps what it computed, and the\n"
    "summary says where and why it stopped (exit 1).\n\n"
    "options:\n"
    "  --set KEY=VALUE      override a scenario key (dotted, VALUE as YAML)\n"
    "  --out DIR            output folder\n"
    "  --no-plot            write the CSV and summary only (no gnuplot)\n"
    "  --integrator I       override the scenario's integrator\n"
    "  --describe           print the drive's numbers (supply, volumes, valve, leakage,\n"
    "                       torque, accelerations) and the position loop's with their\n"
    "                       sources, and do not run\n"
    "  --derivative D       CVODE's right-hand side: direct (default: the force code with\n"
    "                       Simbody's constant M^-1) or simbody-realize (a Simbody\n"
    "                       realization per evaluation); the two agree to rounding\n";

}  // namespace

int run_simulate(int argc, char** argv) {
  const Arguments args = parse(argc, argv, 2, {"--set", "--out", "--integrator", "--derivative"}, {"--describe", "--no-plot"});
  if (args.help) {
    std::cout << kHelp;
    return kExitOk;
  }
  if (args.positional.size() != 1) throw UsageError("expected one SCENARIO.yaml");
  // Ctrl-C from here on stops the run after the row in progress, and everything so far is
  // written; during the set-up (the loader builds a long gust series) the run then stops
  // soon after it starts, with the same message.
  std::optional<InterruptGuard> interrupt(std::in_place);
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
  const std::vector<simulation::DriveFigure> drive = simulation::drive_figures(sc.drive, params);
  if (args.flags.count("--describe")) {  // the drive's numbers and their sources; no run
    std::printf("%s: drive of %s (calibrated to omega_m = %.4g rad/s, D/C = %.4g 1/s)\n", sc.name.c_str(), sc.model.name.c_str(),
                sc.model.omega_m, sc.model.D_over_C);
    for (const auto& f : drive) std::printf("  %-38s %14.6g  %s\n", f.key.c_str(), f.value, f.source.c_str());
    const auto loop = simulation::position_loop_figures(params);
    if (!loop.empty()) std::printf("position loop:\n");
    for (const auto& f : loop) std::printf("  %-38s %14.6g  %s\n", f.key.c_str(), f.value, f.source.c_str());
    if (sc.simulation.integrator == simulation::Integrator::Cvode) {
      // where the run starts: the trim of the inputs at t = 0 (or rest), as the
      // time series' first row would give it
      const multibody::AxisMachine machine(params, sc.inputs());
      simulation::SimulationResult info;
      const std::vector<double> y = simulation::initial_state_vector(machine, sc.simulation, &info);
      const multibody::MachineSample s0 = machine.sample(0.0, y.data(), sc.inputs());
      simulation::RunSummarizer summarizer(sc, params);
      summarizer.add(s0);
      std::ostringstream row;
      simulation::write_timeseries_row(row, {s0, summarizer, params.gear_ratio});
      const std::vector<std::string> names = io::split_csv_line(simulation::timeseries_header()), values = io::split_csv_line(row.str());
      std::printf("start at t = 0 (initial: %s", info.initial_mode.c_str());
      if (info.initial_mode == "trim")
        std::printf("; trim %s, residual |ydot| %.3g of the rest state's, %d Newton iterations%s%s", info.trim_converged ? "converged" : "NOT converged",
                    info.trim_residual_relative, info.trim_iterations, info.trim_problem.empty() ? "" : ": ", info.trim_problem.c_str());
      if (info.breakaways_at_start > 0) std::printf("; %d friction joints slip at once (load above breakaway)", info.breakaways_at_start);
      std::printf("):\n");
      for (std::size_t i = 0; i < names.size() && i < values.size(); ++i)
        if (names[i] != "time_s") std::printf("  %-38s %14s\n", names[i].c_str(), values[i].c_str());
    }
    return kExitOk;
  }
  // The default folder is one safe path component under out/ (the loader checks the name).
  const std::string dir = output_path_option(args, "--out", "out/" + sc.name);
  make_directories(dir);
  const std::string csv_path = dir + "/timeseries.csv";
  io::OutputFile csv(csv_path, io::OutputFile::Mode::Streaming);  // grows as the run goes
  csv << simulation::timeseries_header() << '\n';  // the columns' table: simulation/output_table.cpp

  const double N = params.gear_ratio;
  long rows = 0;
  const auto wall0 = std::chrono::steady_clock::now();
  bool progress_shown = false;
  double last_shown = -1.0;
  const bool terminal = isatty(fileno(stderr)) != 0;  // a progress bar for a person watching, never into a log file
  double last_time = 0.0;
  studies::RunObserver observer;
  observer.stop = interrupt->flag();
  observer.on_sample = [&](const multibody::MachineSample& s, const simulation::RunSummarizer& summarizer) {
    simulation::write_timeseries_row(csv.stream(), {s, summarizer, N});
    csv.stream() << '\n';
    if (++rows % 100 == 0) csv.flush();
    last_time = s.time;
  };
  observer.on_progress = [&](double f) {
    if (!terminal) return;
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    if (wall < 1.0 || (f < 1.0 && wall - last_shown < 0.2)) return;  // runs over a second, 5 updates a second
    last_shown = wall;
    progress_shown = true;
    const int w = 40, filled = static_cast<int>(f * w + 0.5);
    std::fprintf(stderr, "\r[%s%s] %5.1f%%  t = %.2f s  %.1f s", std::string(filled, '#').c_str(),
                 std::string(w - filled, ' ').c_str(), 100.0 * f, f * sc.simulation.duration, wall);
  };
  studies::ScenarioRun run = [&] {
    try {
      return studies::run_scenario(sc, observer);  // studies/run.hpp: the pipeline the study engine runs too
    } catch (const io::WriteError&) {
      if (progress_shown) std::fprintf(stderr, "\n");
      std::fprintf(stderr, "antservo simulate: the run stopped at t = %.6g s: its time series could not be written\n", last_time);
      throw;
    }
  }();
  interrupt.reset();  // the default handlers again
  if (progress_shown) std::fprintf(stderr, "\n");
  csv.close();  // checked: "completed" is said only when every row is on disk

  const simulation::SimulationResult& res = run.result;
  simulation::RunSummary& sum = run.summary;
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
    w.field("units", "angles mdeg at the axis, pressure psia (absolute) or psig (gauge) as named, current mA, energy J, power kW");
    // where the run started (simulation/trim.hpp): the trim's residual relative to the rest state's
    w.key("initial").begin_object().field("mode", res.initial_mode);
    if (res.initial_mode == "trim") {
      w.field("trim_residual_relative", res.trim_residual_relative).field("trim_converged", res.trim_converged);
      w.field("trim_iterations", static_cast<long>(res.trim_iterations));
      if (!res.trim_converged) w.field("trim_problem", res.trim_problem);
    }
    w.field("friction_breakaways", static_cast<long>(res.breakaways_at_start));
    w.end_object();
    // A dotted name is a field of nested objects ("energy.losses_J.leakage"); the
    // table lists each object's fields together.
    std::vector<std::string> open;  // the objects open now, outermost first
    for (const auto& f : simulation::summary_fields()) {  // the summary's table: simulation/output_table.cpp
      const std::optional<double> v = f.value(sum);
      std::vector<std::string> path;
      for (std::size_t b = 0, e; (e = f.name.find('.', b)) != std::string::npos; b = e + 1) path.push_back(f.name.substr(b, e - b));
      std::size_t common = 0;
      while (common < open.size() && common < path.size() && open[common] == path[common]) ++common;
      while (open.size() > common) {
        w.end_object();
        open.pop_back();
      }
      for (std::size_t k = common; k < path.size(); ++k) {
        w.key(path[k]).begin_object();
        open.push_back(path[k]);
      }
      w.key(f.name.substr(f.name.rfind('.') == std::string::npos ? 0 : f.name.rfind('.') + 1));
      if (!v) w.null();
      else if (f.kind == simulation::SummaryField::Kind::Integer) w.value(static_cast<long>(*v));
      else if (f.kind == simulation::SummaryField::Kind::Boolean) w.value(*v != 0.0);
      else w.value(*v);
    }
    for (std::size_t k = 0; k < open.size(); ++k) w.end_object();
    w.key("warnings").begin_array();  // what the command asks that the machine cannot give
    for (const auto& text : sum.warnings) w.value(text);
    w.end_array();
    w.key("drive").begin_object();  // every derived drive number with its source (simulation/drive_figures.hpp)
    for (const auto& f : drive) {
      w.key(f.key).begin_object().field("value", f.value).field("source", f.source).end_object();
    }
    w.end_object();
    w.key("position_loop").begin_object();  // the loop's settings with their sources (simulation/drive_figures.hpp)
    for (const auto& f : simulation::position_loop_figures(params)) {
      w.key(f.key).begin_object().field("value", f.value).field("source", f.source).end_object();
    }
    w.end_object();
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
  if (sc.wind.kind == simulation::Profile::Kind::Gust) {
    // The target spectrum beside the run (wind/gust.hpp), for a user's own PSD check of
    // the wind_torque_axis_Nm column: 200 frequencies, log-spaced to the cut-off.
    std::ostringstream gs;
    gs << "frequency_Hz,torque_psd_axis_Nm2_per_Hz,speed_psd_m2_s2_per_Hz\n";
    gs.precision(10);
    const double f0 = 1e-4, f1 = sc.wind.gust.max_frequency;
    for (int k = 0; k < 200; ++k) {
      const double f = f0 * std::pow(f1 / f0, k / 199.0);
      gs << f << ',' << wind::torque_spectrum(sc.wind.gust, f) << ',' << wind::speed_spectrum(sc.wind.gust, f) << '\n';
    }
    io::write_file(dir + "/gust_spectrum.csv", gs.str());
  }
  int rc = res.completed ? kExitOk : kExitFailure;
  const bool plots = args.flags.count("--no-plot") == 0;
  bool plots_failed = false;
  // Events for the plots, from the table: valve saturation entries and mesh openings
  // (a mesh's deflection inside its clearance band).
  std::vector<report::EventMark> events;
  if (plots) {
    std::ifstream in(csv_path);
    std::string line;
    std::getline(in, line);
    const int sat = simulation::timeseries_column("valve_saturated");
    int mesh[4];
    for (int k = 0; k < 4; ++k) mesh[k] = simulation::timeseries_column("mesh" + std::to_string(k + 1) + "_deflection_mrad");
    const double half_mrad = sc.machine.backlash ? 500.0 * sc.machine.clearance : 0.0;
    bool was_sat = false, was_open[4] = {false, false, false, false}, first = true;
    while (std::getline(in, line) && events.size() < 200) {
      std::vector<double> cells;
      std::stringstream ls(line);
      for (std::string c; std::getline(ls, c, ',');) cells.push_back(std::strtod(c.c_str(), nullptr));
      if (cells.empty()) continue;
      auto at = [&](int col) { return col >= 1 && static_cast<std::size_t>(col) <= cells.size() ? cells[col - 1] : 0.0; };
      const bool s_now = at(sat) > 0.5;
      if (s_now && !was_sat && !first) events.push_back({cells[0], 0});
      was_sat = s_now;
      for (int k = 0; k < 4; ++k) {
        const bool open = half_mrad > 0.0 && std::abs(at(mesh[k])) < half_mrad;
        if (open && !was_open[k] && !first) events.push_back({cells[0], 1});
        was_open[k] = open;
      }
      first = false;
    }
  }
  const std::vector<std::string> event_kinds = {"valve saturates", "a mesh opens"};
  if (plots) try {
    // Rendered from the CSV after the run, all four in one gnuplot process, so that the
    // run's wall time is the integrator's.
    const std::string title = sc.name + " (" + sc.model.name + ")";
    // Columns by name from the time-series table (simulation/output_table.hpp).
    auto col = [](const char* name) { return simulation::timeseries_column(name); };
    const double psi = units::kPsiToPa, atm = units::kAtmospherePa;
    std::vector<report::LimitLine> pressure_limits = {{(sc.drive.P_S + atm) / psi, "supply"}, {0.0, "absolute zero"}};
    if (sc.drive.relief_pressure > 0.0) pressure_limits.push_back({(sc.drive.relief_pressure + atm) / psi, "relief"});
    std::vector<report::LimitLine> mesh_limits;
    if (sc.machine.backlash && sc.machine.clearance > 0.0)
      mesh_limits = {{500.0 * sc.machine.clearance, "flank (+clearance/2)"}, {-500.0 * sc.machine.clearance, "flank (-clearance/2)"}};
    // each plot built by name (GCC 12 warns of a maybe-uninitialized ColumnAxis inside
    // one nested brace list of these aggregates)
    std::vector<report::TimeseriesPlot> figs;
    auto fig = [&](const std::string& file, std::vector<report::Panel> panels) {
      report::TimeseriesPlot p;
      p.path = dir + "/" + file;
      p.title = title;
      p.panels = std::move(panels);
      p.events = events;
      p.event_kinds = event_kinds;
      figs.push_back(std::move(p));
    };
    auto panel = [](const std::string& ylabel, std::vector<std::pair<int, std::string>> columns, std::vector<report::LimitLine> limits = {}) {
      report::Panel p;
      p.ylabel = ylabel;
      p.columns = std::move(columns);
      p.limits = std::move(limits);
      return p;
    };
    fig("rates.svg", {panel("rate, axis deg/s", {{col("rate_command_deg_s"), "command"}, {col("tachometer_deg_s"), "tachometer"},
                                                {col("encoder_rate_deg_s"), "encoder"}})});
    fig("errors.svg", {panel("position error, mdeg", {{col("encoder_error_mdeg"), "encoder"}, {col("autocollimator_error_mdeg"), "autocollimator"}})});
    fig("hydraulics.svg", {panel("pressure, psia", {{col("P_A_psia"), "P_A"}, {col("P_B_psia"), "P_B"}}, pressure_limits),
                           panel("valve current, mA", {{col("valve_current_mA"), "current"}},
                                 {{sum.valve_current_limit_mA, "rated"}, {-sum.valve_current_limit_mA, "-rated"}})});
    fig("meshes.svg", {panel("mesh deflection, motor mrad",
                             {{col("mesh1_deflection_mrad"), "mesh 1"}, {col("mesh2_deflection_mrad"), "mesh 2"},
                              {col("mesh3_deflection_mrad"), "mesh 3"}, {col("mesh4_deflection_mrad"), "mesh 4"}},
                             mesh_limits),
                       panel("mesh torque, N-m", {{col("mesh1_torque_Nm"), "mesh 1"}, {col("mesh2_torque_Nm"), "mesh 2"},
                                                  {col("mesh3_torque_Nm"), "mesh 3"}, {col("mesh4_torque_Nm"), "mesh 4"}})});
    report::write_timeseries_plots(csv_path, figs);
  } catch (const report::PlotError& e) {
    std::cerr << "antservo simulate: " << e.what() << "\n";
    rc = rc == kExitOk ? kExitFailure : rc;
    plots_failed = true;
  }
  std::printf("%s: %s at t = %.3f s (%s); peak encoder error %.4g mdeg, peak pressure %.0f psig, %.3f s in saturation, "
              "%d backlash openings; %ld steps, %.3f s wall\n",
              sc.name.c_str(), res.completed ? "completed" : "STOPPED", res.end_time, simulation::to_string(sc.simulation.integrator),
              sum.peak_encoder_error_mdeg, sum.peak_pressure_psig, sum.time_in_saturation_s, sum.backlash_openings, res.stats.steps,
              res.stats.wall_seconds);
  if (!res.completed) std::fprintf(stderr, "antservo simulate: %s\n", res.stop_reason.c_str());
  for (const auto& text : sum.warnings) std::fprintf(stderr, "antservo simulate: warning: %s\n", text.c_str());
  if (res.initial_mode == "trim" && !res.trim_converged)
    std::fprintf(stderr, "antservo simulate: warning: the trim at t = 0 did not converge (%s, residual %g of the rest state's); the run starts at rest\n",
                 res.trim_problem.c_str(), res.trim_residual_relative);
  if (plots && plots_failed) std::printf("written: %s, %s (the plots failed: see the message above)\n", csv_path.c_str(), json_path.c_str());
  else if (plots) std::printf("written: %s, %s, plots in %s\n", csv_path.c_str(), json_path.c_str(), dir.c_str());
  else std::printf("written: %s, %s (--no-plot)\n", csv_path.c_str(), json_path.c_str());
  return rc;
}

}  // namespace antservo::cli

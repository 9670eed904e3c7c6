// antservo linearize: the nonlinear machine's Jacobian at the end of a scenario,
// its eigenvalues paired with the analytic closed-loop poles of the same axis.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "analysis/frequency_response.hpp"
#include "analysis/poles_zeros.hpp"
#include "cli/arguments.hpp"
#include "cli/commands.hpp"
#include "linear/rate_loop_model.hpp"
#include "report/gnuplot.hpp"
#include "report/json_writer.hpp"
#include "report/octave_export.hpp"
#include "studies/linearize.hpp"
#include "simulation/scenario.hpp"

namespace antservo::cli {

namespace {
const char* const kHelp =
    "usage: antservo linearize SCENARIO.yaml [--set KEY=VALUE]... [--format table|json|octave]\n"
    "                          [--plot FILE.svg|FILE.png] [--bode FILE.svg|FILE.png]\n\n"
    "Runs the scenario to its end (the operating point: e.g. a steady slow slew with\n"
    "every mesh preloaded), takes the Jacobian of the whole machine (q, u, z) there by\n"
    "central differences, and pairs its eigenvalues with the poles of the analytic\n"
    "closed-rate-loop F of the same axis (for a position-command scenario, that loop\n"
    "closed by the machine's position loop on its encoder or autocollimator angle,\n"
    "one state more). The machine's other modes are classified:\n"
    "bookkeeping zeros, reducers moving against one another (+-j sqrt(K_G/J_m)), the\n"
    "mean line pressure, or 'other' (a mode the lumped model does not have, e.g. from\n"
    "an open mesh or the sqrt orifice away from the report's assumptions).\n"
    "The machine's frequency responses from the command (rate or position) to the\n"
    "tachometer, encoder and autocollimator rates, C (jwI - A)^-1 B, are compared with\n"
    "the analytic loop's (0.1 to 300 rad/s, 400 points, and its resonances).\n"
    "--format octave writes the model as lin.A, lin.B, lin.C, lin.D with StateName, InputName,\n"
    "OutputName, the operating point lin.x0, lin.u0 (and ss when the control package or toolbox\n"
    "is there); --format json holds the same matrices, names and operating point; --plot also draws the\n"
    "analytic poles and the machine's eigenvalues on a pole-zero map, --bode the two\n"
    "sets of frequency responses on a Bode plot (gnuplot).\n";

}  // namespace

int run_linearize(int argc, char** argv) {
  const Arguments args = parse(argc, argv, 2, {"--set", "--format", "--plot", "--bode"});
  if (args.help) {
    std::cout << kHelp;
    return kExitOk;
  }
  if (args.positional.size() != 1) throw UsageError("expected one SCENARIO.yaml");
  const std::string format = args.get("--format", "table");
  if (format != "table" && format != "json" && format != "octave")
    throw UsageError("--format expects table, json or octave, got '" + format + "'");
  const std::string plot = plot_option(args, "--plot"), bode = plot_option(args, "--bode");
  const simulation::Scenario sc = simulation::load_scenario(args.positional[0], set_overrides(args));
  const multibody::MachineParameters params = simulation::machine_parameters(sc);
  const multibody::AxisMachine machine(params, sc.inputs());
  simulation::SimulationOptions so = sc.simulation;
  so.integrator = simulation::Integrator::Cvode;
  const auto res = simulation::simulate(machine, so, [](const multibody::MachineSample&) {});
  if (!res.completed) {
    std::cerr << "antservo linearize: the run to the operating point stopped: " << res.stop_reason << "\n";
    return kExitFailure;
  }
  const auto lin = studies::linearize_machine(machine, res.end_time, res.final_y);
  // The analytic reference: the closed rate loop, or for a position-command scenario
  // that loop closed by the machine's position loop (studies::analytic_reference).
  const linear::StateSpace reference = studies::analytic_reference(params, lin.position_input);
  const char* reference_name = lin.position_input ? "closed position loop" : "closed-loop F";
  const auto analytic = analysis::poles(reference.F);
  const auto id = studies::identify_modes(lin.eigenvalues, analytic);
  const studies::ExtraModeKinds kinds = studies::extra_mode_kinds(params);
  double worst = 0.0;
  for (double e : id.relative_error) worst = std::max(worst, e);
  const studies::FrequencyResponseComparison fr =
      studies::compare_frequency_response(lin, reference, analysis::log_space(0.1, 300.0, 400));
  const std::string input_name = lin.position_input ? "position command" : "rate command";
  if (!bode.empty()) {
    std::vector<report::BodeSeries> series;
    for (int k = 0; k < 3; ++k)
      for (int which = 0; which < 2; ++which) {
        report::BodeSeries b;
        b.name = std::string(which ? "analytic " : "machine ") + linear::to_string(static_cast<linear::Output>(k));
        b.color = k + 1;
        b.dashed = which == 1;
        const auto& h = which ? fr.analytic[static_cast<std::size_t>(k)] : fr.machine[static_cast<std::size_t>(k)];
        for (std::size_t i = 0; i < h.size(); ++i) b.append(fr.omega[i], h[i]);
        series.push_back(std::move(b));
      }
    if (write_plot("linearize", "Bode plot", bode, [&] {
          report::write_bode_plot(bode, sc.name + ": " + input_name + " to rates, machine linearized and analytic", series);
        }) != kExitOk)
      return kExitFailure;
  }
  if (!plot.empty()) {
    std::ostringstream title;
    title << sc.name << ": machine linearized at t = " << res.end_time << " s";
    if (write_plot("linearize", "pole map", plot, [&] {
          report::write_pole_zero_map(plot, title.str(),
                                      {{std::string("analytic ") + reference_name + " poles (" + sc.model.name + ")", analytic, false},
                                       {"machine eigenvalues", lin.eigenvalues, true}});
        }) != kExitOk)
      return kExitFailure;
  }

  // The operating point: the state y at the end and the inputs there (the command, in
  // the units of B's input, and the wind torque), and the names of A, B, C, D.
  const multibody::MachineInputs inputs = sc.inputs();
  const double t_end = res.end_time;
  const double u_command = lin.position_input ? (inputs.position_command ? inputs.position_command(t_end) : 0.0)
                                              : (inputs.rate_command ? inputs.rate_command(t_end) : 0.0);
  const double u_wind = inputs.wind_torque ? inputs.wind_torque(t_end) : 0.0;
  const std::vector<std::string> input_names = {lin.position_input ? "position_command_motor_rad" : "rate_command_motor_rad_s",
                                                "wind_torque_motor_Nm"};
  const std::vector<std::string> output_names = {"tachometer_motor_rad_s", "encoder_rate_motor_rad_s", "autocollimator_rate_motor_rad_s"};
  std::vector<std::string> state_names, state_units;
  for (const auto& st : machine.state_table()) {
    state_names.push_back(st.name);
    state_units.push_back(st.unit);
  }
  Eigen::MatrixXd Bfull(lin.A.rows(), 2);
  Bfull.col(0) = lin.B;
  Bfull.col(1) = lin.B_wind;
  const Eigen::MatrixXd D = Eigen::MatrixXd::Zero(3, 2);
  Eigen::VectorXd x0(static_cast<Eigen::Index>(res.final_y.size()));
  for (std::size_t i = 0; i < res.final_y.size(); ++i) x0(static_cast<Eigen::Index>(i)) = res.final_y[i];
  if (format == "octave") {
    std::cout << "% antservo linearize " << sc.name << ": the machine linearized at t = " << res.end_time << " s, as\n"
              << "%   dx/dt = A dx + B du,  dy = C dx + D du,  about x0 (the state y: q, u, z; SI units per state_units) and u0.\n"
              << "% Inputs (columns of B): " << input_names[0] << " (an offset on the command; the rate loop's input is\n"
              << "% a commanded axis rate times B(0), so its DC gain is close to 1, where antservo linear's closed_loop input r\n"
              << "% is already in tachometer units: the two sit 20 log10(1/B(0)) dB apart), and " << input_names[1] << "\n"
              << "% (spread over the structure like the scenario's wind.distribution). Outputs: motor-shaft rad/s.\n";
    std::cout << "lin = struct();\n";
    report::write_octave_ss(std::cout, "lin", lin.A, Bfull, lin.C, D, state_names, input_names, output_names);
    report::write_octave_names(std::cout, "lin.StateUnit", state_units);
    report::write_octave_matrix(std::cout, "lin.x0", x0);
    report::write_octave_matrix(std::cout, "lin.u0", Eigen::Vector2d(u_command, u_wind));
    std::cout << "lin.t0 = " << report::JsonWriter::number(res.end_time) << ";\n";
    std::cout << "% the same as bare matrices (A, B for the command, B_wind, C), as before\n"
              << "A = lin.A; B = lin.B(:, 1); B_wind = lin.B(:, 2); C = lin.C;\n"
              << "state_names = lin.StateName; state_units = lin.StateUnit;\n";
    return kExitOk;
  }
  if (format == "json") {
    report::JsonWriter w(std::cout);
    w.begin_object().field("scenario", sc.name).field("time_s", res.end_time).field("states", static_cast<int>(lin.A.rows()));
    w.key("state_names").begin_array();
    for (const auto& st : machine.state_table()) w.value(st.name);
    w.end_array().key("state_units").begin_array();
    for (const auto& st : machine.state_table()) w.value(st.unit);
    w.end_array();
    auto matrix = [&](const char* key, const Eigen::MatrixXd& M) {
      w.key(key).begin_array();
      for (Eigen::Index i = 0; i < M.rows(); ++i) {
        w.begin_array();
        for (Eigen::Index j = 0; j < M.cols(); ++j) w.value(M(i, j));
        w.end_array();
      }
      w.end_array();
    };
    auto names = [&](const char* key, const std::vector<std::string>& v) {
      w.key(key).begin_array();
      for (const auto& n : v) w.value(n);
      w.end_array();
    };
    w.field("model", "dx/dt = A dx + B du, dy = C dx + D du about x0, u0 (SI per state_units; outputs motor-shaft rad/s)");
    matrix("A", lin.A);
    matrix("B", Bfull);
    matrix("C", lin.C);
    matrix("D", D);
    names("input_names", input_names);
    names("output_names", output_names);
    w.key("x0").begin_array();
    for (double v : res.final_y) w.value(v);
    w.end_array();
    w.key("u0").begin_array().value(u_command).value(u_wind).end_array();
    w.field("worst_relative_error", worst);
    w.field("input", input_name).field("reference", std::string("analytic ") + reference_name);
    w.key("frequency_response_worst_relative_difference").begin_object();
    for (int k = 0; k < 3; ++k) w.field(linear::to_string(static_cast<linear::Output>(k)), fr.worst_relative_difference[static_cast<std::size_t>(k)]);
    w.end_object();
    w.key("matched").begin_array();
    for (std::size_t i = 0; i < analytic.size(); ++i) {
      w.begin_object().key("analytic").begin_array().value(analytic[i].real()).value(analytic[i].imag()).end_array();
      w.key("machine").begin_array().value(id.matched_machine[i].real()).value(id.matched_machine[i].imag()).end_array();
      w.field("relative_error", id.relative_error[i]).end_object();
    }
    w.end_array();
    w.key("extra").begin_array();
    for (const auto& e : id.extra)
      w.begin_object().key("eigenvalue").begin_array().value(e.real()).value(e.imag()).end_array()
          .field("kind", studies::classify_extra_mode(e, kinds)).end_object();
    w.end_array().end_object();
    return kExitOk;
  }
  std::printf("%s: machine linearized at t = %.3f s, %ld states; analytic %s of %s, %d modes: %zu poles\n",
              sc.name.c_str(), res.end_time, static_cast<long>(lin.A.rows()), reference_name, sc.model.name.c_str(),
              params.axis.modes, analytic.size());
  std::printf("%-28s %-28s %s\n", "   analytic pole (re, im)", "   machine eigenvalue", "rel. error");
  for (std::size_t i = 0; i < analytic.size(); ++i)
    std::printf("%13.5E %13.5E  %13.5E %13.5E  %9.2e\n", analytic[i].real(), analytic[i].imag(), id.matched_machine[i].real(),
                id.matched_machine[i].imag(), id.relative_error[i]);
  std::printf("worst relative error %.2e\n", worst);
  std::printf("frequency response from the %s, 0.1 to 300 rad/s, worst difference relative to the analytic peak:\n"
              "  tachometer %.2e, encoder %.2e, autocollimator %.2e\n",
              input_name.c_str(), fr.worst_relative_difference[0], fr.worst_relative_difference[1],
              fr.worst_relative_difference[2]);
  std::printf("extra machine modes:\n");
  for (const auto& e : id.extra) std::printf("%13.5E %13.5E  %s\n", e.real(), e.imag(), studies::classify_extra_mode(e, kinds));
  return kExitOk;
}

}  // namespace antservo::cli

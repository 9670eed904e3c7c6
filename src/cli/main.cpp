// antservo: servo dynamics of the DSN 64-m and 70-m antenna axes.
//
// Two programs are built from this file. `antservo` runs the linear commands itself
// and links neither Simbody nor SUNDIALS, so a linear command does not pay for loading
// them (about 15 ms of dynamic linking, perf, docs/benchmarks.md); it hands every
// nonlinear command to `antservo-machine` beside it by execv (same process id, same
// standard streams and exit code). `antservo-machine` (ANTSERVO_MACHINE_PROGRAM) runs
// every command in-process.
#include <cerrno>
#include <cstring>
#include <iostream>
#include <string>
#ifndef ANTSERVO_MACHINE_PROGRAM
#include <unistd.h>
#endif

#include "cli/arguments.hpp"
#include "cli/commands.hpp"
#include "io/output_file.hpp"
#include "io/text.hpp"
#include "input/yaml_util.hpp"

namespace {

const char* const kHelp =
    "antservo: servo dynamics of the NASA/JPL DSN 64-m and 70-m antenna axes\n"
    "(after R. E. Hill, JPL TDA Progress Report 42-91, 1987)\n\n"
    "usage: antservo COMMAND [options]      antservo COMMAND --help for each\n\n"
    "commands:\n"
    "  linear     state matrices, poles, zeros and transfer functions of one axis\n"
    "  freqresp   frequency response (CSV/JSON) and Bode plot\n"
    "  loop       loop transfer L(s) at a break point: gain, phase and delay margins, every\n"
    "             crossover, Nyquist and Nichols plots\n"
    "  step       step response of the linear model (exact discretization), stepinfo metrics\n"
    "  lsim       the linear model's response to an input read from a CSV file\n"
    "  diagram    Graphviz DOT block diagram built from the state matrices\n"
    "  validate   reproduce Table 6a-6c of the report\n"
    "  simulate   nonlinear simulation of a scenario (config/scenarios/*.yaml)\n"
    "  linearize  the nonlinear machine linearized at the end of a scenario, vs the analytic poles\n"
    "  assumptions  each report simplification switched at an operating point: pole and response shifts\n"
    "  sweep      one scenario over a range of one key (e.g. the countertorque pressure)\n"
    "  study      one scenario over a grid of keys or a list of cases: on the cores, sharded,\n"
    "             resumed, merged, or on a Slurm cluster (config/studies/*.yaml)\n"
    "  report     one self-contained HTML page of a study's folder (charts, tables, the study)\n\n"
    "exit codes: 0 ok, 1 the command found a failure, 2 bad command line,\n"
    "            3 unusable input file (the message names file, line and key)\n";

#ifndef ANTSERVO_MACHINE_PROGRAM
/// Replaces this process by antservo-machine (in the same directory as this program,
/// found through /proc/self/exe) with the same arguments; returns only on failure,
/// after saying why on stderr.
int run_in_machine(const std::string& cmd, char** argv) {
  char self[4096];
  const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  std::string machine;
  if (n > 0) {
    self[n] = '\0';
    machine = self;
    const std::size_t slash = machine.rfind('/');
    machine = (slash == std::string::npos ? std::string(".") : machine.substr(0, slash)) + "/antservo-machine";
    execv(machine.c_str(), argv);
  }
  std::cerr << "antservo " << antservo::io::printable(cmd) << ": cannot run the nonlinear machine program "
            << (machine.empty() ? "(no /proc/self/exe)" : machine) << ": " << std::strerror(errno)
            << "\n(antservo-machine is built and installed beside antservo)\n";
  return antservo::cli::kExitFailure;
}
#endif

}  // namespace

int main(int argc, char** argv) {
  using namespace antservo::cli;
  if (argc < 2) {
    std::cerr << kHelp;
    return kExitUsage;
  }
  const std::string cmd = argv[1];
  if (cmd == "-h" || cmd == "--help" || cmd == "help" || cmd == "--version") {
    std::cout << (cmd == "--version" ? std::string("antservo " ANTSERVO_VERSION "\n") : std::string(kHelp));
    try {
      antservo::io::check_stdout();  // the help into /dev/full is a failure too
    } catch (const antservo::io::WriteError& e) {
      std::cerr << "antservo: " << e.what() << "\n";
      return kExitFailure;
    }
    return kExitOk;
  }
  try {
    int rc = kExitUsage;
    if (cmd == "linear") rc = run_linear(argc, argv);
    else if (cmd == "freqresp") rc = run_freqresp(argc, argv);
    else if (cmd == "loop") rc = run_loop(argc, argv);
    else if (cmd == "step") rc = run_step(argc, argv);
    else if (cmd == "lsim") rc = run_lsim(argc, argv);
    else if (cmd == "diagram") rc = run_diagram(argc, argv);
    else if (cmd == "validate") rc = run_validate(argc, argv);
#ifdef ANTSERVO_MACHINE_PROGRAM
    else if (cmd == "simulate") rc = run_simulate(argc, argv);
    else if (cmd == "linearize") rc = run_linearize(argc, argv);
    else if (cmd == "assumptions") rc = run_assumptions(argc, argv);
    else if (cmd == "sweep") rc = run_sweep(argc, argv);
    else if (cmd == "study") rc = run_study(argc, argv);
    else if (cmd == "report") rc = run_report(argc, argv);
#else
    else if (cmd == "simulate" || cmd == "linearize" || cmd == "assumptions" || cmd == "sweep" || cmd == "study" ||
             cmd == "report")
      return run_in_machine(cmd, argv);
#endif
    else {
      std::cerr << "antservo: unknown command '" << antservo::io::printable(cmd) << "'\n\n" << kHelp;
      return kExitUsage;
    }
    antservo::io::check_stdout();  // stdout on a full disk or a closed pipe is a failure, not a success
    return rc;
  } catch (const antservo::io::WriteError& e) {
    std::cerr << "antservo " << cmd << ": " << e.what() << "\n";
    return kExitFailure;
  } catch (const UsageError& e) {
    std::cerr << "antservo " << cmd << ": " << e.what() << "\n(see antservo " << cmd << " --help)\n";
    return kExitUsage;
  } catch (const antservo::input::InputError& e) {
    std::cerr << "antservo " << cmd << ": " << e.what() << "\n";
    return kExitInput;
  } catch (const std::exception& e) {
    std::cerr << "antservo " << cmd << ": error: " << e.what() << "\n";
    return kExitFailure;
  }
}

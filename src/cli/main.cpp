// antservo: servo dynamics of the DSN 64-m and 70-m antenna axes.
#include <cstring>
#include <iostream>
#include <string>

#include "cli/arguments.hpp"
#include "cli/commands.hpp"
#include "model/yaml_util.hpp"

namespace {

const char* const kHelp =
    "antservo: servo dynamics of the NASA/JPL DSN 64-m and 70-m antenna axes\n"
    "(after R. E. Hill, JPL TDA Progress Report 42-91, 1987)\n\n"
    "usage: antservo COMMAND [options]      antservo COMMAND --help for each\n\n"
    "commands:\n"
    "  linear     state matrices, poles, zeros and transfer functions of one axis\n"
    "  freqresp   frequency response (CSV/JSON) and Bode plot\n"
    "  diagram    Graphviz DOT block diagram built from the state matrices\n"
    "  validate   reproduce Table 6a-6c of the report\n"
    "  simulate   nonlinear simulation of a scenario (config/scenarios/*.yaml)\n"
    "  linearize  the nonlinear machine linearized at the end of a scenario, vs the analytic poles\n"
    "  assumptions  each report simplification switched at an operating point: pole and response shifts\n"
    "  sweep      one scenario over a range of one key (e.g. the countertorque pressure)\n\n"
    "exit codes: 0 ok, 1 the command found a failure, 2 bad command line,\n"
    "            3 unusable input file (the message names file, line and key)\n";

}  // namespace

int main(int argc, char** argv) {
  using namespace antservo::cli;
  if (argc < 2) {
    std::cerr << kHelp;
    return kExitUsage;
  }
  const std::string cmd = argv[1];
  if (cmd == "-h" || cmd == "--help" || cmd == "help") {
    std::cout << kHelp;
    return kExitOk;
  }
  if (cmd == "--version") {
    std::cout << "antservo 0.1.0\n";
    return kExitOk;
  }
  try {
    if (cmd == "linear") return run_linear(argc, argv);
    if (cmd == "freqresp") return run_freqresp(argc, argv);
    if (cmd == "diagram") return run_diagram(argc, argv);
    if (cmd == "validate") return run_validate(argc, argv);
    if (cmd == "simulate") return run_simulate(argc, argv);
    if (cmd == "linearize") return run_linearize(argc, argv);
    if (cmd == "assumptions") return run_assumptions(argc, argv);
    if (cmd == "sweep") return run_sweep(argc, argv);
    std::cerr << "antservo: unknown command '" << cmd << "'\n\n" << kHelp;
    return kExitUsage;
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

#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "analysis/table6_validation.hpp"
#include "cli/arguments.hpp"
#include "io/input_file.hpp"
#include "cli/commands.hpp"
#include "model/model_loader.hpp"

namespace antservo::cli {

namespace {
const char* const kHelp =
    "usage: antservo validate [--data FILE] [--quiet]\n\n"
    "Reproduces every set of Table 6a-6c of Hill (1987) from the built-in models and\n"
    "prints, root by root, the paper value, the computed value, the relative error\n"
    "|computed - paper| / |paper| and pass/fail against the set's tolerance. Sets the\n"
    "report computed by its approximate superposition method are shown with their\n"
    "deviation, marked APPROX, and tested instead against a second exact method.\n"
    "Exits 1 when any set fails.\n\n"
    "options:\n"
    "  --data FILE          validation data (default: the built-in validation/table6.yaml)\n"
    "  --quiet              one line per set\n";

std::string c(const analysis::Complex& z) {
  char b[64];
  std::snprintf(b, sizeof b, "%12.5E %12.5E", z.real(), z.imag());
  return b;
}
}  // namespace

int run_validate(int argc, char** argv) {
  const Arguments args = parse(argc, argv, 2, {"--data"}, {"--quiet"});
  if (args.help) {
    std::cout << kHelp;
    return kExitOk;
  }
  if (!args.positional.empty()) throw UsageError("unexpected argument '" + args.positional[0] + "'");
  std::string text, file = "validation/table6.yaml (built-in)";
  if (args.has("--data")) {
    file = args.get("--data", "");
    text = io::read_input_file(file, "validation data file");  // regular, bounded: no FIFO, device or folder
  } else {
    text = model::builtin_file("validation/table6.yaml");
  }
  double exact_tol = 0.0;
  const auto sets = analysis::read_table6(text, file, exact_tol);
  const auto results = analysis::run_table6(sets, exact_tol);
  const bool quiet = args.flags.count("--quiet") > 0;
  int failed = 0;
  for (const auto& r : results) {
    if (!r.pass()) ++failed;
    if (quiet && r.pass()) {
      // one line per set: the verdict and the worst pole error (a failure gets the details)
      std::printf("PASS %s: poles %.2e\n", r.label().c_str(), r.poles.worst_relative_error());
      continue;
    }
    std::printf("%s %s\n", r.pass() ? "PASS" : "FAIL", r.label().c_str());
    std::printf("     poles: worst relative error %.2e (tolerance %.0e) %s\n", r.poles.worst_relative_error(),
                r.set.pole_tolerance, r.poles_pass ? "pass" : "FAIL");
    if (r.set.zeros_exact)
      std::printf("     zeros: worst relative error %.2e (tolerance %.0e) %s\n", r.zeros.worst_relative_error(),
                  r.set.zero_tolerance, r.zeros_pass ? "pass" : "FAIL");
    else
      std::printf("     zeros: APPROX worst deviation %.2e from the paper, whose values come from the report's\n"
                  "            approximate superposition method (not a failure); exact cross-check below\n",
                  r.zeros.worst_relative_error());
    std::printf("     exact cross-check, pencil vs high-gain zeros: %.2e (tolerance %.0e) %s\n", r.exact_crosscheck,
                r.exact_tolerance, r.crosscheck_pass ? "pass" : "FAIL");
    if (quiet) continue;
    auto table = [&](const char* what, const analysis::RootMatch& m, double tol, bool approx) {
      std::printf("     %-6s %-25s %-25s %-10s\n", what, "      paper (re, im)", "    computed (re, im)", " rel.err");
      for (const auto& p : m.pairs)
        std::printf("            %s  %s  %9.2e  %s\n", c(p.reference).c_str(), c(p.computed).c_str(), p.relative_error,
                    approx ? "APPROX" : (p.relative_error <= tol ? "pass" : "FAIL"));
      for (const auto& z : m.unmatched_computed)
        std::printf("            %25s  %s  (computed, not printed in the paper)\n", "", c(z).c_str());
      if (m.unmatched_reference)
        std::printf("            %d paper value(s) without a computed counterpart: FAIL\n", m.unmatched_reference);
    };
    table("poles", r.poles, r.set.pole_tolerance, false);
    table("zeros", r.zeros, r.set.zero_tolerance, !r.set.zeros_exact);
    std::printf("\n");
  }
  std::printf("%zu sets: %zu passed, %d failed\n", results.size(), results.size() - failed, failed);
  return failed ? kExitFailure : kExitOk;
}

}  // namespace antservo::cli

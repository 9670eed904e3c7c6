#include <cstdio>
#include <iostream>

#include "cli/arguments.hpp"
#include "cli/commands.hpp"
#include "linear/rate_loop_model.hpp"
#include "report/block_diagram.hpp"

namespace antservo::cli {

namespace {
const char* const kHelp =
    "usage: antservo diagram MODEL.yaml [--modes N] [--damping Z] [--set KEY=VALUE]...\n"
    "                        [--loop open|closed]\n\n"
    "Prints a Graphviz DOT block diagram built from F, G and H (the report's Fig. 4 made\n"
    "from the matrices): one integrator per state, one arrow per nonzero coefficient.\n"
    "Render it with: antservo diagram MODEL.yaml | dot -Tsvg > diagram.svg\n\n"
    "options:\n"
    "%s"
    "  --loop L             open or closed (default closed)\n";
}  // namespace

int run_diagram(int argc, char** argv) {
  const Arguments args = parse(argc, argv, 2, {"--modes", "--damping", "--set", "--loop"});
  if (args.help) {
    std::printf(kHelp, kModelOptionsHelp);
    return kExitOk;
  }
  const std::string loop_s = args.get("--loop", "closed");
  if (loop_s != "open" && loop_s != "closed") throw UsageError("--loop expects open or closed, got '" + loop_s + "'");
  const ModelSelection sel = select_model(args);
  const linear::LumpedAxis axis = linear::lump(sel.model, sel.options);
  const linear::StateSpace ss = linear::build(axis, loop_s == "open" ? linear::Loop::Open : linear::Loop::Closed);
  report::write_block_diagram(std::cout, ss,
                              sel.model.name + ", " + std::to_string(axis.modes) + " modes, " + loop_s + " loop");
  return kExitOk;
}

}  // namespace antservo::cli

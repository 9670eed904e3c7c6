#pragma once
// Command-line options of the nonlinear commands only (they need the machine's
// headers, which the linear program antservo does not link).
#include <optional>
#include <stdexcept>
#include <string>

#include "cli/arguments.hpp"
#include "simulation/simulate.hpp"

namespace antservo::cli {

/// --integrator, when given; a bad name is a UsageError.
inline std::optional<simulation::Integrator> integrator_option(const Arguments& args) {
  if (!args.has("--integrator")) return std::nullopt;
  try {
    return simulation::parse_integrator(args.get("--integrator", ""));
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--integrator: ") + e.what());
  }
}

}  // namespace antservo::cli

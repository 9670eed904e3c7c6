#pragma once
// Graphviz DOT block diagram of a state model, built from F, G and H so it always
// matches the matrices (the report's Fig. 4): one integrator node per state,
// an arrow for each nonzero coefficient, labelled with its value.
#include <ostream>
#include <string>

#include "linear/state_space.hpp"

namespace antservo::report {

void write_block_diagram(std::ostream& os, const linear::StateSpace& ss, const std::string& title);

}  // namespace antservo::report

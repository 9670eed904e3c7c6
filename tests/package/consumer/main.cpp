// A program that uses antservo as a library: load a built-in model, build the
// report's closed rate loop, print its poles (one "re im" per line, 1/s).
#include <antservo/analysis/poles_zeros.hpp>
#include <antservo/linear/rate_loop_model.hpp>
#include <antservo/model/model_loader.hpp>

#include <cstdio>

int main(int argc, char** argv) {
  const char* name = argc > 1 ? argv[1] : "dsn70m-elevation";
  const antservo::model::AxisModel m = antservo::model::load_model(name);
  const antservo::linear::LumpedAxis axis = antservo::linear::lump(m, {});
  const antservo::linear::StateSpace cl = antservo::linear::build_closed_loop(axis);
  for (const auto& p : antservo::analysis::poles(cl.F)) std::printf("%.10e %.10e\n", p.real(), p.imag());
  return 0;
}

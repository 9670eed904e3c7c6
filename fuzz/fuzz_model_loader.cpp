// Fuzz target: a model file's text through the loader, then the linear analysis a
// user runs next (lumped axis, closed loop, poles and zeros, a frequency response),
// which must not hang or fail unclearly for any model the loader accepts.
#include <cstddef>
#include <cstdint>
#include <string>

#include "analysis/frequency_response.hpp"
#include "analysis/linear_analysis.hpp"
#include "fuzz_common.hpp"
#include "io/text.hpp"
#include "linear/rate_loop_model.hpp"
#include "model/model_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace antservo;
  const std::string text(reinterpret_cast<const char*>(data), size);
  ANTSERVO_FUZZ_GUARD({
    const model::AxisModel m = model::parse_model(text, "fuzz-model.yaml", {}, {});
    const analysis::LinearAnalysis a = analysis::analyze_linear(m, {}, {linear::Loop::Open, linear::Loop::Closed});
    const linear::StateSpace ss = linear::build_closed_loop(a.axis);
    Eigen::MatrixXd out(3, ss.states());
    for (int k = 0; k < 3; ++k) out.row(k) = ss.H[static_cast<std::size_t>(k)];
    const analysis::FrequencyResponse fr(ss.F, ss.G, out);
    std::complex<double> y[3];
    for (double w : {0.1, 1.0, 10.0, 100.0}) fr.evaluate(w, y);
  });
  return 0;
}

// Fuzz target: a time_s,value table (an lsim input, a scenario's kind: table file):
// rows of two finite numbers with increasing times, a header only when it holds no
// number. Every input is accepted (and then its times increase and its values are
// finite) or rejected with the file and the line.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_common.hpp"
#include "io/input_file.hpp"
#include "io/text.hpp"
#include "input/yaml_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace antservo;
  const std::string text(reinterpret_cast<const char*>(data), size);
  ANTSERVO_FUZZ_GUARD({
    const io::TimeValueTable t = io::parse_time_value_table(text, "table.csv", 10000);
    for (std::size_t i = 0; i < t.t.size(); ++i) {
      if (!std::isfinite(t.t[i]) || !std::isfinite(t.v[i])) fuzz::unclear("a non-finite value accepted");
      if (i > 0 && !(t.t[i] > t.t[i - 1])) fuzz::unclear("times that do not increase accepted");
    }
  });
  return 0;
}

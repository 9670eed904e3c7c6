// Fuzz target: the files of a study folder as --resume, merge and report read them
// back: results.csv through the table check (every row against the header, case
// numbers, completed, numbers) and study.json through the JSON reader. The first
// input byte sets the key count (0 to 3), the next two the case count (1 to 65536);
// the rest is the file's text. Every input is accepted or rejected with a clear
// error (file, line, column); the JSON reader's errors carry a line.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_common.hpp"
#include "io/text.hpp"
#include "input/yaml_util.hpp"
#include "report/json_reader.hpp"
#include "studies/study.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace antservo;
  if (size < 3) return 0;
  const std::size_t n_keys = data[0] % 4;
  const long cases = 1 + (static_cast<long>(data[1]) << 8 | data[2]);
  const std::string text(reinterpret_cast<const char*>(data) + 3, size - 3);
  ANTSERVO_FUZZ_GUARD({
    const std::size_t rows = studies::check_results_table("results.csv", text, n_keys, cases);
    if (rows > static_cast<std::size_t>(cases)) fuzz::unclear("more rows than cases accepted");
  });
  try {
    (void)report::read_json_object(text);
  } catch (const report::JsonSyntaxError& e) {
    if (e.line() < 1) fuzz::unclear("a JSON error without a line");
  } catch (const std::exception& e) {
    fuzz::unclear(e.what());
  }
  return 0;
}

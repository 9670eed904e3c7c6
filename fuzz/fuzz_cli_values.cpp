// Fuzz target: command-line values, one argument per input line, through the
// option parser and the value parsers the commands use (--modes, --damping,
// --omega FROM:TO:COUNT, --vary KEY=FROM:TO:COUNT, --set, --out, --plot): each is
// accepted in range or refused as a usage error, never wrapped or misread.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "cli/arguments.hpp"
#include "fuzz_common.hpp"
#include "io/text.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace antservo;
  if (size > 4096) return 0;
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> words{"antservo", "linear"};
  std::istringstream in(text);
  for (std::string w; std::getline(in, w) && words.size() < 34;) words.push_back(w);
  std::vector<char*> argv;
  for (auto& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  ANTSERVO_FUZZ_GUARD({
    try {
      const cli::Arguments args = cli::parse(static_cast<int>(words.size()), argv.data(), 2,
                                             {"--modes", "--damping", "--set", "--omega", "--vary", "--out", "--plot"}, {"--log"});
      if (args.has("--omega")) {
        const io::Range r = io::parse_range(args.single("--omega", ""), 2, 1000000, "--omega");
        if (r.count < 2 || r.count > 1000000) std::abort();  // the bound itself
      }
      if (args.has("--vary")) (void)io::parse_range(args.single("--vary", ""), 2, 1000, "--vary");
      if (args.has("--plot")) (void)cli::plot_option(args, "--plot");
      if (args.has("--out")) (void)cli::output_path_option(args, "--out", "");
      if (!args.positional.empty()) {
        const cli::ModelSelection sel = cli::select_model(args);
        if (sel.options.modes != -1 && (sel.options.modes < 1 || sel.options.modes > model::kMaxModes)) std::abort();
      }
    } catch (const cli::UsageError&) {
    }
  });
  return 0;
}

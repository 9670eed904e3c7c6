// Fuzz target: the batch scripts of `antservo study --slurm` (cli/slurm_scripts.hpp)
// from hostile values: the output folder, the program's path, the study file's path
// and --set values (one per input line; the first byte sets the shard count). Values
// must stay data: with every single-quoted span (and the '\'' of a quote inside one)
// reduced to one mark, each script's shell structure equals the one that plain values
// give. The sbatch job-id parser and the partition check run on the same text.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli/slurm_scripts.hpp"
#include "fuzz_common.hpp"
#include "io/text.hpp"
#include "input/yaml_util.hpp"

namespace {
/// The script with each quoted span as "Q" (shell quoting: no escape inside '...').
std::string skeleton(const std::string& s) {
  std::string o;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '\\' && i + 1 < s.size()) {  // an escaped character outside quotes: kept as it is
      o += s[i];
      o += s[++i];
    } else if (s[i] == '\'') {
      const std::size_t end = s.find('\'', i + 1);
      if (end == std::string::npos) antservo::fuzz::unclear("an unbalanced quote in a generated script");
      o += 'Q';
      i = end;
    } else {
      o += s[i];
    }
  }
  // 'a'\''b' is one word: Q\'Q -> Q
  for (std::size_t at; (at = o.find("Q\\'Q")) != std::string::npos;) o.replace(at, 4, "Q");
  return o;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace antservo;
  if (size < 1) return 0;
  std::vector<std::string> lines;
  {
    std::string text(reinterpret_cast<const char*>(data) + 1, size - 1), line;
    std::istringstream in(text);
    while (std::getline(in, line, '\x1e')) lines.push_back(line);  // record separator: values may hold newlines
  }
  while (lines.size() < 3) lines.emplace_back("x");
  cli::SlurmScriptInputs in, plain;
  in.dir = lines[0];
  in.exe = lines[1];
  in.study = lines[2];
  in.shards = plain.shards = 1 + data[0] % 64;
  for (std::size_t i = 3; i < lines.size() && i < 10; ++i) in.sets.push_back(lines[i]);
  plain.dir = plain.exe = plain.study = "a";
  plain.sets.assign(in.sets.size(), "a");
  const cli::SlurmScripts got = cli::slurm_scripts(in), want = cli::slurm_scripts(plain);
  if (skeleton(got.task) != skeleton(want.task)) fuzz::unclear("a value changed task.sh's shell structure");
  if (skeleton(got.merge) != skeleton(want.merge)) fuzz::unclear("a value changed merge.sh's shell structure");
  for (const std::string& l : lines) {
    try {
      const std::string id = cli::parse_job_id(l, "", "fuzz");
      if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos) fuzz::unclear("a job id that is not digits");
    } catch (const std::runtime_error&) {
    }
    if (cli::partition_problem(l).empty() && l.find_first_of(" =\n\t$`'\"") != std::string::npos) fuzz::unclear("a partition with shell or option characters");
  }
  return 0;
}

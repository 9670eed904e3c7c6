#include "cli/slurm_scripts.hpp"

#include <stdexcept>

#include "io/text.hpp"

namespace antservo::cli {

std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string slurm_literal(const std::string& s) {
  std::string o;
  for (char c : s) o += c == '%' ? std::string("%%") : std::string(1, c);
  return o;
}

std::string partition_problem(const std::string& p) {
  if (p.empty() || p.size() > 200 ||
      p.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_.,-") != std::string::npos || p[0] == '-')
    return "expects a Slurm partition name or a comma-separated list of names (letters, digits, _ . , -), got '" +
           io::printable(p) + "'";
  return "";
}

std::string parse_job_id(const std::string& out, const std::string& err, const char* what) {
  std::string line = out;
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r' || line.back() == ' ')) line.pop_back();
  const std::string id = line.substr(0, line.find(';'));
  const bool ok = !id.empty() && id.size() <= 18 && id.find_first_not_of("0123456789") == std::string::npos &&
                  line.find('\n') == std::string::npos &&
                  (line.size() == id.size() ||
                   line.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_-", id.size() + 1) == std::string::npos);
  if (!ok)
    throw std::runtime_error(std::string("sbatch of the ") + what + " printed no job id ('ID' or 'ID;CLUSTER' with --parsable): '" +
                             io::printable(line, 200) + "'" + (err.empty() ? "" : "; its messages: " + io::printable(err, 300)));
  return id;
}

SlurmScripts slurm_scripts(const SlurmScriptInputs& in) {
  const std::string n = std::to_string(in.shards), d = quoted(in.dir), exe = quoted(in.exe);
  std::string sets;
  for (const auto& s : in.sets) sets += " --set " + quoted(s);
  SlurmScripts out;
  out.task = "#!/bin/bash\n# One shard of the study " + quoted(io::printable(in.study, 400)) +
             " (written by antservo study --slurm, submitted with --array=1-" + n + ").\n" + "k=${SLURM_ARRAY_TASK_ID}\nmkdir -p " + d +
             "/shard-$k\n" + exe + " study " + quoted(in.study) + " --shard $k/" + n + " --jobs 1 --resume --out " + d + "/shard-$k" +
             sets + "\nrc=$?\necho $rc > " + d + "/shard-$k/exit\nexit $rc\n";
  out.merge = "#!/bin/bash\n# Joins the shards into " + quoted(io::printable(in.dir, 400)) + "/results.csv; fails if any shard did.\n" +
              "dirs=()\nfor k in $(seq 1 " + n + "); do dirs+=(" + d + "/shard-$k); done\n" + exe + " study merge \"${dirs[@]}\" --out " +
              d + " || exit 1\n" + "for k in $(seq 1 " + n + "); do\n" + "  rc=$(cat " + d +
              "/shard-$k/exit 2>/dev/null || echo missing)\n" + "  if [ \"$rc\" != 0 ]; then echo \"shard $k: exit $rc\" >&2; exit 1; fi\ndone\n";
  return out;
}

}  // namespace antservo::cli

#pragma once
// The batch scripts of `antservo study --slurm` and what goes with them: every value
// that reaches the shell is single-quoted (quoted()), the log paths that reach Slurm
// escape its filename patterns (slurm_literal()), the job id is read strictly from
// `sbatch --parsable` (parse_job_id()), and a partition is a Slurm name only
// (partition_problem()). Values never reach sbatch as #SBATCH lines: they are its
// arguments (command_study.cpp), so the scripts hold only quoted values and fixed text.
#include <string>
#include <vector>

namespace antservo::cli {

/// `s` as one shell word: single-quoted, a ' inside written '\''.
std::string quoted(const std::string& s);

/// A path for a Slurm filename pattern (--output): '%' written as "%%", so that
/// Slurm does not expand it.
std::string slurm_literal(const std::string& s);

/// Why `p` is not a Slurm partition name or comma-separated list of names (letters,
/// digits, _ . , - and not starting with '-'), or empty when it is one.
std::string partition_problem(const std::string& p);

/// The job id in `sbatch --parsable`'s standard output: "ID" or "ID;CLUSTER" on its
/// one line, the id digits only. Throws std::runtime_error quoting what sbatch printed
/// (and `err`, its standard error) otherwise; `what` names the job in the message.
std::string parse_job_id(const std::string& out, const std::string& err, const char* what);

struct SlurmScriptInputs {
  std::string dir;    ///< the absolute output folder
  std::string exe;    ///< the antservo program the tasks run
  std::string study;  ///< the absolute study file
  int shards = 1;
  std::vector<std::string> sets;  ///< KEY=VALUE of each --set
};

struct SlurmScripts {
  std::string task, merge;  ///< DIR/slurm/task.sh and DIR/slurm/merge.sh
};

/// The two scripts: a task of the array runs shard $SLURM_ARRAY_TASK_ID into
/// DIR/shard-K with --resume and leaves its exit code in DIR/shard-K/exit; the merge
/// joins the shards into DIR and fails if any shard did.
SlurmScripts slurm_scripts(const SlurmScriptInputs& in);

}  // namespace antservo::cli

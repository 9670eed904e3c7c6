#pragma once
// Reading input files (models, scenarios, CSV tables) safely: the path must name a
// regular file (not a directory, FIFO, device or socket, which could block or never
// end) of at most kMaxInputFileBytes, checked on the open descriptor before any
// byte is read, so the read is bounded in time and memory.
#include <cstddef>
#include <string>
#include <vector>

namespace antservo::io {

/// Largest input file read, bytes (16 MiB). The shipped models are 3 kB and a
/// scenario table of 200 000 rows (kMaxTableRows) of two numbers is about 6 MB.
constexpr std::size_t kMaxInputFileBytes = 16u << 20;

/// True when something exists at `path` (any type): the caller then reads it with
/// read_input_file, which says why it cannot be used.
bool path_exists(const std::string& path);

/// The whole file. Throws input::InputError(path, 0, "", reason) when it cannot be
/// opened ("no such file", "permission denied", ...), is not a regular file, is
/// larger than the bound, or fails while being read. `what` names the file's role
/// in the message ("model file", "scenario file", "CSV table").
std::string read_input_file(const std::string& path, const std::string& what);
/// The same with another bound (a study's results.csv: kMaxResultsFileBytes).
std::string read_input_file(const std::string& path, const std::string& what, std::size_t max_bytes);

/// Largest study table read back (results.csv for --resume, merge and report):
/// 100 000 cases (studies::kMaxStudyCases) of about 1.3 kB each, with room.
constexpr std::size_t kMaxResultsFileBytes = 512u << 20;

/// A table of time_s,value rows (an lsim input, a scenario's kind: table file).
struct TimeValueTable {
  std::vector<double> t, v;
};

/// Parses `text` (the contents of `path`) as rows of two finite numbers, time_s and
/// value, with increasing times, at most `max_rows` of them. Blank lines and lines
/// starting with '#' are skipped; the first other line is a header only when none
/// of its fields is a number ("time_s,value"), so a first row "nan,1" or " 0,1" is
/// data (and refused or taken as such). A row of other than two fields, a NUL byte
/// or a field that is not a whole number is an InputError(path, line, column, ...);
/// the row itself is not echoed (a table is data; the message says where).
TimeValueTable parse_time_value_table(const std::string& text, const std::string& path, std::size_t max_rows);

}  // namespace antservo::io

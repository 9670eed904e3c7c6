#pragma once
// Reading input files (models, scenarios, CSV tables) safely: the path must name a
// regular file (not a directory, FIFO, device or socket, which could block or never
// end) of at most kMaxInputFileBytes, checked on the open descriptor before any
// byte is read, so the read is bounded in time and memory.
#include <cstddef>
#include <string>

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

}  // namespace antservo::io

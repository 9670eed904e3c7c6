#include "io/input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include "input/yaml_util.hpp"

namespace antservo::io {

namespace {
std::string kind_of(mode_t m) {
  if (S_ISDIR(m)) return "a directory";
  if (S_ISFIFO(m)) return "a FIFO (named pipe)";
  if (S_ISCHR(m)) return "a character device";
  if (S_ISBLK(m)) return "a block device";
  if (S_ISSOCK(m)) return "a socket";
  return "not a regular file";
}
struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};
}  // namespace

bool path_exists(const std::string& path) {
  struct stat st {};
  return !path.empty() && ::stat(path.c_str(), &st) == 0;
}

std::string read_input_file(const std::string& path, const std::string& what) {
  return read_input_file(path, what, kMaxInputFileBytes);
}

std::string read_input_file(const std::string& path, const std::string& what, const std::size_t max_bytes) {
  auto fail = [&](const std::string& why) -> std::string { throw input::InputError(path, 0, "", "cannot read the " + what + ": " + why); };
  if (path.empty()) fail("empty file name");
  if (path.find('\0') != std::string::npos) fail("a NUL character in the file name");
  Fd f;
  // O_NONBLOCK: opening a FIFO must not wait for a writer; the type is checked next.
  f.fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
  if (f.fd < 0) {
    const int e = errno;
    fail(e == ENOENT ? std::string("no such file") : std::string(std::strerror(e)));
  }
  struct stat st {};
  if (::fstat(f.fd, &st) != 0) fail(std::strerror(errno));
  if (!S_ISREG(st.st_mode)) fail("it is " + kind_of(st.st_mode) + ", not a regular file");
  if (static_cast<unsigned long long>(st.st_size) > max_bytes)
    fail("it has " + std::to_string(static_cast<long long>(st.st_size)) + " bytes, more than the limit of " +
         std::to_string(max_bytes) + " bytes");
  std::string text;
  text.reserve(static_cast<std::size_t>(st.st_size));
  char buf[65536];
  while (true) {
    const ssize_t n = ::read(f.fd, buf, sizeof buf);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail(std::strerror(errno));
    }
    if (n == 0) break;
    text.append(buf, static_cast<std::size_t>(n));
    if (text.size() > max_bytes)  // the file grew while being read
      fail("it grew beyond the limit of " + std::to_string(max_bytes) + " bytes while being read");
  }
  return text;
}

namespace {
/// `s` as a whole number (surrounding spaces allowed), or false.
bool whole_number(const std::string& s, double* v) {
  const std::size_t a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return false;
  const std::size_t b = s.find_last_not_of(" \t");
  const std::string t = s.substr(a, b - a + 1);
  char* end = nullptr;
  *v = std::strtod(t.c_str(), &end);
  return end == t.c_str() + t.size();
}
}  // namespace

TimeValueTable parse_time_value_table(const std::string& text, const std::string& path, const std::size_t max_rows) {
  TimeValueTable out;
  std::size_t start = 0;
  int ln = 0;
  bool first = true;
  while (start < text.size()) {
    std::size_t nl = text.find('\n', start);
    if (nl == std::string::npos) nl = text.size();
    std::string line = text.substr(start, nl - start);
    start = nl + 1;
    ++ln;
    if (line.find('\0') != std::string::npos) throw input::InputError(path, ln, "", "a NUL byte: expected a text table of time_s,value");
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos || line[line.find_first_not_of(" \t")] == '#') continue;
    std::vector<std::string> fields;
    for (std::size_t i = 0;;) {
      const std::size_t c = line.find(',', i);
      fields.push_back(line.substr(i, c == std::string::npos ? std::string::npos : c - i));
      if (c == std::string::npos) break;
      i = c + 1;
    }
    double a = 0.0, b = 0.0;
    const bool na = whole_number(fields[0], &a), nb = fields.size() > 1 && whole_number(fields[1], &b);
    if (first) {
      first = false;
      bool any_number = false;
      for (const auto& f : fields) {
        double x = 0.0;
        any_number = any_number || whole_number(f, &x);
      }
      if (!any_number) continue;  // a header row: no field is a number
    }
    if (fields.size() != 2)
      throw input::InputError(path, ln, "", "expected two fields, time_s,value, got " + std::to_string(fields.size()));
    if (!na) throw input::InputError(path, ln, "time_s", "expected a number");
    if (!nb) throw input::InputError(path, ln, "value", "expected a number");
    if (!std::isfinite(a)) throw input::InputError(path, ln, "time_s", "expected a finite time in s");
    if (!std::isfinite(b)) throw input::InputError(path, ln, "value", "expected a finite value");
    if (!out.t.empty() && !(a > out.t.back())) throw input::InputError(path, ln, "time_s", "times must increase (expected each time increasing over the row before)");
    if (out.t.size() >= max_rows)
      throw input::InputError(path, ln, "", "more than " + std::to_string(max_rows) + " rows (the limit of a table)");
    out.t.push_back(a);
    out.v.push_back(b);
  }
  return out;
}

}  // namespace antservo::io

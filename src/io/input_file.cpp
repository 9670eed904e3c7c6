#include "io/input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "model/yaml_util.hpp"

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
  if (static_cast<unsigned long long>(st.st_size) > kMaxInputFileBytes)
    fail("it has " + std::to_string(static_cast<long long>(st.st_size)) + " bytes, more than the limit of " +
         std::to_string(kMaxInputFileBytes) + " bytes");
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
    if (text.size() > kMaxInputFileBytes)  // the file grew while being read
      fail("it grew beyond the limit of " + std::to_string(kMaxInputFileBytes) + " bytes while being read");
  }
  return text;
}

}  // namespace antservo::io

#include "io/output_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <algorithm>
#include <iostream>

namespace antservo::io {

WriteError::WriteError(const std::string& path, const std::string& reason)
    : std::runtime_error("cannot write " + path + ": " + reason), path_(path) {}

namespace {
std::string reason_from_errno(const char* fallback) {
  const int e = errno;
  return e != 0 ? std::string(std::strerror(e)) : std::string(fallback);
}
}  // namespace

CheckedFileBuffer::CheckedFileBuffer(int fd) : fd_(fd), buffer_(1 << 16) {
  setp(buffer_.data(), buffer_.data() + buffer_.size());
}

CheckedFileBuffer::~CheckedFileBuffer() {
  if (fd_ >= 0) ::close(fd_);
}

bool CheckedFileBuffer::drain() {
  const char* p = pbase();
  std::size_t left = static_cast<std::size_t>(pptr() - pbase());
  while (left > 0 && error_ == 0) {
    const ssize_t n = ::write(fd_, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      error_ = errno;
    } else if (n == 0) {
      error_ = EIO;
    } else {
      p += n;
      left -= static_cast<std::size_t>(n);
    }
  }
  setp(buffer_.data(), buffer_.data() + buffer_.size());
  return error_ == 0;
}

CheckedFileBuffer::int_type CheckedFileBuffer::overflow(int_type c) {
  if (fd_ < 0 || !drain()) return traits_type::eof();
  if (!traits_type::eq_int_type(c, traits_type::eof())) {
    *pptr() = traits_type::to_char_type(c);
    pbump(1);
  }
  return traits_type::not_eof(c);
}

std::streamsize CheckedFileBuffer::xsputn(const char* s, std::streamsize n) {
  std::streamsize done = 0;
  while (done < n) {
    if (pptr() == epptr() && (fd_ < 0 || !drain())) break;
    const std::streamsize room = epptr() - pptr();
    const std::streamsize k = std::min(room, n - done);
    traits_type::copy(pptr(), s + done, static_cast<std::size_t>(k));
    pbump(static_cast<int>(k));
    done += k;
  }
  return done;
}

int CheckedFileBuffer::sync() { return fd_ >= 0 && drain() ? 0 : -1; }

bool CheckedFileBuffer::close() {
  if (fd_ < 0) return error_ == 0;
  drain();
  if (::close(fd_) != 0 && error_ == 0) error_ = errno;
  fd_ = -1;
  return error_ == 0;
}

namespace {
mode_t file_mode() {
  static const mode_t m = [] {
    const mode_t u = ::umask(0);  // read once, before any thread writes files
    ::umask(u);
    return static_cast<mode_t>(0644 & ~u);
  }();
  return m;
}

/// Opens `path` for writing as OutputFile documents; `*temp` is the temporary name
/// (empty when the path is a device or FIFO written directly).
int open_for_writing(const std::string& path, std::string* temp) {
  if (path.empty()) throw WriteError(path, "empty file name");
  struct stat st {};
  if (::lstat(path.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) throw WriteError(path, "it is a directory");
    if (S_ISLNK(st.st_mode)) {
      struct stat target {};
      const bool device = ::stat(path.c_str(), &target) == 0 && (S_ISCHR(target.st_mode) || S_ISFIFO(target.st_mode));
      if (!device)
        throw WriteError(path, "it is a symbolic link; antservo does not write through links (remove it or choose another name)");
      st = target;
    }
    if (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode)) {
      const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC | O_NOCTTY);
      if (fd < 0) throw WriteError(path, std::strerror(errno));
      temp->clear();
      return fd;
    }
    if (!S_ISREG(st.st_mode)) throw WriteError(path, "it is not a regular file");
  }
  const std::size_t slash = path.rfind('/');
  const std::string dir = slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
  const std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
  if (base.empty()) throw WriteError(path, "the name ends in '/' (a folder, not a file)");
  // ".NAME.tmp-XXXXXX" beside the file (the same file system, so the rename is atomic)
  std::string name = dir + "." + (base.size() <= 200 ? base : base.substr(0, 200)) + ".tmp-XXXXXX";
  std::vector<char> buf(name.begin(), name.end());
  buf.push_back('\0');
  const int fd = ::mkostemp(buf.data(), O_CLOEXEC);
  if (fd < 0) throw WriteError(path, std::strerror(errno));
  if (::fchmod(fd, file_mode()) != 0) {
    const int e = errno;
    ::close(fd);
    ::unlink(buf.data());
    throw WriteError(path, std::strerror(e));
  }
  *temp = buf.data();
  return fd;
}
}  // namespace

OutputFile::OutputFile(std::string path, Mode mode)
    : path_(std::move(path)), buffer_(open_for_writing(path_, &temp_)), out_(&buffer_) {
  if (mode == Mode::Streaming) publish();
}

OutputFile::~OutputFile() {
  if (!closed_) buffer_.close();
  discard();
}

void OutputFile::discard() {
  if (temp_.empty()) return;
  ::unlink(temp_.c_str());
  temp_.clear();
}

void OutputFile::fail(const char* during) {
  const int e = buffer_.error();
  closed_ = true;
  buffer_.close();
  discard();
  throw WriteError(path_, (e != 0 ? std::string(std::strerror(e)) : std::string("a write failed")) +
                              (during[0] ? std::string(" (") + during + ")" : std::string()));
}

void OutputFile::flush() {
  if (closed_) return;
  out_.flush();
  if (!out_.good() || buffer_.error() != 0) fail("while writing");
}

void OutputFile::publish() {
  if (temp_.empty()) return;
  flush();
  if (::rename(temp_.c_str(), path_.c_str()) != 0) {
    const int e = errno;
    closed_ = true;
    buffer_.close();
    discard();
    throw WriteError(path_, std::string(std::strerror(e)) + " (renaming the finished file into place)");
  }
  temp_.clear();
}

void OutputFile::close() {
  if (closed_) return;
  out_.flush();
  if (!out_.good() || buffer_.error() != 0) fail("while writing");
  closed_ = true;
  if (!buffer_.close()) {
    const int e = buffer_.error();
    discard();
    throw WriteError(path_, std::string(std::strerror(e)) + " (closing the file)");
  }
  if (!temp_.empty() && ::rename(temp_.c_str(), path_.c_str()) != 0) {
    const int e = errno;
    discard();
    throw WriteError(path_, std::string(std::strerror(e)) + " (renaming the finished file into place)");
  }
  temp_.clear();
}

void write_file(const std::string& path, const std::string& text) {
  OutputFile f(path);
  f.stream().write(text.data(), static_cast<std::streamsize>(text.size()));
  f.close();
}

void make_directories(const std::string& dir) {
  if (dir.empty()) throw WriteError(dir, "empty folder name");
  std::string cur;
  for (std::size_t i = 0; i <= dir.size(); ++i) {
    if ((i == dir.size() || dir[i] == '/') && !cur.empty()) {
      struct stat st {};
      if (::stat(cur.c_str(), &st) == 0) {
        if (!S_ISDIR(st.st_mode)) throw WriteError(dir, "'" + cur + "' exists and is not a folder");
      } else if (::mkdir(cur.c_str(), 0755) != 0 && errno != EEXIST) {
        throw WriteError(dir, "cannot create the folder '" + cur + "': " + std::strerror(errno));
      }
    }
    if (i < dir.size()) cur += dir[i];
  }
}

void check_stdout() {
  errno = 0;
  std::cout.flush();
  const bool cpp_ok = std::cout.good();
  const int rc = std::fflush(stdout);
  if (!cpp_ok || rc != 0 || std::ferror(stdout)) throw WriteError("standard output", reason_from_errno("output was lost (a full device or a closed pipe)"));
}

}  // namespace antservo::io

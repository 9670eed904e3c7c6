#include "io/output_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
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
int open_for_writing(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) throw WriteError(path, "it is a directory");
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC | O_NOCTTY, 0644);
  if (fd < 0) throw WriteError(path, std::strerror(errno));
  return fd;
}
}  // namespace

OutputFile::OutputFile(std::string path) : path_(std::move(path)), buffer_(open_for_writing(path_)), out_(&buffer_) {}

OutputFile::~OutputFile() {
  if (!closed_) buffer_.close();
}

void OutputFile::fail(const char* during) {
  const int e = buffer_.error();
  closed_ = true;
  buffer_.close();
  throw WriteError(path_, (e != 0 ? std::string(std::strerror(e)) : std::string("a write failed")) +
                              (during[0] ? std::string(" (") + during + ")" : std::string()));
}

void OutputFile::flush() {
  if (closed_) return;
  out_.flush();
  if (!out_.good() || buffer_.error() != 0) fail("while writing");
}

void OutputFile::close() {
  if (closed_) return;
  out_.flush();
  if (!out_.good() || buffer_.error() != 0) fail("while writing");
  closed_ = true;
  if (!buffer_.close()) throw WriteError(path_, std::string(std::strerror(buffer_.error())) + " (closing the file)");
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

#include "io/output_file.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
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

OutputFile::OutputFile(std::string path) : path_(std::move(path)) {
  struct stat st {};
  if (::stat(path_.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) throw WriteError(path_, "it is a directory");
  errno = 0;
  out_.open(path_, std::ios::out | std::ios::trunc | std::ios::binary);
  if (!out_.is_open()) throw WriteError(path_, reason_from_errno("cannot open the file"));
}

OutputFile::~OutputFile() {
  if (!closed_) out_.close();
}

void OutputFile::fail(const char* during) {
  const std::string why = reason_from_errno("a write failed");
  closed_ = true;
  out_.close();
  throw WriteError(path_, why + (during[0] ? std::string(" (") + during + ")" : std::string()));
}

void OutputFile::flush() {
  if (closed_) return;
  errno = 0;
  out_.flush();
  if (!out_.good()) fail("while writing");
}

void OutputFile::close() {
  if (closed_) return;
  errno = 0;
  out_.flush();
  if (!out_.good()) fail("while writing");
  out_.close();
  closed_ = true;
  if (out_.fail()) throw WriteError(path_, reason_from_errno("closing the file failed"));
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

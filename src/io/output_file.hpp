#pragma once
// Checked writes: every output file is opened, written, flushed and closed with its
// stream state checked at each step, so a full disk, a path that is a directory or
// a missing folder is an error naming the path and the reason, never a silent
// truncation. Standard output is checked at the end of every command (check_stdout).
#include <ostream>
#include <stdexcept>
#include <streambuf>
#include <string>
#include <vector>

namespace antservo::io {

/// A write that failed: what() is "cannot write PATH: REASON".
class WriteError : public std::runtime_error {
 public:
  WriteError(const std::string& path, const std::string& reason);
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

/// A buffered stream buffer on a file descriptor that keeps the errno of its first
/// failed write(2), so the message says why (ENOSPC, EIO, EPIPE), not just that.
class CheckedFileBuffer : public std::streambuf {
 public:
  explicit CheckedFileBuffer(int fd);
  ~CheckedFileBuffer() override;
  int error() const { return error_; }  ///< 0 while every write succeeded
  /// Writes out the buffer and closes the descriptor; false on any failure.
  bool close();

 protected:
  int_type overflow(int_type c) override;
  int sync() override;
  std::streamsize xsputn(const char* s, std::streamsize n) override;

 private:
  bool drain();
  int fd_;
  int error_ = 0;
  std::vector<char> buffer_;
};

/// An output file. The constructor opens it (or throws WriteError); flush() and
/// close() throw WriteError when any write so far failed, with the system's
/// reason. The destructor closes without checking: call close() to know.
class OutputFile {
 public:
  explicit OutputFile(std::string path);
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  std::ostream& stream() { return out_; }
  template <typename T>
  OutputFile& operator<<(const T& v) {
    out_ << v;
    return *this;
  }
  /// Flushes and checks the stream; throws WriteError on any failed write.
  void flush();
  /// Flushes, closes and checks; throws WriteError. Idempotent.
  void close();
  /// True while no write has failed (cheap: no flush).
  bool good() const { return out_.good(); }
  const std::string& path() const { return path_; }

 private:
  [[noreturn]] void fail(const char* during);
  std::string path_;
  CheckedFileBuffer buffer_;
  std::ostream out_;
  bool closed_ = false;
};

/// Writes `text` to `path` through an OutputFile (opened, written, closed, checked).
void write_file(const std::string& path, const std::string& text);

/// Creates `dir` and its missing parents (an existing directory is fine); throws
/// WriteError when a component cannot be made or exists and is not a directory.
void make_directories(const std::string& dir);

/// Flushes standard output and standard error's C and C++ streams; throws
/// WriteError("standard output", reason) when anything written to stdout was lost
/// (e.g. stdout on /dev/full or a closed pipe).
void check_stdout();

}  // namespace antservo::io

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

/// An output file, never written in place and never through a link.
///
/// The constructor creates a fresh temporary file beside `path` (O_EXCL, so no
/// planted file or symbolic link is followed) and the text goes there; the file
/// is renamed onto `path` when it is published: at close() (Mode::Atomic, the
/// default: a reader, a kill or a failed run never sees half a file, and the old
/// file stays whole until the new one is complete), or at once (Mode::Streaming:
/// the file appears at `path` from the start and grows, as a run's time series),
/// or when publish() is called (a table whose kept part must be whole before it
/// grows). A `path` that exists as a symbolic link is refused, unless the link
/// names a device or a FIFO (/dev/stdout), which is written directly, as any
/// existing device or FIFO is. The constructor throws WriteError; flush() and
/// close() throw WriteError when any write so far failed, with the system's
/// reason. The destructor of a file never published removes the temporary file
/// (the old `path`, if any, is untouched); call close() to publish and to know.
class OutputFile {
 public:
  enum class Mode { Atomic, Streaming };
  explicit OutputFile(std::string path, Mode mode = Mode::Atomic);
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
  /// Flushes, checks and renames the file onto its path now; later writes go on
  /// into the published file. Throws WriteError. Idempotent.
  void publish();
  /// Flushes, closes, checks and publishes; throws WriteError. Idempotent.
  void close();
  /// True while no write has failed (cheap: no flush).
  bool good() const { return out_.good(); }
  const std::string& path() const { return path_; }

 private:
  [[noreturn]] void fail(const char* during);
  void discard();
  std::string path_;
  std::string temp_;  ///< the temporary name while not published ("" once published or written directly)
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

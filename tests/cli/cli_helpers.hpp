#pragma once
// Helpers of the command-line tests: run the antservo binary, capture its output.
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

namespace {  // each test binary has its own copy

struct CliRun {
  int code;
  std::string out;  // stdout and stderr, stderr after "\n--stderr--\n"
  std::string stdout_text;
};

inline std::string tmp_dir() {
  static std::string dir = [] {
    char tmpl[] = "/tmp/antservo-cli-XXXXXX";
    return std::string(mkdtemp(tmpl));
  }();
  return dir;
}

inline CliRun run(const std::string& args) {
  const std::string err = tmp_dir() + "/stderr.txt";
  const std::string cmd = std::string(ANTSERVO_EXE) + " " + args + " 2>" + err;
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int status = pclose(p);
  std::ifstream e(err);
  std::string errtext((std::istreambuf_iterator<char>(e)), {});
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out + "\n--stderr--\n" + errtext, out};
}

inline std::string write_file(const std::string& name, const std::string& text) {
  const std::string path = tmp_dir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

inline bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

}  // namespace

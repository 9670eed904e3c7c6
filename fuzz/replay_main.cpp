// Replays fuzz inputs in a normal build (no libFuzzer): each file of each folder
// given is passed to the target's LLVMFuzzerTestOneInput under a per-input time
// limit. An input that crashes, hangs past the limit or gives an unclear error
// (the target aborts) fails the run, naming the input. ctest runs this over the
// seed corpus and the regression corpus of every target (fuzz/README.md).
#include <dirent.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

namespace {
char g_current[4096] = "";
extern "C" void on_alarm(int) {
  const char msg[] = "antservo fuzz replay: time limit exceeded on input ";
  (void)!write(2, msg, sizeof msg - 1);
  (void)!write(2, g_current, std::strlen(g_current));
  (void)!write(2, "\n", 1);
  _exit(3);
}
std::vector<std::string> files_in(const std::string& dir) {
  std::vector<std::string> out;
  if (DIR* d = opendir(dir.c_str())) {
    while (const dirent* e = readdir(d)) {
      const std::string name = e->d_name;
      if (name == "." || name == ".." || name == "README.md") continue;
      const std::string path = dir + "/" + name;
      struct stat st {};
      if (stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode)) out.push_back(path);
    }
    closedir(d);
  }
  std::sort(out.begin(), out.end());
  return out;
}
}  // namespace

int main(int argc, char** argv) {
  unsigned limit = 10;  // s per input
  std::vector<std::string> dirs;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("--time-limit=", 0) == 0) limit = static_cast<unsigned>(std::strtoul(a.c_str() + 13, nullptr, 10));
    else dirs.push_back(a);
  }
  std::signal(SIGALRM, on_alarm);
  long n = 0;
  for (const auto& dir : dirs) {
    const auto files = files_in(dir);
    if (files.empty()) {
      std::fprintf(stderr, "antservo fuzz replay: no inputs in %s\n", dir.c_str());
      return 2;
    }
    for (const auto& f : files) {
      std::snprintf(g_current, sizeof g_current, "%s", f.c_str());
      std::ifstream in(f, std::ios::binary);
      const std::string data((std::istreambuf_iterator<char>(in)), {});
      alarm(limit);
      LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t*>(data.data()), data.size());
      alarm(0);
      ++n;
    }
  }
  std::printf("antservo fuzz replay: %ld inputs, none crashed, hung (limit %u s) or gave an unclear error\n", n, limit);
  return 0;
}

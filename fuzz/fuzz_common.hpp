#pragma once
// The contract every fuzz target checks: an input is either accepted or rejected
// with a clear error (input::InputError naming file, line and key, or
// io::ParseError / cli::UsageError naming the option); any other exception is an
// "unclear error" and, like a crash, a hang or a sanitizer report, a finding: the
// target aborts so that libFuzzer (or the regression replay) records it.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

namespace antservo::fuzz {

[[noreturn]] inline void unclear(const char* what) {
  std::fprintf(stderr, "antservo fuzz: unclear error (not an InputError or usage error): %s\n", what);
  std::abort();
}

}  // namespace antservo::fuzz

/// Runs `body`; the clear rejections pass, anything else aborts.
#define ANTSERVO_FUZZ_GUARD(body)                                              \
  try {                                                                        \
    body;                                                                      \
  } catch (const antservo::input::InputError&) {                               \
  } catch (const antservo::io::ParseError&) {                                  \
  } catch (const std::exception& e) {                                          \
    antservo::fuzz::unclear(e.what());                                         \
  }

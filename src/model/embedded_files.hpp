#pragma once
// Text of the built-in model files and of validation/table6.yaml, compiled in
// by CMake so the tool works from any directory.
#include <string>
#include <vector>

namespace antservo::embedded {

struct File {
  const char* path;  ///< path relative to the source tree, e.g. "models/dsn70m-azimuth.yaml"
  const char* text;
};

const std::vector<File>& files();

}  // namespace antservo::embedded

#pragma once
// Loads an AxisModel from a YAML model file (see models/*.yaml for the format),
// converting the declared units to SI at this boundary. Unknown keys, missing keys,
// wrong types and non-physical values are rejected with an InputError naming the
// file, the line and the key; nothing the report specifies is defaulted.
#include <string>
#include <vector>

#include "model/axis_model.hpp"
#include "input/yaml_util.hpp"

namespace antservo::model {

/// What the caller will ask of the model, checked against the file so the error
/// can name the file and line (e.g. more modes than the file lists).
struct LoadRequest {
  int modes = -1;  ///< structure modes to be used; -1: all listed
};

/// Parses model text; `file` names it in messages.
AxisModel parse_model(const std::string& text, const std::string& file,
                      const std::vector<input::Override>& overrides = {}, const LoadRequest& request = {});

/// Loads `path_or_name`: a file path, or the name of a built-in model
/// ("dsn70m-elevation", see builtin_model_names()) when no such file exists.
AxisModel load_model(const std::string& path_or_name,
                     const std::vector<input::Override>& overrides = {}, const LoadRequest& request = {});

/// The top-level keys of a model file (name, axis, J_B, rate_loop, ...): a scenario's
/// --set routes an override whose first component is one of them (and not a scenario
/// key) to its model.
const std::vector<std::string>& model_file_keys();

/// Names of the four built-in models of Table 5.
std::vector<std::string> builtin_model_names();
/// Text of a built-in file by its source path ("models/x.yaml", "validation/table6.yaml"); throws if absent.
const char* builtin_file(const std::string& path);

}  // namespace antservo::model

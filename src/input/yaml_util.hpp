#pragma once
// Strict YAML reading shared by every input file of antservo (models, scenarios,
// validation data): each error names the file, the line, the key, what was expected
// and what was found. `--set KEY=VALUE` overrides are applied to the parsed tree
// and reported as such instead of a file line.
#include <yaml-cpp/yaml.h>

#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace antservo::input {

/// An input file that cannot be used. what() is the full one-line message
/// "FILE:LINE: key 'KEY': MESSAGE" (or "FILE: --set KEY=VALUE: ..." for overrides).
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, int line, std::string key, const std::string& message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }  ///< 1-based, 0 when the value came from --set or the file as a whole
  const std::string& key() const { return key_; }

 private:
  std::string file_;
  int line_;
  std::string key_;
};

/// One `--set KEY=VALUE` override: KEY a (dotted) key path, VALUE parsed as YAML.
struct Override {
  std::string key;
  std::string value;
};
/// Splits "KEY=VALUE"; throws std::invalid_argument when there is no '=' or no key.
Override parse_override(const std::string& text);

/// A parsed YAML document plus where it came from, with overrides applied.
class Document {
 public:
  /// Parses `text`; `file` is the name used in messages. Throws InputError on a
  /// YAML syntax error (with its line), a bad override, a key given twice in one
  /// mapping (naming both lines), a non-text key, a value with control characters
  /// or malformed UTF-8, or a tree deeper than 64 levels or over 200 000 nodes.
  Document(const std::string& text, std::string file, const std::vector<Override>& overrides = {});
  /// Reads `path` with io::read_input_file (a regular file of bounded size).
  static Document from_file(const std::string& path, const std::vector<Override>& overrides = {});

  const YAML::Node& root() const { return root_; }
  const std::string& file() const { return file_; }

  [[noreturn]] void fail(const std::string& key_path, const YAML::Node& at,
                         const std::string& message) const;

  /// `node` must be a mapping; keys outside `allowed` are rejected (first unknown key).
  void require_map(const YAML::Node& node, const std::string& path) const;
  void reject_unknown_keys(const YAML::Node& map, const std::string& path,
                           const std::vector<std::string>& allowed) const;
  /// The child `key` of `map`; missing -> error at the map's line.
  YAML::Node required(const YAML::Node& map, const std::string& path, const std::string& key) const;

  double number(const YAML::Node& node, const std::string& path) const;
  long integer(const YAML::Node& node, const std::string& path) const;
  /// An integer in [min, max]; outside is an error naming the bounds (never wrapped).
  long integer(const YAML::Node& node, const std::string& path, long min, long max) const;
  std::string string(const YAML::Node& node, const std::string& path) const;
  bool boolean(const YAML::Node& node, const std::string& path) const;
  std::vector<double> number_list(const YAML::Node& node, const std::string& path) const;

  int line_of(const std::string& path, const YAML::Node& at) const;

  /// The node at a key path ("machine.clearance_motor_rad", "a[2]"), or the deepest
  /// existing ancestor (the root at worst): where a message about the path points.
  YAML::Node find(const std::string& path) const;
  /// Fails at the key of a validate() finding: "expected RULE, got VALUE", with the
  /// value as written in the file when the finding's value is converted (e.g. SI).
  [[noreturn]] void fail_issue(const std::string& field, const std::string& value, const std::string& rule) const;

 private:
  const Override* override_for(const std::string& path) const;
  std::string file_;
  YAML::Node root_;
  std::vector<Override> overrides_;
};

std::string join_path(const std::string& prefix, const std::string& key);

}  // namespace antservo::input

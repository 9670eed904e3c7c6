#include "input/yaml_util.hpp"

#include <cmath>
#include <cstdlib>
#include <map>
#include <sstream>

#include "io/input_file.hpp"
#include "io/text.hpp"

namespace antservo::input {

namespace {
std::string format(const std::string& file, int line, const std::string& key,
                   const std::string& message) {
  std::ostringstream os;
  os << file;
  if (line > 0) os << ':' << line;
  os << ": ";
  if (!key.empty()) os << "key '" << key << "': ";
  os << message;
  return os.str();
}
std::string describe(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsScalar()) return "'" + io::printable(node.Scalar()) + "'";
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a mapping";
  return "an unknown node";
}
// Walks the parsed tree once: every mapping key a text scalar, no key twice in one
// mapping (yaml-cpp keeps the first and drops the rest silently), every scalar
// usable text, a bounded depth and node count (aliases are walked through, so the
// count also bounds an alias bomb).
constexpr int kMaxDepth = 64;
constexpr long kMaxNodes = 200000;
constexpr std::size_t kMaxScalarLength = 4096;
void check_tree(const std::string& file, const YAML::Node& n, const std::string& path, int depth, long& count) {
  if (++count > kMaxNodes)
    throw InputError(file, n.Mark().line + 1, path, "more than " + std::to_string(kMaxNodes) + " YAML nodes (an alias bomb?)");
  if (depth > kMaxDepth)
    throw InputError(file, n.Mark().line + 1, path, "nested deeper than " + std::to_string(kMaxDepth) + " levels");
  if (n.IsScalar()) {
    if (n.Scalar().size() > kMaxScalarLength)
      throw InputError(file, n.Mark().line + 1, path, "a value of " + std::to_string(n.Scalar().size()) +
                                                          " characters (at most " + std::to_string(kMaxScalarLength) + ")");
    const std::string problem = io::text_problem(n.Scalar());
    if (!problem.empty()) throw InputError(file, n.Mark().line + 1, path, "the value has " + problem);
  } else if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i) check_tree(file, n[i], path + "[" + std::to_string(i) + "]", depth + 1, count);
  } else if (n.IsMap()) {
    std::map<std::string, int> seen;
    for (auto it = n.begin(); it != n.end(); ++it) {
      const int line = it->first.Mark().line + 1;
      if (!it->first.IsScalar()) throw InputError(file, line, path, "a mapping key must be text, got a list or a mapping");
      const std::string key = it->first.Scalar();
      const std::string problem = io::text_problem(key);
      if (!problem.empty()) throw InputError(file, line, path, "a key has " + problem);
      const std::string full = path.empty() ? key : path + "." + key;
      const auto [at, inserted] = seen.emplace(key, line);
      if (!inserted)
        throw InputError(file, line, full, "duplicate key: also given at line " + std::to_string(at->second) +
                                               " (each key may appear once in a mapping)");
      check_tree(file, it->second, full, depth + 1, count);
    }
  }
}

bool is_prefix_path(const std::string& a, const std::string& b) {
  // a == b, or a is an ancestor of b ("x" of "x.y" or "x[2]").
  if (b.compare(0, a.size(), a) != 0) return false;
  return b.size() == a.size() || b[a.size()] == '.' || b[a.size()] == '[';
}
}  // namespace

InputError::InputError(std::string file, int line, std::string key, const std::string& message)
    : std::runtime_error(format(file, line, key, message)),
      file_(std::move(file)),
      line_(line),
      key_(std::move(key)) {}

Override parse_override(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw std::invalid_argument("--set expects KEY=VALUE, got '" + text + "'");
  return {text.substr(0, eq), text.substr(eq + 1)};
}

std::string join_path(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key : prefix + "." + key;
}

Document::Document(const std::string& text, std::string file, const std::vector<Override>& overrides)
    : file_(std::move(file)), overrides_(overrides) {
  try {
    root_ = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(file_, e.mark.line + 1, "", "YAML syntax error: " + e.msg);
  }
  if (!root_.IsMap()) throw InputError(file_, 0, "", "expected a mapping of keys at the top level");
  long count = 0;
  check_tree(file_, root_, "", 0, count);
  for (const auto& ov : overrides_) {
    for (const std::string& t : {ov.key, ov.value})
      if (const std::string problem = io::text_problem(t); !problem.empty())
        throw InputError(file_, 0, io::printable(ov.key), "--set: the override has " + problem);
    YAML::Node value;
    try {
      value = YAML::Load(ov.value);
    } catch (const YAML::ParserException& e) {
      throw InputError(file_, 0, ov.key, "--set " + ov.key + "=" + ov.value + ": value is not valid YAML (" + e.msg + ")");
    }
    // Walk the dotted path, creating mappings as needed, then assign.
    // KEY is a dotted path of identifiers (the keys of model and scenario files):
    // "J_B", "rate_loop.K_r"; no empty component ("J_B." or "a..b").
    std::vector<std::string> parts;
    {
      std::string cur;
      for (std::size_t i = 0; i <= ov.key.size(); ++i) {
        const char c = i < ov.key.size() ? ov.key[i] : '.';
        if (c == '.') {
          if (cur.empty()) throw InputError(file_, 0, ov.key, "--set: empty component in the key path '" + ov.key + "'");
          parts.push_back(cur);
          cur.clear();
        } else if ((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_') {
          cur += c;
        } else {
          throw InputError(file_, 0, io::printable(ov.key), "--set: a key path is names of letters, digits and _ joined by '.', got '" +
                                                               io::printable(ov.key) + "'");
        }
      }
    }
    YAML::Node node = root_;
    for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
      YAML::Node child = node[parts[i]];
      if (child.IsDefined() && !child.IsMap() && !child.IsNull())
        throw InputError(file_, 0, ov.key, "--set: '" + parts[i] + "' is not a mapping, so it has no key '" + parts[i + 1] + "'");
      if (!child.IsDefined() || child.IsNull()) node[parts[i]] = YAML::Node(YAML::NodeType::Map);
      node.reset(node[parts[i]]);
    }
    node[parts.back()] = value;
    long n = 0;
    check_tree(file_, value, ov.key, 1, n);
  }
}

Document Document::from_file(const std::string& path, const std::vector<Override>& overrides) {
  return Document(io::read_input_file(path, "input file"), path, overrides);
}

const Override* Document::override_for(const std::string& path) const {
  for (auto it = overrides_.rbegin(); it != overrides_.rend(); ++it)
    if (is_prefix_path(it->key, path)) return &*it;
  return nullptr;
}

int Document::line_of(const std::string& path, const YAML::Node& at) const {
  if (override_for(path)) return 0;
  if (at.IsDefined() && at.Mark().line >= 0) return at.Mark().line + 1;
  return 0;
}

void Document::fail(const std::string& key_path, const YAML::Node& at, const std::string& message) const {
  if (const Override* ov = override_for(key_path))
    throw InputError(file_, 0, key_path, "(from --set " + ov->key + "=" + ov->value + ") " + message);
  throw InputError(file_, line_of(key_path, at), key_path, message);
}

YAML::Node Document::find(const std::string& path) const {
  YAML::Node node = root_;
  std::size_t i = 0;
  while (i < path.size()) {
    std::size_t j = path.find_first_of(".[", i);
    if (j == std::string::npos) j = path.size();
    YAML::Node next;
    if (j > i) {
      const std::string key = path.substr(i, j - i);
      const YAML::Node& cur = node;  // const lookups: never insert a key
      if (!cur.IsMap() || !cur[key].IsDefined()) return node;
      next = cur[key];
    } else if (path[i] == '[') {
      const std::size_t close = path.find(']', i);
      if (close == std::string::npos || !node.IsSequence()) return node;
      std::size_t idx = 0;
      try {
        idx = std::stoul(path.substr(i + 1, close - i - 1));
      } catch (const std::exception&) {
        return node;
      }
      const YAML::Node& cur = node;
      if (idx >= cur.size()) return node;
      next = cur[idx];
      j = close + 1;
    } else {  // '.'
      i = j + 1;
      continue;
    }
    node.reset(next);
    i = j;
  }
  return node;
}

void Document::fail_issue(const std::string& field, const std::string& value, const std::string& rule) const {
  const YAML::Node at = find(field);
  std::string message = "expected " + rule + ", got " + value;
  if (at.IsScalar() && at.Scalar() != value) message += " (written as " + io::printable(at.Scalar()) + ")";
  fail(field, at, message);
}

void Document::require_map(const YAML::Node& node, const std::string& path) const {
  if (!node.IsMap()) fail(path, node, "expected a mapping of keys, got " + describe(node));
}

void Document::reject_unknown_keys(const YAML::Node& map, const std::string& path,
                                   const std::vector<std::string>& allowed) const {
  for (auto it = map.begin(); it != map.end(); ++it) {
    const std::string key = it->first.Scalar();
    bool ok = false;
    for (const auto& a : allowed) ok = ok || a == key;
    if (!ok) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      fail(join_path(path, key), it->first, "unknown key (expected one of: " + list + ")");
    }
  }
}

YAML::Node Document::required(const YAML::Node& map, const std::string& path, const std::string& key) const {
  YAML::Node child = map[key];
  if (!child.IsDefined() || child.IsNull()) {
    const std::string full = join_path(path, key);
    if (child.IsDefined()) fail(full, child, "has no value");
    fail(full, map, "missing key" + std::string(path.empty() ? "" : " in '" + path + "'"));
  }
  return child;
}

double Document::number(const YAML::Node& node, const std::string& path) const {
  if (!node.IsScalar()) fail(path, node, "expected a number, got " + describe(node));
  double v = 0.0;
  try {
    v = node.as<double>();
  } catch (const YAML::Exception&) {
    char* end = nullptr;
    const double big = std::strtod(node.Scalar().c_str(), &end);
    if (end && *end == '\0' && end != node.Scalar().c_str() && !std::isfinite(big))
      fail(path, node, "expected a finite number, got " + describe(node) + " (beyond the range of a double, 1.8e308)");
    fail(path, node, "expected a number, got " + describe(node));
  }
  if (!std::isfinite(v)) fail(path, node, "expected a finite number, got " + describe(node));
  return v;
}

long Document::integer(const YAML::Node& node, const std::string& path) const {
  if (!node.IsScalar()) fail(path, node, "expected an integer, got " + describe(node));
  long v = 0;
  try {
    v = node.as<long>();
  } catch (const YAML::Exception&) {
    fail(path, node, "expected an integer, got " + describe(node));
  }
  return v;
}

long Document::integer(const YAML::Node& node, const std::string& path, long min, long max) const {
  const long v = integer(node, path);
  if (v < min || v > max)
    fail(path, node, "expected an integer from " + std::to_string(min) + " to " + std::to_string(max) + ", got " + describe(node));
  return v;
}

std::string Document::string(const YAML::Node& node, const std::string& path) const {
  if (!node.IsScalar()) fail(path, node, "expected a text value, got " + describe(node));
  return node.Scalar();
}

bool Document::boolean(const YAML::Node& node, const std::string& path) const {
  if (!node.IsScalar()) fail(path, node, "expected true or false, got " + describe(node));
  try {
    return node.as<bool>();
  } catch (const YAML::Exception&) {
    fail(path, node, "expected true or false, got " + describe(node));
  }
}

std::vector<double> Document::number_list(const YAML::Node& node, const std::string& path) const {
  if (!node.IsSequence()) fail(path, node, "expected a list of numbers, got " + describe(node));
  std::vector<double> out;
  for (std::size_t i = 0; i < node.size(); ++i)
    out.push_back(number(node[i], path + "[" + std::to_string(i) + "]"));
  return out;
}

}  // namespace antservo::input

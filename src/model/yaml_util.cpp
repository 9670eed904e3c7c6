#include "model/yaml_util.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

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
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a mapping";
  return "an unknown node";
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
  for (const auto& ov : overrides_) {
    YAML::Node value;
    try {
      value = YAML::Load(ov.value);
    } catch (const YAML::ParserException& e) {
      throw InputError(file_, 0, ov.key, "--set " + ov.key + "=" + ov.value + ": value is not valid YAML (" + e.msg + ")");
    }
    // Walk the dotted path, creating mappings as needed, then assign.
    std::vector<std::string> parts;
    std::stringstream ss(ov.key);
    for (std::string p; std::getline(ss, p, '.');) {
      if (p.empty()) throw InputError(file_, 0, ov.key, "--set: empty component in key path");
      parts.push_back(p);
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
  }
}

Document Document::from_file(const std::string& path, const std::vector<Override>& overrides) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "", "cannot open the file for reading");
  std::ostringstream os;
  os << in.rdbuf();
  return Document(os.str(), path, overrides);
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

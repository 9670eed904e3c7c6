#include "model/validation.hpp"

#include <cmath>
#include <cstdio>

#include "input/yaml_util.hpp"

namespace antservo::model {

std::string value_text(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

void check_range(ValidationIssues& out, const std::string& field, double v, double lo, double hi, const std::string& what,
                 bool lo_open) {
  const bool ok = std::isfinite(v) && (lo_open ? v > lo : v >= lo) && v <= hi;
  if (!ok)
    out.push_back({field, value_text(v),
                   what + " within " + (lo_open ? "(" : "[") + value_text(lo) + ", " + value_text(hi) + "]"});
}

void throw_if_invalid(const ValidationIssues& issues, const std::string& source) {
  if (issues.empty()) return;
  const ValidationIssue& i = issues.front();
  throw input::InputError(source, 0, i.field, "expected " + i.rule + ", got " + i.value);
}

ValidationIssues prefixed(ValidationIssues issues, const std::string& prefix) {
  for (auto& i : issues) i.field = prefix + "." + i.field;
  return issues;
}

}  // namespace antservo::model

#pragma once
// The validate() convention of every options struct (model, machine, drive,
// simulation, scenario profiles): a list of findings, each naming the field (as
// the YAML key path a user writes), its value and the broken rule. Loaders turn
// the first finding into an InputError at the key's line; constructors and
// analyses called from code throw it with throw_if_invalid, so library callers get
// the same messages.
#include <string>
#include <vector>

namespace antservo::model {

/// A finding of a validate(): the field (YAML key path), its value and the rule it breaks.
struct ValidationIssue {
  std::string field;  ///< e.g. "J_B", "mode_frequencies[2]", "machine.clearance_motor_rad"
  std::string value;  ///< the offending value as text, with its unit where it has one
  std::string rule;   ///< what was expected
};
using ValidationIssues = std::vector<ValidationIssue>;

/// "%.10g" of v.
std::string value_text(double v);

/// Appends a finding unless v is finite and in [lo, hi] (or (lo, hi] when
/// lo_open). `what` names the quantity with its unit, e.g. "frequency in rad/s".
void check_range(ValidationIssues& out, const std::string& field, double v, double lo, double hi, const std::string& what,
                 bool lo_open = false);

/// Throws input::InputError(source, 0, field, "expected RULE, got VALUE") for the
/// first finding; does nothing when there is none.
void throw_if_invalid(const ValidationIssues& issues, const std::string& source);

/// Prefixes every finding's field with `prefix` + "." (for nested structs).
ValidationIssues prefixed(ValidationIssues issues, const std::string& prefix);

}  // namespace antservo::model

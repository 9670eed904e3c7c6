#pragma once
// Checks on text that comes from outside the program (input files, --set values,
// command-line options) before it reaches a file name, a plot script or a JSON
// file, and range-checked number parsing for command-line values.
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace antservo::io {

/// Longest scenario or model name, characters.
constexpr std::size_t kMaxNameLength = 100;

/// Why `s` is not a safe name (it becomes a folder name under out/ and a plot
/// title), or empty when it is: 1 to kMaxNameLength characters from A-Z a-z 0-9
/// and . _ + -, not starting with '.' or '-' (so never ".", ".." or an option).
std::string name_problem(const std::string& s);

/// Why `s` cannot be used as text from an input file, or empty: it must be valid
/// UTF-8 without control characters (U+0000-U+001F, U+007F). Tabs are refused too.
std::string text_problem(const std::string& s);

/// True when `s` is well-formed UTF-8 (no overlong forms, no surrogates, <= U+10FFFF).
bool is_valid_utf8(const std::string& s);

/// `s` for a message: control characters and malformed UTF-8 bytes shown as '?',
/// cut to `max_chars` bytes with "..." after.
std::string printable(const std::string& s, std::size_t max_chars = 80);

/// The fields of one CSV line as the program writes it: comma-separated, a field
/// in double quotes may hold commas and "" for a quote.
std::vector<std::string> split_csv_line(const std::string& line);

/// A command-line or list value that is not a number in range. what() names the
/// value and the rule.
class ParseError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// The whole of `text` as a base-10 integer in [min, max]; anything else (a sign
/// where none fits, trailing characters, overflow) is a ParseError naming `what`.
long long parse_integer(const std::string& text, long long min, long long max, const std::string& what);
/// The whole of `text` as a finite number; otherwise a ParseError naming `what`.
double parse_finite(const std::string& text, const std::string& what);

/// A FROM:TO:COUNT range of a command-line option.
struct Range {
  double from = 0.0, to = 0.0;
  long count = 0;
};
/// Parses "FROM:TO:COUNT" with finite FROM and TO and COUNT in [min_count, max_count].
/// `what` names the option in the message (e.g. "--omega").
Range parse_range(const std::string& text, long min_count, long max_count, const std::string& what);

}  // namespace antservo::io

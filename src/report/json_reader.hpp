#pragma once
// Reading back the JSON files the program writes (study.json, for --resume, merge
// and report): the top-level fields of one object. Iterative (no recursion, so no
// nesting depth can exhaust the stack), linear in the text's length, strict about
// the syntax; a problem is a JsonSyntaxError with the 1-based line.
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace antservo::report {

class JsonSyntaxError : public std::runtime_error {
 public:
  JsonSyntaxError(int line, const std::string& what) : std::runtime_error(what), line_(line) {}
  int line() const { return line_; }

 private:
  int line_;
};

/// One top-level field: its kind and, for a string, its unescaped text; for a
/// number, true, false or null, the literal; for an array or object, its raw JSON
/// text and, for an array, the raw text of each element.
struct JsonField {
  enum class Kind { String, Number, Literal, Array, Object } kind = Kind::Literal;
  std::string text;
  std::vector<std::string> elements;
  int line = 1;
};

/// The top-level fields of a JSON object, by name. Throws JsonSyntaxError when the
/// text is not one JSON object (trailing text, a bad escape, a field given twice).
std::map<std::string, JsonField> read_json_object(const std::string& text);

}  // namespace antservo::report

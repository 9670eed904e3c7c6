#include "report/json_writer.hpp"
#include "report/shortest_double.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "io/text.hpp"

namespace antservo::report {

JsonWriter::~JsonWriter() = default;

std::string JsonWriter::escape(const std::string& text) {
  // JSON text is UTF-8: malformed bytes (not from the loaders, which refuse them)
  // are written as U+FFFD rather than producing an invalid file.
  std::string s;
  if (io::is_valid_utf8(text)) {
    s = text;
  } else {
    for (unsigned char c : text) s += c < 0x80 ? std::string(1, static_cast<char>(c)) : std::string("\xEF\xBF\xBD");
  }
  std::string o = "\"";
  for (unsigned char c : s) {
    switch (c) {
      case '"': o += "\\\""; break;
      case '\\': o += "\\\\"; break;
      case '\n': o += "\\n"; break;
      case '\t': o += "\\t"; break;
      case '\r': o += "\\r"; break;
      default:
        if (c < 0x20) {
          char b[8];
          std::snprintf(b, sizeof b, "\\u%04x", c);
          o += b;
        } else {
          o += static_cast<char>(c);
        }
    }
  }
  return o + "\"";
}

std::string JsonWriter::number(double v) {
  char b[kMaxNumberChars];
  return std::string(b, put_number(b, v));
}

void JsonWriter::append_number(std::string& out, double v) {
  char b[kMaxNumberChars];
  out.append(b, put_number(b, v));
}

char* JsonWriter::put_number(char* p, double v) {
  if (!std::isfinite(v)) throw std::domain_error("JSON cannot hold a non-finite number");
  if (v == 0.0) {
    *p = '0';
    return p + 1;
  }
  // the shortest text that reads back as v, fixed or scientific: std::to_chars's bytes
  // (report/shortest_double.hpp), a fifth faster
  return write_shortest(p, v);
}

void JsonWriter::before_value() {
  if (after_key_) {
    after_key_ = false;
    return;
  }
  if (stack_.empty()) return;
  Level& l = stack_.back();
  const bool was_first = l.first;
  if (!was_first) os_ << ',';
  l.first = false;
  if (l.array) {
    if (l.has_container) os_ << '\n' << std::string(2 * stack_.size(), ' ');
    else if (!was_first) os_ << ' ';
  }
}

void JsonWriter::open(char bracket, bool array) {
  if (!stack_.empty() && stack_.back().array && !after_key_) {
    // A container inside an array goes on its own line.
    Level& l = stack_.back();
    if (!l.first) os_ << ',';
    l.first = false;
    l.has_container = true;
    os_ << '\n' << std::string(2 * stack_.size(), ' ');
  } else {
    before_value();
  }
  os_ << bracket;
  stack_.push_back(Level{array, true, false, {}});
}

JsonWriter& JsonWriter::begin_object() {
  open('{', false);
  return *this;
}

JsonWriter& JsonWriter::end_object() {
  const bool empty = stack_.back().first;
  stack_.pop_back();
  if (!empty) os_ << '\n' << std::string(2 * stack_.size(), ' ');
  os_ << '}';
  if (stack_.empty()) os_ << '\n';
  return *this;
}

JsonWriter& JsonWriter::begin_array() {
  open('[', true);
  return *this;
}

JsonWriter& JsonWriter::end_array() {
  const bool nested = stack_.back().has_container;
  stack_.pop_back();
  if (nested) os_ << '\n' << std::string(2 * stack_.size(), ' ');
  os_ << ']';
  if (stack_.empty()) os_ << '\n';
  return *this;
}

JsonWriter& JsonWriter::key(const std::string& k) {
  Level& l = stack_.back();
  if (!l.first) os_ << ',';
  l.first = false;
  l.key = k;
  os_ << '\n' << std::string(2 * stack_.size(), ' ') << escape(k) << ": ";
  after_key_ = true;
  return *this;
}

std::string JsonWriter::key_path() const {
  std::string p;
  for (const Level& l : stack_)
    if (!l.array && !l.key.empty()) p += (p.empty() ? "" : ".") + l.key;
  return p;
}

JsonWriter& JsonWriter::value(double v) {
  if (!std::isfinite(v))  // the key says which figure of the run is not a number
    throw std::domain_error("JSON cannot hold a non-finite number" +
                            (key_path().empty() ? std::string() : " (at '" + key_path() + "': " + (std::isnan(v) ? "nan" : "inf") + ")"));
  const std::string s = number(v);
  before_value();
  os_ << s;
  return *this;
}
JsonWriter& JsonWriter::value(int v) { before_value(); os_ << v; return *this; }
JsonWriter& JsonWriter::value(long v) { before_value(); os_ << v; return *this; }
JsonWriter& JsonWriter::value(bool v) { before_value(); os_ << (v ? "true" : "false"); return *this; }
JsonWriter& JsonWriter::value(const std::string& v) { before_value(); os_ << escape(v); return *this; }
JsonWriter& JsonWriter::null() { before_value(); os_ << "null"; return *this; }

}  // namespace antservo::report

#include "io/text.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace antservo::io {

std::string name_problem(const std::string& s) {
  if (s.empty()) return "an empty name";
  if (s.size() > kMaxNameLength)
    return "a name of " + std::to_string(s.size()) + " characters (at most " + std::to_string(kMaxNameLength) + ")";
  for (unsigned char c : s) {
    const bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '.' || c == '_' ||
                    c == '+' || c == '-';
    if (!ok) return "a character outside A-Z a-z 0-9 . _ + - ('" + printable(std::string(1, static_cast<char>(c))) + "')";
  }
  if (s[0] == '.' || s[0] == '-') return "a name starting with '" + s.substr(0, 1) + "'";
  return "";
}

bool is_valid_utf8(const std::string& s) {
  const auto* p = reinterpret_cast<const unsigned char*>(s.data());
  const std::size_t n = s.size();
  for (std::size_t i = 0; i < n;) {
    const unsigned c = p[i];
    if (c < 0x80) {
      ++i;
      continue;
    }
    std::size_t len = 0;
    unsigned cp = 0, min = 0;
    if ((c & 0xE0) == 0xC0) len = 2, cp = c & 0x1F, min = 0x80;
    else if ((c & 0xF0) == 0xE0) len = 3, cp = c & 0x0F, min = 0x800;
    else if ((c & 0xF8) == 0xF0) len = 4, cp = c & 0x07, min = 0x10000;
    else return false;
    if (i + len > n) return false;
    for (std::size_t k = 1; k < len; ++k) {
      if ((p[i + k] & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (p[i + k] & 0x3F);
    }
    if (cp < min || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return false;
    i += len;
  }
  return true;
}

std::string text_problem(const std::string& s) {
  for (std::size_t i = 0; i < s.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c < 0x20 || c == 0x7F) {
      char b[8];
      std::snprintf(b, sizeof b, "0x%02x", c);
      return std::string("a control character (") + b + ") at character " + std::to_string(i + 1);
    }
  }
  if (!is_valid_utf8(s)) return "text that is not valid UTF-8";
  return "";
}

std::string printable(const std::string& s, std::size_t max_chars) {
  std::string o;
  const bool utf8 = is_valid_utf8(s);
  for (unsigned char c : s) {
    if (o.size() >= max_chars) return o + "...";
    o += (c < 0x20 || c == 0x7F || (!utf8 && c >= 0x80)) ? '?' : static_cast<char>(c);
  }
  return o;
}

long long parse_integer(const std::string& text, long long min, long long max, const std::string& what) {
  const std::string rule = what + " expects an integer from " + std::to_string(min) + " to " + std::to_string(max) + ", got '" +
                           printable(text) + "'";
  if (text.empty() || text.size() > 40) throw ParseError(rule);
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (!((c >= '0' && c <= '9') || (i == 0 && (c == '-' || c == '+')))) throw ParseError(rule);
  }
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (errno == ERANGE || end == text.c_str() || *end != '\0' || v < min || v > max) throw ParseError(rule);
  return v;
}

double parse_finite(const std::string& text, const std::string& what) {
  const std::string rule = what + " expects a finite number, got '" + printable(text) + "'";
  if (text.empty() || text.size() > 64) throw ParseError(rule);
  for (char c : text)
    if (!((c >= '0' && c <= '9') || c == '.' || c == '-' || c == '+' || c == 'e' || c == 'E')) throw ParseError(rule);
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || !std::isfinite(v) || errno == ERANGE) throw ParseError(rule);
  return v;
}

Range parse_range(const std::string& text, long min_count, long max_count, const std::string& what) {
  const std::string form = what + " expects FROM:TO:COUNT";
  const auto a = text.find(':');
  const auto b = a == std::string::npos ? a : text.find(':', a + 1);
  if (a == std::string::npos || b == std::string::npos || text.find(':', b + 1) != std::string::npos)
    throw ParseError(form + ", got '" + printable(text) + "'");
  Range r;
  r.from = parse_finite(text.substr(0, a), what + " FROM");
  r.to = parse_finite(text.substr(a + 1, b - a - 1), what + " TO");
  r.count = static_cast<long>(parse_integer(text.substr(b + 1), min_count, max_count, what + " COUNT"));
  return r;
}

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cell += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cell += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      cells.push_back(cell);
      cell.clear();
    } else {
      cell += c;
    }
  }
  cells.push_back(cell);
  return cells;
}

}  // namespace antservo::io

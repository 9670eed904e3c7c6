#include "report/json_reader.hpp"

#include <cstdint>

namespace antservo::report {

namespace {

class Reader {
 public:
  explicit Reader(const std::string& t) : t_(t) {}

  [[noreturn]] void fail(const std::string& what) const { throw JsonSyntaxError(line_, what); }

  void space() {
    while (i_ < t_.size() && (t_[i_] == ' ' || t_[i_] == '\t' || t_[i_] == '\n' || t_[i_] == '\r')) {
      if (t_[i_] == '\n') ++line_;
      ++i_;
    }
  }
  bool at_end() const { return i_ >= t_.size(); }
  char peek() const { return i_ < t_.size() ? t_[i_] : '\0'; }
  void expect(char c) {
    space();
    if (peek() != c) fail(std::string("expected '") + c + "'" + found());
    ++i_;
  }
  std::string found() const {
    if (at_end()) return ", found the end of the text";
    const unsigned char c = static_cast<unsigned char>(t_[i_]);
    return c >= 0x20 && c < 0x7F ? std::string(", found '") + t_[i_] + "'" : ", found byte " + std::to_string(c);
  }

  static void put_utf8(std::string& o, std::uint32_t cp) {
    if (cp < 0x80) {
      o += static_cast<char>(cp);
    } else if (cp < 0x800) {
      o += static_cast<char>(0xC0 | (cp >> 6));
      o += static_cast<char>(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
      o += static_cast<char>(0xE0 | (cp >> 12));
      o += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      o += static_cast<char>(0x80 | (cp & 0x3F));
    } else {
      o += static_cast<char>(0xF0 | (cp >> 18));
      o += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
      o += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      o += static_cast<char>(0x80 | (cp & 0x3F));
    }
  }
  std::uint32_t hex4() {
    if (i_ + 4 > t_.size()) fail("a \\u escape cut short");
    std::uint32_t v = 0;
    for (int k = 0; k < 4; ++k) {
      const char c = t_[i_++];
      v <<= 4;
      if (c >= '0' && c <= '9') v |= static_cast<std::uint32_t>(c - '0');
      else if (c >= 'a' && c <= 'f') v |= static_cast<std::uint32_t>(c - 'a' + 10);
      else if (c >= 'A' && c <= 'F') v |= static_cast<std::uint32_t>(c - 'A' + 10);
      else fail("a \\u escape with a non-hex digit");
    }
    return v;
  }
  /// A string at i_ (which is '"'); returns its unescaped text.
  std::string string() {
    expect('"');
    std::string o;
    while (true) {
      if (at_end()) fail("a string that does not end");
      const char c = t_[i_++];
      if (c == '"') return o;
      if (static_cast<unsigned char>(c) < 0x20) fail("a control character inside a string");
      if (c != '\\') {
        o += c;
        continue;
      }
      if (at_end()) fail("an escape cut short");
      const char e = t_[i_++];
      switch (e) {
        case '"': o += '"'; break;
        case '\\': o += '\\'; break;
        case '/': o += '/'; break;
        case 'b': o += '\b'; break;
        case 'f': o += '\f'; break;
        case 'n': o += '\n'; break;
        case 'r': o += '\r'; break;
        case 't': o += '\t'; break;
        case 'u': {
          std::uint32_t cp = hex4();
          if (cp >= 0xD800 && cp < 0xDC00) {
            if (i_ + 2 > t_.size() || t_[i_] != '\\' || t_[i_ + 1] != 'u') fail("a lone surrogate in a \\u escape");
            i_ += 2;
            const std::uint32_t lo = hex4();
            if (lo < 0xDC00 || lo >= 0xE000) fail("a lone surrogate in a \\u escape");
            cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
          } else if (cp >= 0xDC00 && cp < 0xE000) {
            fail("a lone surrogate in a \\u escape");
          }
          put_utf8(o, cp);
          break;
        }
        default: fail(std::string("an unknown escape '\\") + e + "'");
      }
    }
  }
  /// Skips any value at i_ (iteratively), returning its raw text; `elements` gets
  /// the raw text of a top-level array's elements.
  std::string value(JsonField* f) {
    space();
    const std::size_t start = i_;
    const char c = peek();
    if (c == '"') {
      f->kind = JsonField::Kind::String;
      f->text = string();
      return t_.substr(start, i_ - start);
    }
    if (c == '[' || c == '{') {
      f->kind = c == '[' ? JsonField::Kind::Array : JsonField::Kind::Object;
      std::vector<char> stack;
      std::size_t element_start = 0;
      while (true) {
        space();
        if (at_end()) fail("an array or object that does not end");
        const char d = t_[i_];
        if (d == '"') {
          string();
          continue;
        }
        if (d == '[' || d == '{') {
          stack.push_back(d == '[' ? ']' : '}');
          ++i_;
          if (stack.size() == 1) element_start = i_;
          continue;
        }
        if (d == ']' || d == '}') {
          if (stack.empty() || stack.back() != d) fail(std::string("an unmatched '") + d + "'");
          if (stack.size() == 1 && f->kind == JsonField::Kind::Array) {
            const std::string e = trim(t_.substr(element_start, i_ - element_start));
            if (!e.empty()) f->elements.push_back(e);
          }
          stack.pop_back();
          ++i_;
          if (stack.empty()) break;
          continue;
        }
        if (d == ',' && stack.size() == 1 && f->kind == JsonField::Kind::Array) {
          f->elements.push_back(trim(t_.substr(element_start, i_ - element_start)));
          ++i_;
          element_start = i_;
          continue;
        }
        if (d == ',' || d == ':') {
          ++i_;
          continue;
        }
        scalar();
      }
      f->text = t_.substr(start, i_ - start);
      return f->text;
    }
    f->kind = scalar();
    f->text = t_.substr(start, i_ - start);
    return f->text;
  }
  JsonField::Kind scalar() {
    for (const char* lit : {"true", "false", "null"}) {
      const std::string l(lit);
      if (t_.compare(i_, l.size(), l) == 0) {
        i_ += l.size();
        return JsonField::Kind::Literal;
      }
    }
    const std::size_t s = i_;
    if (peek() == '-') ++i_;
    bool digits = false;
    while (i_ < t_.size() && ((t_[i_] >= '0' && t_[i_] <= '9') || t_[i_] == '.' || t_[i_] == 'e' || t_[i_] == 'E' ||
                              ((t_[i_] == '+' || t_[i_] == '-') && i_ > s && (t_[i_ - 1] == 'e' || t_[i_ - 1] == 'E')))) {
      digits = digits || (t_[i_] >= '0' && t_[i_] <= '9');
      ++i_;
    }
    if (!digits) {
      i_ = s;
      fail("expected a value" + found());
    }
    return JsonField::Kind::Number;
  }
  static std::string trim(const std::string& s) {
    const std::size_t a = s.find_first_not_of(" \t\r\n");
    if (a == std::string::npos) return "";
    return s.substr(a, s.find_last_not_of(" \t\r\n") - a + 1);
  }

  std::map<std::string, JsonField> object() {
    std::map<std::string, JsonField> out;
    expect('{');
    space();
    if (peek() == '}') {
      ++i_;
    } else {
      while (true) {
        space();
        const int line = line_;
        const std::string key = string();
        expect(':');
        JsonField f;
        f.line = line;
        value(&f);
        if (!out.emplace(key, std::move(f)).second) {
          line_ = line;
          fail("the field \"" + key + "\" is given twice");
        }
        space();
        if (peek() == ',') {
          ++i_;
          continue;
        }
        expect('}');
        break;
      }
    }
    space();
    if (!at_end()) fail("text after the object" + found());
    return out;
  }

 private:
  const std::string& t_;
  std::size_t i_ = 0;
  int line_ = 1;
};

}  // namespace

std::map<std::string, JsonField> read_json_object(const std::string& text) { return Reader(text).object(); }

}  // namespace antservo::report

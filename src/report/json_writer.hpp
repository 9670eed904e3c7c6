#pragma once
// A small streaming JSON writer (objects, arrays, strings, finite numbers).
// Arrays of scalars are written on one line; non-finite numbers are refused.
#include <ostream>
#include <string>
#include <vector>

namespace antservo::report {

class JsonWriter {
 public:
  explicit JsonWriter(std::ostream& os) : os_(os) {}
  ~JsonWriter();
  JsonWriter& begin_object();
  JsonWriter& end_object();
  JsonWriter& begin_array();
  JsonWriter& end_array();
  JsonWriter& key(const std::string& k);
  JsonWriter& value(double v);
  JsonWriter& value(int v);
  JsonWriter& value(long v);
  JsonWriter& value(bool v);
  JsonWriter& value(const std::string& v);
  JsonWriter& value(const char* v) { return value(std::string(v)); }
  JsonWriter& null();
  template <typename K, typename V>
  JsonWriter& field(const K& k, const V& v) {
    key(k);
    return value(v);
  }

  static std::string escape(const std::string& s);
  /// The shortest text that reads back as exactly v (std::to_chars's bytes, written by
  /// report/shortest_double.hpp): 0.1, not 0.10000000000000001; 0 for -0. Every number
  /// antservo writes goes through it.
  static std::string number(double v);
  /// number(v) appended to `out` without a temporary (the fast path of bulk CSV output).
  static void append_number(std::string& out, double v);
  /// number(v) written at `p`, which must have kMaxNumberChars of room (it may write
  /// past the number's end within them); the end of the number.
  static char* put_number(char* p, double v);
  static constexpr std::size_t kMaxNumberChars = 40;  ///< room: write_shortest's kShortestRoom (its longest text is 24)

 private:
  void before_value();
  void open(char bracket, bool array);
  struct Level {
    bool array;
    bool first = true;
    bool has_container = false;
    std::string key;  ///< the key of the value being written in this object
  };
  /// "a.b.c": the keys from the top to the value being written (for messages).
  std::string key_path() const;
  std::ostream& os_;
  std::vector<Level> stack_;
  bool after_key_ = false;
};

}  // namespace antservo::report

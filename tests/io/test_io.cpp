// Input and output safety helpers (src/io): number parsing that never wraps, safe
// names, text checks, bounded reads of regular files only, checked writes, and the
// gnuplot quoting that keeps input text out of gnuplot's shell escape.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <dirent.h>
#include <fstream>
#include <string>

#include "io/input_file.hpp"
#include "io/output_file.hpp"
#include "io/text.hpp"
#include "input/yaml_util.hpp"
#include "report/gnuplot.hpp"
#include "report/json_reader.hpp"
#include "report/json_writer.hpp"

using namespace antservo;

namespace {
std::string scratch(const std::string& name) {
  static const std::string dir = [] {
    char tmpl[] = "/tmp/antservo-io-XXXXXX";
    return std::string(mkdtemp(tmpl));
  }();
  return dir + "/" + name;
}
bool exists(const std::string& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0;
}
}  // namespace

TEST(ParseInteger, RangeCheckedNeverWrapped) {
  EXPECT_EQ(io::parse_integer("5", 1, 40, "--modes"), 5);
  EXPECT_EQ(io::parse_integer("+7", 1, 40, "--modes"), 7);
  EXPECT_EQ(io::parse_integer("-3", -5, 5, "x"), -3);
  // 2^32 + 1 is 1 after a 32-bit wrap: it must be refused, not read as 1.
  for (const char* bad : {"4294967297", "41", "0", "99999999999999999999999", "", " 5", "5 ", "5x", "0x10", "1e3", "--5", "5-"}) {
    try {
      io::parse_integer(bad, 1, 40, "--modes");
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const io::ParseError& e) {
      EXPECT_NE(std::string(e.what()).find("--modes expects an integer from 1 to 40"), std::string::npos) << e.what();
    }
  }
}

TEST(ParseFinite, RefusesNonFiniteAndJunk) {
  EXPECT_DOUBLE_EQ(io::parse_finite("2.5e-3", "x"), 2.5e-3);
  EXPECT_DOUBLE_EQ(io::parse_finite("-10", "x"), -10.0);
  for (const char* bad : {"inf", "-inf", "nan", "1e400", "0x10", "", "1,5", "1.5 ", "e", "--1"}) {
    EXPECT_THROW(io::parse_finite(bad, "x"), io::ParseError) << bad;
  }
}

TEST(ParseRange, FromToCountWithBoundedCount) {
  const io::Range r = io::parse_range("0.1:1000:2000", 2, 1000000, "--omega");
  EXPECT_DOUBLE_EQ(r.from, 0.1);
  EXPECT_DOUBLE_EQ(r.to, 1000.0);
  EXPECT_EQ(r.count, 2000);
  for (const char* bad : {"1:10:4294967298", "1:10:1", "1:inf:10", "1:10", "1:10:5:6", "1:10:5x", ":10:5", "1::5"}) {
    EXPECT_THROW(io::parse_range(bad, 2, 1000000, "--omega"), io::ParseError) << bad;
  }
}

TEST(Names, OneSafePathComponent) {
  for (const char* ok : {"dsn70m-elevation", "slew_10deg", "a.b+c", "X1"}) EXPECT_EQ(io::name_problem(ok), "") << ok;
  for (const char* bad : {"", ".", "..", "../../x", "a/b", "-rf", ".hidden", "a b", "a\nb", "a'b", "a`b", "a$b", "caf\xc3\xa9"})
    EXPECT_NE(io::name_problem(bad), "") << bad;
  EXPECT_NE(io::name_problem(std::string(io::kMaxNameLength + 1, 'a')), "");
  EXPECT_EQ(io::name_problem(std::string(io::kMaxNameLength, 'a')), "");
}

TEST(Text, ControlCharactersAndMalformedUtf8) {
  EXPECT_EQ(io::text_problem("plain text, deg/s (mdeg) \xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80"), "");
  EXPECT_NE(io::text_problem("a\nb"), "");
  EXPECT_NE(io::text_problem("a\tb"), "");
  EXPECT_NE(io::text_problem(std::string("a\0b", 3)), "");
  EXPECT_NE(io::text_problem("a\x7f"), "");
  EXPECT_FALSE(io::is_valid_utf8("\xc0\x80"));          // overlong NUL
  EXPECT_FALSE(io::is_valid_utf8("\xed\xa0\x80"));      // a surrogate
  EXPECT_FALSE(io::is_valid_utf8("\xf4\x90\x80\x80"));  // above U+10FFFF
  EXPECT_FALSE(io::is_valid_utf8("\xe2\x82"));          // cut short
  EXPECT_FALSE(io::is_valid_utf8("\xff"));
  EXPECT_EQ(io::printable("a\nb\xff"), "a?b?");
  EXPECT_EQ(io::printable(std::string(100, 'x'), 10), "xxxxxxxxxx...");
}

TEST(InputFile, RegularFilesOfBoundedSizeOnly) {
  const std::string good = scratch("good.yaml");
  std::ofstream(good) << "a: 1\n";
  EXPECT_EQ(io::read_input_file(good, "model file"), "a: 1\n");
  auto message = [](const std::string& path) {
    try {
      io::read_input_file(path, "model file");
    } catch (const input::InputError& e) {
      EXPECT_EQ(e.file(), path);
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_NE(message(scratch("missing.yaml")).find("no such file"), std::string::npos);
  const std::string dir = scratch("a-dir");
  ::mkdir(dir.c_str(), 0755);
  EXPECT_NE(message(dir).find("a directory, not a regular file"), std::string::npos);
  const std::string fifo = scratch("a-fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  EXPECT_NE(message(fifo).find("a FIFO"), std::string::npos);  // returns at once: no writer is waited for
  EXPECT_NE(message("/dev/zero").find("a character device"), std::string::npos);
  const std::string big = scratch("big.yaml");
  {
    std::ofstream(big) << "x";
    ASSERT_EQ(::truncate(big.c_str(), static_cast<off_t>(io::kMaxInputFileBytes) + 1), 0);  // sparse: no disk used
  }
  EXPECT_NE(message(big).find("more than the limit of 16777216 bytes"), std::string::npos) << message(big);
  ASSERT_EQ(::truncate(big.c_str(), static_cast<off_t>(io::kMaxInputFileBytes)), 0);
  EXPECT_EQ(io::read_input_file(big, "model file").size(), io::kMaxInputFileBytes);  // the bound itself is fine
}

TEST(OutputFile, EveryFailedWriteIsAnErrorWithThePath) {
  const std::string dir = scratch("out-dir");
  ::mkdir(dir.c_str(), 0755);
  try {
    io::OutputFile f(dir);
    ADD_FAILURE() << "a directory opened for writing";
  } catch (const io::WriteError& e) {
    EXPECT_EQ(std::string(e.what()), "cannot write " + dir + ": it is a directory");
  }
  EXPECT_THROW(io::OutputFile(scratch("no/such/folder/x.csv")), io::WriteError);
  // /dev/full fails every write with ENOSPC, as a full disk does.
  io::OutputFile full("/dev/full");
  full << std::string(100000, 'x');
  try {
    full.close();
    ADD_FAILURE() << "a write to /dev/full was not detected";
  } catch (const io::WriteError& e) {
    EXPECT_NE(std::string(e.what()).find("No space left on device"), std::string::npos) << e.what();
  }
  const std::string ok = scratch("ok.txt");
  io::write_file(ok, "abc");
  std::ifstream in(ok);
  EXPECT_EQ(std::string((std::istreambuf_iterator<char>(in)), {}), "abc");
  // make_directories: a file in the way is an error, not silently ignored.
  EXPECT_THROW(io::make_directories(ok + "/sub"), io::WriteError);
  io::make_directories(scratch("made/a/b"));
  EXPECT_TRUE(exists(scratch("made/a/b")));
}

TEST(Json, MalformedUtf8IsReplacedSoTheFileStaysValid) {
  EXPECT_EQ(report::JsonWriter::escape("a\xff" "b"), "\"a\xef\xbf\xbd" "b\"");
  EXPECT_EQ(report::JsonWriter::escape("\xc3\xa9\n"), "\"\xc3\xa9\\n\"");
}

TEST(Gnuplot, InputTextNeverReachesGnuplotsShell) {
  // gnuplot runs a line that starts with '!' in a shell: a title with newlines
  // would start such a line. Every string is quoted with control characters removed.
  const std::string marker = scratch("gnuplot-injected");
  const std::string csv = scratch("series.csv");
  std::ofstream(csv) << "time_s,y\n0,1\n1,2\n";
  const std::string svg = scratch("plot.svg");
  const std::string evil = "t\n!touch " + marker + "\nset output '" + marker + "'\n`touch " + marker + "` @x '";
  report::write_timeseries_plot(svg, evil, csv, {{evil, {{2, evil}}, {}}}, report::ColumnAxis{evil});
  report::BodeSeries b;
  b.name = evil;
  b.append(1.0, {1.0, 0.0});
  b.append(10.0, {0.5, 0.1});
  report::write_bode_plot(svg, evil, {b});
  report::write_pole_zero_map(svg, evil, {{evil, {{-1.0, 2.0}}, false}});
  EXPECT_FALSE(exists(marker));
  struct stat st {};
  ASSERT_EQ(::stat(svg.c_str(), &st), 0);
  EXPECT_GT(st.st_size, 1000);
}

TEST(Gnuplot, MissingFolderAndEmptyColumnsAreHandled) {
  const std::string csv = scratch("nan.csv");
  std::ofstream(csv) << "x,a,b\n1,NaN,2\n2,NaN,3\n";
  // An all-NaN column (a sweep in which no mesh opened) is an empty legend entry, not a gnuplot failure.
  const std::string svg = scratch("nan.svg");
  report::write_timeseries_plot(svg, "t", csv, {{"a", {{2, "a"}}, {}}, {"b", {{3, "b"}, {2, "a"}}, {}}}, report::ColumnAxis{"x", false, true, 1.0, 2.0});
  std::ifstream in(svg);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(text.find("a (no data)"), std::string::npos);
  try {
    report::write_timeseries_plot(scratch("nowhere/x.svg"), "t", csv, {{"b", {{3, "b"}}, {}}});
    ADD_FAILURE() << "a plot into a missing folder was not refused";
  } catch (const report::PlotError& e) {
    EXPECT_NE(std::string(e.what()).find("nowhere/x.svg"), std::string::npos) << e.what();
  }
}

namespace {
std::string slurp(const std::string& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}
/// Names in `dir` that start with '.' and hold ".tmp-" (an OutputFile's temporaries).
int temporaries_in(const std::string& dir) {
  int n = 0;
  if (DIR* d = ::opendir(dir.c_str())) {
    while (const dirent* e = ::readdir(d)) n += std::string(e->d_name).find(".tmp-") != std::string::npos;
    ::closedir(d);
  }
  return n;
}
}  // namespace

// Issue 19: a write never lands through a planted link, never leaves half a file at
// its name, and the old file stays whole until the new one is complete.
TEST(OutputFile, NeverThroughALinkAndNeverHalfWritten) {
  const std::string dir = scratch("atomic");
  io::make_directories(dir);
  const std::string victim = dir + "/victim.txt", link = dir + "/results.csv";
  io::write_file(victim, "precious\n");
  ASSERT_EQ(::symlink("victim.txt", link.c_str()), 0);
  try {
    io::OutputFile f(link);
    ADD_FAILURE() << "a symbolic link was opened for writing";
  } catch (const io::WriteError& e) {
    EXPECT_NE(std::string(e.what()).find("symbolic link"), std::string::npos) << e.what();
  }
  EXPECT_THROW(io::write_file(link, "x"), io::WriteError);
  EXPECT_EQ(slurp(victim), "precious\n");
  // a dangling link is refused too (it would create its target)
  const std::string dangling = dir + "/dangling.svg";
  ASSERT_EQ(::symlink("elsewhere.svg", dangling.c_str()), 0);
  EXPECT_THROW(io::write_file(dangling, "x"), io::WriteError);
  EXPECT_FALSE(exists(dir + "/elsewhere.svg"));
  // Atomic: the old text until close(), then the new text whole
  const std::string f = dir + "/table.csv";
  io::write_file(f, "old\n");
  {
    io::OutputFile out(f);
    out << std::string(200000, 'n');
    out.flush();
    EXPECT_EQ(slurp(f), "old\n");
    out.close();
  }
  EXPECT_EQ(slurp(f).size(), 200000u);
  // a file given up (an exception before close) leaves the old one and no temporary
  io::write_file(f, "old\n");
  try {
    io::OutputFile out(f);
    out << "half";
    throw std::runtime_error("the run failed");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(slurp(f), "old\n");
  // publish(): the kept part appears whole, later rows are appended to it
  {
    io::OutputFile out(f);
    out << "header\nkept\n";
    out.publish();
    EXPECT_EQ(slurp(f), "header\nkept\n");
    out << "new\n";
    out.close();
  }
  EXPECT_EQ(slurp(f), "header\nkept\nnew\n");
  // Streaming: at its name from the start
  {
    io::OutputFile out(dir + "/series.csv", io::OutputFile::Mode::Streaming);
    out << "t\n";
    out.flush();
    EXPECT_EQ(slurp(dir + "/series.csv"), "t\n");
    out.close();
  }
  EXPECT_EQ(temporaries_in(dir), 0);
  // a device is written directly (no temporary beside /dev/null), through a link too
  io::write_file("/dev/null", "discarded");
  const std::string devlink = dir + "/null-link";
  ASSERT_EQ(::symlink("/dev/null", devlink.c_str()), 0);
  io::write_file(devlink, "discarded");
  EXPECT_EQ(temporaries_in("/dev"), 0);
}

// Issue 19: the tables of lsim and of a scenario's kind: table. A first row is a
// header only when none of its fields is a number; NUL bytes, a third column and
// non-finite values are errors naming the line.
TEST(TimeValueTable, HeaderOnlyWhenNoNumberAndEveryRowChecked) {
  auto parse = [](const std::string& text) { return io::parse_time_value_table(text, "t.csv", 100); };
  auto line_of = [&](const std::string& text) {
    try {
      parse(text);
    } catch (const input::InputError& e) {
      EXPECT_EQ(e.file(), "t.csv");
      return e.line();
    }
    return -1;
  };
  EXPECT_EQ(parse("time_s,value\n0,1\n1,2\n").t.size(), 2u);
  EXPECT_EQ(parse(" 0,1\n1,2\n").t.size(), 2u);  // a leading space: data, not a header
  EXPECT_EQ(parse("# comment\n\n0,1\r\n1,2\r\n").v, (std::vector<double>{1, 2}));
  EXPECT_EQ(line_of("nan,1\n1,2\n"), 1);  // a first row of numbers is data: nan is refused, not dropped
  EXPECT_EQ(line_of("inf,0\n1,2\n"), 1);
  EXPECT_EQ(line_of("0,nan\n1,2\n"), 1);
  EXPECT_EQ(line_of("t,v\n0,1,junk\n"), 2);  // a third column
  EXPECT_EQ(line_of("t,v\n0,1\n1\n"), 3);    // one column
  EXPECT_EQ(line_of(std::string("t,v\n0,1\n1,2\0", 13) + "\n"), 3);  // a NUL byte
  EXPECT_EQ(line_of("t,v\n0,garbage\n"), 2);
  EXPECT_EQ(line_of("0,1\n0,2\n"), 2);  // times must increase
  std::string many = "t,v\n";
  for (int i = 0; i <= 100; ++i) many += std::to_string(i) + ",0\n";
  EXPECT_EQ(line_of(many), 102);  // the 101st row is over the limit of 100
}

// Issue 19: study.json read back without recursion, strictly.
TEST(JsonReader, TopLevelFieldsStrictAndBounded) {
  const auto f = report::read_json_object("{\n  \"a\": \"x\\ny\\u00e9\",\n  \"n\": 12,\n  \"k\": [\"p\", \"q,r\"],\n  \"o\": {\"z\": [1, {\"w\": 2}]}\n}\n");
  EXPECT_EQ(f.at("a").text, "x\ny\xc3\xa9");
  EXPECT_EQ(f.at("n").kind, report::JsonField::Kind::Number);
  EXPECT_EQ(f.at("n").text, "12");
  EXPECT_EQ(f.at("k").elements, (std::vector<std::string>{"\"p\"", "\"q,r\""}));
  EXPECT_EQ(f.at("o").kind, report::JsonField::Kind::Object);
  EXPECT_EQ(f.at("n").line, 3);
  auto line_of = [](const std::string& text) {
    try {
      report::read_json_object(text);
    } catch (const report::JsonSyntaxError& e) {
      return e.line();
    }
    return -1;
  };
  EXPECT_EQ(line_of("{\"a\": 1,\n\"a\": 2}"), 2);  // a field twice
  EXPECT_EQ(line_of("{\"a\": 1} x"), 1);
  EXPECT_EQ(line_of("{\"a\": \"\\q\"}"), 1);
  EXPECT_EQ(line_of("{\"a\": [1, 2}"), 1);
  EXPECT_EQ(line_of(""), 1);
  // a million levels of nesting: an error or a value, never a stack overflow
  const std::string deep = "{\"a\": " + std::string(1000000, '[') + std::string(1000000, ']') + "}";
  EXPECT_EQ(report::read_json_object(deep).at("a").kind, report::JsonField::Kind::Array);
  EXPECT_GT(line_of("{\"a\": " + std::string(1000000, '[') + "}"), 0);
}

// Issue 19: gnuplot takes a name starting with '|' (set output) or '<' (a data
// file) as a command. Every name reaches it as an absolute path.
TEST(Gnuplot, PipeNamesAreFilesNotCommands) {
  const std::string dir = scratch("pipes");
  io::make_directories(dir);
  char old[4096];
  ASSERT_NE(::getcwd(old, sizeof old), nullptr);
  ASSERT_EQ(::chdir(dir.c_str()), 0);
  const std::string csv = "<touch PWNED_DATA #.csv";
  std::ofstream(csv) << "time_s,y\n0,1\n1,2\n";
  report::write_timeseries_plot("|touch PWNED_OUT #.svg", "t", csv, {{"y", {{2, "y"}}, {}}});
  report::BodeSeries b;
  b.name = "b";
  b.append(1.0, {1.0, 0.0});
  b.append(10.0, {0.5, 0.1});
  report::write_bode_plot("|touch PWNED_BODE #.svg", "t", {b});
  report::write_pole_zero_map("|touch PWNED_PZ #.png", "t", {{"p", {{-1.0, 2.0}}, false}});
  const bool out = exists("PWNED_OUT"), data = exists("PWNED_DATA"), bode = exists("PWNED_BODE"), pz = exists("PWNED_PZ");
  const bool wrote = exists("|touch PWNED_OUT #.svg") && exists("|touch PWNED_PZ #.png");
  ASSERT_EQ(::chdir(old), 0);
  EXPECT_FALSE(out || data || bode || pz);
  EXPECT_TRUE(wrote);  // the plots are files with those odd names
}

// antservo study (studies/study.hpp): the grid's case order, the table the same for
// any --jobs, by shards merged and after a resume; a failed case is a row with its
// reason; bad study files are clear errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "input/yaml_util.hpp"
#include "studies/study.hpp"
#include "studies/study_report.hpp"

using namespace antservo;
namespace fs = std::filesystem;

namespace {

std::string dir_for(const std::string& name) {
  const std::string d = std::string(ANTSERVO_BINARY_DIR) + "/study-" + name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

/// A study beside a short copy of a shipped scenario (a 3 s wind ramp).
std::string write_study(const std::string& dir, const std::string& body) {
  std::ofstream(dir + "/scenario.yaml") << "name: ramp\nmodel: dsn70m-azimuth\n"
                                           "units: {angle: deg, rate: deg/s, torque: N-m, pressure: psi, time: s}\n"
                                           "machine: {orifice: sqrt, backlash: true, clearance_motor_rad: 0.02, "
                                           "countertorque_pressure: 1000, position_loop: {kp: 1.0}}\n"
                                           "command: {kind: slew, time: 0.0, distance: 0.0, max_rate: 0.25, max_accel: 0.2}\n"
                                           "wind: {kind: ramp, time: 0.5, rate: 1.0e6, max: 3.0e6}\n"
                                           "duration: 3\noutput_interval: 0.05\n";
  std::ofstream(dir + "/study.yaml") << "scenario: scenario.yaml\n" << body;
  return dir + "/study.yaml";
}

std::vector<std::vector<std::string>> table(const std::string& path, bool drop_wall = true) {
  std::ifstream f(path);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  std::vector<bool> keep;
  while (std::getline(f, line)) {
    std::vector<std::string> cells;
    std::string cell;
    bool quoted = false;
    for (char c : line) {
      if (c == '"') quoted = !quoted;
      else if (c == ',' && !quoted) {
        cells.push_back(cell);
        cell.clear();
      } else cell += c;
    }
    cells.push_back(cell);
    if (keep.empty())
      for (const auto& h : cells) keep.push_back(!drop_wall || h.find("wall") == std::string::npos);
    std::vector<std::string> kept;
    for (std::size_t i = 0; i < cells.size() && i < keep.size(); ++i)
      if (keep[i]) kept.push_back(cells[i]);
    rows.push_back(kept);
  }
  return rows;
}

studies::StudyOptions options(const std::string& out, int jobs) {
  studies::StudyOptions o;
  o.out = out;
  o.jobs = jobs;
  return o;
}

}  // namespace

TEST(Study, GridIsTheProductWithTheLastKeyFastest) {
  const std::string d = dir_for("grid");
  const auto spec = studies::load_study(write_study(d, "grid:\n  machine.countertorque_pressure: [250, 1000]\n"
                                                      "  damping: {from: 0.001, to: 0.1, count: 3, spacing: log}\n"));
  ASSERT_EQ(spec.cases.size(), 6u);
  EXPECT_EQ(spec.keys, (std::vector<std::string>{"machine.countertorque_pressure", "damping"}));
  EXPECT_EQ(spec.cases[0], (std::vector<std::string>{"250", "0.001"}));
  EXPECT_EQ(spec.cases[1], (std::vector<std::string>{"250", "0.01"}));  // log spacing: the geometric mean, to rounding
  EXPECT_EQ(spec.cases[2], (std::vector<std::string>{"250", "0.1"}));
  EXPECT_EQ(spec.cases[3], (std::vector<std::string>{"1000", "0.001"}));
  const auto header = studies::results_header(spec);
  EXPECT_EQ(header[0], "case");
  EXPECT_EQ(header[1], "machine.countertorque_pressure");
  EXPECT_EQ(header[3], "completed");
  EXPECT_EQ(header[4], "reason");
  EXPECT_EQ(header.back(), "wall_time_s");
  EXPECT_NE(std::find(header.begin(), header.end(), "hydraulics.min_pressure_psia"), header.end());
  EXPECT_NE(std::find(header.begin(), header.end(), "slew.overshoot_mdeg"), header.end());
}

TEST(Study, SameTableForAnyJobsBySharedAndMergedAndAfterAResume) {
  const std::string d = dir_for("same");
  const auto spec = studies::load_study(write_study(d, "grid:\n  machine.countertorque_pressure: [250, 500, 1000]\n"
                                                      "  machine.clearance_motor_rad: [0.01, 0.02]\n"));
  const auto one = studies::run_study(spec, options(d + "/j1", 1));
  EXPECT_EQ(one.ran, 6);
  EXPECT_EQ(one.failed, 0);
  studies::run_study(spec, options(d + "/j2", 2));
  const auto t1 = table(d + "/j1/results.csv");
  ASSERT_EQ(t1.size(), 7u);
  EXPECT_EQ(t1, table(d + "/j2/results.csv"));
  // shards 1/3..3/3 merged
  std::vector<std::string> shards;
  for (int k = 1; k <= 3; ++k) {
    auto o = options(d + "/s" + std::to_string(k), 2);
    o.shard = k;
    o.shards = 3;
    const auto r = studies::run_study(spec, o);
    EXPECT_EQ(r.cases, 2);
    shards.push_back(o.out);
  }
  studies::merge_studies(shards, d + "/merged");
  EXPECT_EQ(t1, table(d + "/merged/results.csv"));
  std::ifstream a(d + "/j1/study.json"), b(d + "/merged/study.json");
  std::stringstream sa, sb;
  sa << a.rdbuf();
  sb << b.rdbuf();
  EXPECT_EQ(sa.str(), sb.str());
  // a missing shard is an error naming the cases without a row
  try {
    studies::merge_studies({shards[0], shards[1]}, d + "/partial");
    ADD_FAILURE() << "merge of two of three shards";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("2 of 6 cases have no row (2, 5)"), std::string::npos) << e.what();
  }
  // resume from the first two rows and a third cut short (a kill mid-write)
  const std::string rd = d + "/resume";
  fs::create_directories(rd);
  {
    std::ifstream in(d + "/j1/results.csv");
    std::ofstream out(rd + "/results.csv");
    std::string line;
    for (int i = 0; i < 3 && std::getline(in, line); ++i) out << line << '\n';
    std::getline(in, line);
    out << line.substr(0, 10);  // no newline: dropped on resume
  }
  fs::copy_file(d + "/j1/study.json", rd + "/study.json");  // the folder's description, as the run wrote it
  auto ro = options(rd, 2);
  ro.resume = true;
  const auto r = studies::run_study(spec, ro);
  EXPECT_EQ(r.skipped, 2);
  EXPECT_EQ(r.ran, 4);
  EXPECT_EQ(t1, table(rd + "/results.csv"));
}

TEST(Study, AFailedCaseIsARowWithItsReasonAndTheRestRun) {
  const std::string d = dir_for("fail");
  // 3000 psi of countertorque exceeds the supply over return (2250 psi): that case's
  // scenario is rejected; its neighbours run
  const auto spec = studies::load_study(write_study(d, "cases:\n  - {machine.countertorque_pressure: 500}\n"
                                                      "  - {machine.countertorque_pressure: 3000}\n"
                                                      "  - {machine.countertorque_pressure: 1000}\n"));
  const auto r = studies::run_study(spec, options(d + "/out", 2));
  EXPECT_EQ(r.ran, 3);
  EXPECT_EQ(r.failed, 1);
  const auto t = table(d + "/out/results.csv");
  ASSERT_EQ(t.size(), 4u);
  EXPECT_EQ(t[1][2], "1");
  EXPECT_EQ(t[2][2], "0");
  EXPECT_NE(t[2][3].find("countertorque_pressure"), std::string::npos) << t[2][3];
  EXPECT_EQ(t[3][2], "1");
  EXPECT_EQ(t[2][5], "");  // no summary for a case that never ran
}

TEST(Study, BadStudyFilesAreClearErrors) {
  struct Case {
    std::string body, part;
  };
  const std::vector<Case> cases = {
      {"grid:\n  damping: {from: 0.1, to: 0.2, count: 100000000000}\n", "grid.damping.count"},
      {"grid:\n  a: [1, 2]\ncases: [{a: 1}]\n", "either grid or cases"},
      {"grid:\n  damping: []\n", "at least one value"},
      {"grid:\n  damping: {from: 0, to: 0.2, count: 3, spacing: log}\n", "positive from and to"},
      {"cases:\n  - {damping: 0.01}\n  - {machine.countertorque_pressure: 500}\n", "missing key"},
      {"kind: envelope\ngrid:\n  damping: [0.01]\n", "has its own block"},
      {"grid:\n  machine.countertorqe_pressure: [250]\n", "countertorqe_pressure"},
      {"grid:\n  d1: {from: 0, to: 1, count: 10000}\n  d2: {from: 0, to: 1, count: 10000}\n  d3: {from: 0, to: 1, count: 2}\n",
       "at most 100000 cases"},
      {"bogus: 1\ngrid:\n  damping: [0.01]\n", "bogus"},
      // the slew study's rate search (issue 20)
      {"grid:\n  damping: [0.01]\nsearch: {from: 0.1, to: 0.3}\n", "belongs to a kind: slew study"},
      {"kind: slew\ngrid:\n  command.max_rate: [0.2]\nsearch: {from: 0.1, to: 0.3}\n", "also a grid key"},
      {"kind: slew\ngrid:\n  damping: [0.01]\nsearch: {from: 0.3, to: 0.1}\n", "search.to"},
      {"kind: slew\ngrid:\n  damping: [0.01]\nsearch: {to: 0.3}\n", "search.from"},
      {"kind: slew\ngrid:\n  damping: [0.01]\nsearch: {from: 0.1, to: 0.3, tolerance: 0.9}\n", "search.tolerance"},
      {"kind: slew\ngrid:\n  damping: [0.01]\nsearch: {key: command.max_rat, from: 0.1, to: 0.3}\n", "max_rat"},
      {"kind: slew\ngrid:\n  damping: [0.01]\nsearch: {from: 0.1, to: 0.3, step: 2}\n", "step"},
  };
  for (const auto& c : cases) {
    const std::string d = dir_for("bad");
    try {
      studies::load_study(write_study(d, c.body));
      ADD_FAILURE() << "accepted: " << c.body;
    } catch (const input::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(c.part), std::string::npos) << c.body << " -> " << e.what();
    }
  }
}

TEST(Study, TheTableCarriesWhereEachRunStartedAndItsWarnings) {
  // Issue 20: the study's columns carry summary.json's initial.mode and its warnings
  // (joined with "; "): a case whose trajectory is beyond the loop's acceleration
  // limit says so, the one within it has an empty cell.
  const std::string d = dir_for("warnings");
  std::ofstream(d + "/scenario.yaml") << "name: slew\nmodel: dsn70m-elevation\n"
                                         "units: {angle: deg, rate: deg/s, torque: N-m, pressure: psi, time: s}\n"
                                         "machine: {friction: false, position_loop: {type: p, kp: 1.0, rate_limit: 0.23, accel_limit: 0.2}}\n"
                                         "command: {kind: slew, time: 0.5, distance: 0.1, max_rate: 0.2, max_accel: 0.15}\n"
                                         "duration: 2\noutput_interval: 0.05\n";
  std::ofstream(d + "/study.yaml") << "scenario: scenario.yaml\ngrid:\n  machine.position_loop.accel_limit: [0.1, 0.2]\n";
  const studies::StudySpec spec = studies::load_study(d + "/study.yaml");
  studies::StudyOptions o;
  o.out = d + "/out";
  o.jobs = 1;
  studies::run_study(spec, o);
  const studies::StudyTable t = studies::read_study_table(o.out);
  ASSERT_EQ(t.rows.size(), 2u);
  const int mode = t.column("initial.mode"), warn = t.column("warnings");
  ASSERT_GE(mode, 0);
  ASSERT_GE(warn, 0);
  EXPECT_EQ(t.rows[0][static_cast<std::size_t>(mode)], "trim");
  EXPECT_NE(t.rows[0][static_cast<std::size_t>(warn)].find("acceleration"), std::string::npos) << t.rows[0][static_cast<std::size_t>(warn)];
  EXPECT_EQ(t.rows[1][static_cast<std::size_t>(warn)], "");
  EXPECT_EQ(t.number(0, "warnings_count"), 1.0);
}

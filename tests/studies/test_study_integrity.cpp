// Issue 19: a study folder cannot lie. --resume and merge keep only rows that belong
// to this study (study.json's definition digest, every row checked), interrupted and
// failed cases run again, a resumed table ends in case order, two shards cannot
// share a folder, and the folder's files are read as bounded regular files only.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <functional>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "io/output_file.hpp"
#include "input/yaml_util.hpp"
#include "studies/study.hpp"

using namespace antservo;
namespace fs = std::filesystem;

namespace {

std::string dir_for(const std::string& name) {
  const std::string d = std::string(ANTSERVO_BINARY_DIR) + "/study-integrity-" + name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

const char* const kScenario =
    "name: ramp\nmodel: MODEL\n"
    "units: {angle: deg, rate: deg/s, torque: N-m, pressure: psi, time: s}\n"
    "machine: {orifice: sqrt, backlash: true, clearance_motor_rad: 0.02, countertorque_pressure: 1000, position_loop: {kp: 1.0}}\n"
    "command: {kind: slew, time: 0.0, distance: 0.0, max_rate: 0.25, max_accel: 0.2}\n"
    "wind: {kind: ramp, time: 0.5, rate: 1.0e6, max: 3.0e6}\n"
    "duration: 3\noutput_interval: 0.05\n";

std::string scenario_text(const std::string& model = "dsn70m-azimuth") {
  std::string s = kScenario;
  s.replace(s.find("MODEL"), 5, model);
  return s;
}

std::string write_study(const std::string& dir, const std::string& body, const std::string& scenario = scenario_text()) {
  std::ofstream(dir + "/scenario.yaml") << scenario;
  std::ofstream(dir + "/study.yaml") << "scenario: scenario.yaml\n" << body;
  return dir + "/study.yaml";
}

std::string slurp(const std::string& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

/// The table without its last column (wall_time_s, the one that differs between runs).
std::string without_wall_time(const std::string& text) {
  std::istringstream in(text);
  std::string out, line;
  while (std::getline(in, line)) out += line.substr(0, line.rfind(',')) + "\n";
  return out;
}

studies::StudyOptions options(const std::string& out, int jobs = 2) {
  studies::StudyOptions o;
  o.out = out;
  o.jobs = jobs;
  return o;
}

/// The InputError of a resume of `spec` into `out`; what() is "" when there is none.
input::InputError resume_error(const studies::StudySpec& spec, const std::string& out) {
  auto o = options(out);
  o.resume = true;
  try {
    studies::run_study(spec, o);
  } catch (const input::InputError& e) {
    return e;
  }
  return input::InputError("", 0, "", "");
}

}  // namespace

TEST(StudyIntegrity, ResumeRefusesTheRowsOfAnotherStudyNamingWhatChanged) {
  const std::string d = dir_for("changed");
  // the model as a file beside the scenario, so that editing it is a change
  fs::copy_file(std::string(ANTSERVO_SOURCE_DIR) + "/models/dsn70m-azimuth.yaml", d + "/model.yaml");
  const std::string body = "grid:\n  machine.countertorque_pressure: [500, 1000]\n";
  const auto spec = studies::load_study(write_study(d, body, scenario_text("model.yaml")));
  studies::run_study(spec, options(d + "/out"));
  const std::string table = slurp(d + "/out/results.csv"), json = slurp(d + "/out/study.json");
  struct Change {
    std::string what;  // the words the message uses
    std::function<studies::StudySpec()> make;
  };
  const std::vector<Change> changes = {
      {"the cases", [&] { return studies::load_study(write_study(d, "grid:\n  machine.countertorque_pressure: [600, 1000]\n", scenario_text("model.yaml"))); }},
      {"the overrides", [&] { return studies::load_study(write_study(d, body + "set: {duration: 2}\n", scenario_text("model.yaml"))); }},
      {"the overrides", [&] {
         write_study(d, body, scenario_text("model.yaml"));
         return studies::load_study(d + "/study.yaml", {{"machine.clearance_motor_rad", "0.01"}});
       }},
      {"the scenario file", [&] { return studies::load_study(write_study(d, body, scenario_text("model.yaml") + "# edited\n")); }},
      {"the model file", [&] {
         std::ofstream(d + "/model.yaml", std::ios::app) << "# edited\n";
         return studies::load_study(write_study(d, body, scenario_text("model.yaml")));
       }},
  };
  for (const auto& c : changes) {
    const input::InputError e = resume_error(c.make(), d + "/out");
    EXPECT_EQ(e.file(), d + "/out/study.json") << c.what;
    EXPECT_EQ(e.key(), "definition_sha256") << c.what;
    EXPECT_NE(std::string(e.what()).find(c.what), std::string::npos) << e.what();
    // nothing of the folder changed
    EXPECT_EQ(slurp(d + "/out/results.csv"), table) << c.what;
    EXPECT_EQ(slurp(d + "/out/study.json"), json) << c.what;
  }
  // a table with no study.json beside it cannot be resumed
  fs::remove(d + "/out/study.json");
  EXPECT_NE(std::string(resume_error(spec, d + "/out").what()).find("no study.json"), std::string::npos);
}

TEST(StudyIntegrity, AnInterruptedCaseHasNoRowAndTheResumeRunsIt) {
  const std::string d = dir_for("interrupted");
  // case 0 ends in 0.5 s of simulated time; case 1 (60 s) is running when case 0's
  // completion sets the stop flag, as a SIGTERM from Slurm would
  const auto spec = studies::load_study(write_study(d, "grid:\n  duration: [0.5, 60]\n"));
  std::atomic<bool> stop{false};
  auto o = options(d + "/out", 2);
  o.stop = &stop;
  o.progress = [&](long, long, long k, bool) {
    if (k == 0) stop = true;
  };
  const auto r = studies::run_study(spec, o);
  EXPECT_TRUE(r.interrupted);
  EXPECT_EQ(r.failed, 0);  // the stop is the user's, not the case's
  const std::string t = slurp(d + "/out/results.csv");
  EXPECT_EQ(std::count(t.begin(), t.end(), '\n'), 2) << t;  // the header and case 0
  EXPECT_EQ(t.find("interrupted"), std::string::npos);
  auto ro = options(d + "/out", 2);
  ro.resume = true;
  const auto rr = studies::run_study(spec, ro);
  EXPECT_EQ(rr.skipped, 1);
  EXPECT_EQ(rr.ran, 1);
  EXPECT_FALSE(rr.interrupted);
  const std::string whole = slurp(d + "/out/results.csv");
  EXPECT_EQ(std::count(whole.begin(), whole.end(), '\n'), 3);
  EXPECT_NE(whole.find("\n1,60,1,"), std::string::npos) << whole;  // case 1 completed
}

TEST(StudyIntegrity, FailedCasesRunAgainUnlessKeptAndCountInTheExitStatus) {
  const std::string d = dir_for("failed");
  // 3000 psi of countertorque exceeds the supply over return: that case fails each time
  const auto spec = studies::load_study(write_study(d, "cases:\n  - {machine.countertorque_pressure: 500}\n"
                                                      "  - {machine.countertorque_pressure: 3000}\n"
                                                      "  - {machine.countertorque_pressure: 1000}\n"));
  studies::run_study(spec, options(d + "/out"));
  auto ro = options(d + "/out");
  ro.resume = true;
  const auto again = studies::run_study(spec, ro);
  EXPECT_EQ(again.ran, 1);  // the failed case, again
  EXPECT_EQ(again.skipped, 2);
  EXPECT_EQ(again.failed, 1);
  ro.keep_failed = true;
  const auto kept = studies::run_study(spec, ro);
  EXPECT_EQ(kept.ran, 0);
  EXPECT_EQ(kept.skipped, 3);
  EXPECT_EQ(kept.kept_failed, 1);
  EXPECT_EQ(kept.failed, 1);  // a kept failure still fails the study
}

TEST(StudyIntegrity, AResumedTableEndsInCaseOrder) {
  const std::string d = dir_for("order");
  const auto spec = studies::load_study(write_study(d, "grid:\n  machine.countertorque_pressure: [250, 500, 1000]\n"));
  studies::run_study(spec, options(d + "/whole"));
  const std::string whole = slurp(d + "/whole/results.csv");
  // rows written 2, 1 and case 0 marked failed: case 0 runs again, the table is sorted
  std::istringstream in(whole);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  ASSERT_EQ(lines.size(), 4u);
  std::string failed0 = lines[1];
  failed0.replace(failed0.find(",1,"), 3, ",0,");  // case,key,completed: completed 0
  fs::create_directories(d + "/out");
  fs::copy_file(d + "/whole/study.json", d + "/out/study.json");
  std::ofstream(d + "/out/results.csv") << lines[0] << "\n" << lines[3] << "\n" << failed0 << "\n" << lines[2] << "\n";
  auto ro = options(d + "/out");
  ro.resume = true;
  const auto r = studies::run_study(spec, ro);
  EXPECT_EQ(r.ran, 1);
  EXPECT_EQ(without_wall_time(slurp(d + "/out/results.csv")), without_wall_time(whole));
}

TEST(StudyIntegrity, DamagedTablesAreErrorsNamingFileLineAndColumn) {
  const std::string d = dir_for("damaged");
  const auto spec = studies::load_study(write_study(d, "grid:\n  machine.countertorque_pressure: [250, 500, 1000]\n"));
  studies::run_study(spec, options(d + "/whole"));
  const std::string whole = slurp(d + "/whole/results.csv");
  const std::string header = whole.substr(0, whole.find('\n') + 1);
  const std::string row0 = whole.substr(header.size(), whole.find('\n', header.size()) + 1 - header.size());
  struct Damage {
    std::string table, column;
    int line;
  };
  std::string wrong_value = row0;
  wrong_value.replace(wrong_value.rfind(',') + 1, std::string::npos, "x\n");  // wall_time_s: x
  std::string other_key = row0;
  other_key.replace(0, 5, "0,300");  // case 0 with P_ct 300 where the study has 250
  const std::vector<Damage> damages = {
      {header + "1\n", "", 2},                   // a row holding only a case number
      {header + "0,garbage\n", "", 2},           // a short row
      {header + "000" + row0, "case", 2},        // 0000: leading zeros
      {header + row0 + row0, "case", 3},         // twice
      {header + "3" + row0.substr(1), "case", 2},  // a case outside the study (3 cases: 0..2)
      {header + "x" + row0.substr(1), "case", 2},
      {header + wrong_value, "wall_time_s", 2},
      {header + other_key, "machine.countertorque_pressure", 2},
      {header + std::string(row0).replace(row0.find(",1,"), 3, ",7,"), "completed", 2},
      {"case,other\n" + row0, "", 1},            // another header
  };
  for (const auto& dmg : damages) {
    const std::string out = d + "/out";
    fs::remove_all(out);
    fs::create_directories(out);
    fs::copy_file(d + "/whole/study.json", out + "/study.json");
    std::ofstream(out + "/results.csv") << dmg.table;
    const input::InputError e = resume_error(spec, out);
    EXPECT_EQ(e.file(), out + "/results.csv") << dmg.table.substr(header.size(), 40);
    EXPECT_EQ(e.line(), dmg.line) << e.what();
    EXPECT_EQ(e.key(), dmg.column) << e.what();
    EXPECT_EQ(slurp(out + "/results.csv"), dmg.table);  // refused before anything is written
  }
}

TEST(StudyIntegrity, MergeChecksStudyJsonAndEveryRow) {
  const std::string d = dir_for("merge");
  const auto spec = studies::load_study(write_study(d, "grid:\n  machine.countertorque_pressure: [250, 500, 1000]\n"));
  std::vector<std::string> shards;
  for (int k = 1; k <= 2; ++k) {
    auto o = options(d + "/s" + std::to_string(k));
    o.shard = k;
    o.shards = 2;
    studies::run_study(spec, o);
    shards.push_back(o.out);
  }
  const std::string json = slurp(shards[0] + "/study.json");
  const std::size_t at = json.find("\"cases\": 3");
  ASSERT_NE(at, std::string::npos);
  auto merge_error = [&](const std::string& edited_json) {
    for (const auto& s : shards) std::ofstream(s + "/study.json") << edited_json;
    try {
      studies::merge_studies(shards, d + "/merged");
    } catch (const input::InputError& e) {
      return std::string(e.file()) + ": " + e.key() + ": " + e.what();
    }
    return std::string("(merged)");
  };
  for (const char* cases : {"\"cases\": \"x\"", "\"cases\": 999999999", "\"cases\": 0", "\"cases\": 1e20", "\"nocases\": 3"}) {
    std::string j = json;
    j.replace(at, std::string("\"cases\": 3").size(), cases);
    const std::string m = merge_error(j);
    EXPECT_NE(m.find("study.json: cases:"), std::string::npos) << cases << " -> " << m;
  }
  EXPECT_NE(merge_error("{\"a\": [[[").find("study.json"), std::string::npos);
  merge_error(json);
  // a row of a case outside the study, a short row
  const std::string t2 = slurp(shards[1] + "/results.csv");
  std::ofstream(shards[1] + "/results.csv") << t2 << "5" << t2.substr(t2.find('\n') + 2);
  EXPECT_NE(merge_error(json).find("results.csv: case:"), std::string::npos);
  std::ofstream(shards[1] + "/results.csv") << t2 << "1,500\n";
  EXPECT_NE(merge_error(json).find("expected"), std::string::npos);
  std::ofstream(shards[1] + "/results.csv") << t2;
  EXPECT_EQ(merge_error(json), "(merged)");
}

TEST(StudyIntegrity, TwoShardsCannotShareAFolder) {
  const std::string d = dir_for("shared");
  const auto spec = studies::load_study(write_study(d, "grid:\n  machine.countertorque_pressure: [250, 500, 1000]\n"));
  auto o1 = options(d + "/out");
  o1.shard = 1;
  o1.shards = 2;
  studies::run_study(spec, o1);
  const std::string rows = slurp(d + "/out/results.csv");
  auto o2 = o1;
  o2.shard = 2;
  EXPECT_THROW(studies::run_study(spec, o2), std::runtime_error);  // after shard 1, without --resume
  EXPECT_EQ(slurp(d + "/out/results.csv"), rows);                  // shard 1's rows are still there
  o2.resume = true;
  EXPECT_THROW(studies::run_study(spec, o2), input::InputError);  // "case 0 is not in shard 2/2"
  // at the same time: the folder's lock is held (here by the test)
  const int fd = ::open((d + "/out/.lock").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX), 0);
  try {
    studies::run_study(spec, o1);
    ADD_FAILURE() << "a study ran into a locked folder";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("another antservo study is writing into this folder"), std::string::npos) << e.what();
  }
  ::close(fd);
  EXPECT_EQ(slurp(d + "/out/results.csv"), rows);
}

TEST(StudyIntegrity, FolderFilesAreBoundedRegularFilesAndWritesNeverFollowLinks) {
  const std::string d = dir_for("files");
  const auto spec = studies::load_study(write_study(d, "grid:\n  machine.countertorque_pressure: [250, 500]\n"));
  studies::run_study(spec, options(d + "/out"));
  // a FIFO for results.csv: refused at once, never waited on
  fs::remove(d + "/out/results.csv");
  ASSERT_EQ(::mkfifo((d + "/out/results.csv").c_str(), 0644), 0);
  EXPECT_NE(std::string(resume_error(spec, d + "/out").what()).find("FIFO"), std::string::npos);
  fs::remove(d + "/out/results.csv");
  // study.json a link to /dev/zero: refused, not read for ever
  const std::string json = slurp(d + "/out/study.json");
  fs::remove(d + "/out/study.json");
  fs::create_symlink("/dev/zero", d + "/out/study.json");
  std::ofstream(d + "/out/results.csv") << "case\n";
  EXPECT_NE(std::string(resume_error(spec, d + "/out").what()).find("character device"), std::string::npos);
  try {
    studies::merge_studies({d + "/out"}, d + "/merged");
    ADD_FAILURE() << "merged a folder whose study.json is /dev/zero";
  } catch (const input::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("character device"), std::string::npos) << e.what();
  }
  // a planted link at results.csv is not written through
  fs::remove(d + "/out/study.json");
  fs::remove(d + "/out/results.csv");
  std::ofstream(d + "/victim.txt") << "precious\n";
  fs::create_symlink("../victim.txt", d + "/out/results.csv");
  EXPECT_THROW(studies::run_study(spec, options(d + "/out")), io::WriteError);
  EXPECT_EQ(slurp(d + "/victim.txt"), "precious\n");
}

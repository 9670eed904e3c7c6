// The command line against hostile and careless input (issue: input safety): no
// shell or path escape from input files, no silent wrong result, every write
// checked, every count bounded; each case exits with a clear message naming the
// file, the key or the option, and writes nothing it should not.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <filesystem>
#include <fstream>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "cli/cli_helpers.hpp"
#include "io/text.hpp"

namespace {

// A short scenario in the scratch folder (runs in about 0.05 s).
const std::string kScenario =
    "name: safety\n"
    "model: dsn70m-elevation\n"
    "units: {angle: deg, rate: deg/s, torque: N-m, pressure: psi, time: s}\n"
    "command: {kind: step, time: 0.01, value: 0.002}\n"
    "duration: 0.05\n"
    "output_interval: 0.01\n";

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}
bool exists(const std::string& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0;
}
std::string read(const std::string& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

}  // namespace

TEST(CliSafety, PlotScriptInjectionCreatesNoFile) {
  const std::string marker = tmp_dir() + "/injected-by-name";
  const std::string out = tmp_dir() + "/inject-out";
  // From the scenario file alone (simulate always plots), and from --set.
  const std::string sc = write_file("inject.yaml", replace(kScenario, "name: safety", "name: \"a\\n!touch " + marker + "\\n\""));
  CliRun r = run("simulate " + sc + " --out " + out);
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_TRUE(contains(r.out, "key 'name': the value has a control character (0x0a)")) << r.out;
  const std::string good = write_file("inject-good.yaml", kScenario);
  r = run("simulate " + good + " --out " + out + " --set 'name=\"a\\n!touch " + marker + "\\n\"'");
  EXPECT_EQ(r.code, 3) << r.out;
  // An --out or --plot path with a newline is refused before anything is written.
  r = run("simulate " + good + " --out \"$(printf 'x\\n!touch " + marker + "')\"");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(contains(r.out, "--out: the path has a control character")) << r.out;
  r = run("freqresp dsn70m-elevation --loop closed --plot \"$(printf 'x\\n!touch " + marker + "\\n.svg')\"");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_FALSE(exists(marker));
}

TEST(CliSafety, DefaultOutputFolderIsOneComponentUnderOut) {
  const std::string sc = write_file("traverse.yaml", kScenario);
  for (const char* name : {"../../../../tmp/antservo-escaped", "a/b", "..", ".", "-x"}) {
    const CliRun r = run("simulate " + sc + " --set 'name=" + std::string(name) + "'");
    EXPECT_EQ(r.code, 3) << name << r.out;
    EXPECT_TRUE(contains(r.out, "key 'name'")) << r.out;
  }
  EXPECT_FALSE(exists("/tmp/antservo-escaped"));
}

TEST(CliSafety, TablesStayInTheScenarioFolderAndAreNotEchoed) {
  for (const char* file : {"/etc/passwd", "../elsewhere.csv", "sub/../../x.csv", "data.txt"}) {
    const std::string sc = write_file("table.yaml", kScenario + "wind: {kind: table, file: " + std::string(file) + "}\n");
    const CliRun r = run("simulate " + sc + " --out " + tmp_dir() + "/table-out");
    EXPECT_EQ(r.code, 3) << file << r.out;
    EXPECT_TRUE(contains(r.out, "key 'wind.file'")) << r.out;
    EXPECT_FALSE(contains(r.out, "root:")) << r.out;
  }
  // A bad row names the file and line but does not print the line's content.
  write_file("secret.csv", "time_s,value\n0,0\nSECRET-TEXT\n");
  const std::string sc = write_file("table2.yaml", kScenario + "wind: {kind: table, file: secret.csv}\n");
  const CliRun r = run("simulate " + sc + " --out " + tmp_dir() + "/table-out");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_TRUE(contains(r.out, "secret.csv:3:")) << r.out;
  EXPECT_FALSE(contains(r.out, "SECRET-TEXT")) << r.out;
  // A position table's row errors point at the table's line, not line 1.
  write_file("pos.csv", "time_s,deg\n0,0\n1,x\n");
  const std::string ps = write_file("pos.yaml", replace(kScenario, "command: {kind: step, time: 0.01, value: 0.002}",
                                                       "machine: {position_loop: {kp: 1.0}}\ncommand: {kind: table, position: true, file: pos.csv}"));
  const CliRun p = run("simulate " + ps + " --out " + tmp_dir() + "/table-out");
  EXPECT_EQ(p.code, 3) << p.out;
  EXPECT_TRUE(contains(p.out, "pos.csv:3:")) << p.out;
  // And an error in the position table's own keys points at the command's line (it said line 1).
  const std::string pm = write_file("pos-missing.yaml", replace(ps.empty() ? "" : read(ps), "file: pos.csv", "file: missing.csv"));
  const CliRun m = run("simulate " + pm + " --out " + tmp_dir() + "/table-out");
  EXPECT_EQ(m.code, 3) << m.out;
  EXPECT_TRUE(contains(m.out, "pos-missing.yaml:5: key 'command.file'")) << m.out;
}

TEST(CliSafety, InputsMustBeRegularFiles) {
  const std::string fifo = tmp_dir() + "/model-fifo";
  ::mkfifo(fifo.c_str(), 0644);
  // `timeout` turns a hang into a failure of this test rather than of the suite.
  for (const std::string& path : {fifo, std::string("/dev/zero"), std::string("/dev/urandom"), tmp_dir()}) {
    const CliRun r = run("linear " + path);
    EXPECT_EQ(r.code, 3) << path << r.out;
    EXPECT_TRUE(contains(r.out, path + ": cannot read the model file: it is ")) << r.out;
    const CliRun s = run("simulate " + path);
    EXPECT_EQ(s.code, 3) << path << s.out;
  }
}

TEST(CliSafety, DuplicateKeysNameBothLines) {
  const std::string m = write_file("dup-model.yaml", read(std::string(ANTSERVO_SOURCE_DIR) + "/models/dsn64m-azimuth.yaml") + "J_B: 5\n");
  CliRun r = run("linear " + m);
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_TRUE(contains(r.out, "key 'J_B': duplicate key: also given at line")) << r.out;
  const std::string sc = write_file("dup.yaml", kScenario + "machine: {backlash: false, backlash: true}\n");
  r = run("simulate " + sc);
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_TRUE(contains(r.out, "dup.yaml:7: key 'machine.backlash': duplicate key: also given at line 7")) << r.out;
}

TEST(CliSafety, EveryWriteIsChecked) {
  // Standard output on a full device: exit 1 naming it, for every command that prints.
  for (const char* c : {"linear dsn70m-elevation", "freqresp dsn70m-elevation --loop closed", "validate",
                        "diagram dsn70m-elevation", "linear dsn70m-elevation --format json"}) {
    const CliRun r = run(std::string(c) + " >/dev/full");
    EXPECT_EQ(r.code, 1) << c << r.out;
    EXPECT_TRUE(contains(r.out, "cannot write standard output")) << c << r.out;
  }
  const std::string sc = write_file("writes.yaml", kScenario);
  // summary.json is a directory: exit 1, and the run never says "completed" or "written".
  const std::string out = tmp_dir() + "/writes-out";
  ::mkdir(out.c_str(), 0755);
  ::mkdir((out + "/summary.json").c_str(), 0755);
  CliRun r = run("simulate " + sc + " --out " + out);
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_TRUE(contains(r.out, "cannot write " + out + "/summary.json: it is a directory")) << r.out;
  EXPECT_FALSE(contains(r.stdout_text, "completed")) << r.out;
  EXPECT_FALSE(contains(r.stdout_text, "written")) << r.out;
  // A full disk under the CSV (a link to /dev/full fails every write with ENOSPC).
  const std::string full = tmp_dir() + "/full-out";
  ::mkdir(full.c_str(), 0755);
  ASSERT_EQ(::symlink("/dev/full", (full + "/timeseries.csv").c_str()), 0);
  r = run("simulate " + sc + " --out " + full);
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_TRUE(contains(r.out, "timeseries.csv: No space left on device")) << r.out;
  EXPECT_FALSE(contains(r.stdout_text, "completed")) << r.out;
  // The output folder cannot be made: a file stands in the way.
  r = run("simulate " + sc + " --out " + sc + "/sub");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_TRUE(contains(r.out, "exists and is not a folder")) << r.out;
  // A plot into a missing folder: exit 1 with the path, nothing dumped to the terminal.
  r = run("freqresp dsn70m-elevation --loop closed --format json --plot " + tmp_dir() + "/missing/bode.svg");
  EXPECT_EQ(r.code, 1) << r.out.substr(0, 300);
  EXPECT_FALSE(contains(r.out, "<svg")) << r.out.substr(0, 300);
}

TEST(CliSafety, CountsAreRangeCheckedNeverWrapped) {
  // 2^32 + 1 wraps to 1 in 32 bits.
  CliRun r = run("linear dsn70m-elevation --modes 4294967297");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(contains(r.out, "--modes expects an integer from 1 to 40, got '4294967297'")) << r.out;
  r = run("freqresp dsn70m-elevation --loop closed --omega 1:10:4294967298");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(contains(r.out, "--omega COUNT expects an integer from 2 to 1000000")) << r.out;
  r = run("freqresp dsn70m-elevation --loop closed --omega 1:inf:10");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_EQ(r.stdout_text, "");  // nothing printed before the error
  const std::string sc = write_file("counts.yaml", kScenario);
  r = run("sweep " + sc + " --vary damping=0:0.1:99999999999");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(contains(r.out, "--vary COUNT expects an integer from 2 to 1000")) << r.out;
  // a second --vary is a second grid key (the product), not silently ignored
  r = run("sweep " + sc + " --vary damping=0:0.1:2 --vary duration=0.02:0.04:2 --out " + tmp_dir() + "/sweep-2keys");
  EXPECT_EQ(r.code, 0) << r.out;
  {
    const std::string t = read(tmp_dir() + "/sweep-2keys/results.csv");
    EXPECT_EQ(t.rfind("case,damping,duration,completed,", 0), 0u) << t;
    EXPECT_TRUE(contains(t, "\n3,0.1,0.04,1,")) << t;  // the fourth case: both keys at their last value
  }
  r = run("simulate " + sc + " --set modes=4294967297");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_TRUE(contains(r.out, "key 'modes'")) << r.out;
}

TEST(CliSafety, NoSilentWrongResults) {
  const std::string sc = write_file("silent.yaml", kScenario);
  struct Case {
    std::string set, key;
  };
  for (const Case& c : std::vector<Case>{{"duration=1e30", "duration"},
                                         {"duration=1e15", "duration"},
                                         {"output_interval=1e9", "output_interval"},
                                         {"output_interval=1e-7", "output_interval"},
                                         {"machine.contact_damping_ratio=9.2e18", "machine.contact_damping_ratio"},
                                         {"machine.position_loop.rate_limit=-1", "machine.position_loop.rate_limit"},
                                         {"command.value=1e300", "command.value"},
                                         {"drive.bulk_modulus=1e-3", "drive.bulk_modulus"},
                                         {"tolerance=0.5", "tolerance"}}) {
    const CliRun r = run("simulate " + sc + " --out " + tmp_dir() + "/silent-out --set " + c.set);
    EXPECT_EQ(r.code, 3) << c.set << r.out;
    EXPECT_TRUE(contains(r.out, "key '" + c.key + "'")) << c.set << r.out;
    EXPECT_FALSE(contains(r.stdout_text, "completed")) << r.out;
  }
  // 1e6 s with 1e-3 s rows would be 1e9 rows: refused naming the limit.
  const CliRun rows = run("simulate " + sc + " --set duration=1e6 --set output_interval=1e-3");
  EXPECT_EQ(rows.code, 3) << rows.out;
  EXPECT_TRUE(contains(rows.out, "at most 1000000 output rows")) << rows.out;
}

TEST(CliSafety, ModelValuesOutOfRangeAreClearInputErrors) {
  // Each used to fail later (exit 1, no key) or hang; now exit 3 naming the key.
  struct Case {
    std::string command, key;
  };
  for (const Case& c : std::vector<Case>{
           {"linear dsn70m-elevation --set rate_loop.K_r_at_omega_m=1.8e308", "rate_loop.K_r_at_omega_m"},
           {"linear dsn70m-elevation --set rate_loop.K_r_at_omega_m=1.7e308", "rate_loop.K_r_at_omega_m"},
           {"linear dsn70m-elevation --set omega_G=1.8e308", "omega_G"},
           {"linear dsn70m-elevation --set omega_m=1.8e308", "omega_m"},
           {"linear dsn70m-elevation --set J_B=1e308", "J_B"},
           {"linear dsn70m-elevation --set rate_loop.K_r=0", "rate_loop.K_r"},
           {"freqresp dsn70m-elevation --loop closed --set 'mode_frequencies=[1e155,17.693,20.276,21.834,25.629]'", "mode_frequencies[0]"},
           {"freqresp dsn70m-elevation --loop closed --set 'mode_frequencies=[1e308,17.693,20.276,21.834,25.629]'", "mode_frequencies[0]"},
           {"linear dsn70m-elevation --set \"name=$(printf 'caf\\351')\"", "name"},
       }) {
    const CliRun r = run(c.command);
    EXPECT_EQ(r.code, 3) << c.command << r.out;
    EXPECT_TRUE(contains(r.out, "key '" + c.key + "'")) << c.command << r.out;
  }
}

TEST(CliSafety, SweepPlotWithAnEmptyColumnIsWritten) {
  // No run opens the backlash, so the first-opening column is empty: the chart is
  // still written (that panel says "no data") and the sweep exits 0.
  const std::string sc = write_file("sweep-nan.yaml", kScenario);
  const std::string out = tmp_dir() + "/sweep-nan";
  const CliRun r = run("sweep " + sc + " --vary damping=0:0.003:2 --out " + out);
  EXPECT_EQ(r.code, 0) << r.out;
  const std::string svg = read(out + "/study.svg");
  EXPECT_TRUE(contains(svg, "first backlash opening, s")) << r.out;
  EXPECT_TRUE(contains(svg, "no data")) << r.out;
}

TEST(CliDrive, DescribeAndTheSummarysDriveBlockGiveEveryNumberWithItsSource) {
  const std::string sc = write_file("drive.yaml", kScenario);
  const CliRun d = run("simulate " + sc + " --describe");
  EXPECT_EQ(d.code, 0) << d.out;
  for (const char* k : {"supply_pressure_psi", "line_volume_m3", "leakage_coefficient_m3_s_Pa", "valve_rated_flow_m3_s",
                        "motor_torque_at_supply_Nm", "axis_torque_at_supply_Nm", "max_acceleration_deg_s2", "valve_damping_share"})
    EXPECT_TRUE(contains(d.stdout_text, k)) << k << d.out;
  EXPECT_TRUE(contains(d.stdout_text, "Merritt")) << d.out;
  const std::string out = tmp_dir() + "/drive-out";
  const CliRun r = run("simulate " + sc + " --out " + out + " --set drive.valve_damping_share=0.5");
  ASSERT_EQ(r.code, 0) << r.out;
  const YAML::Node drive = YAML::Load(read(out + "/summary.json"))["drive"];
  EXPECT_DOUBLE_EQ(drive["valve_damping_share"]["value"].as<double>(), 0.5);
  EXPECT_EQ(drive["valve_damping_share"]["source"].as<std::string>(), "scenario (drive.valve_damping_share)");
  EXPECT_EQ(drive["leakage_coefficient_m3_s_Pa"]["source"].as<std::string>().rfind("derived: ", 0), 0u);
  // --describe states where the run starts (issue 20: the trim at t = 0): the time
  // series' first row, every column by name
  const CliRun ds = run("simulate " + sc + " --describe --set drive.valve_damping_share=0.5");
  ASSERT_EQ(ds.code, 0) << ds.out;
  EXPECT_TRUE(contains(ds.stdout_text, "start at t = 0 (initial: trim; trim converged")) << ds.out;
  {
    std::istringstream ts(read(out + "/timeseries.csv"));
    std::string header, first;
    std::getline(ts, header);
    std::getline(ts, first);
    const auto names = antservo::io::split_csv_line(header), values = antservo::io::split_csv_line(first);
    for (const char* col : {"mesh1_torque_Nm", "mesh3_torque_Nm", "P_A_psia", "encoder_error_mdeg", "valve_current_mA"}) {
      const std::size_t i = static_cast<std::size_t>(std::find(names.begin(), names.end(), col) - names.begin());
      ASSERT_LT(i, values.size()) << col;
      const std::size_t at = ds.stdout_text.find(std::string("  ") + col + " ");
      ASSERT_NE(at, std::string::npos) << col << ds.out;
      EXPECT_NEAR(std::strtod(ds.stdout_text.c_str() + at + 2 + std::strlen(col), nullptr), std::strtod(values[i].c_str(), nullptr),
                  1e-5 * std::max(1.0, std::abs(std::strtod(values[i].c_str(), nullptr))))
          << col;
    }
  }
  // hand check: V (P_S - P_R) = 3e-5 m^3/rad x 2250 psi = 465.4 N m at the motor shaft
  EXPECT_NEAR(drive["motor_torque_at_supply_Nm"]["value"].as<double>(), 3e-5 * 2250 * 6894.757293168361, 1e-9);
  const CliRun both = run("simulate " + sc + " --set drive.valve_damping_share=0.5 --set drive.operating_rate=0.004");
  EXPECT_EQ(both.code, 3) << both.out;
  EXPECT_TRUE(contains(both.out, "either as operating_rate or as valve_damping_share")) << both.out;
}

TEST(CliExports, LinearizeNamesItsStatesFromTheStateTable) {
  const std::string slow = std::string(ANTSERVO_SOURCE_DIR) + "/config/scenarios/linearize-70m-elevation-slow-slew.yaml";
  const CliRun j = run("linearize " + slow + " --format json");
  ASSERT_EQ(j.code, 0) << j.out;
  const YAML::Node n = YAML::Load(j.stdout_text);
  ASSERT_EQ(n["state_names"].size(), n["states"].as<std::size_t>());
  ASSERT_EQ(n["state_units"].size(), n["states"].as<std::size_t>());
  EXPECT_EQ(n["state_names"][0].as<std::string>(), "q bullgear");
  EXPECT_EQ(n["state_units"][0].as<std::string>(), "rad");
  // the model itself, with its operating point: A (n x n), B (command, wind), C, D; x0 the
  // state at the end, u0 the command there (0.004 deg/s = 0.004 pi/180 N_r motor rad/s,
  // N_r = 28700) and no wind
  const std::size_t ns = n["states"].as<std::size_t>();
  ASSERT_EQ(n["A"].size(), ns);
  EXPECT_EQ(n["A"][0].size(), ns);
  EXPECT_EQ(n["B"].size(), ns);
  EXPECT_EQ(n["B"][0].size(), 2u);
  EXPECT_EQ(n["C"].size(), 3u);
  EXPECT_EQ(n["D"].size(), 3u);
  EXPECT_EQ(n["x0"].size(), ns);
  EXPECT_NEAR(n["u0"][0].as<double>(), 0.004 * M_PI / 180.0 * 28700.0, 1e-9);
  EXPECT_EQ(n["u0"][1].as<double>(), 0.0);
  EXPECT_EQ(n["input_names"][0].as<std::string>(), "rate_command_motor_rad_s");
  EXPECT_EQ(n["output_names"][2].as<std::string>(), "autocollimator_rate_motor_rad_s");
  const CliRun o = run("linearize " + slow + " --format octave");
  ASSERT_EQ(o.code, 0) << o.out;
  for (const char* k : {"lin.StateName = {'q bullgear', 'q mode 1'", "lin.InputName = {'rate_command_motor_rad_s', 'wind_torque_motor_Nm'}",
                        "lin.x0 = [", "lin.u0 = [", "'OutputName', lin.OutputName", "B_wind = lin.B(:, 2)"})
    EXPECT_TRUE(contains(o.stdout_text, k)) << k;
}

namespace {
/// `antservo ARGS` run in `dir` (for the default output folders, relative to it).
CliRun run_in(const std::string& dir, const std::string& args) {
  const std::string cmd = "cd '" + dir + "' && " + std::string(ANTSERVO_EXE) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out, out};
}
}  // namespace

// Issue 19: output names that gnuplot would run as commands ('|' for set output, '<'
// for a data file), whatever command passes them on.
TEST(CliSafety, PipeNamesReachNoCommand) {
  const std::string dir = tmp_dir() + "/pipes";
  ::mkdir(dir.c_str(), 0755);
  std::ofstream(dir + "/s.yaml") << kScenario;
  for (const std::string& args : {std::string("linear dsn70m-elevation --plot '|touch PWNED #.svg'"),
                                  std::string("freqresp dsn70m-elevation --loop closed --plot '|touch PWNED #.png'"),
                                  std::string("simulate s.yaml --out '<touch PWNED #'"),
                                  std::string("simulate s.yaml --out '|touch PWNED #'")}) {
    const CliRun r = run_in(dir, args);
    EXPECT_EQ(r.code, 0) << args << ": " << r.out;
    EXPECT_FALSE(exists(dir + "/PWNED")) << args;
  }
  EXPECT_TRUE(exists(dir + "/|touch PWNED #.svg"));  // a file with that odd name
}

// Issue 19: a study file named "...yaml" or "..yaml" writes inside out/, never beside
// or above it.
TEST(CliSafety, StudyDefaultFolderStaysInsideOut) {
  const std::string dir = tmp_dir() + "/dots";
  ::mkdir(dir.c_str(), 0755);
  std::ofstream(dir + "/s.yaml") << kScenario;
  for (const char* name : {"...yaml", "..yaml"}) {
    std::ofstream(dir + "/" + name) << "scenario: s.yaml\ngrid:\n  damping: [0.01]\n";
    const CliRun r = run_in(dir, std::string("study ") + name + " --jobs 1");
    EXPECT_EQ(r.code, 0) << r.out;
    // the stem ("..", ".") after "study": one folder inside out/
    EXPECT_TRUE(exists(dir + "/out/study" + std::filesystem::path(name).stem().string() + "/results.csv")) << r.out;
    EXPECT_FALSE(exists(dir + "/results.csv"));
    EXPECT_FALSE(exists(dir + "/out/results.csv"));
  }
}

// Issue 19: command-line values and input files that were taken leniently.
TEST(CliSafety, LenientValuesAndFilesAreRefused) {
  for (const char* shard : {"1x/2", "1.9/2", "+1/+2", "' 1/ 2'", "0/2", "3/2"}) {
    const CliRun r = run(std::string("study ") + ANTSERVO_SOURCE_DIR + "/config/studies/slew-70m-elevation.yaml --shard " + shard +
                         " --out " + tmp_dir() + "/never");
    EXPECT_EQ(r.code, 2) << shard << r.out;
    EXPECT_TRUE(contains(r.out, "--shard expects K/N")) << r.out;
  }
  const std::string sl = ANTSERVO_SOURCE_DIR + std::string("/config/studies/slew-70m-elevation.yaml");
  CliRun r = run("study " + sl + " --slurm --out " + tmp_dir() + "/never --partition 'debug --export=ALL'");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(contains(r.out, "--partition expects a Slurm partition name")) << r.out;
  // validate --data: the one integer that wrapped, a FIFO, /dev/zero
  std::string table = read(ANTSERVO_SOURCE_DIR + std::string("/validation/table6.yaml"));
  const std::size_t at = table.find("modes: 3");
  ASSERT_NE(at, std::string::npos);
  for (const char* modes : {"modes: 4294967299", "modes: -1", "modes: 0"}) {
    std::string t = table;
    t.replace(at, 8, modes);
    r = run("validate --quiet --data " + write_file("v.yaml", t));
    EXPECT_EQ(r.code, 3) << modes << r.out;
    EXPECT_TRUE(contains(r.out, ".modes': expected an integer")) << r.out;
  }
  const std::string fifo = tmp_dir() + "/v.fifo";
  ::mkfifo(fifo.c_str(), 0644);
  r = run("validate --data " + fifo);
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_TRUE(contains(r.out, "a FIFO")) << r.out;
  r = run("validate --data /dev/zero");
  EXPECT_EQ(r.code, 3) << r.out;
  // lsim inputs: a first row that is data, a third column, a NUL byte, a huge value
  const std::vector<std::pair<std::string, std::string>> inputs = {
      {"nan,1\n1,2\n", ":1: key 'time_s'"},    {"inf,0\n1,2\n", ":1: key 'time_s'"}, {"t,v\n0,1,junk\n1,2\n", ":2:"},
      {std::string("t,v\n0,1\0\n1,2\n", 12), ":2:"}, {"0,1\n1,1e308\n", "within +-1e6"}};
  for (const auto& [text, part] : inputs) {
    std::ofstream(tmp_dir() + "/in.csv", std::ios::binary) << text;
    r = run("lsim dsn70m-elevation --format csv --input-file " + tmp_dir() + "/in.csv");
    EXPECT_EQ(r.code, 3) << r.out;
    EXPECT_TRUE(contains(r.out, part)) << part << ": " << r.out;
  }
  std::ofstream(tmp_dir() + "/in.csv") << " 0,1\n1,2\n";  // a leading space: the first row is data
  r = run("lsim dsn70m-elevation --format csv --input-file " + tmp_dir() + "/in.csv");
  EXPECT_EQ(r.code, 0) << r.out;
  // --help into a full device
  EXPECT_EQ(std::system((std::string(ANTSERVO_EXE) + " --help > /dev/full 2>/dev/null").c_str()) >> 8, 1);
}

// Issue 19: values within the old bounds that ended in "JSON cannot hold a
// non-finite number" with no key: refused at load, naming the key.
TEST(CliSafety, DegenerateNumbersAreRefusedAtTheirKey) {
  const std::string pi = ANTSERVO_SOURCE_DIR + std::string("/config/scenarios/slew-70m-elevation-10deg-pi.yaml");
  const std::string gust = ANTSERVO_SOURCE_DIR + std::string("/config/scenarios/tracking-70m-elevation-gust.yaml");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {pi + " --set machine.position_loop.kp=1e-320", "key 'machine.position_loop.kp'"},
      {gust + " --set wind.mean_speed=1e-300", "key 'wind.mean_speed'"},
      {gust + " --set wind.mean=1e10", "key 'wind.mean'"},
  };
  for (const auto& [args, part] : cases) {
    const CliRun r = run("simulate " + args + " --no-plot --out " + tmp_dir() + "/never");
    EXPECT_EQ(r.code, 3) << r.out;
    EXPECT_TRUE(contains(r.out, part)) << r.out;
  }
  const std::string st = write_file("ct-study.yaml", "scenario: " + pi + "\nkind: countertorque\ngrid:\n  damping: [0.01]\n");
  const CliRun r = run("study " + st + " --out " + tmp_dir() + "/never");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_TRUE(contains(r.out, "varies machine.countertorque_pressure")) << r.out;
}

// Issue 19: the first failed write stops a study (a full disk here is a file size
// limit: ulimit -f, with SIGXFSZ ignored so that write(2) fails with EFBIG), and the
// message says what the table kept and how many cases have no row.
TEST(CliSafety, TheFirstFailedWriteStopsTheStudy) {
  const std::string dir = tmp_dir() + "/full";
  ::mkdir(dir.c_str(), 0755);
  std::ofstream(dir + "/s.yaml") << kScenario;
  std::ofstream(dir + "/many.yaml") << "scenario: s.yaml\ngrid:\n  damping: {from: 0.001, to: 0.01, count: 40}\n";
  // 12 KiB: study.json and about eight rows of 1.4 kB
  const std::string cmd = "cd '" + dir + "' && bash -c \"trap '' XFSZ; ulimit -f 12; exec " + std::string(ANTSERVO_EXE) +
                          " study many.yaml --jobs 1 --out fz\" 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int status = pclose(p);
  EXPECT_EQ(WEXITSTATUS(status), 1) << out;
  EXPECT_TRUE(contains(out, "cannot write fz/results.csv: File too large")) << out;
  const std::size_t at = out.find(" of the 40 cases to run have no row");
  ASSERT_NE(at, std::string::npos) << out;
  const int not_run = std::atoi(out.substr(out.rfind(' ', at - 1) + 1).c_str());
  EXPECT_GE(not_run, 25) << out;  // measured: 31 (the study stopped at the ninth row)
  EXPECT_FALSE(contains(out, "written:")) << out;
}

// Issue 19: what sbatch prints is data. A fake sbatch (first in PATH) records its
// arguments and prints a job id with a shell command in it, or a warning line
// before the id: the study refuses both, runs nothing, and every value reached
// sbatch as one argument.
TEST(CliSafety, SbatchOutputIsParsedStrictlyAndValuesAreArguments) {
  const std::string dir = tmp_dir() + "/fake-sbatch";
  ::mkdir(dir.c_str(), 0755);
  std::ofstream(dir + "/s.yaml") << kScenario;
  std::ofstream(dir + "/st.yaml") << "scenario: s.yaml\ngrid:\n  damping: [0.01, 0.02]\n";
  auto with_sbatch = [&](const std::string& prints) {
    std::ofstream(dir + "/sbatch") << "#!/bin/bash\nfor a in \"$@\"; do printf '%s\\n' \"$a\"; done > '" << dir
                                   << "/sbatch-args'\n" << prints << "\n";
    ::chmod((dir + "/sbatch").c_str(), 0755);
    const std::string cmd = "cd '" + dir + "' && PATH='" + dir + "':$PATH " + std::string(ANTSERVO_EXE) +
                            " study st.yaml --slurm --shards 2 --out 'o dir %a' 2>&1";
    FILE* p = popen(cmd.c_str(), "r");
    std::string out;
    char buf[4096];
    while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
    const int status = pclose(p);
    return std::make_pair(WEXITSTATUS(status), out);
  };
  auto [code, out] = with_sbatch("echo '4242 $(touch PWNED)'");
  EXPECT_EQ(code, 1) << out;
  EXPECT_TRUE(contains(out, "printed no job id")) << out;
  EXPECT_FALSE(exists(dir + "/PWNED"));
  std::tie(code, out) = with_sbatch("echo 'sbatch: warning: something'; echo 4242");
  EXPECT_EQ(code, 1) << out;
  std::tie(code, out) = with_sbatch("echo 'sbatch: warning on stderr' >&2; echo '4242;cluster'");
  EXPECT_EQ(code, 0) << out;  // the id and its cluster; warnings on stderr apart
  EXPECT_TRUE(contains(out, "merge job 4242 (afterany:4242)")) << out;
  // the merge job's arguments, one per line: the dependency and the log with '%' escaped
  const std::string args = read(dir + "/sbatch-args");
  EXPECT_TRUE(contains(args, "\n--dependency=afterany:4242\n")) << args;
  EXPECT_TRUE(contains(args, "/o dir %%a/slurm/merge.log\n")) << args;
}

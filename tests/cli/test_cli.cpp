// The command line end to end: exit codes, messages, JSON fields, CSV header, plots.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>
#include <sys/wait.h>

#include "analysis/frequency_response.hpp"
#include "cli/cli_helpers.hpp"
#include "linear/rate_loop_model.hpp"
#include "model/model_loader.hpp"

TEST(Cli, HelpForEveryCommand) {
  for (const char* c : {"--help", "linear --help", "freqresp --help", "loop --help", "step --help", "lsim --help", "diagram --help", "validate --help", "simulate --help", "linearize --help", "assumptions --help", "sweep --help", "study --help", "report --help"}) {
    const CliRun r = run(c);
    EXPECT_EQ(r.code, 0) << c;
    EXPECT_TRUE(contains(r.out, "usage")) << c;
  }
}

TEST(Cli, UsageErrorsExitTwo) {
  EXPECT_EQ(run("").code, 2);
  EXPECT_EQ(run("frobnicate").code, 2);
  EXPECT_EQ(run("linear").code, 2);
  EXPECT_EQ(run("linear dsn70m-azimuth --loop sideways").code, 2);
  EXPECT_EQ(run("linear dsn70m-azimuth --format xml").code, 2);
  EXPECT_EQ(run("linear dsn70m-azimuth --bogus").code, 2);
  EXPECT_EQ(run("linear dsn70m-azimuth --damping 2").code, 2);
  EXPECT_EQ(run("linear dsn70m-azimuth --modes zero").code, 2);
  EXPECT_EQ(run("linear dsn70m-azimuth --set novalue").code, 2);
  EXPECT_EQ(run("freqresp dsn70m-azimuth").code, 2);  // --loop required
  EXPECT_EQ(run("freqresp dsn70m-azimuth --loop open --omega 10:1:5").code, 2);
  EXPECT_EQ(run("freqresp dsn70m-azimuth --loop open --plot out.gif").code, 2);
  const CliRun r = run("linear dsn70m-azimuth --loop sideways");
  EXPECT_TRUE(contains(r.out, "--loop expects open, closed or both")) << r.out;
}

TEST(Cli, InputErrorsExitThreeWithFileLineKey) {
  const CliRun missing = run("linear /nonexistent.yaml");
  EXPECT_EQ(missing.code, 3);
  EXPECT_TRUE(contains(missing.out, "/nonexistent.yaml")) << missing.out;
  const std::string bad = write_file("bad.yaml", "name: x\naxis: azimuth\nJ_Q: 1\n");
  const CliRun r = run("linear " + bad);
  EXPECT_EQ(r.code, 3);
  EXPECT_TRUE(contains(r.out, bad + ":3: key 'J_Q': unknown key")) << r.out;
  const CliRun modes = run("linear dsn64m-elevation --modes 4");
  EXPECT_EQ(modes.code, 3);
  EXPECT_TRUE(contains(modes.out, "models/dsn64m-elevation.yaml (built-in)")) << modes.out;
  EXPECT_TRUE(contains(modes.out, "key 'mode_frequencies'")) << modes.out;
  const CliRun set = run("linear dsn64m-elevation --set J_B=-1");
  EXPECT_EQ(set.code, 3);
  EXPECT_TRUE(contains(set.out, "--set J_B=-1")) << set.out;
}

TEST(Cli, LinearJsonHasTheDocumentedFields) {
  for (const char* name : {"dsn64m-azimuth", "dsn64m-elevation", "dsn70m-azimuth", "dsn70m-elevation"}) {
    const CliRun r = run(std::string("linear ") + name + " --format json");
    ASSERT_EQ(r.code, 0) << r.out;
    const YAML::Node j = YAML::Load(r.stdout_text);
    EXPECT_EQ(j["model"].as<std::string>(), name);
    EXPECT_TRUE(j["axis"].IsScalar());
    const int modes = j["modes"].as<int>();
    for (const char* loop : {"open", "closed"}) {
      const YAML::Node l = j["loops"][loop];
      ASSERT_TRUE(l.IsMap()) << loop;
      const int n = l["states"].as<int>();
      const bool el = j["axis"].as<std::string>() == "elevation";
      EXPECT_EQ(n, 2 * modes + (el ? 9 : 5) + (std::string(loop) == "closed" ? 2 : 0));
      EXPECT_EQ(static_cast<int>(l["F"].size()), n);
      EXPECT_EQ(static_cast<int>(l["F"][0].size()), n);
      EXPECT_EQ(static_cast<int>(l["G"].size()), n);
      EXPECT_EQ(static_cast<int>(l["poles"].size()), n);
      EXPECT_EQ(l["poles"][0].size(), 2u);
      for (const char* out : {"tachometer", "encoder", "autocollimator"}) {
        EXPECT_EQ(static_cast<int>(l["H"][out].size()), n);
        const YAML::Node o = l["outputs"][out];
        ASSERT_TRUE(o["zeros"].IsSequence()) << out;
        EXPECT_EQ(static_cast<int>(o["zeros"].size()), n - o["relative_degree"].as<int>());
        EXPECT_TRUE(o["gain"].IsScalar());
        EXPECT_TRUE(o["origin_cancellation"]["pole"].IsSequence());
      }
    }
  }
}

TEST(Cli, LinearTableCsvOctave) {
  const CliRun t = run("linear dsn70m-azimuth --modes 4 --loop closed");
  ASSERT_EQ(t.code, 0);
  EXPECT_TRUE(contains(t.out, "RESIDUAL J_B 0.1837")) << t.out;  // Table 6b header
  EXPECT_TRUE(contains(t.out, "-1.5156E+00")) << t.out;
  const CliRun c = run("linear dsn70m-azimuth --format csv --loop open");
  ASSERT_EQ(c.code, 0);
  EXPECT_EQ(c.stdout_text.rfind("loop,output,kind,index,real,imag\n", 0), 0u);
  const CliRun o = run("linear dsn70m-elevation --format octave");
  ASSERT_EQ(o.code, 0);
  EXPECT_TRUE(contains(o.stdout_text, "closed_loop.F = ["));
  EXPECT_TRUE(contains(o.stdout_text, "open_loop.zeros.tachometer = ["));
  // names, a zpk for every output, a guard MATLAB and Octave both answer, the input scaling
  for (const char* k : {"closed_loop.StateName = {'x1 bullgear rate'", "closed_loop.InputName = {'r = rate command in tachometer units (motor rad/s), before the forward network'}",
                        "closed_loop.OutputName = {'tachometer', 'encoder', 'autocollimator'}", "closed_loop.zpk_tachometer = zpk(",
                        "closed_loop.zpk_encoder = zpk(", "closed_loop.zpk_autocollimator = zpk(", "open_loop.zpk_encoder = zpk(",
                        "if any(exist('ss') == [2 5 8]) || ~isempty(which('ss'))", "closed_loop.input_scale_B0 = ",
                        "'StateName', closed_loop.StateName"})
    EXPECT_TRUE(contains(o.stdout_text, k)) << k;
  EXPECT_FALSE(contains(o.stdout_text, "exist('ss') == 2 ||"));
}

TEST(Cli, SetChangesTheModel) {
  const CliRun a = run("linear dsn70m-azimuth --loop open --format json");
  const CliRun b = run("linear dsn70m-azimuth --loop open --format json --set mode_frequencies=[7.9,8.3,9.9,13.7,16.9]");
  ASSERT_EQ(b.code, 0) << b.out;
  EXPECT_NE(YAML::Load(a.stdout_text)["loops"]["open"]["F"][5][0].as<double>(),
            YAML::Load(b.stdout_text)["loops"]["open"]["F"][5][0].as<double>());
  EXPECT_DOUBLE_EQ(YAML::Load(b.stdout_text)["loops"]["open"]["F"][5][0].as<double>(), 7.9 * 7.9);
}

// The CSV is computed and formatted on every core in blocks of 2048 frequencies, with
// the phase unwrapped in order between them: 5000 frequencies (three blocks, the
// elevation loop's phase falls through -180 deg and on) must hold exactly the JSON's
// numbers, and on one core (taskset) exactly the same bytes.
TEST(Cli, FreqrespCsvOnEveryCoreEqualsJsonAndOneCore) {
  const std::string args = "freqresp dsn70m-elevation --loop closed --omega 0.01:1000:5000";
  const CliRun c = run(args);
  ASSERT_EQ(c.code, 0) << c.out;
  const CliRun j = run(args + " --format json");
  ASSERT_EQ(j.code, 0) << j.out;
  const YAML::Node n = YAML::Load(j.stdout_text);
  std::istringstream csv(c.stdout_text);
  std::string line;
  std::getline(csv, line);
  const char* names[] = {"tachometer", "encoder", "autocollimator"};
  std::size_t row = 0, mismatches = 0;
  double lowest_phase = 0.0;
  while (std::getline(csv, line)) {
    std::vector<double> v;
    std::istringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) v.push_back(std::strtod(cell.c_str(), nullptr));
    ASSERT_EQ(v.size(), 7u) << line;
    mismatches += v[0] != n["omega_rad_s"][row].as<double>();
    for (int k = 0; k < 3; ++k) {
      mismatches += v[1 + 2 * k] != n["outputs"][names[k]]["magnitude_dB"][row].as<double>();
      mismatches += v[2 + 2 * k] != n["outputs"][names[k]]["phase_deg"][row].as<double>();
    }
    lowest_phase = std::min(lowest_phase, v[2]);
    ++row;
  }
  EXPECT_EQ(row, 5000u);
  EXPECT_EQ(mismatches, 0u);
  EXPECT_LT(lowest_phase, -180.0);  // the unwrapping is exercised (measured: -180.04 deg)
  if (std::system("taskset -c 0 true > /dev/null 2>&1") == 0) {
    const std::string exe = ANTSERVO_EXE;
    FILE* p = popen(("taskset -c 0 " + exe + " " + args).c_str(), "r");
    ASSERT_NE(p, nullptr);
    std::string one;
    char buf[65536];
    while (std::size_t k = std::fread(buf, 1, sizeof buf, p)) one.append(buf, k);
    EXPECT_EQ(pclose(p), 0);
    EXPECT_TRUE(one == c.stdout_text) << "one core wrote " << one.size() << " bytes, every core " << c.stdout_text.size();
  }
}

// antservo runs the linear commands itself and hands the nonlinear ones to
// antservo-machine beside it: without that program a nonlinear command says so and
// fails (exit 1), and a linear one still runs.
TEST(Cli, NonlinearCommandsNeedAntservoMachineBesideTheProgram) {
  const std::string dir = tmp_dir() + "/lonely";
  ASSERT_EQ(std::system(("mkdir -p " + dir + " && cp " + std::string(ANTSERVO_EXE) + " " + dir + "/antservo").c_str()), 0);
  const std::string err = dir + "/err.txt";
  int status = std::system((dir + "/antservo simulate slew-60s 2> " + err + " > /dev/null").c_str());
  EXPECT_EQ(WEXITSTATUS(status), 1);
  std::ifstream e(err);
  const std::string text((std::istreambuf_iterator<char>(e)), {});
  EXPECT_TRUE(contains(text, "antservo simulate: cannot run the nonlinear machine program " + dir + "/antservo-machine")) << text;
  status = std::system((dir + "/antservo linear dsn70m-elevation > /dev/null 2>&1").c_str());
  EXPECT_EQ(WEXITSTATUS(status), 0);
  // through the real program the hand-off keeps the exit code of the machine (2: bad option)
  EXPECT_EQ(run("simulate slew-60s --no-such-option").code, 2);
}

TEST(Cli, FreqrespCsvJsonAndPlot) {
  const CliRun r = run("freqresp dsn70m-elevation --loop closed --output encoder --omega 0.1:100:50");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.stdout_text.rfind("omega_rad_s,encoder_magnitude_dB,encoder_phase_deg\n", 0), 0u) << r.out;
  int lines = 0;
  for (char ch : r.stdout_text) lines += ch == '\n';
  EXPECT_EQ(lines, 51);
  // Closed rate loop at 0.01 rad/s, against a dense complex solve C (jwI - F)^-1 G of
  // the library's matrices (an independent method; a direct solve in double strays by up
  // to 4e-12 relative, docs/models.md "How it computes", which is 3.5e-11 dB). At DC
  // the type-0 loop passes L/(1+L) = 0.976 of 1/B(0) = 81/7.1 (docs/linear-model.md, "Input scaling"): the DC gain
  // times B(0) is checked against that figure to its printed 3 digits.
  const CliRun j = run("freqresp dsn70m-elevation --loop closed --omega 0.01:1000:20 --format json");
  ASSERT_EQ(j.code, 0);
  const YAML::Node n = YAML::Load(j.stdout_text);
  EXPECT_EQ(n["omega_rad_s"].size(), 20u);
  const auto ss = antservo::linear::build_closed_loop(antservo::linear::lump(antservo::model::load_model("dsn70m-elevation"), {}));
  const Eigen::MatrixXd h = ss.h(antservo::linear::Output::Tachometer);
  const std::complex<double> y = antservo::analysis::dense_frequency_response(ss.F, ss.G, h, {0.0, 0.01})(0);
  EXPECT_NEAR(n["outputs"]["tachometer"]["magnitude_dB"][0].as<double>(), 20.0 * std::log10(std::abs(y)), 3e-10);
  // (F has the origin pole of the position states, so DC is taken at 1e-6 rad/s.)
  const double dc = std::abs(antservo::analysis::dense_frequency_response(ss.F, ss.G, h, {0.0, 1e-6})(0));
  EXPECT_NEAR(dc * 7.1 / 81.0, 0.976, 1e-3);
  const std::string svg = tmp_dir() + "/bode.svg";
  const CliRun p = run("freqresp dsn70m-elevation --loop closed --omega 0.1:100:200 --plot " + svg);
  ASSERT_EQ(p.code, 0) << p.out;
  std::ifstream f(svg);
  const std::string text((std::istreambuf_iterator<char>(f)), {});
  EXPECT_TRUE(contains(text, "<svg")) << "no SVG written";
}

TEST(Cli, DiagramIsDotFromTheMatrices) {
  const CliRun r = run("diagram dsn70m-azimuth --modes 1 --loop open");
  ASSERT_EQ(r.code, 0);
  EXPECT_EQ(r.stdout_text.rfind("digraph antservo {", 0), 0u);
  EXPECT_TRUE(contains(r.stdout_text, "x4 -> x3 [label=\"1\"]"));  // x3' = x4
  EXPECT_TRUE(contains(r.stdout_text, "u -> x4 [label=\"60.84\"]"));  // omega_m^2 = 7.8^2
}

TEST(Cli, DiagramRendersWithGraphvizDot) {
  // Debian's graphviz 2.43 failed on the 70-m elevation diagram ("trouble in
  // init_rank") until newrank=true; dot must render every built-in model.
  ASSERT_EQ(std::system("command -v dot > /dev/null 2>&1"), 0) << "dot not found (scripts/install-deps.sh installs graphviz)";
  for (const char* m : {"dsn70m-elevation", "dsn70m-azimuth", "dsn64m-elevation", "dsn64m-azimuth"}) {
    const std::string dot = tmp_dir() + "/" + m + ".dot", svg = tmp_dir() + "/" + m + ".svg";
    const CliRun r = run(std::string("diagram ") + m);
    ASSERT_EQ(r.code, 0) << m;
    std::ofstream(dot) << r.stdout_text;
    EXPECT_EQ(std::system(("dot -Tsvg " + dot + " -o " + svg + " 2> " + svg + ".err").c_str()), 0) << m;
    std::ifstream e(svg + ".err");
    const std::string err((std::istreambuf_iterator<char>(e)), {});
    EXPECT_TRUE(err.empty()) << m << ": " << err;
  }
}

TEST(Cli, SimulateWritesNoProgressBarIntoALog) {
  // stderr is a pipe here (a log file, a CI job): the carriage-return progress bar
  // is for a terminal only. A run of over a second, when the bar would show.
  const CliRun r = run("simulate " + std::string(ANTSERVO_SOURCE_DIR) +
                       "/config/scenarios/slew-70m-elevation-90deg-pi.yaml --set duration=300 --out " + tmp_dir() + "/progress");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.out.find('\r'), std::string::npos) << "a carriage return in the output";
}

TEST(Cli, ValidatePassesAndFailsOnBadData) {
  const CliRun ok = run("validate --quiet");
  EXPECT_EQ(ok.code, 0) << ok.out;
  EXPECT_TRUE(contains(ok.out, "10 sets: 10 passed, 0 failed")) << ok.out;
  // A perturbed paper value must fail.
  std::ifstream in(std::string(ANTSERVO_SOURCE_DIR) + "/validation/table6.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), {});
  const auto pos = text.find("[-3.1927, 44.833]");
  ASSERT_NE(pos, std::string::npos);
  text.replace(pos, 17, "[-3.1927, 44.933]");
  const CliRun bad = run("validate --quiet --data " + write_file("t6.yaml", text));
  EXPECT_EQ(bad.code, 1) << bad.out;
  EXPECT_TRUE(contains(bad.out, "FAIL dsn64m-azimuth")) << bad.out;
}

TEST(Cli, ShippedScenariosShowWhatTheirNamesSay) {
  const std::string scen = std::string(ANTSERVO_SOURCE_DIR) + "/config/scenarios/";
  auto summary = [&](const std::string& name) {
    const std::string out = tmp_dir() + "/" + name;
    const CliRun r = run("simulate " + scen + name + ".yaml --out " + out);
    EXPECT_EQ(r.code, 0) << r.out;
    std::ifstream in(out + "/summary.json");
    const std::string text((std::istreambuf_iterator<char>(in)), {});
    for (const char* f : {"timeseries.csv", "rates.svg", "errors.svg", "hydraulics.svg", "meshes.svg"})
      EXPECT_TRUE(std::ifstream(out + "/" + f).good()) << name << " " << f;
    return YAML::Load(text);
  };
  const YAML::Node step = summary("linear-rate-step-70m-elevation");
  EXPECT_TRUE(step["completed"].as<bool>());
  // within 1 % of the linear model at every output (measured: tachometer 0.0033,
  // encoder 0.0082, autocollimator 0.0035 at 0.002 deg/s without friction)
  EXPECT_TRUE(step["stayed_linear"].as<bool>());
  EXPECT_LT(step["linearity"]["deviation_encoder"].as<double>(), 0.01);
  EXPECT_GT(step["linearity"]["deviation_encoder"].as<double>(), 0.004);
  EXPECT_EQ(step["backlash_openings"].as<int>(), 0);
  EXPECT_LT(step["energy_residual_relative"].as<double>(), 1e-6);
  // the step at 0.5 s settles (the structure rings at a damping ratio near 1e-3)
  EXPECT_GT(step["rate_settling_time_s"].as<double>(), 0.5);
  EXPECT_LT(step["rate_settling_time_s"].as<double>(), 7.0);
  const YAML::Node slew = summary("slew-70m-elevation-saturating");
  EXPECT_GT(slew["time_in_saturation_s"].as<double>(), 10.0);
  EXPECT_TRUE(slew["stayed_linear"].IsNull());  // not a step: no linear response to compare
  const YAML::Node lo = summary("wind-ramp-70m-azimuth-ct250psi");
  const YAML::Node hi = summary("wind-ramp-70m-azimuth-ct500psi");
  const YAML::Node held = summary("wind-ramp-70m-azimuth-ct1000psi");
  ASSERT_TRUE(lo["first_backlash_opening_s"].IsScalar());
  ASSERT_TRUE(hi["first_backlash_opening_s"].IsScalar());
  EXPECT_GT(lo["backlash_openings"].as<int>(), 0);
  EXPECT_TRUE(lo["rate_settling_time_s"].IsNull());  // no command
  // Openings start when the wind passes 4 T_ct N_r, T_ct = P_ct V_ct with V_ct = V/4 =
  // 7.5e-6 m^3/rad: at twice the pressure, about twice as late after the ramp's start.
  const double V_ct = 7.5e-6, psi = 6894.757293168361;
  for (const auto& [node, P] : {std::pair{lo, 250.0}, std::pair{hi, 500.0}}) {
    // the regulated pressure droops by its leakage flow at rest (about 0.45 % early,
    // measured in the sweep test below) and the axis bearing's friction carries up to
    // its breakaway torque, 3e4 N-m at the axis, of the wind: within 0.2 s of the
    // frictionless time (measured 0.17 s late at 250 psi)
    const double t0 = 1.0 + 4 * P * psi * V_ct * 28700 / 1.5e5;
    EXPECT_NEAR(node["first_backlash_opening_s"].as<double>(), t0, 0.0045 * t0 + 3e4 / 1.5e5) << P;
  }
  // 1000 psi holds 5.9 MN-m: the 3.6 MN-m wind opens nothing.
  EXPECT_TRUE(held["first_backlash_opening_s"].IsNull());
  EXPECT_EQ(held["backlash_openings"].as<int>(), 0);
}

TEST(Cli, SimulateBadScenarioExitsThree) {
  const std::string bad = write_file("bad-scenario.yaml", "name: x\nmodel: dsn70m-azimuth\nwat: 1\n");
  const CliRun r = run("simulate " + bad);
  EXPECT_EQ(r.code, 3);
  EXPECT_TRUE(contains(r.out, bad + ":3: key 'wat': unknown key")) << r.out;
  EXPECT_EQ(run("simulate").code, 2);
  EXPECT_EQ(run("simulate --help").code, 0);
  const std::string slew = std::string(ANTSERVO_SOURCE_DIR) + "/config/scenarios/slew-70m-elevation-saturating.yaml";
  const CliRun d = run("simulate " + slew + " --derivative fast");
  EXPECT_EQ(d.code, 2);
  EXPECT_TRUE(contains(d.out, "--derivative: unknown derivative path 'fast'")) << d.out;
  EXPECT_EQ(run("simulate " + slew + " --integrator euler").code, 2);
}

TEST(Cli, SimulateOnTheSimbodyRealizationPathGivesTheSameSummary) {
  // The direct derivative and a Simbody realization per evaluation: the same run.
  const std::string scen = std::string(ANTSERVO_SOURCE_DIR) + "/config/scenarios/linear-rate-step-70m-elevation.yaml";
  auto summary = [&](const std::string& path) {
    const std::string out = tmp_dir() + "/derivative-" + path;
    const CliRun r = run("simulate " + scen + " --derivative " + path + " --out " + out);
    EXPECT_EQ(r.code, 0) << r.out;
    std::ifstream in(out + "/summary.json");
    return YAML::Load(std::string((std::istreambuf_iterator<char>(in)), {}));
  };
  const YAML::Node a = summary("direct"), b = summary("simbody-realize");
  EXPECT_EQ(a["derivative"].as<std::string>(), "direct");
  EXPECT_EQ(b["derivative"].as<std::string>(), "simbody-realize");
  const double pa = a["peak_encoder_error_mdeg"].as<double>(), pb = b["peak_encoder_error_mdeg"].as<double>();
  EXPECT_NEAR(pa, pb, 1e-6 * std::abs(pa));
}

TEST(Cli, LinearizeReproducesTheAnalyticPoles) {
  const std::string scen = std::string(ANTSERVO_SOURCE_DIR) + "/config/scenarios/linearize-70m-elevation-slow-slew.yaml";
  const CliRun r = run("linearize " + scen + " --format json");
  ASSERT_EQ(r.code, 0) << r.out;
  const YAML::Node j = YAML::Load(r.stdout_text);
  EXPECT_EQ(j["matched"].size(), 21u);  // the closed-loop F of 70-m elevation, 5 modes
  EXPECT_LT(j["worst_relative_error"].as<double>(), 1e-6);
  int other = 0;
  for (const auto& e : j["extra"]) other += e["kind"].as<std::string>() == "other";
  EXPECT_EQ(other, 0);
  EXPECT_EQ(run("linearize").code, 2);
  EXPECT_EQ(run("linearize " + scen + " --format xml").code, 2);
  EXPECT_EQ(run("linearize " + scen + " --plot poles.pdf").code, 2);
  const std::string svg = tmp_dir() + "/linearize-poles.svg";
  const CliRun p = run("linearize " + scen + " --plot " + svg);
  ASSERT_EQ(p.code, 0) << p.out;
  std::ifstream f(svg);
  const std::string text((std::istreambuf_iterator<char>(f)), {});
  EXPECT_TRUE(contains(text, "<svg")) << "no SVG written";
  EXPECT_TRUE(contains(text, "machine eigenvalues")) << "no legend";
}

TEST(Cli, LinearPoleZeroMap) {
  EXPECT_EQ(run("linear dsn70m-elevation --plot pz.jpg").code, 2);
  const std::string svg = tmp_dir() + "/pz.svg";
  const CliRun p = run("linear dsn70m-elevation --loop closed --plot " + svg);
  ASSERT_EQ(p.code, 0) << p.out;
  EXPECT_TRUE(contains(p.out, "pole-zero map written to")) << p.out;
  std::ifstream f(svg);
  const std::string text((std::istreambuf_iterator<char>(f)), {});
  EXPECT_TRUE(contains(text, "<svg")) << "no SVG written";
  for (const char* legend : {"closed loop poles", "closed loop, tachometer zeros", "closed loop, encoder zeros",
                             "closed loop, autocollimator zeros"})
    EXPECT_TRUE(contains(text, legend)) << legend;
  EXPECT_FALSE(contains(text, "open loop poles"));
}

TEST(Cli, AssumptionsStudyJsonAndErrors) {
  const std::string scen = std::string(ANTSERVO_SOURCE_DIR) + "/config/scenarios/";
  // by default at the ladder 0.004 (the scenario's own), 0.02, 0.1, 0.2 deg/s: 4 x 10 rows
  const CliRun ladder = run("assumptions " + scen + "linearize-70m-elevation-slow-slew.yaml --format json");
  ASSERT_EQ(ladder.code, 0) << ladder.out;
  const YAML::Node jl = YAML::Load(ladder.stdout_text);
  ASSERT_EQ(jl["cases"].size(), 40u);
  EXPECT_EQ(jl["cases"][39]["operating_value"].as<double>(), 0.2);
  EXPECT_TRUE(jl["cases"][0]["stable"].IsScalar());
  const CliRun r = run("assumptions " + scen + "linearize-70m-elevation-slow-slew.yaml --format json --ladder none");
  ASSERT_EQ(r.code, 0) << r.out;
  const YAML::Node j = YAML::Load(r.stdout_text);
  ASSERT_EQ(j["cases"].size(), 10u);
  EXPECT_EQ(j["cases"][0]["assumption"].as<std::string>(), "as given");
  EXPECT_LT(j["cases"][0]["largest_pole_shift"].as<double>(), 1e-6);
  for (const auto& c : j["cases"]) {
    EXPECT_TRUE(c["completed"].as<bool>());
    EXPECT_TRUE(c["response_difference"]["encoder"].IsScalar());
  }
  EXPECT_EQ(run("assumptions " + scen + "linearize-70m-elevation-slow-slew.yaml --format xml").code, 2);
  EXPECT_EQ(run("assumptions " + scen + "linearize-70m-elevation-slow-slew.yaml --ladder command.value=0.01,fast").code, 2);
  EXPECT_EQ(run("assumptions").code, 2);
}

TEST(Cli, SweepOfTheCountertorquePressureOpensTheBacklashWhenThePreloadSays) {
  // The wind ramp (1.5e5 N-m/s at the axis from 1 s) passes 4 T_ct = 4 P_ct V_ct
  // (at the motor shaft, times N_r at the axis) at 1 + 4 P_ct V_ct N_r / 1.5e5 s.
  const std::string scen = std::string(ANTSERVO_SOURCE_DIR) + "/config/scenarios/wind-ramp-70m-azimuth-ct1000psi.yaml";
  const std::string out = tmp_dir() + "/sweep";
  // friction off: the hand formula is the preload's alone (the bearing's friction moves
  // the opening by up to its breakaway torque over the ramp rate, 0.2 s)
  const CliRun r = run("sweep " + scen + " --set machine.friction=false --vary machine.countertorque_pressure=200:500:4 --out " + out);
  ASSERT_EQ(r.code, 0) << r.out;
  // a one-key study: results.csv by column name, and the study file it ran
  std::ifstream in(out + "/results.csv");
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("case,machine.countertorque_pressure,completed,reason,", 0), 0u) << header;
  std::vector<std::string> names;
  {
    std::stringstream h(header);
    for (std::string c; std::getline(h, c, ',');) names.push_back(c);
  }
  const auto col = [&](const char* n) { return std::find(names.begin(), names.end(), n) - names.begin(); };
  const auto first_col = col("first_backlash_opening_s");
  ASSERT_LT(first_col, static_cast<long>(names.size()));
  // summary.json's drive settings are columns too, each case's own
  const auto pct_col = col("drive.countertorque_pressure_psid");
  ASSERT_LT(pct_col, static_cast<long>(names.size()));
  int rows = 0;
  const double V_ct = 7.5e-6;  // a drive motor's V/4
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream l(line);
    for (std::string c; std::getline(l, c, ',');) cells.push_back(c);
    ASSERT_GT(cells.size(), static_cast<std::size_t>(first_col)) << line;
    const double p = std::stod(cells[1]), first = std::stod(cells[first_col]);
    EXPECT_EQ(cells[2], "1");
    EXPECT_NEAR(p, 200.0 + 100.0 * rows, 1e-9);
    EXPECT_NEAR(std::stod(cells[pct_col]), p, 1e-9 * p);  // psi to Pa and back: measured 1.2e-16 relative
    // The hand formula leaves out the regulator's droop at rest, about C_L tau / (2 C_c)
    // of P_ct whatever P_ct: measured 0.42 % to 0.48 % early.
    EXPECT_NEAR(first, 1.0 + 4.0 * p * 6894.757293168361 * V_ct * 28700.0 / 1.5e5, 0.006 * first) << "P_ct " << p;
    ++rows;
  }
  EXPECT_EQ(rows, 4);
  EXPECT_TRUE(std::ifstream(out + "/study.svg").good());
  // the same table from the study file the sweep wrote (wall-clock columns aside)
  const CliRun again = run("study " + out + "/sweep-study.yaml --jobs 1 --out " + out + "/again");
  ASSERT_EQ(again.code, 0) << again.out;
  auto strip_wall = [](const std::string& path) {
    std::ifstream f(path);
    std::string all, l;
    std::vector<std::size_t> wall;
    bool head = true;
    while (std::getline(f, l)) {
      std::vector<std::string> cells;
      std::stringstream ls(l);
      for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
      if (head) {
        for (std::size_t i = 0; i < cells.size(); ++i)
          if (cells[i].find("wall") != std::string::npos) wall.push_back(i);
        head = false;
      }
      for (std::size_t i = 0; i < cells.size(); ++i)
        if (std::find(wall.begin(), wall.end(), i) == wall.end()) all += cells[i] + ",";
      all += "\n";
    }
    return all;
  };
  EXPECT_EQ(strip_wall(out + "/results.csv"), strip_wall(out + "/again/results.csv"));
  EXPECT_EQ(run("sweep " + scen).code, 2);                                            // --vary required
  EXPECT_EQ(run("sweep " + scen + " --vary machine.countertorque_pressure=1:2").code, 2);  // no count
  EXPECT_EQ(run("sweep " + scen + " --vary machine.countertorque_pressure=0:2:3 --log").code, 2);
  const CliRun bad = run("sweep " + scen + " --vary machine.nonsense=1:2:2");
  EXPECT_EQ(bad.code, 3);
  EXPECT_TRUE(contains(bad.out, "nonsense")) << bad.out;
}

TEST(Cli, LoopGivesTheMarginsAndEveryCrossover) {
  // The 70-m elevation rate loop opened at the valve (damping 0): 17 unity crossings,
  // the phase margin nearest 0 at the gear mode (21.27 deg at 184.2 rad/s, as the
  // analysis test measures), no phase crossover, so a null gain margin.
  const CliRun r = run("loop dsn70m-elevation --format json");
  ASSERT_EQ(r.code, 0) << r.out;
  const YAML::Node j = YAML::Load(r.stdout_text);
  EXPECT_NEAR(j["phase_margin_deg"].as<double>(), 21.27, 0.004);  // measured 21.2696
  EXPECT_NEAR(j["phase_margin_frequency_rad_s"].as<double>(), 184.226, 0.002);  // measured 184.2258
  EXPECT_TRUE(j["gain_margin_dB"].IsNull());
  EXPECT_TRUE(j["gain_margin_frequency_rad_s"].IsNull());
  EXPECT_GT(j["delay_margin_s"].as<double>(), 0.0);
  EXPECT_EQ(j["crossings"]["gain"].size(), 17u);
  EXPECT_EQ(j["crossings"]["phase"].size(), 0u);
  EXPECT_TRUE(j["stable"].as<bool>());
  // the position loop at the rate command: a finite gain margin (measured 17.16 dB at 9.19 rad/s)
  const CliRun p = run("loop dsn70m-elevation --break rate-command --kp 1 --format json");
  ASSERT_EQ(p.code, 0) << p.out;
  const YAML::Node q = YAML::Load(p.stdout_text);
  EXPECT_NEAR(q["gain_margin_dB"].as<double>(), 17.16, 0.025);  // measured 17.1574
  EXPECT_NEAR(q["phase_margin_frequency_rad_s"].as<double>(), 0.8965, 4e-4);  // measured 0.896537
  // the other formats
  const CliRun c = run("loop dsn70m-elevation --format csv --omega 1:100:5");
  ASSERT_EQ(c.code, 0) << c.out;
  EXPECT_EQ(c.stdout_text.rfind("omega_rad_s,L_magnitude_dB,L_phase_deg,L_real,L_imag\n", 0), 0u) << c.stdout_text;
  EXPECT_EQ(std::count(c.stdout_text.begin(), c.stdout_text.end(), '\n'), 6);
  const CliRun o = run("loop dsn70m-elevation --format octave");
  ASSERT_EQ(o.code, 0) << o.out;
  for (const char* k : {"loop.A = [", "loop.StateName = {'x1 bullgear rate'", "'InputName', loop.InputName", "allmargin(loop.sys)",
                        "any(exist('ss') == [2 5 8]) || ~isempty(which('ss'))"})
    EXPECT_TRUE(contains(o.stdout_text, k)) << k;
  const std::string svg = tmp_dir() + "/loop.svg";
  const CliRun g = run("loop dsn70m-elevation --plot " + svg);
  ASSERT_EQ(g.code, 0) << g.out;
  std::ifstream svg_in(svg);
  const std::string text((std::istreambuf_iterator<char>(svg_in)), std::istreambuf_iterator<char>());
  EXPECT_TRUE(contains(text, "Nyquist")) << text.substr(0, 200);
  EXPECT_TRUE(contains(text, "Nichols"));
  // the root locus over the gain: the stability boundary at the gain margin (17.16 dB above)
  const CliRun lo = run("loop dsn70m-elevation --break rate-command --locus 0.5:50:40 --plot " + tmp_dir() + "/locus.svg");
  ASSERT_EQ(lo.code, 0) << lo.out;
  EXPECT_EQ(lo.stdout_text.rfind("gain_factor,pole_real_1_s,pole_imag_rad_s\n", 0), 0u);
  EXPECT_TRUE(contains(lo.out, "stability boundary: gain factor 7.2")) << lo.out;  // 10^(17.157/20) = 7.21
  EXPECT_EQ(run("loop dsn70m-elevation --locus 0:1:5").code, 2);
  // bad input
  EXPECT_EQ(run("loop dsn70m-elevation --break nowhere").code, 2);
  EXPECT_EQ(run("loop dsn70m-elevation --kp 2").code, 2);  // a position gain with the valve break
  EXPECT_EQ(run("loop dsn70m-elevation --break rate-command --kp -1").code, 2);
  EXPECT_EQ(run("loop dsn70m-elevation --break rate-command --sensor tachometer").code, 2);
  EXPECT_EQ(run("loop dsn70m-elevation --plot x.png").code, 2);
}

TEST(Cli, StepAndLsimOfTheLinearModel) {
  // A commanded axis rate settles at L(0)/(1 + L(0)) of itself, the valve loop's DC
  // loop gain L(0) = 40.19 (antservo loop): 0.97572 (measured 0.975722).
  const CliRun r = run("step dsn70m-elevation --input axis-rate --damping 0.02 --duration 20 --format json");
  ASSERT_EQ(r.code, 0) << r.out;
  const YAML::Node j = YAML::Load(r.stdout_text);
  EXPECT_NEAR(j["metrics"]["tachometer"]["final_value_rad_s"].as<double>(), 40.19 / 41.19, 2e-4);
  EXPECT_NEAR(j["time_s"][j["time_s"].size() - 1].as<double>(), 20.0, 1e-12);
  // by the time the record ends the step has settled onto that value (to 0.1 %)
  const YAML::Node tach = j["tachometer_rad_s"];
  EXPECT_NEAR(tach[tach.size() - 1].as<double>(), 40.19 / 41.19, 1e-3);
  EXPECT_FALSE(j["metrics"]["encoder"]["settling_time_s"].IsNull());
  // the tachometer-unit input r: 1/B(0) = P1/Z1 times as much
  const CliRun rr = run("step dsn70m-elevation --damping 0.02 --duration 20 --format json");
  ASSERT_EQ(rr.code, 0) << rr.out;
  const YAML::Node k = YAML::Load(rr.stdout_text);
  EXPECT_NEAR(k["metrics"]["tachometer"]["final_value_rad_s"].as<double>() * k["input_scale_B0"].as<double>(),
              j["metrics"]["tachometer"]["final_value_rad_s"].as<double>(), 1e-9);
  // lsim of a file holding the same step equals step, sample for sample
  const std::string csv = write_file("lsim-step.csv", [] {
    std::string s = "time_s,value\n";
    for (int i = 0; i <= 100; ++i) s += std::to_string(0.05 * i) + ",1\n";
    return s;
  }());
  const CliRun l = run("lsim dsn70m-elevation --input-file " + csv + " --format csv");
  const CliRun st = run("step dsn70m-elevation --duration 5 --dt 0.05 --format csv");
  ASSERT_EQ(l.code, 0) << l.out;
  ASSERT_EQ(st.code, 0) << st.out;
  {
    std::stringstream a(l.stdout_text), b(st.stdout_text);
    std::string la, lb;
    std::getline(a, la);
    std::getline(b, lb);
    EXPECT_EQ(la, "time_s,input_rad_s,tachometer_rad_s,encoder_rad_s,autocollimator_rad_s");
    int rows = 0;
    while (std::getline(a, la) && std::getline(b, lb)) {
      double x[5], y[5];
      ASSERT_EQ(std::sscanf(la.c_str(), "%lf,%lf,%lf,%lf,%lf", &x[0], &x[1], &x[2], &x[3], &x[4]), 5);
      ASSERT_EQ(std::sscanf(lb.c_str(), "%lf,%lf,%lf,%lf,%lf", &y[0], &y[1], &y[2], &y[3], &y[4]), 5);
      for (int c = 2; c < 5; ++c) EXPECT_NEAR(x[c], y[c], 1e-9 * (1.0 + std::abs(y[c])));
      ++rows;
    }
    EXPECT_EQ(rows, 101);
  }
  // bad input files name the file, the line and what was expected
  const CliRun bad = run("lsim dsn70m-elevation --input-file " + write_file("lsim-bad.csv", "time_s,value\n0,1\n0.1,x\n"));
  EXPECT_EQ(bad.code, 3);
  EXPECT_TRUE(contains(bad.out, "lsim-bad.csv")) << bad.out;
  EXPECT_TRUE(contains(bad.out, "lsim-bad.csv:3: key 'value'")) << bad.out;
  const CliRun back = run("lsim dsn70m-elevation --input-file " + write_file("lsim-back.csv", "0,1\n0.2,1\n0.1,1\n"));
  EXPECT_EQ(back.code, 3);
  EXPECT_TRUE(contains(back.out, "increasing")) << back.out;
  EXPECT_EQ(run("lsim dsn70m-elevation").code, 2);
  EXPECT_EQ(run("step dsn70m-elevation --dt 1e-9").code, 2);  // 1e10 samples: refused, not allocated
  EXPECT_EQ(run("step dsn70m-elevation --loop open --input axis-rate").code, 2);
}

namespace {
std::string slurp(const std::string& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}
/// The PNG rsvg-convert renders from an SVG: its size in bytes (0 when it fails).
long rendered_png_size(const std::string& svg) {
  const std::string png = svg + ".png";
  if (std::system(("rsvg-convert " + svg + " -o " + png + " 2>/dev/null").c_str()) != 0) return 0;
  std::ifstream in(png, std::ios::binary | std::ios::ate);
  return in ? static_cast<long>(in.tellg()) : 0;
}
}  // namespace

TEST(CliPlots, EveryPlotTypeRendersWithoutAGnuplotWarning) {
  // Each plot the tool writes, rendered to PNG by rsvg-convert: a picture of some size
  // (the smallest measured is 40 kB; 10 kB is a frame with little in it), and gnuplot
  // said nothing (antservo reports a gnuplot message as "gnuplot warning").
  const std::string d = tmp_dir() + "/plots";
  std::system(("mkdir -p " + d).c_str());
  const std::string scen = std::string(ANTSERVO_SOURCE_DIR) + "/config/scenarios/";
  struct Case {
    std::string command;
    std::vector<std::string> files;
  };
  const std::vector<Case> cases = {
      {"simulate " + scen + "slew-70m-elevation-saturating.yaml --set duration=10 --out " + d + "/sim",
       {d + "/sim/rates.svg", d + "/sim/errors.svg", d + "/sim/hydraulics.svg", d + "/sim/meshes.svg"}},
      {"freqresp dsn70m-elevation --loop closed --omega 0.1:300:400 --plot " + d + "/bode.svg", {d + "/bode.svg"}},
      {"linear dsn70m-elevation --loop closed --plot " + d + "/pz.svg", {d + "/pz.svg"}},
      {"linearize " + scen + "linearize-70m-elevation-slow-slew.yaml --plot " + d + "/lin-pz.svg --bode " + d + "/lin-bode.svg",
       {d + "/lin-pz.svg", d + "/lin-bode.svg"}},
      {"loop dsn70m-elevation --plot " + d + "/loop.svg", {d + "/loop.svg"}},
      {"step dsn70m-elevation --plot " + d + "/step.svg", {d + "/step.svg"}},
  };
  for (const auto& c : cases) {
    const CliRun r = run(c.command);
    ASSERT_EQ(r.code, 0) << c.command << "\n" << r.out;
    EXPECT_FALSE(contains(r.out, "gnuplot warning")) << c.command << "\n" << r.out;
    // no plotting warning (a saturating slew's own warning, that the drive cannot follow
    // its command, is the run's: simulation::command_warnings)
    EXPECT_FALSE(contains(r.out, "warning:") && !contains(r.out, "cannot follow")) << c.command << "\n" << r.out;
    for (const auto& f : c.files) EXPECT_GT(rendered_png_size(f), 10000) << f;
  }
  // the simulate plots draw their limits and keep the legend off the data
  const std::string hyd = slurp(d + "/sim/hydraulics.svg");
  EXPECT_TRUE(contains(hyd, "absolute zero")) << "no zero-pressure line";
  EXPECT_TRUE(contains(hyd, "supply"));
  // events marked: the slew saturates the valve at about 2 s
  EXPECT_TRUE(contains(slurp(d + "/sim/rates.svg"), "valve saturates"));
}

TEST(CliBugs, TheIssue12BugsStayFixed) {
  // --plot into a missing folder: a clear error, no SVG on stderr
  const CliRun p = run("freqresp dsn70m-elevation --loop closed --omega 1:10:3 --plot /nonexistent-dir/x.svg");
  EXPECT_EQ(p.code, 1) << p.out;
  EXPECT_TRUE(contains(p.out, "/nonexistent-dir/x.svg")) << p.out;
  EXPECT_FALSE(contains(p.out, "<svg")) << p.out;
  // validate --quiet: one line per set and the total
  const CliRun v = run("validate --quiet");
  ASSERT_EQ(v.code, 0) << v.out;
  EXPECT_EQ(std::count(v.stdout_text.begin(), v.stdout_text.end(), '\n'), 11) << v.stdout_text;
  // simulate --set of a model key (as the model commands take it), bare or behind model.
  const std::string step = std::string(ANTSERVO_SOURCE_DIR) + "/config/scenarios/linear-rate-step-70m-elevation.yaml";
  const std::string d = tmp_dir();
  ASSERT_EQ(run("simulate " + step + " --no-plot --out " + d + "/k0").code, 0);
  const CliRun k1 = run("simulate " + step + " --no-plot --set rate_loop.K_r=1000 --out " + d + "/k1");
  ASSERT_EQ(k1.code, 0) << k1.out;
  const CliRun k2 = run("simulate " + step + " --no-plot --set model.rate_loop.K_r=1000 --out " + d + "/k2");
  ASSERT_EQ(k2.code, 0) << k2.out;
  const double e0 = YAML::LoadFile(d + "/k0/summary.json")["peak_encoder_error_mdeg"].as<double>();
  const double e1 = YAML::LoadFile(d + "/k1/summary.json")["peak_encoder_error_mdeg"].as<double>();
  const double e2 = YAML::LoadFile(d + "/k2/summary.json")["peak_encoder_error_mdeg"].as<double>();
  EXPECT_GT(e1, 1.5 * e0);  // a softer rate loop lags more (measured 1.859 against 0.988 mdeg)
  EXPECT_EQ(e1, e2);
  EXPECT_FALSE(std::ifstream(d + "/k1/rates.svg").good());  // --no-plot
  // an interrupt's message in the table's units: SIGINT after 1 s of a long run
  const std::string gust = std::string(ANTSERVO_SOURCE_DIR) + "/config/scenarios/slew-70m-elevation-saturating.yaml";
  // (sent 1 s after the process catches SIGINT, as below: a fixed delay from the
  // start could land before the guard on a loaded machine, and the default action
  // ends the process without a word)
  const std::string log = d + "/interrupt.txt";
  std::ofstream(d + "/interrupt.sh") << std::string(ANTSERVO_EXE) + " simulate " + gust +
                                            " --no-plot --set duration=100000 --set output_interval=10 --out " + d + "/int > " + log +
                                            " 2>&1 & p=$!; i=0; while [ $i -lt 3000 ]; do"
                                            " m=$(awk '/^SigCgt/ {print $2}' /proc/$p/status 2>/dev/null); "
                                            "[ -n \"$m\" ] && [ $(( 0x$m & 2 )) -ne 0 ] && break; sleep 0.01; i=$((i + 1)); done; "
                                            "sleep 1; kill -INT $p; wait $p\n";
  const int rc = std::system(("bash " + d + "/interrupt.sh").c_str());
  EXPECT_NE(rc, 0);
  CliRun b{1, slurp(log), ""};
  EXPECT_TRUE(contains(b.out, "interrupted at t = ")) << b.out;
  EXPECT_TRUE(contains(b.out, "deg/s at the axis")) << b.out;
  EXPECT_TRUE(contains(b.out, "psia")) << b.out;
  EXPECT_TRUE(contains(b.out, " mA")) << b.out;
  // SIGINT during the set-up: the loader builds the gust series of a 1e5 s run (measured
  // 1.1 s here), and the interrupt still ends in the message and a summary. The signal is
  // sent as soon as the process catches SIGINT (its SigCgt mask in /proc), which is when
  // the guard is installed, just before the loader starts: whatever the machine's load.
  const std::string gusty = std::string(ANTSERVO_SOURCE_DIR) + "/config/scenarios/tracking-70m-elevation-gust.yaml";
  const std::string log2 = d + "/interrupt-setup.txt";
  const std::string script = std::string(ANTSERVO_EXE) + " simulate " + gusty +
                             " --no-plot --set duration=100000 --set output_interval=100 --out " + d + "/int2 > " + log2 +
                             " 2>&1 & p=$!; i=0; while [ $i -lt 3000 ]; do"
                             " m=$(awk '/^SigCgt/ {print $2}' /proc/$p/status 2>/dev/null); "
                             "[ -n \"$m\" ] && [ $(( 0x$m & 2 )) -ne 0 ] && break; sleep 0.01; i=$((i + 1)); done; "
                             "kill -INT $p; wait $p";
  std::ofstream(d + "/interrupt-setup.sh") << script << "\n";
  std::system(("bash " + d + "/interrupt-setup.sh").c_str());
  const std::string t2 = slurp(log2);
  EXPECT_TRUE(contains(t2, "interrupted at t = ")) << t2;
  EXPECT_TRUE(std::ifstream(d + "/int2/summary.json").good()) << t2;
}

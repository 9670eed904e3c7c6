// The countertorque threshold found by search, not read off the grid (issue 20): the
// bisected smallest closed P_ct against an independent reading. The meshes are
// preloaded linear springs, so the gear's load share hardly depends on P_ct: one run
// at the grid's top (2000 psi) gives the largest load share L = T_ct - margin, and the
// threshold P* = L / V_ct (the physics review's method), which the bisection, run at
// other pressures, must meet within its tolerance.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include "io/text.hpp"
#include "report/json_writer.hpp"
#include "studies/study.hpp"
#include "studies/study_report.hpp"
#include "simulation/scenario.hpp"
#include "simulation/simulate.hpp"
#include "multibody/axis_machine.hpp"

using namespace antservo;
namespace fs = std::filesystem;

TEST(ThresholdSearch, BisectedThresholdMeetsTheLoadShareReading) {
  const std::string d = std::string(ANTSERVO_BINARY_DIR) + "/threshold-search";
  fs::remove_all(d);
  fs::create_directories(d);
  // a 3 MN-m wind ramped in over 3 s onto the held 70-m azimuth axis; the ideal
  // countertorque (no regulator droop) and no friction, so that the gear carries the wind
  std::ofstream(d + "/scenario.yaml") << "name: ramp\nmodel: dsn70m-azimuth\n"
                                         "units: {angle: deg, rate: deg/s, torque: N-m, pressure: psi, time: s}\n"
                                         "machine: {orifice: sqrt, backlash: true, clearance_motor_rad: 0.02, countertorque_pressure: 1000,"
                                         " countertorque_model: ideal, friction: false, position_loop: {kp: 1.0}}\n"
                                         "command: {kind: slew, time: 0.0, distance: 0.0, max_rate: 0.25, max_accel: 0.2}\n"
                                         "wind: {kind: ramp, time: 0.5, rate: 1.0e6, max: 3.0e6}\n"
                                         "duration: 6\noutput_interval: 0.05\n";
  std::ofstream(d + "/study.yaml") << "scenario: scenario.yaml\nkind: countertorque\n"
                                      "grid:\n  machine.countertorque_pressure: [250, 1000, 2000]\n";
  const studies::StudySpec spec = studies::load_study(d + "/study.yaml");
  studies::StudyOptions o;
  o.out = d + "/out";
  o.jobs = 2;
  studies::run_study(spec, o);
  studies::ThresholdSearchOptions so;
  const long runs = studies::search_countertorque_thresholds(spec, o.out, so);
  EXPECT_GT(runs, 4);  // 250 -> 1000 psi down to 5 psi: measured 8 runs
  const studies::StudyTable t = studies::read_study_table(o.out);
  ASSERT_EQ(t.grid_rows, 3u);
  const studies::CountertorqueAnswer a = studies::countertorque_answer(t);
  ASSERT_EQ(a.groups.size(), 1u);
  const auto& g = a.groups[0];
  ASSERT_TRUE(g.smallest_closed_psi && g.bracket_lo_psi && g.margin_zero_psi && g.hand_psi);
  const double hi = *g.smallest_closed_psi, lo = *g.bracket_lo_psi, tol = std::max(5.0, 0.01 * hi);
  EXPECT_LE(hi - lo, tol);
  // the independent reading from the 2000 psi grid run's margin alone
  const double psi = 6894.757293168361, V_ct = 7.5e-6;
  std::size_t top = 0;
  for (std::size_t r = 0; r < t.grid_rows; ++r)
    if (t.number(r, "machine.countertorque_pressure") == 2000.0) top = r;
  const double load_share = 2000.0 * psi * V_ct - t.number(top, "meshes.min_load_margin_Nm");
  const double p_star = load_share / (psi * V_ct);
  // measured: bracket [519.53, 522.46] psi, P* = 520.45 psi, the margin's zero 520.26 psi
  EXPECT_GE(p_star, lo - tol);
  EXPECT_LE(p_star, hi + tol);
  EXPECT_NEAR(*g.margin_zero_psi, p_star, tol);
  // the hand value T_peak / (4 V_ct N), quasi-static: 3e6 / (4 x 7.5e-6 x 28700) Pa = 505.36 psi
  EXPECT_NEAR(*g.hand_psi, 3e6 / (4.0 * V_ct * 28700.0) / psi, 1e-6);
  ASSERT_TRUE(a.recommended_psi.has_value());
  EXPECT_DOUBLE_EQ(*a.recommended_psi, hi);  // no more the grid's 1000 psi
  // countertorque.json carries the names other tools read
  studies::write_study_outputs(o.out);
  std::ifstream in(o.out + "/countertorque.json");
  const std::string js((std::istreambuf_iterator<char>(in)), {});
  for (const char* k : {"\"smallest_closed_psi\"", "\"smallest_closed_bracket_psi\"", "\"hand_psi\"", "\"margin_zero_psi\""})
    EXPECT_NE(js.find(k), std::string::npos) << k;
}

namespace {
/// The slew study's rate search on a slow trapezoid of the 70-m elevation axis with no
/// load (no friction, the ideal countertorque, no backlash): the largest max_rate with
/// no valve saturation, and the peak axis rate of a run at it (deg/s).
struct RateAnswer {
  double lo = 0.0, hi = 0.0, peak_rate_deg_s = 0.0;
};
RateAnswer slow_slew_answer(const std::string& name, double accel) {
  const std::string d = std::string(ANTSERVO_BINARY_DIR) + "/rate-search-" + name;
  fs::remove_all(d);
  fs::create_directories(d);
  const double t_acc = 0.25 / accel, distance = 0.25 * t_acc + 0.25 * 10.0;  // ramp up and down, then 10 s at full rate
  std::ofstream(d + "/scenario.yaml") << "name: slow-slew\nmodel: dsn70m-elevation\n"
                                         "units: {angle: deg, rate: deg/s, torque: N-m, pressure: psi, time: s}\n"
                                         "machine: {orifice: sqrt, backlash: false, countertorque_pressure: 1000, countertorque_model: ideal,"
                                         " friction: false, position_loop: {type: p, sensor: encoder, kp: 1.0, rate_limit: 1.0, accel_limit: 1.0}}\n"
                                         "command: {kind: slew, time: 1.0, distance: "
                                      << distance << ", max_rate: 0.2, max_accel: " << accel << "}\nduration: " << 2.0 * t_acc + 25.0
                                      << "\noutput_interval: 0.05\n";
  std::ofstream(d + "/study.yaml") << "scenario: scenario.yaml\nkind: slew\ngrid:\n  machine.position_loop.kp: [1.0]\n"
                                      "search: {key: command.max_rate, from: 0.1, to: 0.4, tolerance: 0.001}\n";
  const studies::StudySpec spec = studies::load_study(d + "/study.yaml");
  studies::StudyOptions o;
  o.out = d + "/out";
  o.jobs = 1;
  studies::run_study(spec, o);
  const studies::SlewSearchResult r = studies::search_slew_rates(spec, o.out, {});
  RateAnswer a;
  if (r.answers.size() != 1 || r.answers[0].status != "bracketed") return a;
  a.lo = *r.answers[0].lo;
  a.hi = *r.answers[0].hi;
  // the peak axis rate of the run at the answer
  const simulation::Scenario sc = simulation::load_scenario(d + "/scenario.yaml", {{"command.max_rate", report::JsonWriter::number(a.lo)}});
  const multibody::MachineParameters params = simulation::machine_parameters(sc);
  const multibody::AxisMachine m(params, sc.inputs());
  double peak = 0.0;
  simulation::simulate(m, sc.simulation, [&](const multibody::MachineSample& s) { peak = std::max(peak, s.tachometer); });
  a.peak_rate_deg_s = peak / params.gear_ratio * 180.0 / 3.14159265358979323846;
  return a;
}
}  // namespace

TEST(ThresholdSearch, LargestUnsaturatedSlewRateMeetsTheValvesNoLoadRate) {
  // Closed form: with no load the steady slew needs load pressure P_L = 0 and the
  // flow V w, which the valve passes at current i = i_max w / w_max (Q = K_v i
  // sqrt((P_S - P_R)/2), K_v set so that i_max gives w_max = 0.25 deg/s, --describe's
  // max_rate_deg_s). The largest slew without saturation is the one whose peak rate
  // (the rate overshoot at the end of the ramp, where the acceleration and so P_L are
  // zero) meets 0.25 deg/s. The overshoot is linear in the ramp's acceleration (the
  // loop is linear but for the valve's sqrt law, which at P_L ~ 0 hardly bends).
  const RateAnswer fast = slow_slew_answer("a02", 0.02), slow = slow_slew_answer("a005", 0.005);
  ASSERT_GT(fast.lo, 0.0);
  ASSERT_GT(slow.lo, 0.0);
  EXPECT_LE(fast.hi / fast.lo - 1.0, 0.001 + 1e-12);
  // the run at the answer peaks at the no-load rate, from below, within the bracket:
  // between 0.25 / (1 + tolerance) and 0.25 (measured 0.249816 and 0.249819 deg/s)
  for (const RateAnswer* a : {&fast, &slow}) {
    EXPECT_LE(a->peak_rate_deg_s, 0.25 * (1.0 + 1e-5)) << a->lo;
    EXPECT_GE(a->peak_rate_deg_s, 0.25 / (1.0 + 0.001) - 1e-5) << a->lo;
  }
  // the overshoot (peak - commanded) scales with the acceleration: 4 x the
  // acceleration, 4 x the overshoot (measured 0.003787 and 0.000943 deg/s, ratio 4.016)
  const double of = fast.peak_rate_deg_s - fast.lo, os = slow.peak_rate_deg_s - slow.lo;
  EXPECT_NEAR(of / os, 4.0, 0.16);
}

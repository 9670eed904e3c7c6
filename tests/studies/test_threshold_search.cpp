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
#include "studies/study.hpp"
#include "studies/study_report.hpp"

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

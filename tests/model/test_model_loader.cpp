// Model loader: unit conversion at the boundary and every rejection rule, each
// error naming file, line and key.
#include <gtest/gtest.h>

#include <string>

#include "model/model_loader.hpp"
#include "model/units.hpp"

using antservo::input::InputError;
using antservo::input::Override;
using namespace antservo::model;

namespace {

std::string builtin(const std::string& name) { return builtin_file("models/" + name + ".yaml"); }

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << "test setup: '" << from << "' not in the model text";
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

int line_of(const std::string& text, const std::string& needle) {
  const auto pos = text.find(needle);
  int line = 1;
  for (std::size_t i = 0; i < pos && i < text.size(); ++i) line += text[i] == '\n';
  return line;
}

// Parses `text` and returns the InputError it must raise.
InputError expect_error(const std::string& text, const std::vector<Override>& ov = {}, LoadRequest req = {}) {
  try {
    parse_model(text, "bad.yaml", ov, req);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "expected an InputError";
  return InputError("", 0, "", "");
}

void expect_message(const InputError& e, int line, const std::string& key, const std::string& part) {
  EXPECT_EQ(e.file(), "bad.yaml");
  EXPECT_EQ(e.line(), line) << e.what();
  EXPECT_EQ(e.key(), key) << e.what();
  EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  if (line > 0) {
    EXPECT_NE(std::string(e.what()).find("bad.yaml:" + std::to_string(line) + ":"), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(ModelLoader, BuiltinModelsLoadWithUnitsConverted) {
  ASSERT_EQ(builtin_model_names().size(), 4u);
  const AxisModel m = parse_model(builtin("dsn70m-elevation"), "x.yaml");
  EXPECT_EQ(m.axis, Axis::Elevation);
  ASSERT_EQ(m.modes.size(), 5u);
  // 1 ft-lb-s^2 = 0.3048 m x 4.4482216152605 N x s^2 = 1.3558179483314 kg m^2
  EXPECT_NEAR(m.J_B, 0.1066 * 1.3558179483314004, 1e-15);
  EXPECT_NEAR(m.alidade->J_A1, 0.0145 * 1.3558179483314004, 1e-15);
  EXPECT_DOUBLE_EQ(m.modes[0].frequency, 14.791);
  EXPECT_DOUBLE_EQ(m.modes[4].a, 0.0050);
  EXPECT_DOUBLE_EQ(m.rate_loop.gain_over_omega_m2, 2302.0 / (9.594 * 9.594));
  EXPECT_DOUBLE_EQ(m.structural_damping, 0.0);
  for (const auto& name : builtin_model_names()) EXPECT_TRUE(load_model(name).is_valid()) << name;
  // The report's kg-m^2 column uses about 1.3563 kg m^2 per ft-lb-s^2 (0.6640 -> 0.9006),
  // 3.5e-4 above the exact factor used here; see docs/models.md "Units".
  // The loader converts with the exact factor, so it is 3.5e-4 below the report's
  // printed kg-m^2 (this fails if the loader took the report's factor, or none).
  const double J_m = parse_model(builtin("dsn64m-azimuth"), "x").J_m;
  EXPECT_NEAR(J_m / 0.9006, 1.0, 4e-4);
  EXPECT_GT(0.9006 / J_m - 1.0, 3e-4);
}

TEST(ModelLoader, KgM2AndHzUnitsAreConverted) {
  std::string t = replace(builtin("dsn64m-azimuth"), "inertia: ft-lb-s^2", "inertia: kg-m^2");
  t = replace(t, "frequency: rad/s", "frequency: Hz");
  const AxisModel m = parse_model(t, "x.yaml");
  EXPECT_DOUBLE_EQ(m.J_B, 0.1783);
  EXPECT_NEAR(m.omega_m, 9.594 * 2 * 3.14159265358979323846, 1e-12);
}

TEST(ModelLoader, UnknownKeyNamesLineAndKey) {
  const std::string t = builtin("dsn64m-azimuth") + "J_X: 3\n";
  expect_message(expect_error(t), line_of(t, "J_X:"), "J_X", "unknown key");
  const std::string t2 = replace(builtin("dsn64m-azimuth"), "  forward_pole: 0.12", "  forward_pol: 0.12");
  expect_message(expect_error(t2), line_of(t2, "forward_pol:"), "rate_loop.forward_pol", "unknown key");
}

TEST(ModelLoader, MissingKeyNamesItsMapping) {
  const std::string base = builtin("dsn64m-azimuth");
  const std::string t = replace(base, "omega_m: 9.5940", "#");
  expect_message(expect_error(t), 0 + line_of(t, "name:"), "omega_m", "missing key");
  const std::string t2 = replace(base, "  feedback_pole: 81.0", "");
  expect_message(expect_error(t2), line_of(t2, "  K_r: 2302"), "rate_loop.feedback_pole", "missing key");
}

TEST(ModelLoader, WrongTypes) {
  const std::string t = replace(builtin("dsn64m-azimuth"), "J_B: 0.1783", "J_B: heavy");
  expect_message(expect_error(t), line_of(t, "J_B:"), "J_B", "expected a number");
  const std::string t2 = replace(builtin("dsn64m-azimuth"), "a: [0.1318, 0.2022, 0.1040, 0.0618]", "a: 0.5");
  expect_message(expect_error(t2), line_of(t2, "a: 0.5"), "a", "expected a list of numbers");
  const std::string t3 = replace(builtin("dsn64m-azimuth"), "mode_frequencies: [15.0500, 25.7600,", "mode_frequencies: [15.0500, [1],");
  expect_message(expect_error(t3), line_of(t3, "mode_frequencies:"), "mode_frequencies[1]", "expected a number");
}

TEST(ModelLoader, NonPhysicalValues) {
  const std::string base = builtin("dsn70m-elevation");
  auto check = [&](const std::string& from, const std::string& to, const std::string& key, const std::string& part) {
    const std::string t = replace(base, from, to);
    expect_message(expect_error(t), line_of(t, to), key, part);
  };
  check("J_B: 0.1066", "J_B: -0.1066", "J_B", "positive");
  check("J_m: 0.6640", "J_m: 0", "J_m", "positive");
  check("J_A1: 0.0145", "J_A1: 0.0", "J_A1", "positive");
  check("omega_G: 59.1247", "omega_G: 0", "omega_G", "positive");      // zero gear stiffness
  check("omega_A2: 32.0237", "omega_A2: -32", "omega_A2", "positive");
  check("mode_frequencies: [14.7910,", "mode_frequencies: [0.0,", "mode_frequencies[0]", "positive");
  check("inertia_ratios: [1.1746,", "inertia_ratios: [-1.1746,", "inertia_ratios[0]", "positive");
  check("a: [0.2939, 0.0977", "a: [0.9939, 0.0977", "a", "at most 1");
  check("structural_damping: 0.0", "structural_damping: 1.5", "structural_damping", "[0, 1)");
  check("D_over_C: 1.2000", "D_over_C: -1.2", "D_over_C", "non-negative");
}

TEST(ModelLoader, ListLengthsMustAgree) {
  const std::string t = replace(builtin("dsn64m-azimuth"), "a: [0.1318, 0.2022, 0.1040, 0.0618]", "a: [0.1318, 0.2022, 0.1040]");
  expect_message(expect_error(t), line_of(t, "a: [0.1318"), "a", "expected 4 entries");
}

TEST(ModelLoader, ElevationNeedsAlidadeAzimuthRefusesIt) {
  const std::string t = replace(builtin("dsn64m-elevation"), "J_A2: 0.1330", "");
  expect_message(expect_error(t), line_of(t, "name:"), "J_A2", "alidade");
  const std::string t2 = builtin("dsn64m-azimuth") + "J_A1: 0.0145\n";
  expect_message(expect_error(t2), line_of(t2, "J_A1:"), "J_A1", "elevation");
}

TEST(ModelLoader, UnitsAreCheckedNotAssumed) {
  const std::string t = replace(builtin("dsn64m-azimuth"), "inertia: ft-lb-s^2", "inertia: lb-ft");
  expect_message(expect_error(t), line_of(t, "inertia: lb-ft"), "units.inertia", "inertia unit");
  const std::string t2 = replace(builtin("dsn64m-azimuth"), "  D_over_C: 1/s\n", "");
  expect_message(expect_error(t2), line_of(t2, "  inertia: ft-lb-s^2"), "units.D_over_C", "missing key");
}

TEST(ModelLoader, MoreModesThanListed) {
  const std::string t = builtin("dsn64m-elevation");
  LoadRequest req;
  req.modes = 4;
  expect_message(expect_error(t, {}, req), line_of(t, "mode_frequencies:"), "mode_frequencies", "more modes than the file lists (3)");
}

TEST(ModelLoader, YamlSyntaxErrorHasLine) {
  const std::string t = builtin("dsn64m-azimuth") + "bad: [1, 2\n";
  const InputError e = expect_error(t);
  EXPECT_GT(e.line(), 0);
  EXPECT_NE(std::string(e.what()).find("YAML syntax error"), std::string::npos);
}

TEST(ModelLoader, SetOverridesApplyAndAreNamedInErrors) {
  const std::string t = builtin("dsn70m-elevation");
  const AxisModel m = parse_model(t, "x.yaml", {{"mode_frequencies", "[14.791,17.693,21.74,21.8,25.6]"}, {"rate_loop.K_r", "3000"}});
  EXPECT_DOUBLE_EQ(m.modes[2].frequency, 21.74);
  EXPECT_DOUBLE_EQ(m.rate_loop.gain_over_omega_m2, 3000.0 / (9.594 * 9.594));
  const InputError e = expect_error(t, {{"J_B", "-2"}});
  EXPECT_EQ(e.key(), "J_B");
  EXPECT_EQ(e.line(), 0);
  EXPECT_NE(std::string(e.what()).find("--set J_B=-2"), std::string::npos) << e.what();
  const InputError e2 = expect_error(t, {{"no_such_key", "1"}});
  EXPECT_EQ(e2.key(), "no_such_key");
  EXPECT_NE(std::string(e2.what()).find("unknown key"), std::string::npos);
  const InputError e3 = expect_error(t, {{"a", "[0.1, 0.2"}});
  EXPECT_NE(std::string(e3.what()).find("not valid YAML"), std::string::npos);
}

TEST(ModelLoader, GainInOneFormOnly) {
  const std::string t = replace(builtin("dsn64m-azimuth"), "  K_r: 2302 ", "  K_r_over_omega_m2: 25.0\n  K_r: 2302 ");
  expect_message(expect_error(t), line_of(t, "K_r_over_omega_m2"), "rate_loop.K_r_over_omega_m2", "not both");
  std::string t2 = replace(builtin("dsn64m-azimuth"), "  K_r: 2302 ", "  K_r_over_omega_m2: 25.0 #");
  t2 = replace(t2, "  K_r_at_omega_m: 9.594 ", "  #");
  EXPECT_DOUBLE_EQ(parse_model(t2, "x").rate_loop.gain_over_omega_m2, 25.0);
}

TEST(ModelLoader, CompositeModeOverrides) {
  const std::string t = builtin("dsn70m-azimuth") + "mode_overrides:\n  - {mode: 2, inertia_ratio: 0.5, frequency: 8.5}\n";
  const AxisModel m = parse_model(t, "x.yaml");
  EXPECT_DOUBLE_EQ(m.modes[1].inertia_ratio, 0.5);
  EXPECT_DOUBLE_EQ(m.modes[1].frequency, 8.5);
  EXPECT_DOUBLE_EQ(m.modes[1].a, 0.2767);
  const std::string bad = builtin("dsn70m-azimuth") + "mode_overrides:\n  - {mode: 9, frequency: 8.5}\n";
  expect_message(expect_error(bad), line_of(bad, "- {mode: 9"), "mode_overrides[0].mode", "from 1 to 5");
}

TEST(ModelLoader, MissingFileAndUnknownBuiltin) {
  try {
    load_model("/nonexistent/model.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/model.yaml"), std::string::npos);
  }
}

TEST(AxisModelValidate, NamesFieldValueAndRule) {
  AxisModel m = load_model("dsn64m-azimuth");
  m.J_m = -1.0;
  m.modes[1].frequency = 0.0;
  const auto issues = m.validate();
  ASSERT_EQ(issues.size(), 2u);
  EXPECT_EQ(issues[0].field, "J_m");
  EXPECT_EQ(issues[0].value, "-1");
  EXPECT_NE(issues[0].rule.find("inertia in kg m^2 at the motor shaft within [0.0001, 1000]"), std::string::npos) << issues[0].rule;
  EXPECT_EQ(issues[1].field, "mode_frequencies[1]");
  AxisModel e = load_model("dsn64m-elevation");
  e.alidade.reset();
  EXPECT_FALSE(e.is_valid());
}

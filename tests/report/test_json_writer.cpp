#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <sstream>

#include "report/json_writer.hpp"

using antservo::report::JsonWriter;

TEST(JsonWriter, NestedStructureParsesBack) {
  std::ostringstream os;
  {
    JsonWriter w(os);
    w.begin_object().field("name", "a \"quoted\"\nname").field("n", 3);
    w.key("m").begin_array();
    for (int i = 0; i < 2; ++i) w.begin_array().value(1.5 * i).value(-2.0).end_array();
    w.end_array();
    w.key("e").begin_object().end_object();
    w.key("z").null();
    w.end_object();
  }
  const YAML::Node n = YAML::Load(os.str());
  EXPECT_EQ(n["name"].as<std::string>(), "a \"quoted\"\nname");
  EXPECT_EQ(n["n"].as<int>(), 3);
  EXPECT_DOUBLE_EQ(n["m"][1][0].as<double>(), 1.5);
  EXPECT_TRUE(n["z"].IsNull());
}

TEST(JsonWriter, NumbersRoundTripAndNonFiniteIsRefused) {
  const double v = 0.1 + 0.2;
  EXPECT_EQ(std::stod(JsonWriter::number(v)), v);
  EXPECT_THROW(JsonWriter::number(std::nan("")), std::domain_error);
}

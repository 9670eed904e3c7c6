// The SVG chart's legend names each series with its line and, where points carry
// markers, with its marker: a root locus (points only) is read from the markers.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "report/svg_chart.hpp"

namespace {
std::size_t count(const std::string& s, const std::string& part) {
  std::size_t n = 0;
  for (std::size_t at = s.find(part); at != std::string::npos; at = s.find(part, at + 1)) ++n;
  return n;
}
}  // namespace

TEST(SvgChart, TheLegendShowsEachSeriesMarker) {
  antservo::report::Chart c;
  c.title = "four series of points";
  for (int k = 0; k < 4; ++k) {
    antservo::report::ChartSeries s;
    s.label = "series " + std::to_string(k);
    for (int i = 0; i < 3; ++i) {  // three isolated points each
      s.x.push_back(i + 0.1 * k);
      s.y.push_back(k);
      s.x.push_back(std::nan(""));
      s.y.push_back(std::nan(""));
    }
    c.series.push_back(s);
  }
  const std::string svg = antservo::report::svg_chart(c);
  EXPECT_EQ(count(svg, "class=\"marker\""), 4u * 3u + 4u);  // 12 points and 4 legend entries
  EXPECT_EQ(count(svg, "<circle class=\"marker\""), 3u + 1u);  // series 0's shape, on its points and in the legend
  c.markers = false;
  EXPECT_EQ(count(antservo::report::svg_chart(c), "class=\"marker\""), 0u);
}

// Degenerate axes (issue 19): values that are adjacent doubles, a log axis down to
// the smallest subnormal, and values at the ends of double's range each give a
// bounded chart with finite coordinates (the tick loop once never ended on them).
TEST(SvgChart, DegenerateAxesGiveABoundedChartWithFiniteCoordinates) {
  using antservo::report::Chart;
  using antservo::report::ChartSeries;
  const double tiny = 5e-324, huge = 1e308;
  const std::vector<std::pair<std::vector<double>, bool>> cases = {
      {{0.1, 0.10000000000000002}, false}, {{1e16, 1e16 + 2}, false}, {{tiny, 1e-3}, true},
      {{tiny, tiny}, true},                 {{-huge, huge}, false},    {{1e-300, 1e300}, true}};
  for (const auto& [xs, log] : cases) {
    Chart c;
    c.x_log = log;
    c.y_log = log;
    c.series.push_back(ChartSeries{"s", xs, xs});
    const std::string svg = antservo::report::svg_chart(c);
    EXPECT_LT(svg.size(), 40000u) << xs[0];  // a handful of ticks, not one per ulp
    EXPECT_EQ(svg.find("nan"), std::string::npos) << xs[0];
    EXPECT_EQ(svg.find("inf"), std::string::npos) << xs[0];
  }
}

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

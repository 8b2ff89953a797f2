#include "svg_plot.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <regex>

namespace marssim::app {
namespace {

std::size_t Count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(SvgPlot, DrawsEachSeriesAsDataAndLabelsTheAxes) {
  SvgPlot p("p1", "Title <&>", "t [s]", "z [m]");
  p.Add({"line", {0, 1, 2}, {0, 1, 4}, "#f00", false});
  p.Add({"dots", {0, 1}, {2, NAN}, "#00f", true});
  const std::string svg = p.Svg();
  EXPECT_NE(svg.find("id=\"p1\""), std::string::npos);
  EXPECT_NE(svg.find("Title &lt;&amp;&gt;"), std::string::npos);
  EXPECT_EQ(Count(svg, "<polyline class=\"data\""), 1u);
  EXPECT_EQ(Count(svg, "<circle class=\"data\""), 1u);  // the NaN is left out
  EXPECT_NE(svg.find(">t [s]<"), std::string::npos);
  // 1-2-5 ticks over [0, 4] (padded): 0, 1, 2, 3, 4 on y.
  for (const char* tick : {">0<", ">1<", ">2<", ">3<", ">4<"}) EXPECT_NE(svg.find(tick), std::string::npos) << tick;
}

TEST(SvgPlot, AnEmptyPlotHasNoDataElements) {
  const std::string svg = SvgPlot("e", "empty", "x", "y").Svg();
  EXPECT_EQ(svg.find("class=\"data\""), std::string::npos);
}

TEST(SvgPlot, RasterCellsLeaveOutNaNAndKeepEqualAspect) {
  SvgPlot p("r", "map", "east", "north");
  p.EqualAspect();
  p.Raster({1, 2, NAN, 4}, 2, 0, 0, 1, 1);
  const std::string svg = p.Svg(400, 400);
  EXPECT_EQ(Count(svg, "<rect class=\"data\""), 3u);
  // Equal aspect: a 1 m cell is as wide as it is high.
  const std::regex cell("<rect class=\"data\" x=\"[0-9.]+\" y=\"[0-9.]+\" width=\"([0-9.]+)\" height=\"([0-9.]+)\"");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(svg, m, cell));
  EXPECT_EQ(m[1].str(), m[2].str());
}

TEST(SvgPlot, BarChartsWriteEveryValue) {
  const std::string svg = BarChart("b", "bars", {{"a", 2.5}, {"b", 0}}, "s");
  EXPECT_EQ(Count(svg, "<rect class=\"data\""), 2u);
  EXPECT_NE(svg.find(">2.5 s<"), std::string::npos);
  EXPECT_NE(svg.find(">0 s<"), std::string::npos);
  EXPECT_EQ(Escaped("a\"b"), "a&quot;b");
}

}  // namespace
}  // namespace marssim::app

#pragma once
// Plots as inline SVG, made here so that a report is one self-contained file
// with no script and nothing to fetch: axes with 1-2-5 ticks, lines, points,
// a colour raster underneath, and bar charts.
#include <string>
#include <utility>
#include <vector>

namespace marssim::app {

struct PlotSeries {
  std::string name;
  std::vector<double> x, y;
  std::string colour = "#1f77b4";
  bool points = false;  // dots instead of a line
};

/// One plot in data coordinates. Every data element carries class "data", so
/// a test (or a reader) can tell an empty plot from a drawn one.
class SvgPlot {
 public:
  SvgPlot(std::string id, std::string title, std::string x_label, std::string y_label);
  /// Same metres on both axes (a map view).
  void EqualAspect() { equal_aspect_ = true; }
  void Add(PlotSeries series);
  /// A grid of values drawn as cells from (x0, y0) with steps (dx, dy); NaN cells are left out.
  void Raster(const std::vector<float>& values, int columns, double x0, double y0, double dx, double dy);
  std::string Svg(int width = 760, int height = 380) const;

 private:
  std::string id_, title_, x_label_, y_label_;
  bool equal_aspect_ = false;
  std::vector<PlotSeries> series_;
  std::vector<float> raster_;
  int raster_columns_ = 0;
  double raster_x0_ = 0, raster_y0_ = 0, raster_dx_ = 0, raster_dy_ = 0;
};

/// Horizontal bars, one per (label, value), with the values written beside them.
std::string BarChart(const std::string& id, const std::string& title, const std::vector<std::pair<std::string, double>>& bars,
                     const std::string& unit);

/// `text` with &, <, > and " escaped for HTML and SVG.
std::string Escaped(const std::string& text);

}  // namespace marssim::app

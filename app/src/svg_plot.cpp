#include "svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace marssim::app {
namespace {

/// A tick or bar value: enough digits to tell ticks a 1-2-5 step apart on large numbers.
std::string Num(double v) {
  char s[32];
  std::snprintf(s, sizeof s, "%.10g", v);
  return s;
}
std::string Px(double v) {
  char s[32];
  std::snprintf(s, sizeof s, "%.1f", v);
  return s;
}

/// Tick positions at a 1-2-5 step giving about five ticks over [lo, hi].
std::vector<double> Ticks(double lo, double hi) {
  const double span = hi - lo;
  const double raw = span / 5.0, magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = magnitude;
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * magnitude;
    if (raw <= step) break;
  }
  std::vector<double> ticks;
  for (double t = std::ceil(lo / step) * step; t <= hi + 1e-9 * span; t += step) ticks.push_back(std::abs(t) < 1e-12 * span ? 0.0 : t);
  return ticks;
}

/// Elevation colours, low to high (a terrain ramp).
std::string Ramp(double f) {
  f = std::clamp(f, 0.0, 1.0);
  const double r = 70 + 150 * f, g = 60 + 120 * f, b = 50 + 90 * f;
  char s[16];
  std::snprintf(s, sizeof s, "#%02x%02x%02x", static_cast<int>(r), static_cast<int>(g), static_cast<int>(b));
  return s;
}

struct Range {
  double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
  void Add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  void Pad() {
    if (!(hi >= lo)) lo = 0, hi = 1;
    if (hi - lo < 1e-12 * std::max(1.0, std::abs(hi))) lo -= 0.5, hi += 0.5;
    const double m = 0.03 * (hi - lo);
    lo -= m;
    hi += m;
  }
};

}  // namespace

std::string Escaped(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

SvgPlot::SvgPlot(std::string id, std::string title, std::string x_label, std::string y_label)
    : id_(std::move(id)), title_(std::move(title)), x_label_(std::move(x_label)), y_label_(std::move(y_label)) {}

void SvgPlot::Add(PlotSeries series) { series_.push_back(std::move(series)); }

void SvgPlot::Raster(const std::vector<float>& values, int columns, double x0, double y0, double dx, double dy) {
  raster_ = values;
  raster_columns_ = columns;
  raster_x0_ = x0, raster_y0_ = y0, raster_dx_ = dx, raster_dy_ = dy;
}

std::string SvgPlot::Svg(int width, int height) const {
  const double left = 70, right = 20 + (series_.size() > 1 ? 110 : 0), top = 30, bottom = 45;
  Range x, y;
  for (const PlotSeries& s : series_) {
    for (const double v : s.x) x.Add(v);
    for (const double v : s.y) y.Add(v);
  }
  const int rows = raster_columns_ > 0 ? static_cast<int>(raster_.size()) / raster_columns_ : 0;
  if (rows > 0) {
    x.Add(raster_x0_), x.Add(raster_x0_ + raster_columns_ * raster_dx_);
    y.Add(raster_y0_), y.Add(raster_y0_ + rows * raster_dy_);
  }
  x.Pad(), y.Pad();
  double w = width - left - right, h = height - top - bottom;
  if (equal_aspect_) {  // grow the shorter data span so that a metre is as long on both axes
    const double scale = std::max((x.hi - x.lo) / w, (y.hi - y.lo) / h);
    const double cx = 0.5 * (x.lo + x.hi), cy = 0.5 * (y.lo + y.hi);
    x.lo = cx - 0.5 * scale * w, x.hi = cx + 0.5 * scale * w;
    y.lo = cy - 0.5 * scale * h, y.hi = cy + 0.5 * scale * h;
  }
  auto X = [&](double v) { return left + (v - x.lo) / (x.hi - x.lo) * w; };
  auto Y = [&](double v) { return top + h - (v - y.lo) / (y.hi - y.lo) * h; };
  std::string s = "<svg class=\"plot\" id=\"" + id_ + "\" xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(width) +
                  "\" height=\"" + std::to_string(height) + "\" viewBox=\"0 0 " + std::to_string(width) + " " + std::to_string(height) +
                  "\">\n<text x=\"" + Px(left) + "\" y=\"18\" class=\"title\">" + Escaped(title_) + "</text>\n";
  s += "<clipPath id=\"" + id_ + "-clip\"><rect x=\"" + Px(left) + "\" y=\"" + Px(top) + "\" width=\"" + Px(w) + "\" height=\"" + Px(h) +
       "\"/></clipPath>\n<g clip-path=\"url(#" + id_ + "-clip)\">\n";
  if (rows > 0) {
    Range z;
    for (const float v : raster_) z.Add(v);
    for (int j = 0; j < rows; ++j) {
      for (int i = 0; i < raster_columns_; ++i) {
        const float v = raster_[static_cast<std::size_t>(j) * raster_columns_ + i];
        if (!std::isfinite(v)) continue;
        const double x0 = X(raster_x0_ + i * raster_dx_), x1 = X(raster_x0_ + (i + 1) * raster_dx_);
        const double y0 = Y(raster_y0_ + (j + 1) * raster_dy_), y1 = Y(raster_y0_ + j * raster_dy_);
        s += "<rect class=\"data\" x=\"" + Px(x0) + "\" y=\"" + Px(y0) + "\" width=\"" + Px(x1 - x0 + 0.6) + "\" height=\"" +
             Px(y1 - y0 + 0.6) + "\" fill=\"" + Ramp((v - z.lo) / std::max(1e-9, z.hi - z.lo)) + "\"/>";
      }
      s += "\n";
    }
  }
  for (const PlotSeries& ps : series_) {
    if (ps.points) {
      s += "<g fill=\"" + ps.colour + "\">";
      for (std::size_t i = 0; i < ps.x.size(); ++i) {
        if (std::isfinite(ps.y[i])) s += "<circle class=\"data\" cx=\"" + Px(X(ps.x[i])) + "\" cy=\"" + Px(Y(ps.y[i])) + "\" r=\"2.5\"/>";
      }
      s += "</g>\n";
    } else {
      s += "<polyline class=\"data\" fill=\"none\" stroke-width=\"1.5\" stroke=\"" + ps.colour + "\" points=\"";
      for (std::size_t i = 0; i < ps.x.size(); ++i) {
        if (std::isfinite(ps.y[i])) s += Px(X(ps.x[i])) + "," + Px(Y(ps.y[i])) + " ";
      }
      s += "\"/>\n";
    }
  }
  s += "</g>\n<rect x=\"" + Px(left) + "\" y=\"" + Px(top) + "\" width=\"" + Px(w) + "\" height=\"" + Px(h) +
       "\" fill=\"none\" stroke=\"#444\"/>\n";
  for (const double t : Ticks(x.lo, x.hi)) {
    s += "<line x1=\"" + Px(X(t)) + "\" x2=\"" + Px(X(t)) + "\" y1=\"" + Px(top + h) + "\" y2=\"" + Px(top + h + 5) +
         "\" stroke=\"#444\"/><text class=\"tick\" text-anchor=\"middle\" x=\"" + Px(X(t)) + "\" y=\"" + Px(top + h + 18) + "\">" +
         Num(t) + "</text>\n";
  }
  for (const double t : Ticks(y.lo, y.hi)) {
    s += "<line x1=\"" + Px(left - 5) + "\" x2=\"" + Px(left) + "\" y1=\"" + Px(Y(t)) + "\" y2=\"" + Px(Y(t)) +
         "\" stroke=\"#444\"/><text class=\"tick\" text-anchor=\"end\" x=\"" + Px(left - 8) + "\" y=\"" + Px(Y(t) + 4) + "\">" +
         Num(t) + "</text>\n";
  }
  s += "<text class=\"label\" text-anchor=\"middle\" x=\"" + Px(left + w / 2) + "\" y=\"" + Px(height - 6.0) + "\">" +
       Escaped(x_label_) + "</text>\n<text class=\"label\" text-anchor=\"middle\" transform=\"translate(14," + Px(top + h / 2) +
       ") rotate(-90)\">" + Escaped(y_label_) + "</text>\n";
  if (series_.size() > 1) {
    for (std::size_t i = 0; i < series_.size(); ++i) {
      const double ly = top + 12 + 16 * i;
      s += "<rect x=\"" + Px(left + w + 10) + "\" y=\"" + Px(ly - 8) + "\" width=\"12\" height=\"3\" fill=\"" + series_[i].colour +
           "\"/><text class=\"tick\" x=\"" + Px(left + w + 26) + "\" y=\"" + Px(ly) + "\">" + Escaped(series_[i].name) + "</text>\n";
    }
  }
  return s + "</svg>\n";
}

std::string BarChart(const std::string& id, const std::string& title, const std::vector<std::pair<std::string, double>>& bars,
                     const std::string& unit) {
  const int width = 760, row = 22, left = 190, height = 40 + row * static_cast<int>(bars.size());
  double max = 0;
  for (const auto& [label, v] : bars) max = std::max(max, v);
  const double scale = max > 0 ? (width - left - 120) / max : 0;
  std::string s = "<svg class=\"plot\" id=\"" + id + "\" xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(width) +
                  "\" height=\"" + std::to_string(height) + "\">\n<text x=\"10\" y=\"18\" class=\"title\">" + Escaped(title) + "</text>\n";
  for (std::size_t i = 0; i < bars.size(); ++i) {
    const double y = 30 + row * static_cast<double>(i);
    s += "<text class=\"tick\" text-anchor=\"end\" x=\"" + std::to_string(left - 8) + "\" y=\"" + Px(y + 14) + "\">" +
         Escaped(bars[i].first) + "</text><rect class=\"data\" x=\"" + std::to_string(left) + "\" y=\"" + Px(y + 3) + "\" width=\"" +
         Px(std::max(1.0, bars[i].second * scale)) + "\" height=\"15\" fill=\"#4c72b0\"/><text class=\"tick\" x=\"" +
         Px(left + bars[i].second * scale + 6) + "\" y=\"" + Px(y + 14) + "\">" + Num(bars[i].second) + " " + Escaped(unit) +
         "</text>\n";
  }
  return s + "</svg>\n";
}

}  // namespace marssim::app

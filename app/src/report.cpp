#include "report.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <regex>
#include <sstream>

#include "aggregate.hpp"
#include "marssim/app/commands.hpp"
#include "marssim/core/error.hpp"
#include "marssim/core/text_fields.hpp"
#include "marssim/terrain/dem_io.hpp"
#include "svg_plot.hpp"
#include "sweep_plan.hpp"

namespace marssim::app {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

const char* kStyle = R"(body{font-family:DejaVu Sans,Arial,sans-serif;margin:24px;color:#222;max-width:1100px}
h1{font-size:22px}h2{font-size:17px;margin-top:28px;border-bottom:1px solid #ccc}
table{border-collapse:collapse;font-size:13px}td,th{border:1px solid #ccc;padding:3px 7px;text-align:right;white-space:nowrap}
.wide{overflow-x:auto}
th{background:#f0f0f0}td.text,th.text{text-align:left}.title{font-size:14px;font-weight:bold}
.tick{font-size:11px}.label{font-size:12px}.note{color:#555;font-size:13px})";

std::string Number(double v) {
  char s[32];
  std::snprintf(s, sizeof s, "%.6g", v);
  return s;
}

std::string Cell(const Json& v, bool text = false) {
  const std::string shown = v.is_string() ? v.get<std::string>() : v.is_number_float() ? Number(v.get<double>()) : v.dump();
  return std::string("<td") + (text || v.is_string() ? " class=\"text\"" : "") + ">" + Escaped(shown) + "</td>";
}

std::string Page(const std::string& title, const std::string& body) {
  return "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" + Escaped(title) + "</title><style>" + kStyle +
         "</style></head>\n<body>\n<h1>" + Escaped(title) + "</h1>\n" + body + "</body></html>\n";
}

std::string Colour(const std::string& kind, std::size_t i) {
  static const char* kOthers[] = {"#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf"};
  if (kind == "ugv" && i < 2) return i == 0 ? "#d62728" : "#ff9896";  // paper fig. 9: UGV red, UAV blue
  if (kind == "uav" && i < 2) return i == 0 ? "#1f77b4" : "#aec7e8";
  return kOthers[i % 6];
}

struct Track {
  std::vector<double> t, x, y, z;
};

/// A TUM file's positions less `origin`, every `stride`-th row (at most about 2000).
Track ReadTum(const fs::path& path, const double origin[3]) {
  Track all;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    double t, x, y, z;
    if (s >> t >> x >> y >> z) {
      all.t.push_back(t), all.x.push_back(x - origin[0]), all.y.push_back(y - origin[1]), all.z.push_back(z - origin[2]);
    }
  }
  const std::size_t stride = std::max<std::size_t>(1, all.t.size() / 2000);
  Track kept;
  for (std::size_t i = 0; i < all.t.size(); i += stride) {
    kept.t.push_back(all.t[i]), kept.x.push_back(all.x[i]), kept.y.push_back(all.y[i]), kept.z.push_back(all.z[i]);
  }
  return kept;
}

/// |specific force| of an IMU CSV against truth time, at most about 2000 samples.
PlotSeries ImuForce(const fs::path& path, const std::string& name, const std::string& colour) {
  PlotSeries s{name, {}, {}, colour, false};
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::pair<double, double>> rows;
  while (std::getline(in, line)) {
    const std::vector<std::string> f = core::SplitFields(line);
    if (f.size() < 8) continue;
    const double ax = std::stod(f[5]), ay = std::stod(f[6]), az = std::stod(f[7]);
    rows.emplace_back(std::stod(f[0]), std::sqrt(ax * ax + ay * ay + az * az));
  }
  const std::size_t stride = std::max<std::size_t>(1, rows.size() / 2000);
  for (std::size_t i = 0; i < rows.size(); i += stride) s.x.push_back(rows[i].first), s.y.push_back(rows[i].second);
  return s;
}

std::string RunReport(const fs::path& dir, const Json& summary) {
  const double origin[3] = {summary["octomap_origin_m"][0].get<double>(), summary["octomap_origin_m"][1].get<double>(),
                            summary["octomap_origin_m"][2].get<double>()};
  std::string body = "<table>";
  for (const char* key : {"scene", "scene_file", "scene_hash", "seed", "planet", "map_crs", "sim_time_s", "wall_time_s", "real_time_factor"}) {
    if (summary.contains(key)) body += "<tr><th class=\"text\">" + std::string(key) + "</th>" + Cell(summary[key], true) + "</tr>";
  }
  std::string overrides;
  for (const auto& o : summary.value("overrides", Json::array())) overrides += (overrides.empty() ? "" : ", ") + o.get<std::string>();
  body += "<tr><th class=\"text\">overrides</th><td class=\"text\">" + Escaped(overrides.empty() ? "none" : overrides) + "</td></tr></table>\n";

  SvgPlot top("plot-top", "Terrain and truth paths, from above", "east of the map origin [m]", "north of the map origin [m]");
  top.EqualAspect();
  SvgPlot height("plot-height", "Height of each vehicle's body origin against time", "t [s]", "up of the map origin [m]");
  SvgPlot imu("plot-imu", "IMU specific force magnitude", "t [s]", "|f| [m/s²]");
  const fs::path tif = dir / "truth" / "terrain.tif";
  if (fs::exists(tif)) {
    const terrain::HeightGrid g = terrain::LoadDem(tif.string());
    const int stride = std::max(1, (std::max(g.width(), g.height()) + 149) / 150);
    std::vector<float> cells;
    int columns = 0;
    for (int j = 0; j < g.height(); j += stride) {
      columns = 0;
      for (int i = 0; i < g.width(); i += stride, ++columns) cells.push_back(static_cast<float>(g.elevation_m(i, j)));
    }
    const double dx = g.georef().spacing_x_m * stride, dy = g.georef().spacing_y_m * stride;
    top.Raster(cells, columns, g.east_m(0) - origin[0] - 0.5 * dx, g.north_m(0) - origin[1] - 0.5 * dy, dx, dy);
  }
  std::vector<std::pair<std::string, double>> coverage, points;
  std::string sensors = "<table><tr><th class=\"text\">vehicle</th><th class=\"text\">kind</th><th>scans</th><th>points</th>"
                        "<th>surface distance rms [m]</th><th>p95 [m]</th><th>distance travelled [m]</th><th>cross-track rms [m]</th></tr>";
  std::size_t index = 0;
  bool has_imu = false;
  for (const Json& v : summary["vehicles"]) {
    const std::string name = v["name"], kind = v.value("kind", "");
    const std::string colour = Colour(kind, index++);
    const Track track = ReadTum(dir / "trajectories" / (name + "_truth.tum"), origin);
    top.Add({name, track.x, track.y, colour, false});
    height.Add({name, track.t, track.z, colour, false});
    if (fs::exists(dir / "sensors" / name / "imu.csv")) {
      imu.Add(ImuForce(dir / "sensors" / name / "imu.csv", name, colour));
      has_imu = true;
    }
    coverage.emplace_back(name, v.value("map_occupied_voxels", 0.0));
    points.emplace_back(name, v.value("points", 0.0));
    const Json sd = v.value("surface_distance", Json::object());
    sensors += "<tr>" + Cell(name) + Cell(kind) + Cell(v.value("scans", Json(0))) + Cell(v.value("points", Json(0))) +
               Cell(sd.value("rms_m", Json(nullptr))) + Cell(sd.value("p95_m", Json(nullptr))) +
               Cell(v.value("distance_travelled_m", Json(nullptr))) + Cell(v.value("cross_track_rms_m", Json("scripted"))) + "</tr>";
  }
  sensors += "</table>\n";
  if (summary.contains("merged_map_occupied_voxels")) coverage.emplace_back("merged", summary["merged_map_occupied_voxels"].get<double>());
  body += "<h2>Paths</h2>\n" + top.Svg(760, 560) + height.Svg();
  body += "<h2>Navigation</h2>\n<p class=\"note\">This run carries no on-board estimates, so there are no position or "
          "attitude errors, 3σ bounds or NEES to plot. They appear here for runs that write estimates.</p>\n";
  body += "<h2>Map coverage</h2>\n" + BarChart("plot-coverage", "Occupied OctoMap voxels", coverage, "voxels") +
          BarChart("plot-points", "Laser points (valid returns)", points, "points");
  std::vector<std::pair<std::string, double>> phases;
  const Json by_phase = summary.value("wall_time_by_phase_s", Json::object());
  for (const auto& [phase, seconds] : by_phase.items()) phases.emplace_back(phase, seconds.get<double>());
  body += "<h2>Wall time per phase</h2>\n<p class=\"note\">Real-time factor " +
          Number(summary.value("real_time_factor", 0.0)) + " (simulated time over the wall time of the stepped phases).</p>\n" +
          BarChart("plot-phases", "Wall time by phase", phases, "s");
  body += "<h2>Sensors</h2>\n" + sensors;
  if (has_imu) body += imu.Svg();
  std::string faults;
  for (const Json& f : summary.value("faults", Json::array())) faults += "<li>" + Escaped(f.dump()) + "</li>";
  for (const Json& f : summary.value("saturation", Json::array())) faults += "<li>saturation: " + Escaped(f.dump()) + "</li>";
  body += "<h2>Faults</h2>\n" + (faults.empty() ? std::string("<p class=\"note\">none</p>\n") : "<ul>" + faults + "</ul>\n");
  return Page("marssim run: " + summary.value("scene", std::string("?")) + ", seed " + summary["seed"].dump(), body);
}

/// The figures a study reads first, where the runs have them.
bool Headline(const std::string& key) {
  static const std::regex kHeadline(
      R"(real_time_factor|wall_time_s|merged_map_occupied_voxels|cloud_overlaps\[\d+\]\.rms_m|)"
      R"(vehicles\[\d+\]\.(points|surface_distance\.rms_m|cross_track_rms_m|energy_j|map_occupied_voxels))");
  return std::regex_match(key, kHeadline);
}

std::string SweepReport(const fs::path& dir) {
  const SweepPlan plan = ReadSweepPlan(dir);
  const Json aggregate = ComputeAggregate(dir, plan).json;  // the figures as the folders hold them now
  std::vector<std::string> keys;
  for (const Json& run : aggregate["runs"]) {
    for (const auto& [key, value] : run["figures"].items()) {
      if (value.is_number() && Headline(key) && std::find(keys.begin(), keys.end(), key) == keys.end()) keys.push_back(key);
    }
  }
  std::string body = "<p>Scene " + Escaped(plan.scene) + " (hash " + plan.scene_hash + "): " +
                     std::to_string(aggregate["runs"].size()) + " complete runs, " + std::to_string(aggregate["incomplete"].size()) +
                     " incomplete.</p>\n<table><tr><th>variant</th><th class=\"text\">overrides</th></tr>";
  for (std::size_t v = 0; v < plan.variants.size(); ++v) {
    std::string o;
    for (const auto& x : plan.variants[v]) o += (o.empty() ? "" : ", ") + x.Text();
    body += "<tr><td>" + std::to_string(v) + "</td><td class=\"text\">" + Escaped(o.empty() ? "the scene as it is" : o) + "</td></tr>";
  }
  body += "</table>\n<h2>Runs</h2>\n<div class=\"wide\"><table id=\"runs\"><tr><th class=\"text\">run</th><th>variant</th><th>seed</th>";
  for (const std::string& k : keys) body += "<th>" + Escaped(k) + "</th>";
  body += "</tr>\n";
  for (const Json& run : aggregate["runs"]) {
    body += "<tr class=\"run\">" + Cell(run["dir"]) + Cell(run["variant"]) + Cell(run["seed"]);
    for (const std::string& k : keys) body += run["figures"].contains(k) ? Cell(run["figures"][k]) : "<td></td>";
    body += "</tr>\n";
  }
  body += "</table></div>\n<h2>Distributions</h2>\n<p class=\"note\">Each dot is one run, at its seed, coloured by its variant.</p>\n";
  for (std::size_t k = 0; k < keys.size(); ++k) {
    SvgPlot p("plot-dist-" + std::to_string(k), keys[k], "seed", keys[k]);
    for (std::size_t v = 0; v < plan.variants.size(); ++v) {
      PlotSeries s{"variant " + std::to_string(v), {}, {}, Colour("", v), true};
      for (const Json& run : aggregate["runs"]) {
        if (run["variant"] != v || !run["figures"].contains(keys[k])) continue;
        s.x.push_back(run["seed"].get<double>());
        s.y.push_back(run["figures"][keys[k]].get<double>());
      }
      if (!s.x.empty()) p.Add(s);
    }
    body += p.Svg(760, 300);
  }
  return Page("marssim sweep: " + fs::path(plan.scene).filename().string(), body);
}

}  // namespace

void WriteReport(const std::string& dir, const std::string& out) {
  if (out.empty()) throw core::InputError("--out: expected an HTML file name, got an empty path");
  const fs::path d(dir);
  std::string html;
  if (fs::exists(d / "sweep.json")) {
    html = SweepReport(d);
  } else if (fs::exists(d / "summary.json")) {
    std::ifstream in(d / "summary.json");
    const Json summary = Json::parse(in, nullptr, false);
    if (!summary.is_object() || !summary.contains("vehicles") || !summary.contains("octomap_origin_m")) {
      throw core::InputError((d / "summary.json").string() + ": not a marssim run summary");
    }
    html = RunReport(d, summary);
  } else {
    throw core::InputError(dir + ": neither a run (summary.json) nor a sweep (sweep.json) folder");
  }
  std::ofstream file(out, std::ios::binary);
  file << html;
  if (!file.flush()) throw core::InputError(out + ": cannot write the report");
}

void ReportCommand(const std::string& dir, const std::string& out) {
  WriteReport(dir, out);
  std::cout << "wrote " << out << " (" << fs::file_size(out) << " bytes)" << std::endl;
}

}  // namespace marssim::app

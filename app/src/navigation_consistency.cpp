#include "navigation_consistency.hpp"

#include <array>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <string>

#include "marssim/core/chi_square.hpp"

namespace marssim::app {
namespace {

namespace fs = std::filesystem;

/// One run's NEES file: its epochs' true times (as written) and NEES rows.
struct NeesFile {
  std::vector<std::string> times;
  std::vector<std::array<double, 3>> nees;
};

/// False when the file is missing or a row is not a time and three numbers
/// (strtod reads the "nan" the evaluator writes where a NEES is undefined).
bool ReadNees(const fs::path& path, NeesFile* f) {
  std::ifstream in(path);
  std::string line;
  if (!std::getline(in, line)) return false;  // the header
  while (std::getline(in, line)) {
    const std::size_t comma = line.find(',');
    if (comma == std::string::npos) return false;
    f->times.push_back(line.substr(0, comma));
    const char* p = line.c_str() + comma;
    std::array<double, 3> n{};
    for (double& x : n) {
      if (*p != ',') return false;
      char* end = nullptr;
      x = std::strtod(p + 1, &end);
      if (end == p + 1) return false;
      p = end;
    }
    if (*p != '\0') return false;
    f->nees.push_back(n);
  }
  return true;
}

nlohmann::ordered_json Consistency(const std::vector<NeesFile>& files) {
  const double n = static_cast<double>(files.size());
  const double low = core::ChiSquareQuantile(0.025, 3.0 * n) / n, high = core::ChiSquareQuantile(0.975, 3.0 * n) / n;
  nlohmann::ordered_json j;
  j["runs"] = files.size();
  j["epochs"] = files.front().nees.size();
  j["band"] = {low, high};
  const char* names[] = {"position", "velocity", "attitude"};
  for (int q = 0; q < 3; ++q) {
    double sum = 0.0;
    std::size_t epochs = 0, inside = 0;
    for (std::size_t e = 0; e < files.front().nees.size(); ++e) {
      double average = 0.0;
      for (const NeesFile& f : files) average += f.nees[e][q] / n;
      if (std::isnan(average)) continue;
      sum += average;
      ++epochs;
      if (average >= low && average <= high) ++inside;
    }
    j[names[q]] = {{"anees_mean", epochs ? sum / epochs : 0.0}, {"in_band", epochs ? double(inside) / epochs : 0.0},
                   {"epochs", epochs}};
  }
  return j;
}

}  // namespace

nlohmann::ordered_json AverageNees(const std::vector<fs::path>& run_dirs) {
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  if (run_dirs.empty() || !fs::is_directory(run_dirs.front() / "estimates")) return out;
  std::map<std::string, fs::path> vehicles;  // sorted: the output does not depend on the directory order
  for (const auto& entry : fs::directory_iterator(run_dirs.front() / "estimates")) {
    const std::string file = entry.path().filename().string();
    const std::string suffix = "_nees.csv";
    if (file.size() > suffix.size() && file.compare(file.size() - suffix.size(), suffix.size(), suffix) == 0) {
      vehicles[file.substr(0, file.size() - suffix.size())] = entry.path().filename();
    }
  }
  for (const auto& [vehicle, file] : vehicles) {
    std::vector<NeesFile> files(run_dirs.size());
    bool same = true;
    for (std::size_t r = 0; r < run_dirs.size() && same; ++r) {
      same = ReadNees(run_dirs[r] / "estimates" / file, &files[r]) && files[r].times == files.front().times &&
             !files[r].times.empty();
    }
    if (!same) {
      out[vehicle] = {{"note", "left out: the runs' estimates/" + file.string() + " differ in their epochs or are missing"}};
      continue;
    }
    out[vehicle] = Consistency(files);
  }
  return out;
}

}  // namespace marssim::app

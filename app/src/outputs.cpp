#include "marssim/app/outputs.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>

#include "marssim/core/error.hpp"

namespace marssim::app {

OutputFile CreateOutputFile(const std::string& path) {
  OutputFile f(std::fopen(path.c_str(), "w"), &std::fclose);
  if (!f) throw core::InputError(path + ": cannot write");
  return f;
}

void CloseOutputFile(OutputFile& file, const std::string& path) {
  if (!file) return;
  const bool ok = std::ferror(file.get()) == 0;
  if (std::fclose(file.release()) != 0 || !ok) throw core::InputError(path + ": write failed");
}

const char* const kRunOutputs[] = {"summary.json", "summary.json.partial", "clouds", "maps", "trajectories", "truth",
                                    "states", "sensors", "frames", "records", "estimates", "ports.json", "serve.json",
                                    "bridge.json", nullptr};

void PrepareRunFolder(const std::string& out, bool force) {
  namespace fs = std::filesystem;
  if (out.empty()) throw core::InputError("--out: expected a folder for the run's outputs, got an empty path");
  std::error_code ec;
  const fs::file_status status = fs::status(out, ec);
  if (!fs::exists(status)) return;  // created when the run starts writing
  if (!fs::is_directory(status)) throw core::InputError("--out " + out + ": exists and is not a folder");
  std::size_t entries = 0;
  for (auto it = fs::directory_iterator(out, ec); !ec && it != fs::directory_iterator(); it.increment(ec)) ++entries;
  if (ec) throw core::InputError("--out " + out + ": cannot read the folder (" + ec.message() + ")");
  if (entries == 0) return;
  if (!force) {
    throw core::InputError("--out " + out + ": the folder is not empty (" + std::to_string(entries) +
                           " entries); give --force to replace an earlier run's outputs there, or choose a new folder");
  }
  for (const char* const* name = kRunOutputs; *name; ++name) {
    fs::remove_all(fs::path(out) / *name, ec);
    if (ec) throw core::InputError("--out " + out + ": cannot remove " + *name + " (" + ec.message() + ")");
  }
}

ProgressLine::ProgressLine(bool enabled) : enabled_(enabled && isatty(STDERR_FILENO)) {}

void ProgressLine::Update(const char* phase, double done_s, double total_s, double wall_s) const {
  if (!enabled_) return;
  std::fprintf(stderr, "\r[marssim] %s %.1f / %.1f s  wall %.1f s  real-time factor %.2f   ", phase, done_s, total_s,
               wall_s, wall_s > 0 ? done_s / wall_s : 0.0);
  std::fflush(stderr);
}

void ProgressLine::Update(const char* phase, double done, double total, double wall_s, const char* unit) const {
  if (!enabled_) return;
  std::fprintf(stderr, "\r[marssim] %s %.0f / %.0f %s  wall %.1f s                    ", phase, done, total, unit, wall_s);
  std::fflush(stderr);
}

void ProgressLine::Done() const {
  if (enabled_) std::fprintf(stderr, "\n");
}

std::array<std::uint8_t, 3> KindColour(const std::string& kind) {
  if (kind == "ugv") return {255, 0, 0};
  if (kind == "uav") return {0, 0, 255};
  return {200, 200, 200};
}

PlyStream::PlyStream(const std::string& path, const core::MapFrame& frame)
    : path_(path), frame_(frame), file_(CreateOutputFile(path)) {
  std::fputs("ply\nformat binary_little_endian 1.0\ncomment marssim point cloud, map coordinates\nelement vertex ",
             file_.get());
  count_offset_ = std::ftell(file_.get());
  std::fputs("00000000000000000000\nproperty double x\nproperty double y\nproperty double z\n"
             "property uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n",
             file_.get());
}

void PlyStream::Append(const std::vector<Eigen::Vector3d>& points_N, const std::array<std::uint8_t, 3>& rgb) {
  buffer_.resize(points_N.size() * 27);
  char* b = buffer_.data();
  for (const auto& p_N : points_N) {
    const Eigen::Vector3d p_M = frame_.ToMap(p_N);
    std::memcpy(b, p_M.data(), 24);
    std::memcpy(b + 24, rgb.data(), 3);
    b += 27;
  }
  std::fwrite(buffer_.data(), 1, buffer_.size(), file_.get());
  count_ += points_N.size();
}

void PlyStream::Close() {
  if (!file_) return;
  char digits[24];
  std::snprintf(digits, sizeof digits, "%020zu", count_);
  const bool patched = std::fseek(file_.get(), count_offset_, SEEK_SET) == 0 && std::fputs(digits, file_.get()) >= 0;
  CloseOutputFile(file_, path_);
  if (!patched) throw core::InputError(path_ + ": write failed");
}

TumWriter::TumWriter(const std::string& path, const core::MapFrame& frame)
    : path_(path), file_(CreateOutputFile(path)), frame_(frame) {
  std::fprintf(file_.get(), "# marssim truth: t[s] x y z [map m] qx qy qz qw (R_MB, body x fwd y right z down)\n");
}

void TumWriter::Write(const vehicles::Waypoint& w) {
  const Eigen::Vector3d p = frame_.ToMap(w.X_NB.translation());
  Eigen::Quaterniond q(core::MapFrame::R_NM().transpose() * w.X_NB.linear());
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  std::fprintf(file_.get(), "%.9f %.6f %.6f %.6f %.9f %.9f %.9f %.9f\n", core::ToSeconds(w.t), p.x(), p.y(), p.z(), q.x(),
               q.y(), q.z(), q.w());
}

}  // namespace marssim::app

#include "marssim/estimation/height_cells.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace marssim::estimation {

double HeightCell::variance_z() const {
  const double m = sum.z() / count;
  return std::max(0.0, sum_z2 / count - m * m);
}

HeightCells::HeightCells(double north0_m, double east0_m, double spacing_m)
    : north0_m_(north0_m), east0_m_(east0_m), spacing_m_(spacing_m) {}

void HeightCells::Add(const std::vector<Eigen::Vector3d>& points_N, double time_s) {
  for (const Eigen::Vector3d& q : points_N) {
    const int i = static_cast<int>(std::lround((q.y() - east0_m_) / spacing_m_));
    const int j = static_cast<int>(std::lround((q.x() - north0_m_) / spacing_m_));
    HeightCell& c = cells_[Key(i, j)];
    ++c.count;
    c.sum += q;
    c.sum_z2 += q.z() * q.z();
    c.sum_time_s += time_s;
  }
}

std::vector<std::pair<CellIndex, const HeightCell*>> HeightCells::Sorted(int min_points) const {
  std::vector<std::pair<std::int64_t, const HeightCell*>> kept;
  for (const auto& [key, c] : cells_) {
    if (c.count >= min_points) kept.emplace_back(key, &c);
  }
  // The key's high half is the row, its low half the column's bits.
  std::sort(kept.begin(), kept.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::pair<CellIndex, const HeightCell*>> sorted;
  sorted.reserve(kept.size());
  for (const auto& [key, c] : kept) {
    const std::int64_t row = (key - static_cast<std::uint32_t>(key)) / (std::int64_t{1} << 32);
    sorted.emplace_back(CellIndex(static_cast<std::int32_t>(static_cast<std::uint32_t>(key)), static_cast<std::int32_t>(row)), c);
  }
  return sorted;
}

HeightCells::Rasters HeightCells::Raster(int min_points) const {
  const auto cells = Sorted(min_points);
  Rasters r;
  r.height.spacing_m = spacing_m_;
  if (cells.empty()) return r;
  CellIndex lo = cells.front().first, hi = lo;
  for (const auto& [k, c] : cells) {
    lo = lo.cwiseMin(k);
    hi = hi.cwiseMax(k);
  }
  r.height.north0_m = north0_m_ + lo.y() * spacing_m_;
  r.height.east0_m = east0_m_ + lo.x() * spacing_m_;
  r.height.columns = hi.x() - lo.x() + 1;
  r.height.rows = hi.y() - lo.y() + 1;
  const std::size_t n = static_cast<std::size_t>(r.height.columns) * r.height.rows;
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  r.height.height_m.assign(n, kNaN);
  r.count.assign(n, 0.0f);
  r.sigma_m.assign(n, kNaN);
  for (const auto& [k, c] : cells) {
    const std::size_t at = static_cast<std::size_t>(k.y() - lo.y()) * r.height.columns + (k.x() - lo.x());
    r.height.height_m[at] = static_cast<float>(-c->mean().z());
    r.count[at] = static_cast<float>(c->count);
    r.sigma_m[at] = static_cast<float>(std::sqrt(c->variance_z()));
  }
  return r;
}

}  // namespace marssim::estimation

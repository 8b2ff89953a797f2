#include "marssim/app/evaluation.hpp"

#include <Eigen/Eigenvalues>
#include <nanoflann.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "marssim/core/parallel.hpp"

namespace marssim::app {
namespace {

constexpr double kBackOff = 0.25;
constexpr std::size_t kChunk = 4096;

struct CloudAdaptor {
  const std::vector<Eigen::Vector3d>& points;
  std::size_t kdtree_get_point_count() const { return points.size(); }
  double kdtree_get_pt(std::size_t i, std::size_t d) const { return points[i][d]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, CloudAdaptor>,
                                                   CloudAdaptor, 3>;

/// Signed distances from points of `a` to local planes of `b` (NaN where b is sparse).
std::vector<float> PlaneDistances(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b,
                                  double radius, int min_neighbours) {
  std::vector<float> out(a.size(), std::numeric_limits<float>::quiet_NaN());
  if (a.empty() || static_cast<int>(b.size()) < min_neighbours) return out;
  const CloudAdaptor adaptor{b};
  KdTree tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  tree.buildIndex();
  const std::size_t k = static_cast<std::size_t>(min_neighbours) * 2;
  const std::size_t chunks = (a.size() + kChunk - 1) / kChunk;
  core::ParallelFor(chunks, [&](std::size_t c) {
    std::vector<unsigned> idx(k);
    std::vector<double> d2(k);
    for (std::size_t i = c * kChunk; i < std::min(a.size(), (c + 1) * kChunk); ++i) {
      const std::size_t found = tree.knnSearch(a[i].data(), k, idx.data(), d2.data());
      std::size_t within = 0;
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (std::size_t q = 0; q < found; ++q) {
        if (d2[q] > radius * radius) break;
        mean += b[idx[q]];
        ++within;
      }
      if (static_cast<int>(within) < min_neighbours) continue;
      mean /= static_cast<double>(within);
      Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
      for (std::size_t q = 0; q < within; ++q) {
        const Eigen::Vector3d dq = b[idx[q]] - mean;
        cov += dq * dq.transpose();
      }
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
      const Eigen::Vector3d normal = eig.eigenvectors().col(0);  // smallest eigenvalue
      out[i] = static_cast<float>(normal.dot(a[i] - mean));
    }
  });
  return out;
}

}  // namespace

std::vector<float> SurfaceDistances(const terrain::RayScene& scene, const std::vector<Eigen::Vector3d>& points_N,
                                    const std::vector<Eigen::Vector3f>& normals_N) {
  std::vector<float> out(points_N.size(), std::numeric_limits<float>::quiet_NaN());
  const std::size_t chunks = (points_N.size() + kChunk - 1) / kChunk;
  core::ParallelFor(chunks, [&](std::size_t c) {
    const std::size_t begin = c * kChunk, end = std::min(points_N.size(), (c + 1) * kChunk);
    terrain::RayBatch rays;
    rays.Resize(end - begin);
    for (std::size_t i = begin; i < end; ++i) {
      const Eigen::Vector3d n = normals_N[i].cast<double>();
      const Eigen::Vector3d o = points_N[i] + kBackOff * n;
      const std::size_t r = i - begin;
      rays.ox[r] = static_cast<float>(o.x());
      rays.oy[r] = static_cast<float>(o.y());
      rays.oz[r] = static_cast<float>(o.z());
      rays.dx[r] = static_cast<float>(-n.x());
      rays.dy[r] = static_cast<float>(-n.y());
      rays.dz[r] = static_cast<float>(-n.z());
      rays.t_max[r] = static_cast<float>(2.0 * kBackOff);
    }
    scene.Cast(rays);
    for (std::size_t i = begin; i < end; ++i) {
      const float t = rays.t_hit[i - begin];
      if (std::isfinite(t)) out[i] = t - static_cast<float>(kBackOff);  // > 0: point in front of the surface
    }
  });
  return out;
}

ErrorStats Summarise(const std::vector<float>& values) {
  ErrorStats s;
  std::vector<float> abs_values;
  double sum = 0.0, sum2 = 0.0;
  for (float v : values) {
    if (!std::isfinite(v)) continue;
    sum += v;
    sum2 += static_cast<double>(v) * v;
    abs_values.push_back(std::abs(v));
  }
  s.count = abs_values.size();
  if (s.count == 0) return s;
  s.rms_m = std::sqrt(sum2 / static_cast<double>(s.count));
  s.mean_m = sum / static_cast<double>(s.count);
  const std::size_t k = std::min(s.count - 1, static_cast<std::size_t>(0.95 * static_cast<double>(s.count)));
  std::nth_element(abs_values.begin(), abs_values.begin() + static_cast<std::ptrdiff_t>(k), abs_values.end());
  s.p95_m = abs_values[k];
  return s;
}

namespace {

constexpr double kMinBin_m = 1e-6, kBinGrowth = 1.001;
const double kLogGrowth = std::log(kBinGrowth);
const std::size_t kBins = static_cast<std::size_t>(std::ceil(std::log(10.0 / kMinBin_m) / std::log(kBinGrowth))) + 1;

std::size_t BinOf(double v) {
  if (v <= kMinBin_m) return 0;
  return std::min(kBins - 1, static_cast<std::size_t>(std::log(v / kMinBin_m) / kLogGrowth) + 1);
}

using Cell = std::array<std::int64_t, 3>;

Cell CellOf(const Eigen::Vector3d& p, double cell) {
  return {static_cast<std::int64_t>(std::floor(p.x() / cell)), static_cast<std::int64_t>(std::floor(p.y() / cell)),
          static_cast<std::int64_t>(std::floor(p.z() / cell))};
}

/// 21 bits per axis (a hash key: cells 2^21 apart share one, which only costs a lookup).
std::uint64_t CellKey(const Cell& c) {
  return (static_cast<std::uint64_t>(c[0]) & 0x1fffff) | ((static_cast<std::uint64_t>(c[1]) & 0x1fffff) << 21) |
         ((static_cast<std::uint64_t>(c[2]) & 0x1fffff) << 42);
}

}  // namespace

StreamingErrorStats::StreamingErrorStats() : bins_(kBins, 0) {}

void StreamingErrorStats::Add(const std::vector<float>& values) {
  for (const float v : values) {
    if (!std::isfinite(v)) continue;
    ++count_;
    sum_ += v;
    sum2_ += static_cast<double>(v) * v;
    ++bins_[BinOf(std::abs(v))];
  }
}

ErrorStats StreamingErrorStats::Stats() const {
  ErrorStats s;
  s.count = count_;
  if (count_ == 0) return s;
  s.rms_m = std::sqrt(sum2_ / static_cast<double>(count_));
  s.mean_m = sum_ / static_cast<double>(count_);
  // The bin holding the same rank as Summarise's nth_element; its upper edge.
  const std::size_t k = std::min(count_ - 1, static_cast<std::size_t>(0.95 * static_cast<double>(count_)));
  std::size_t seen = 0, b = 0;
  for (; b < kBins; ++b) {
    seen += bins_[b];
    if (seen > k) break;
  }
  s.p95_m = b == 0 ? kMinBin_m : kMinBin_m * std::pow(kBinGrowth, static_cast<double>(b));
  return s;
}

CloudSample::CloudSample(double cell_m, int per_cell, std::size_t max_points)
    : cell_m_(cell_m), per_cell_(per_cell), max_points_(max_points),
      min_(Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity())),
      max_(Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity())) {}

void CloudSample::Add(const std::vector<Eigen::Vector3d>& points_N) {
  offered_ += points_N.size();
  for (const Eigen::Vector3d& p : points_N) {
    if (points_.size() >= max_points_) return;
    std::uint16_t& n = cells_[CellKey(CellOf(p, cell_m_))];
    if (n >= per_cell_) continue;
    ++n;
    points_.push_back(p);
    min_ = min_.cwiseMin(p);
    max_ = max_.cwiseMax(p);
  }
}

bool BoundsMeet(const CloudSample& a, const CloudSample& b, double radius_m) {
  if (a.points().empty() || b.points().empty()) return false;
  return ((a.min().array() - radius_m) <= b.max().array()).all() && ((b.min().array() - radius_m) <= a.max().array()).all();
}

std::array<std::vector<Eigen::Vector3d>, 2> OverlappingParts(const std::vector<Eigen::Vector3d>& a,
                                                             const std::vector<Eigen::Vector3d>& b, double radius_m) {
  const double cell = std::max(radius_m, 0.5);
  auto cells_of = [&](const std::vector<Eigen::Vector3d>& c) {
    std::unordered_set<std::uint64_t> s;
    for (const auto& p : c) s.insert(CellKey(CellOf(p, cell)));
    return s;
  };
  auto near = [&](const std::vector<Eigen::Vector3d>& from, const std::unordered_set<std::uint64_t>& cells) {
    std::vector<Eigen::Vector3d> out;
    for (const auto& p : from) {
      const Cell c = CellOf(p, cell);
      bool hit = false;
      for (int dx = -1; dx <= 1 && !hit; ++dx)
        for (int dy = -1; dy <= 1 && !hit; ++dy)
          for (int dz = -1; dz <= 1 && !hit; ++dz) hit = cells.count(CellKey({c[0] + dx, c[1] + dy, c[2] + dz})) > 0;
      if (hit) out.push_back(p);
    }
    return out;
  };
  return {near(a, cells_of(b)), near(b, cells_of(a))};
}

ErrorStats CloudAgreement(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b,
                          double radius_m, int min_neighbours) {
  std::vector<float> d = PlaneDistances(a, b, radius_m, min_neighbours);
  const std::vector<float> back = PlaneDistances(b, a, radius_m, min_neighbours);
  d.insert(d.end(), back.begin(), back.end());
  ErrorStats s = Summarise(d);
  s.mean_m = 0.0;  // the sign of a PCA normal is arbitrary: no bias from local planes
  return s;
}

std::vector<CloudOverlap> CloudOverlaps(const std::vector<const CloudSample*>& samples, double radius_m,
                                        int min_neighbours,
                                        const std::function<void(std::size_t, std::size_t)>& progress) {
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  for (std::size_t a = 0; a < samples.size(); ++a) {
    for (std::size_t b = a + 1; b < samples.size(); ++b) {
      if (BoundsMeet(*samples[a], *samples[b], radius_m)) pairs.emplace_back(a, b);
    }
  }
  std::vector<CloudOverlap> overlaps;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const auto [a, b] = pairs[k];
    const auto parts = OverlappingParts(samples[a]->points(), samples[b]->points(), radius_m);
    const ErrorStats s = CloudAgreement(parts[0], parts[1], radius_m, min_neighbours);
    if (progress) progress(k + 1, pairs.size());
    if (s.count > 0) overlaps.push_back({a, b, s});
  }
  return overlaps;
}

}  // namespace marssim::app

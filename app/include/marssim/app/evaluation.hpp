#pragma once
#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <functional>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "marssim/terrain/ray_scene.hpp"

namespace marssim::app {

/// Evaluators compare what the vehicles produced with the simulator's truth.
/// They are the only code that reads truth and vehicle output together.

/// Distance of each point to the true surface it came from: the surface is
/// found by casting a ray back along the true normal n from p + 0.25·n, so the
/// result is the point-to-surface distance along n (exact for locally planar
/// surfaces). NaN where the surface is not found within ±0.25 m.
std::vector<float> SurfaceDistances(const terrain::RayScene& scene, const std::vector<Eigen::Vector3d>& points_N,
                                    const std::vector<Eigen::Vector3f>& normals_N);

struct ErrorStats {
  std::size_t count = 0;
  double rms_m = 0.0;
  double mean_m = 0.0;   // signed mean (bias), where meaningful
  double p95_m = 0.0;    // 95th percentile of |error|
};

/// RMS, mean and 95th percentile of the finite values.
ErrorStats Summarise(const std::vector<float>& values);

/// The same figures from values that arrive in batches, in bounded memory: sums
/// for the RMS and mean; |error| in logarithmic bins 0.1 % wide from 1 µm to
/// 10 m for the 95th percentile, which is thus within 0.1 % (and below 1 µm
/// reads as 1 µm).
class StreamingErrorStats {
 public:
  StreamingErrorStats();
  void Add(const std::vector<float>& values);
  ErrorStats Stats() const;

 private:
  std::vector<std::uint64_t> bins_;
  std::size_t count_ = 0;
  double sum_ = 0.0, sum2_ = 0.0;
};

/// A bounded, deterministic subset of a cloud for the overlap evaluator and
/// the viewer: each cell of `cell_m` keeps its first `per_cell` points, and no
/// point is taken once `max_points` are held, so memory follows the surface
/// scanned, not the time spent scanning it. Points are only ever appended.
class CloudSample {
 public:
  CloudSample(double cell_m, int per_cell, std::size_t max_points);
  void Add(const std::vector<Eigen::Vector3d>& points_N);
  const std::vector<Eigen::Vector3d>& points() const { return points_; }
  const Eigen::Vector3d& min() const { return min_; }
  const Eigen::Vector3d& max() const { return max_; }
  std::size_t offered() const { return offered_; }

 private:
  double cell_m_;
  int per_cell_;
  std::size_t max_points_;
  std::unordered_map<std::uint64_t, std::uint16_t> cells_;
  std::vector<Eigen::Vector3d> points_;
  Eigen::Vector3d min_, max_;
  std::size_t offered_ = 0;
};

/// True when the two samples' bounding boxes, grown by `radius_m`, meet: only
/// then can CloudAgreement find any pair of points.
bool BoundsMeet(const CloudSample& a, const CloudSample& b, double radius_m);

/// The points of `a` within about `radius_m` of some point of `b` and vice
/// versa (cells of at least radius_m, with their 26 neighbours): everything
/// CloudAgreement(a, b) uses, so that it gives the same figures on these.
std::array<std::vector<Eigen::Vector3d>, 2> OverlappingParts(const std::vector<Eigen::Vector3d>& a,
                                                             const std::vector<Eigen::Vector3d>& b, double radius_m);

/// Cloud-to-cloud agreement where two clouds overlap: for every point of `a`
/// with at least `min_neighbours` points of `b` within `radius_m`, the signed
/// distance to the plane fitted (PCA) to those neighbours; and the same from b
/// to a. Local-plane distances are not inflated by the clouds' sampling density.
ErrorStats CloudAgreement(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b,
                          double radius_m, int min_neighbours);

/// The agreement of clouds a and b (indices into the samples given) where they overlap.
struct CloudOverlap {
  std::size_t a, b;
  ErrorStats stats;
};

/// CloudAgreement over every pair of cloud samples whose bounds meet
/// (BoundsMeet first, so far-apart members cost nothing), in pair order;
/// pairs with no overlapping points are left out. `progress` (optional)
/// hears (pairs done, pairs to compare).
std::vector<CloudOverlap> CloudOverlaps(const std::vector<const CloudSample*>& samples, double radius_m,
                                        int min_neighbours,
                                        const std::function<void(std::size_t done, std::size_t total)>& progress = nullptr);

}  // namespace marssim::app

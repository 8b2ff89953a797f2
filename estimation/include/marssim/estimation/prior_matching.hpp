#pragma once
// Absolute fixes from an orbital prior map: the vehicle grids the terrain its
// placed scans saw over a window into a local elevation model at the prior's
// posts, finds it in the prior (a coarse search, then point-to-plane
// registration), and measures its pose in N: position, tilt and heading, in
// the directions the terrain constrains.
#include <Eigen/Geometry>

#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>

#include "marssim/core/interval.hpp"
#include "marssim/core/time.hpp"
#include "marssim/estimation/height_cells.hpp"
#include "marssim/estimation/prior_map.hpp"
#include "marssim/estimation/scan_placer.hpp"
#include "marssim/estimation/scan_registration.hpp"

namespace marssim::estimation {

struct PriorMatchingConfig {
  /// How long the local elevation model gathers scans before it is matched.
  /// Its points are placed on the poses the vehicle believed, so the window is
  /// short enough that their drift over it stays below the prior's posts.
  double window_s = 10.0;
  int min_points_per_cell = 3;    // a local cell's height needs this many points
  int min_cells = 50;             // a window with fewer heights is not matched
  /// The coarse search covers ±search_sigmas·σ of the filter's horizontal
  /// position, at least one post and at most max_search_m.
  double search_sigmas = 3.0;
  double max_search_m = 20.0;
  /// The product's stated horizontal (georeferencing) accuracy, 1σ: what no
  /// match can remove, added to every fix's position.
  double horizontal_sigma_m = 0.1;
  /// Its vertical datum's accuracy, 1σ, added to every fix's height: the
  /// prior's elevations are heights in N, so the match fixes the vehicle's too.
  double datum_sigma_m = 0.05;
  double gate_probability = 0.999;  // as laser odometry's: a fix less likely than this is refused
  /// Registration of the prior's posts onto the local elevation model. A
  /// local cell's mean height differs from the prior's post by the relief
  /// below the post's size: range_sigma_m, kernel_m. The flat directions: a
  /// gentle plain still fixes x and y through its small slopes, but a vertical
  /// misfit of plane_bias_m is worth plane_bias_m/ν along a direction of normal RMS ν.
  RegistrationConfig registration = DefaultRegistration();
  static RegistrationConfig DefaultRegistration();
  static constexpr core::Interval kWindow{0.5, 3600.0}, kPoints{1, 1e6}, kCells{6, 1e9}, kSigmas{0.1, 100.0};
  static constexpr core::Interval kSearch{0.0, 10000.0}, kHorizontal{0.0, 1000.0}, kDatum{0.0, 1000.0}, kGate{0.5, 1.0 - 1e-12};
  void Validate() const;  // core::InputError naming the key
};

/// One window's match, for the filter and for the run's record.
struct PriorFix {
  core::Time stamp = 0;            // the window's middle scan's middle beam, where the fix applies
  Eigen::Isometry3d X_NB_placed = Eigen::Isometry3d::Identity();  // the pose the window was placed on there
  int cells = 0;                   // local heights matched
  Eigen::Vector2d coarse_m = Eigen::Vector2d::Zero();  // the coarse search's offset (north, east)
  Registration registration;       // of the prior's posts onto the coarse-shifted local heights
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // where the registration linearised: the placed position, shifted
  /// The fix: z = basisᵀ·δ (δ about `center`, the directions the registration
  /// constrained) with `covariance`, the product's georeferencing σ included;
  /// no columns when the prior constrains none there.
  Eigen::Isometry3d X_NB_measured = Eigen::Isometry3d::Identity();
  Eigen::Matrix<double, 6, Eigen::Dynamic> basis;
  Eigen::MatrixXd covariance;
  /// ∂δ/∂δv (6 × 3): the window's points were placed on poses whose error
  /// drifts with the filter's velocity error δv, a point seen τ from `stamp`
  /// by δv·τ more than the pose there, and the registration reads that drift
  /// as part of δ: a vertical drift over a line scanner's swath as a slope
  /// along it (δv/v) and a shift along it. Found by registering the model
  /// drifted by a probe velocity along each axis of N.
  Eigen::Matrix<double, 6, 3> velocity_sensitivity = Eigen::Matrix<double, 6, 3>::Zero();
  double nis = std::numeric_limits<double>::quiet_NaN();  // as SweepFix's
  bool fused = false;
  /// "no prior under the window", "too few heights (N)", or the registration's status.
  std::string status;
};

class PriorMatcher {
 public:
  PriorMatcher(const PriorMatchingConfig& config, std::shared_ptr<const ElevationPrior> prior);
  /// A scan placed on the vehicle's poses in N (unplaced ones are skipped). A
  /// scan stamped window_s or more after the window's first closes the window
  /// and is left out of it; the window's match is returned, searched within
  /// search_sigmas·`position_sigma_m()` (the filter's horizontal σ, asked for
  /// only then) of its place.
  /// The next window begins with the next scan, placed after the fix was offered.
  std::optional<PriorFix> AddScan(const PlacedScan& scan, const std::function<double()>& position_sigma_m);

 private:
  PriorFix Match(double position_sigma_m) const;
  /// The offset (north, east) and height shift that best fit the heights to
  /// the prior within ±radius, on the prior's posts.
  Eigen::Vector3d CoarseSearch(const std::vector<Eigen::Vector3d>& heights, double radius_m) const;
  /// The local heights, shifted, as an elevation grid on the prior's posts;
  /// `height_sigma_m`: the RMS over the cells of their mean's σ.
  ElevationPrior LocalModel(const std::vector<Eigen::Vector3d>& heights, const Eigen::Vector3d& shift, double height_sigma_m) const;
  /// PriorFix::velocity_sensitivity: each height seen `ages_s` from the fix's
  /// stamp, the posts registered about `center` onto `local` (its surface
  /// `surface`) as the fix was (`registered`).
  Eigen::Matrix<double, 6, 3> VelocitySensitivity(const std::vector<Eigen::Vector3d>& heights, const std::vector<double>& ages_s,
                                                  const Eigen::Vector3d& shift, const ElevationPrior& local, const PriorSurface& surface,
                                                  const std::vector<Eigen::Vector3d>& posts, const Eigen::Vector3d& center,
                                                  const RegistrationConfig& registration, const Registration& registered) const;

  PriorMatchingConfig config_;
  std::shared_ptr<const ElevationPrior> prior_;
  PriorSurface surface_;
  HeightCells cells_;  // the window's points about the prior's posts
  std::optional<core::Time> window_start_;
  std::vector<std::pair<core::Time, Eigen::Isometry3d>> middles_;  // each scan's middle beam and its pose
};

}  // namespace marssim::estimation

#pragma once
// Laser odometry against the vehicle's own local map: the placed scans are
// gathered into sweeps, each sweep registered to the map and then added to it.
#include <Eigen/Geometry>

#include <cstddef>
#include <limits>
#include <optional>
#include <vector>

#include "marssim/estimation/scan_placer.hpp"
#include "marssim/estimation/scan_registration.hpp"
#include "marssim/estimation/surface_map.hpp"

namespace marssim::estimation {

struct LaserOdometryConfig {
  SurfaceMapConfig map;
  RegistrationConfig registration;
  /// A sweep's span: half a revolution of a turret at 4 s per revolution sees
  /// all around; a vertical scanner's sweep is the stretch it flies in this time.
  double sweep_s = 2.0;
  double downsample_m = 0.4;      // the registered sweep keeps one point per cell of this edge
  /// The map takes one point per cell of this edge from each sweep, so that a
  /// voxel's points come from several scan lines before it is full.
  double map_cell_m = 0.2;
  /// The local map's own drift, a random walk of its frame per √m the sweeps'
  /// centres move: new terrain is laid down on registrations of partial
  /// overlap, each a little off, so the map bends as it grows. `marssim bench
  /// slam` leaves 0.038° of rotation and 2.8 cm of translation per turret sweep
  /// on 1 m of travel (most of it along the free x and y): 6.6e-4 rad/√m, and
  /// 2 cm/√m.
  double map_drift_m = 0.02;      // [m/√m]
  double map_drift_rad = 7e-4;    // [rad/√m]
  /// A fix whose innovation is less likely than this under its own covariance
  /// (its NIS above χ²_k's quantile) is refused: a registration that slid.
  double gate_probability = 0.999;
  static constexpr core::Interval kSweep{0.025, 600.0}, kDownsample{0.01, 100.0}, kMapCell{0.01, 100.0}, kDrift{0.0, 1.0};
  static constexpr core::Interval kGate{0.5, 1.0 - 1e-12};
  void Validate() const;          // core::InputError naming the key
};

/// One sweep's outcome, for the filter and for the run's record.
struct SweepFix {
  /// The sweep's instant: its middle scan's middle beam. The INS's error grows
  /// smoothly over a sweep, so the deskewed sweep is bent least about its
  /// middle, and a rigid correction fits the pose there best.
  core::Time stamp = 0;
  /// The pose the sweep was placed on then, in the map's frame K as the filter
  /// believed it when the scans came (K̂⁻¹·X̂_NB).
  Eigen::Isometry3d X_KB_placed = Eigen::Isometry3d::Identity();
  Registration registration;      // against the map as it was before this sweep
  std::size_t points = 0;         // placed points in the sweep
  std::size_t registered = 0;     // of them, after the downsampling
  bool first = false;             // the map's first sweep: it anchors the map, nothing to register against
  double travelled_m = 0.0;       // the sweep's centre from the previous one's
  /// What the filter made of it: the NIS of its innovation (NaN when it was not
  /// offered: the first sweep, no constrained direction, too late), and whether it passed the gate.
  double nis = std::numeric_limits<double>::quiet_NaN();
  bool fused = false;
  /// The body pose in K the registration measures (correction·X_KB_placed).
  Eigen::Isometry3d X_KB() const { return registration.correction * X_KB_placed; }
};

class LaserOdometry {
 public:
  explicit LaserOdometry(const LaserOdometryConfig& config);
  /// A scan placed on the vehicle's poses in N (unplaced ones are skipped),
  /// taken into the map's frame by X_KN, the filter's belief K̂⁻¹ (the map is
  /// kept in K, which the filter's corrections move against N). A scan stamped
  /// at or past the sweep's span closes it: the closed sweep's fix is
  /// returned, and that scan begins the next sweep.
  std::optional<SweepFix> AddScan(PlacedScan scan, const Eigen::Isometry3d& X_KN);
  /// The filter refused the last fix: its sweep stays out of the map, which
  /// holds only what the filter believes. Otherwise a sweep joins the map,
  /// with its correction, when the next one closes (the first one at once).
  void Refuse() { pending_.clear(); }
  const SurfaceMap& map() const { return map_; }

 private:
  SweepFix CloseSweep();
  void JoinPending();

  LaserOdometryConfig config_;
  SurfaceMap map_;
  std::vector<PlacedScan> sweep_;
  std::vector<Eigen::Vector3d> pending_;  // the last closed sweep, corrected, waiting to join the map
  std::optional<Eigen::Vector3d> last_center_;
};

}  // namespace marssim::estimation

#pragma once
// Places a vehicle's scans on its own navigation solutions: each beam at the
// body pose the vehicle believed at the beam's firing stamp. What it gives is
// what the vehicle's clouds and maps are made of.
#include <Eigen/Geometry>

#include <cstdint>
#include <deque>
#include <functional>
#include <optional>
#include <vector>

#include "marssim/comm/laser_mount_geometry.hpp"
#include "marssim/comm/laser_scan.hpp"
#include "marssim/estimation/scan_projection.hpp"

namespace marssim::estimation {

/// One scan as the vehicle placed it, or could not: `placed` is empty for a
/// scan its solutions do not cover (before the levelling, or at the end of a
/// run), or a turret scan whose sync pulse never came.
struct PlacedScan {
  std::size_t laser = 0;
  core::Time stamp = 0;                 // the scan's, on the vehicle's clock
  std::optional<PlacedPoints> placed;   // in N
  core::Time mid_stamp = 0;             // its middle beam's firing stamp
  Eigen::Isometry3d X_NB_mid = Eigen::Isometry3d::Identity();  // the body pose it was placed on there
};

/// A laser as the vehicle places its scans: its mount, and which echoes its clouds hold.
struct PlacedLaser {
  comm::LaserMountGeometry mount;
  CloudEchoes echoes = CloudEchoes::kReported;
};

class ScanPlacer {
 public:
  using Sink = std::function<void(PlacedScan&&)>;
  /// `lasers[k]` is laser k; every scan is handed to `sink` once, in the order it came.
  ScanPlacer(std::vector<PlacedLaser> lasers, Sink sink);

  void AddScan(std::size_t laser, const comm::LaserScan& scan);
  /// A turret's sync pulse, at its scan's stamp (before or after the scan itself).
  void AddSync(std::size_t laser, const comm::TurretSync& sync);
  /// The body pose the vehicle believes at `stamp` (stamps ascending).
  void AddPose(core::Time stamp, const Eigen::Isometry3d& X_NB);
  /// Hands on every scan still waiting, unplaced.
  void Finish();

 private:
  struct Pending {
    std::size_t laser;
    comm::LaserScan scan;
    std::optional<comm::TurretSync> sync;
    core::Time last_beam;
  };
  void PlaceReady();
  /// The pose between the two solutions around t (t inside the history).
  Eigen::Isometry3d PoseAt(core::Time t) const;

  std::vector<PlacedLaser> lasers_;
  Sink sink_;
  std::deque<Pending> pending_;
  std::deque<std::pair<core::Time, Eigen::Isometry3d>> poses_;
  std::optional<core::Time> first_pose_;
  std::vector<std::optional<comm::TurretSync>> early_syncs_;  // per laser: a pulse that came before its scan
};

}  // namespace marssim::estimation

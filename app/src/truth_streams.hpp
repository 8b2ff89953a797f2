#pragma once
// A vehicle's truth written as it becomes final, so that a run need not keep it.
// Private to the runner.
#include <Eigen/Core>

#include <cstdio>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "marssim/app/outputs.hpp"
#include "marssim/app/world.hpp"
#include "marssim/terrain/height_grid.hpp"
#include "marssim/vehicles/trajectory.hpp"

namespace marssim::app {

/// One vehicle's truth files, trajectories/<vehicle>_truth.tum and, for a
/// vehicle with a mission, states/<vehicle>.csv, written a pose and a row at a
/// time; and what the summary needs of the whole path: its length and the
/// region of the map it crossed.
class TruthStreams {
 public:
  /// `tum_path` empty: nothing is written (a viewer); the figures are kept all
  /// the same. `states_path` empty: the vehicle has no states (a scripted route).
  TruthStreams(const core::MapFrame& frame, const std::string& tum_path, const std::string& states_path,
               const std::vector<std::string>& state_header);

  /// Writes the poses of `truth` not taken yet, and hands each to the listener;
  /// a std::logic_error when it dropped one of them first.
  void TakePoses(const vehicles::Trajectory& truth);
  /// Who else hears every pose as it is taken (an evaluator); one at most.
  void Listen(std::function<void(const vehicles::Waypoint&)> listener) { listener_ = std::move(listener); }
  /// Writes state rows: t_s, then the header's columns.
  void TakeStateRows(const std::vector<std::vector<double>>& rows);

  /// Closes the files, keeping the figures; an InputError when a write failed.
  void Close();

  /// Length of the path taken so far, in metres.
  double path_length_m() const { return path_length_m_; }
  /// The map rectangle the positions taken so far lie in (empty before the first).
  const terrain::MapRect& extent_M() const { return extent_M_; }

 private:
  const core::MapFrame& frame_;
  std::optional<TumWriter> tum_;
  std::function<void(const vehicles::Waypoint&)> listener_;
  std::string states_path_;
  OutputFile states_{nullptr, &std::fclose};
  std::size_t poses_taken_ = 0;
  Eigen::Vector3d last_p_NB_ = Eigen::Vector3d::Zero();
  double path_length_m_ = 0.0;
  terrain::MapRect extent_M_;
};

/// The region the vehicles and their lasers reached, in map coordinates: every
/// truth position grown by its vehicle's longest laser range and a margin.
/// truth/terrain.tif covers it rather than the whole DEM.
terrain::MapRect TouchedRegion(const World& w, const std::vector<TruthStreams>& truths);

}  // namespace marssim::app

#pragma once
// The evaluator of a vehicle's own navigation: its estimates against its truth,
// both taken as the run makes them. Private to the runner.
#include <Eigen/Geometry>

#include <cstddef>
#include <deque>
#include <functional>
#include <optional>
#include <vector>

#include "marssim/core/time.hpp"
#include "marssim/vehicles/trajectory.hpp"

namespace marssim::app {

/// How well a vehicle's navigation followed its truth (summary.json: `navigation`).
/// A NEES's mean over the epochs it was defined at, and the fraction inside its band.
struct Nees {
  double mean = 0.0;
  double in_band = 0.0;
};

/// What the evaluator scores of one solution, at true time t: the body pose and
/// velocity in N, and the covariance of [δp, δv] (in N) and of the attitude
/// error (a rotation vector about B's axes).
struct ScoredEstimate {
  core::Time t = 0;
  Eigen::Isometry3d X_NB = Eigen::Isometry3d::Identity();
  Eigen::Vector3d v_NB_N = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, 9, 9> P = Eigen::Matrix<double, 9, 9>::Identity();
};

struct NavigationFigures {
  std::size_t epochs = 0;                 // estimates scored
  double final_horizontal_error_m = 0.0;  // at the last estimate
  double final_vertical_error_m = 0.0;
  double final_horizontal_sigma_m = 0.0;  // the filter's own: √(P_nn + P_ee) at the last estimate
  double final_error_percent_of_distance = 0.0;  // horizontal, of the distance travelled
  double position_ate_rms_m = 0.0;        // RMS of the 3-D position error over the epochs
  double vertical_rms_m = 0.0;            // RMS of its vertical part
  double attitude_rms_deg = 0.0;          // RMS of the angle between the believed and the true attitude
  double heading_rms_deg = 0.0;           // RMS of the believed heading less the true one (yaw from north)
  /// The position error's RMS over the epochs of the first and of the second
  /// half of the path travelled: whether the error grows with distance.
  double position_ate_rms_first_half_m = 0.0;
  double position_ate_rms_second_half_m = 0.0;
  /// Normalised estimation error squared, eᵀ·P⁻¹·e, of the position, the
  /// velocity and the attitude: 3 on average for a consistent filter, inside
  /// χ²(3)'s two-sided 95 % band [0.216, 9.348] in 95 % of the epochs
  /// (Bar-Shalom et al. 2001, §5.4); with the fraction of epochs inside it.
  Nees position_nees, velocity_nees, attitude_nees;
  /// Roll and pitch errors (the attitude error about B's x and y axes), RMS over
  /// the epochs of the second half of the path travelled.
  double roll_rms_second_half_deg = 0.0;
  double pitch_rms_second_half_deg = 0.0;
  /// Relative pose error (Sturm et al. 2012) over the path's 10 m and 100 m
  /// segments: RMS of the translation error of the believed motion over each,
  /// against the true one [m]; 0 where the path was shorter.
  double rpe_10m_rms_m = 0.0;
  double rpe_100m_rms_m = 0.0;
};

class NavigationEvaluator {
 public:
  /// A truth pose, in time order, as the run records it.
  void AddTruth(const vehicles::Waypoint& pose_NB);
  /// Scored once the truth reaches its time, and the truth before it forgotten.
  void AddEstimate(const ScoredEstimate& estimate);
  /// Scores what is left against the truth held at its end: the run is over.
  void Finish();
  /// `distance_m`: the distance the vehicle travelled.
  NavigationFigures Figures(double distance_m) const;
  /// Called at each scored epoch with its true time and its position, velocity
  /// and attitude NEES (NaN where the covariance is not positive definite):
  /// what `marssim sweep` averages across seeds (estimates/<v>_nees.csv).
  using EpochSink = std::function<void(core::Time, const Eigen::Vector3d&)>;
  void SetEpochSink(EpochSink sink) { epoch_sink_ = std::move(sink); }

 private:
  /// A NEES summed over the epochs where its covariance is positive definite.
  struct NeesSum {
    double sum = 0.0;
    std::size_t epochs = 0, in_band = 0;
    /// The epoch's NEES, or NaN (and not counted) where P is not positive definite.
    double Add(const Eigen::Vector3d& e, const Eigen::Matrix3d& P);
    Nees Mean() const;
  };
  /// Roll, pitch and position errors summed over a metre of path.
  struct PathBin {
    double roll_sq = 0.0, pitch_sq = 0.0, position_sq = 0.0;
    std::size_t epochs = 0;
  };
  /// The poses a relative pose error compares, every kRpeStep_m of path.
  struct PathSample {
    double s_m;
    Eigen::Isometry3d X_true, X_estimate;
  };
  struct RpeSum {
    double d_m, sq = 0.0;
    std::size_t segments = 0;
  };
  /// Scores the estimates the truth has reached, oldest first.
  void ScoreReady();
  void Score(const ScoredEstimate& e);
  /// `e_B`: the attitude error as a rotation vector about B's axes (x roll, y pitch).
  void ScorePath(const Eigen::Isometry3d& X_true, const Eigen::Isometry3d& X_estimate, const Eigen::Vector3d& e_B);
  /// The bins of the path's first (or second) half, summed.
  PathBin Half(bool second) const;

  std::optional<vehicles::Trajectory> truth_;
  std::deque<ScoredEstimate> pending_;
  std::size_t epochs_ = 0;
  double position_sq_ = 0.0, vertical_sq_ = 0.0, attitude_sq_ = 0.0, heading_sq_ = 0.0;
  NeesSum position_nees_, velocity_nees_, attitude_nees_;
  EpochSink epoch_sink_;
  Eigen::Vector3d last_error_N_ = Eigen::Vector3d::Zero();
  double last_horizontal_sigma_ = 0.0;
  double path_m_ = 0.0;  // along the true positions scored
  std::optional<Eigen::Vector3d> last_true_p_;
  std::vector<PathBin> path_bins_;
  std::deque<PathSample> path_;
  RpeSum rpe_[2] = {{10.0}, {100.0}};
};

}  // namespace marssim::app

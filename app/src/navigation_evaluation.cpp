#include "navigation_evaluation.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <limits>

#include "marssim/core/rotation.hpp"

namespace marssim::app {
namespace {

// χ²(3)'s 2.5 % and 97.5 % points.
constexpr double kNeesLow = 0.2158, kNeesHigh = 9.3484;
constexpr double kPathBin_m = 1.0;   // the resolution of "the second half of the path"
constexpr double kRpeStep_m = 0.1;   // the spacing of the poses segments start and end at

double Rms(double sum_sq, std::size_t n) { return n > 0 ? std::sqrt(sum_sq / static_cast<double>(n)) : 0.0; }

}  // namespace

void NavigationEvaluator::AddTruth(const vehicles::Waypoint& pose_NB) {
  if (!truth_) {
    truth_.emplace(std::vector<vehicles::Waypoint>{pose_NB});
  } else {
    truth_->Append(pose_NB);
  }
  ScoreReady();
}

void NavigationEvaluator::AddEstimate(const ScoredEstimate& estimate) {
  pending_.push_back(estimate);
  ScoreReady();
}

double NavigationEvaluator::NeesSum::Add(const Eigen::Vector3d& e, const Eigen::Matrix3d& P) {
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(P);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive() || !(ldlt.vectorD().array() > 0.0).all()) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  const double nees = e.dot(ldlt.solve(e));
  sum += nees;
  ++epochs;
  if (nees >= kNeesLow && nees <= kNeesHigh) ++in_band;
  return nees;
}

Nees NavigationEvaluator::NeesSum::Mean() const {
  if (epochs == 0) return {};
  const auto n = static_cast<double>(epochs);
  return {sum / n, static_cast<double>(in_band) / n};
}

void NavigationEvaluator::ScoreReady() {
  while (truth_ && !pending_.empty() && pending_.front().t <= truth_->end_time()) {
    Score(pending_.front());
    pending_.pop_front();
  }
}

void NavigationEvaluator::Finish() {
  if (!truth_) return;
  for (const ScoredEstimate& e : pending_) Score(e);
  pending_.clear();
}

void NavigationEvaluator::Score(const ScoredEstimate& e) {
  const Eigen::Isometry3d X_true = truth_->X_NB(e.t);
  const Eigen::Vector3d v_true = truth_->v_NB_N(e.t);
  truth_->DropBefore(e.t);  // estimates come in time order
  const Eigen::Vector3d dp = e.X_NB.translation() - X_true.translation();
  const Eigen::AngleAxisd error(X_true.linear().transpose() * e.X_NB.linear());
  const double angle = error.angle();
  position_sq_ += dp.squaredNorm();
  vertical_sq_ += dp.z() * dp.z();
  last_horizontal_sigma_ = std::sqrt(std::max(0.0, e.P(0, 0) + e.P(1, 1)));
  attitude_sq_ += angle * angle;
  const double heading = core::YawPitchRollFromRotation(e.X_NB.linear())[0] - core::YawPitchRollFromRotation(X_true.linear())[0];
  const double wrapped = std::remainder(heading, 2.0 * M_PI);
  heading_sq_ += wrapped * wrapped;
  last_error_N_ = dp;
  ++epochs_;
  const Eigen::Vector3d e_B = angle * error.axis();
  ScorePath(X_true, e.X_NB, e_B);
  path_bins_.back().position_sq += dp.squaredNorm();
  const Eigen::Vector3d nees(position_nees_.Add(dp, e.P.topLeftCorner<3, 3>()),
                             velocity_nees_.Add(e.v_NB_N - v_true, e.P.block<3, 3>(3, 3)),
                             attitude_nees_.Add(e_B, e.P.bottomRightCorner<3, 3>()));
  if (epoch_sink_) epoch_sink_(e.t, nees);
}

void NavigationEvaluator::ScorePath(const Eigen::Isometry3d& X_true, const Eigen::Isometry3d& X_estimate,
                                    const Eigen::Vector3d& e_B) {
  if (last_true_p_) path_m_ += (X_true.translation() - *last_true_p_).norm();
  last_true_p_ = X_true.translation();
  const auto bin = static_cast<std::size_t>(path_m_ / kPathBin_m);
  if (path_bins_.size() <= bin) path_bins_.resize(bin + 1);
  path_bins_[bin].roll_sq += e_B.x() * e_B.x();
  path_bins_[bin].pitch_sq += e_B.y() * e_B.y();
  ++path_bins_[bin].epochs;

  if (!path_.empty() && path_m_ - path_.back().s_m < kRpeStep_m) return;
  path_.push_back({path_m_, X_true, X_estimate});
  for (RpeSum& r : rpe_) {
    // The newest pose at least d behind: the segment's start.
    const auto after = std::upper_bound(path_.begin(), path_.end(), path_m_ - r.d_m,
                                        [](double s, const PathSample& p) { return s < p.s_m; });
    if (after == path_.begin()) continue;
    const PathSample& start = *(after - 1);
    const Eigen::Isometry3d moved_true = start.X_true.inverse() * X_true;
    const Eigen::Isometry3d moved_estimate = start.X_estimate.inverse() * X_estimate;
    r.sq += (moved_true.inverse() * moved_estimate).translation().squaredNorm();
    ++r.segments;
  }
  const double longest = rpe_[1].d_m;
  while (path_.size() > 1 && path_[1].s_m <= path_m_ - longest) path_.pop_front();
}

NavigationEvaluator::PathBin NavigationEvaluator::Half(bool second) const {
  const auto middle = std::min(path_bins_.size(), static_cast<std::size_t>(0.5 * path_m_ / kPathBin_m));
  PathBin sum;
  for (std::size_t b = second ? middle : 0; b < (second ? path_bins_.size() : middle); ++b) {
    sum.roll_sq += path_bins_[b].roll_sq;
    sum.pitch_sq += path_bins_[b].pitch_sq;
    sum.position_sq += path_bins_[b].position_sq;
    sum.epochs += path_bins_[b].epochs;
  }
  return sum;
}

NavigationFigures NavigationEvaluator::Figures(double distance_m) const {
  NavigationFigures f;
  f.epochs = epochs_;
  if (epochs_ == 0) return f;
  const auto n = static_cast<double>(epochs_);
  f.final_horizontal_error_m = last_error_N_.head<2>().norm();  // N: north, east, down
  f.final_vertical_error_m = std::abs(last_error_N_.z());
  f.final_horizontal_sigma_m = last_horizontal_sigma_;
  f.final_error_percent_of_distance = distance_m > 0.0 ? 100.0 * f.final_horizontal_error_m / distance_m : 0.0;
  f.position_ate_rms_m = std::sqrt(position_sq_ / n);
  f.vertical_rms_m = std::sqrt(vertical_sq_ / n);
  f.attitude_rms_deg = core::RadToDeg(std::sqrt(attitude_sq_ / n));
  f.position_nees = position_nees_.Mean();
  f.velocity_nees = velocity_nees_.Mean();
  f.attitude_nees = attitude_nees_.Mean();
  f.heading_rms_deg = core::RadToDeg(std::sqrt(heading_sq_ / n));
  const PathBin first_half = Half(false), second_half = Half(true);
  f.position_ate_rms_first_half_m = Rms(first_half.position_sq, first_half.epochs);
  f.position_ate_rms_second_half_m = Rms(second_half.position_sq, second_half.epochs);
  f.roll_rms_second_half_deg = core::RadToDeg(Rms(second_half.roll_sq, second_half.epochs));
  f.pitch_rms_second_half_deg = core::RadToDeg(Rms(second_half.pitch_sq, second_half.epochs));
  f.rpe_10m_rms_m = Rms(rpe_[0].sq, rpe_[0].segments);
  f.rpe_100m_rms_m = Rms(rpe_[1].sq, rpe_[1].segments);
  return f;
}

}  // namespace marssim::app

#pragma once
// A vehicle's on-board navigation in the run: its stack fed the messages that
// left the wire, its estimate written and scored. Private to the runner.
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "marssim/app/outputs.hpp"
#include "marssim/app/world.hpp"
#include "marssim/comm/message_sink.hpp"
#include "marssim/estimation/onboard_stack.hpp"
#include "marssim/vehicles/pilots.hpp"
#include "navigation_evaluation.hpp"

namespace marssim::app {

/// An IMU model's figures as the stack's designers read them off its datasheet.
estimation::ImuNoiseFigures DatasheetFigures(const sensors::ImuModel& m);

/// What vehicle v's stack is built from: the datasheets of its IMU and
/// barometer, its mounts and wheels, and the start pose its scene gives (the
/// landing site's, settled on the DEM as the fleet starts it) with the scene's
/// uncertainty. Nothing of it comes from the run. An InputError for a scene
/// whose vehicle cannot navigate.
estimation::StackConfig StackConfigFor(const World& w, std::size_t v);

/// Vehicle v's stack and what its solutions become: trajectories/<v>_estimate.tum
/// and estimates/<v>.csv on the true time axis, and the navigation figures.
/// Without true times (a bridge to a real rover) the files are on the stamps'
/// axis, the CSV's t_true_s is empty, and nothing is scored.
class OnboardNavigation {
 public:
  /// Which scans the stack places on its solutions for the maps.
  enum class Placement { kAsTheSceneSays, kAlways };
  /// `out` empty: nothing is written (a viewer); the figures are kept.
  OnboardNavigation(const World& w, std::size_t v, const std::string& out, Placement placement = Placement::kAsTheSceneSays);
  ~OnboardNavigation();
  /// The sink the wire hands the vehicle's messages to.
  comm::MessageSink& stack();
  /// The true time of the IMU message the stack is handed next (truth the
  /// stack never sees: it puts the estimate on the truth's time axis).
  void SetTrueTime(core::Time t_true) { t_true_ = t_true; }
  NavigationEvaluator& evaluator() { return evaluator_; }
  /// What the vehicle's pilot follows when it is guided by its estimate, at
  /// `now` on the vehicle's clock: the newest solution carried on to `now` at
  /// its velocity (messages wait in the stamp-order collator for the scan in
  /// progress, up to 25 ms), or the known start pose before the first.
  vehicles::FollowedState Followed(core::Time now) const;
  /// The scans its stack placed on its solutions since the last call, in the order they came.
  std::vector<estimation::PlacedScan> TakePlacedScans() { return std::exchange(placed_, {}); }
  /// The end of the messages: the scans the solutions did not cover go unplaced.
  void FinishScans() { stack_->Finish(); }
  /// Closes the files; an InputError when a write failed.
  void Close();

 private:
  void OnSolution(const estimation::NavigationSolution& s);

  const World& w_;
  std::optional<core::Time> t_true_;
  Eigen::Isometry3d start_X_NB_;
  Eigen::Matrix3d C_BU_;  // the IMU's mount
  std::optional<estimation::NavigationSolution> latest_;
  std::optional<TumWriter> tum_;
  std::string csv_path_, nees_path_, sweeps_path_, prior_path_;
  OutputFile csv_{nullptr, &std::fclose}, nees_{nullptr, &std::fclose}, sweeps_{nullptr, &std::fclose};
  OutputFile prior_{nullptr, &std::fclose};
  void WriteSweep(const estimation::SweepFix& fix);
  void WritePriorFix(const estimation::PriorFix& fix);
  NavigationEvaluator evaluator_;
  std::vector<estimation::PlacedScan> placed_;
  std::unique_ptr<estimation::OnboardStack> stack_;
};

}  // namespace marssim::app

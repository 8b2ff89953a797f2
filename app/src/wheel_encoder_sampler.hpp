#pragma once
// A UGV's wheel encoders latched as its physics wheel angles grow, each sample
// emitted as a message once the angles it reads are final. Private to the runner.
#include "marssim/comm/message_sink.hpp"
#include "marssim/sensors/readout_clock.hpp"
#include "marssim/sensors/wheel_encoders.hpp"
#include "marssim/vehicles/fleet.hpp"

namespace marssim::app {

class WheelEncoderSampler {
 public:
  /// Latches at 0, one period, two periods … up to `end`.
  WheelEncoderSampler(const sensors::WheelEncoderConfig& config, core::Time end);
  /// Emits to `sink`, in time order, every sample up to `t` whose wheel angles
  /// are final (`complete`: the log is whole), stamped by `clock`. The angle
  /// between two physics steps is linear in time.
  void EmitUntil(const vehicles::WheelAngleLog& log, bool complete, core::Time t, const sensors::ReadoutClock& clock,
                 comm::MessageSink& sink);
  /// Every sample before this true time has been emitted.
  core::Time emitted_until() const { return next_; }

 private:
  static std::array<double, 4> AnglesAt(const vehicles::WheelAngleLog& log, core::Time t);

  sensors::WheelEncoderConfig config_;
  core::Time end_, next_ = 0;
};

}  // namespace marssim::app

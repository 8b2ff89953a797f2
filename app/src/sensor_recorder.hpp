#pragma once
// The sensor streams of one vehicle as CSV files (docs/outputs.md:
// OUT/sensors/<vehicle>/laser_<laser>.csv, turret.csv, imu.csv, baro.csv, wheel_encoders.csv),
// written message by message as a sink. Private to the runner.
#include <filesystem>
#include <vector>

#include "marssim/app/outputs.hpp"
#include "marssim/app/world.hpp"
#include "marssim/comm/message_sink.hpp"

namespace marssim::app {

class SensorRecorder : public comm::MessageSink {
 public:
  /// Creates `dir` and one file per sensor of `vehicle`, each with its header row.
  SensorRecorder(const VehicleModel& vehicle, const std::filesystem::path& dir);
  /// Every delivery must carry its true time (the first column).
  void Consume(const comm::Delivery& delivery) override;

 private:
  const VehicleModel& vehicle_;
  std::vector<OutputFile> lasers_;  // by laser index
  OutputFile turret_{nullptr, &std::fclose}, imu_{nullptr, &std::fclose}, baro_{nullptr, &std::fclose},
      wheels_{nullptr, &std::fclose};
};

}  // namespace marssim::app

// `marssim navigate RECORD --out DIR`: runs a vehicle's on-board stack again on
// the messages it received in a run (records/<vehicle>.msgs), and writes its
// estimate as the run did. The stack is built from the run's scene, as in the
// run; the record's true times (records/<vehicle>.times) only put the estimate
// on the truth's time axis. That the estimate comes out byte for byte the
// run's shows that the stack read nothing but its messages.
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "marssim/app/commands.hpp"
#include "marssim/app/outputs.hpp"
#include "marssim/app/world.hpp"
#include "marssim/comm/record.hpp"
#include "marssim/core/error.hpp"
#include "finished_run.hpp"
#include "onboard_navigation.hpp"
#include "true_times.hpp"

namespace marssim::app {
namespace {

namespace fs = std::filesystem;

/// The index of the vehicle `name` of the run's scene, which must navigate.
std::size_t NavigatingVehicle(const World& w, const std::string& name, const std::string& record) {
  for (std::size_t v = 0; v < w.vehicles.size(); ++v) {
    if (w.vehicles[v].name != name) continue;
    if (!w.config.vehicles[v].navigation) throw core::InputError(record + ": vehicle '" + name + "' does not navigate in its scene");
    return v;
  }
  throw core::InputError(record + ": the run's scene has no vehicle '" + name + "'");
}

/// Feeds every frame of the record to the stack, each IMU frame with its true time.
std::size_t Replay(const std::string& record, const std::vector<core::Time>& true_times, OnboardNavigation& navigation) {
  comm::RecordReader reader(record);
  std::size_t frames = 0, imu = 0;
  while (const std::optional<comm::Frame> f = reader.Next()) {
    if (std::holds_alternative<comm::ImuSample>(f->message)) {
      if (imu == true_times.size()) throw core::InputError(record + ": more IMU frames than its .times file has times");
      navigation.SetTrueTime(true_times[imu++]);
    }
    navigation.stack().Consume({f->source, std::nullopt, f->message});
    ++frames;
  }
  if (imu != true_times.size()) {
    throw core::InputError(record + ": " + std::to_string(imu) + " IMU frames, but its .times file has " +
                           std::to_string(true_times.size()) + " times");
  }
  return frames;
}

}  // namespace

void NavigateCommand(const NavigateOptions& o) {
  const fs::path record(o.record);
  if (record.extension() != ".msgs" || record.parent_path().filename() != "records") {
    throw core::InputError(o.record + ": expected a run's records/<vehicle>.msgs");
  }
  PrepareRunFolder(o.out, o.force);
  const std::string name = record.stem().string();
  const FinishedRun run = ReadFinishedRun(record.parent_path().parent_path());
  const World w = BuildWorld(run.scene);
  const std::size_t v = NavigatingVehicle(w, name, o.record);
  const std::vector<core::Time> true_times = ReadTrueTimes((record.parent_path() / (name + ".times")).string());
  comm::RecordReader(o.record);  // a record from another version is refused before anything is written
  for (const char* sub : {"trajectories", "estimates"}) fs::create_directories(fs::path(o.out) / sub);
  std::size_t frames = 0;
  try {
    OnboardNavigation navigation(w, v, o.out);
    frames = Replay(o.record, true_times, navigation);
    navigation.Close();
  } catch (const core::InputError&) {
    // Nothing that looks like a finished estimate stays behind.
    for (const char* sub : {"trajectories", "estimates"}) fs::remove_all(fs::path(o.out) / sub);
    throw;
  }
  std::cout << "wrote " << o.out << " (vehicle " << name << ", " << frames << " frames, " << true_times.size()
            << " IMU samples)" << std::endl;
}

}  // namespace marssim::app

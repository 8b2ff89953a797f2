// `marssim replay RECORD...`: serves message records again over the ports
// `marssim serve` would open (docs/protocol.md), paced by their stamps. A
// record cut short by a killed run is served up to the frame that breaks off.
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <set>

#include "marssim/app/commands.hpp"
#include "marssim/comm/record.hpp"
#include "marssim/comm/wire_link.hpp"
#include "marssim/core/atomic_file.hpp"
#include "marssim/core/error.hpp"
#include "sensor_ports.hpp"
#include "stop_signals.hpp"

namespace marssim::app {
namespace {

using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

void Log(const std::string& line) { std::cerr << "marssim: replay: " << line << std::endl; }

/// The vehicle a record belongs to (RUN/records/<vehicle>.msgs) and its sensors, read once through.
struct RecordInfo {
  std::string path, vehicle;
  std::set<std::uint16_t> sources;
  std::size_t frames = 0;
};

RecordInfo Survey(const std::string& path) {
  if (fs::path(path).extension() != ".msgs") throw core::InputError(path + ": expected a message record <vehicle>.msgs");
  RecordInfo info{path, fs::path(path).stem().string(), {}, 0};
  comm::RecordReader reader(path, comm::TruncatedTail::kStop);
  while (const auto f = reader.Next()) {
    info.sources.insert(f->source);
    ++info.frames;
  }
  if (reader.truncated_tail_bytes() > 0) {
    Log(path + ": the record breaks off at byte " + std::to_string(reader.offset()) + " (" +
        std::to_string(reader.truncated_tail_bytes()) + " bytes of a frame: a run that was stopped); its " +
        std::to_string(info.frames) + " whole frames are served");
  }
  return info;
}

/// One reader per record, each holding its next frame, merged in stamp order.
struct Cursor {
  std::unique_ptr<comm::RecordReader> reader;
  std::optional<comm::Frame> next;
  void Advance() { next = reader->Next(); }
};

}  // namespace

void ReplayCommand(const ReplayOptions& o) {
  std::vector<RecordInfo> records;
  std::vector<std::string> vehicles;
  std::vector<SensorPorts::Stream> streams;
  for (const std::string& path : o.records) {
    records.push_back(Survey(path));
    const RecordInfo& r = records.back();
    if (std::find(vehicles.begin(), vehicles.end(), r.vehicle) != vehicles.end()) {
      throw core::InputError(path + ": a second record of vehicle '" + r.vehicle + "'");
    }
    vehicles.push_back(r.vehicle);
    for (const std::uint16_t s : r.sources) streams.push_back({r.vehicle, SensorPorts::SourceName(s), s});
  }
  const comm::StreamServerConfig config = ServerConfig(o.network);
  comm::StreamServer network(config, Log);
  SensorPorts ports(vehicles, streams, network, PortPlan(o.network, false));
  if (!o.ports_json.empty()) core::WriteFileAtomically(o.ports_json, ports.Json(o.network.bind, "replay"));
  ports.Print(std::cout, o.network.bind);

  const StopSignals signals;
  std::size_t connected = 0;
  while (!stop_signal() && connected < o.wait_clients) {
    network.Pump(50);
    connected = ports.stream_clients();
  }
  std::vector<Cursor> cursors;
  for (const RecordInfo& r : records) {
    cursors.push_back({std::make_unique<comm::RecordReader>(r.path, comm::TruncatedTail::kStop), std::nullopt});
    cursors.back().Advance();
  }
  const auto start = Clock::now();
  std::optional<core::Time> t0;
  std::size_t sent = 0;
  for (;;) {
    std::size_t k = cursors.size();
    for (std::size_t i = 0; i < cursors.size(); ++i) {
      if (cursors[i].next && (k == cursors.size() || comm::StampOf(cursors[i].next->message) <
                                                         comm::StampOf(cursors[k].next->message))) {
        k = i;
      }
    }
    if (k == cursors.size() || stop_signal()) break;
    const comm::Frame& f = *cursors[k].next;
    const core::Time stamp = comm::StampOf(f.message);
    if (!t0) t0 = stamp;
    const auto answer = [&] {
      for (auto& r : network.TakeRequests()) {
        if (ports.AnswerScip(r)) continue;
        network.Send(r.client, r.line == "time" ? "ok " + std::to_string(stamp) + "\n" : "error replay answers only 'time'\n");
      }
    };
    if (o.speed > 0) {  // paced: the frame goes when the wall clock reaches its stamp
      const auto due = start + std::chrono::nanoseconds(static_cast<long long>(static_cast<double>(stamp - *t0) / o.speed));
      while (!stop_signal() && Clock::now() < due) {
        network.Pump(static_cast<int>(std::clamp<long long>(
            std::chrono::duration_cast<std::chrono::milliseconds>(due - Clock::now()).count(), 0, 50)));
        answer();
      }
    } else {  // as fast as the slowest client reads: nothing is dropped
      while (!stop_signal() && network.queued_bytes() > config.max_queue_bytes / 2) {
        network.Pump(10);
        answer();
      }
    }
    answer();
    ports.listener(k).Consume({f.source, std::nullopt, f.message});
    ++sent;
    cursors[k].Advance();
  }
  if (stop_signal()) Log(std::string(stop_signal() == SIGINT ? "SIGINT" : "SIGTERM") + ": stopped");
  if (!stop_signal() && !network.Drain(5000)) Log("some clients had not read everything after 5 s");
  std::cout << "replayed " << sent << " frames of " << records.size() << " records" << std::endl;
}

}  // namespace marssim::app

#pragma once
// The TCP ports of `marssim serve` and `marssim replay` (docs/protocol.md):
// one control port, one stream port per sensor per vehicle, each carrying the
// wire frames (comm/wire.hpp) that the vehicle's on-board stack is handed,
// byte for byte as records/<vehicle>.msgs holds them; then a command port per
// vehicle and a SCIP 2.0 port per laser, where asked for.
#include <cstdint>
#include <map>
#include <ostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "marssim/app/commands.hpp"
#include "marssim/app/world.hpp"
#include "marssim/comm/fixed_layout.hpp"
#include "marssim/comm/message_sink.hpp"
#include "marssim/comm/scip.hpp"
#include "marssim/comm/stream_server.hpp"

namespace marssim::app {

class SensorPorts {
 public:
  struct Stream {
    std::string vehicle, sensor;  // "ugv1", "imu" | "barometer" | "wheel_encoders" | a laser's name
    std::uint16_t source = 0;     // the frames' source id (comm/message_sink.hpp)
    std::size_t endpoint = 0;
    std::size_t fixed_endpoint = 0;  // its fixed-layout records' port
    comm::ByteOrder fixed_order = comm::ByteOrder::kLittle;
  };
  /// Which ports to open; 0 lets the system pick each port of a kind.
  struct Plan {
    std::uint16_t base = 0;                 // the control port; the streams follow it, then the command ports
    bool commands = false;                  // one command port per vehicle
    std::optional<std::uint16_t> scip_base; // one SCIP 2.0 port per laser stream, from here on
    /// The fixed-layout ports' byte orders (comm/fixed_layout.hpp), one per
    /// stream after the command ports: "little" | "big" for every port, or
    /// "VEHICLE/SENSOR=little|big" for one; the last word on a port holds.
    std::vector<std::string> fixed_byte_order;
  };
  /// Opens the ports of `plan`, the streams in their order. `vehicles`: the
  /// names listener() is indexed by.
  SensorPorts(const std::vector<std::string>& vehicles, std::vector<Stream> streams, comm::StreamServer& server,
              const Plan& plan);
  /// A sensor's port name from its source id alone (a record's view):
  /// imu, barometer, wheel_encoders, laser<k>.
  static std::string SourceName(std::uint16_t source);
  /// Every sensor of the world's vehicles, in vehicle then sensor order, lasers by their names.
  static std::vector<Stream> StreamsOf(const World& world);
  static std::vector<std::string> VehiclesOf(const World& world);
  ~SensorPorts();
  std::size_t control() const { return control_; }
  const std::vector<Stream>& streams() const { return streams_; }
  /// Clients on the sensor ports, frames and fixed-layout records alike.
  std::size_t stream_clients() const;
  /// The vehicle whose command port `endpoint` is, if it is one.
  std::optional<std::size_t> CommandedVehicle(std::size_t endpoint) const;
  /// Answers `request` when it came to a SCIP port (false: it did not), and
  /// lets the SCIP sessions of clients that have left go.
  bool AnswerScip(const comm::Request& request);
  /// What vehicle v's stack hears, for Simulation::Listen: each frame goes to
  /// its sensor's port, and each laser scan to the laser's SCIP subscribers.
  comm::MessageSink& listener(std::size_t vehicle);
  /// The port map as ports.json holds it.
  std::string Json(const std::string& bind, const std::string& mode) const;
  /// "control ADDR:PORT", then "VEHICLE/SENSOR ADDR:PORT" per stream, one per line.
  void Print(std::ostream& out, const std::string& bind) const;
  /// Every port's counts, for serve.json.
  std::string StatsJson() const;

 private:
  class Publisher;
  Publisher& PublisherOf(const std::string& vehicle);
  void OpenScip(const std::vector<Stream>& streams, std::uint16_t base);
  /// Each stream's fixed-layout byte order from the plan; an InputError naming a word that is not one.
  static void SetByteOrders(std::vector<Stream>& streams, const std::vector<std::string>& words);
  /// An InputError naming `option` when `ports` ports from `base` would pass 65535.
  static void CheckRange(const char* option, std::uint16_t base, std::size_t ports);
  comm::StreamServer& server_;
  std::size_t control_ = 0;
  std::vector<Stream> streams_;
  std::vector<std::string> vehicles_;
  std::vector<std::unique_ptr<Publisher>> publishers_;  // per vehicle
  std::vector<std::size_t> command_endpoints_;          // per vehicle, with commands
  struct ScipPort {
    std::size_t stream = 0, endpoint = 0;
    std::unique_ptr<comm::ScipDevice> device;
  };
  std::vector<ScipPort> scip_;
};

/// The server's limits, and the ports to open, from the command line's options.
comm::StreamServerConfig ServerConfig(const NetworkOptions& o);
SensorPorts::Plan PortPlan(const NetworkOptions& o, bool commands);

}  // namespace marssim::app

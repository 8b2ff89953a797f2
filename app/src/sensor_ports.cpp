#include "sensor_ports.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <stdexcept>

#include "marssim/comm/wire.hpp"
#include "marssim/comm/wire_link.hpp"
#include "marssim/core/error.hpp"

namespace marssim::app {

/// Sends each delivery's wire frame to the port of the sensor it comes from,
/// and keeps the vehicle's emulated scanners on its readout clock and scans.
class SensorPorts::Publisher : public comm::MessageSink {
 public:
  explicit Publisher(comm::StreamServer& server) : server_(server) {}
  void Consume(const comm::Delivery& d) override {
    const core::Time stamp = comm::StampOf(d.message);
    for (auto& [source, device] : scip_of_source) device->OnStamp(stamp);
    const auto scip = scip_of_source.find(d.source);
    if (const auto* scan = std::get_if<comm::LaserScan>(&d.message); scan && scip != scip_of_source.end()) {
      for (const auto& [client, reply] : scip->second->OnScan(*scan)) server_.Send(client, reply);
    }
    const auto port = endpoint_of_source.find(d.source);
    if (port == endpoint_of_source.end()) return;  // a sensor with no port (none today)
    const std::vector<std::uint8_t> frame = comm::Encode(d.message, d.source);
    server_.Publish(port->second, frame.data(), frame.size());
    const auto fixed = fixed_of_source.find(d.source);
    if (fixed == fixed_of_source.end()) return;
    if (const auto record = fixed->second.encoder.Encode(d.message)) server_.Publish(fixed->second.endpoint, record->data(), record->size());
  }
  struct Fixed {
    std::size_t endpoint;
    comm::FixedRecordEncoder encoder;
  };
  std::map<std::uint16_t, std::size_t> endpoint_of_source;
  std::map<std::uint16_t, Fixed> fixed_of_source;
  std::map<std::uint16_t, comm::ScipDevice*> scip_of_source;

 private:
  comm::StreamServer& server_;
};

std::string SensorPorts::SourceName(std::uint16_t source) {
  switch (source) {
    case comm::kImuSource: return "imu";
    case comm::kBarometerSource: return "barometer";
    case comm::kWheelEncoderSource: return "wheel_encoders";
    default: return "laser" + std::to_string(source - comm::kFirstLaserSource);
  }
}

std::vector<SensorPorts::Stream> SensorPorts::StreamsOf(const World& world) {
  std::vector<Stream> streams;
  for (const VehicleModel& v : world.vehicles) {
    if (v.imu) streams.push_back({v.name, SourceName(comm::kImuSource), comm::kImuSource});
    if (v.barometer) streams.push_back({v.name, SourceName(comm::kBarometerSource), comm::kBarometerSource});
    if (v.wheel_encoders) streams.push_back({v.name, SourceName(comm::kWheelEncoderSource), comm::kWheelEncoderSource});
    for (std::size_t k = 0; k < v.lasers.size(); ++k) streams.push_back({v.name, v.lasers[k].name, comm::LaserSource(k)});
  }
  return streams;
}

std::vector<std::string> SensorPorts::VehiclesOf(const World& world) {
  std::vector<std::string> names;
  for (const VehicleModel& v : world.vehicles) names.push_back(v.name);
  return names;
}

SensorPorts::SensorPorts(const std::vector<std::string>& vehicles, std::vector<Stream> streams,
                         comm::StreamServer& server, const Plan& plan)
    : server_(server), vehicles_(vehicles) {
  SetByteOrders(streams, plan.fixed_byte_order);
  const std::size_t commands = plan.commands ? vehicles.size() : 0;
  const std::size_t ports = 1 + 2 * streams.size() + commands;
  CheckRange("--port-base", plan.base, ports);
  const auto port_at = [&](std::size_t k) { return static_cast<std::uint16_t>(plan.base == 0 ? 0 : plan.base + k); };
  control_ = server.Listen("control", port_at(0), true);
  for (std::size_t v = 0; v < vehicles.size(); ++v) publishers_.push_back(std::make_unique<Publisher>(server));
  for (std::size_t k = 0; k < streams.size(); ++k) {
    Stream& s = streams[k];
    s.endpoint = server.Listen(s.vehicle + "/" + s.sensor, port_at(k + 1), false);
    PublisherOf(s.vehicle).endpoint_of_source[s.source] = s.endpoint;
  }
  for (std::size_t v = 0; plan.commands && v < vehicles.size(); ++v) {
    command_endpoints_.push_back(server.Listen(vehicles[v] + "/command", port_at(1 + streams.size() + v), true));
  }
  for (std::size_t k = 0; k < streams.size(); ++k) {
    Stream& s = streams[k];
    s.fixed_endpoint = server.Listen(s.vehicle + "/" + s.sensor + "/fixed", port_at(1 + streams.size() + commands + k), false);
    PublisherOf(s.vehicle).fixed_of_source.emplace(s.source, Publisher::Fixed{s.fixed_endpoint, comm::FixedRecordEncoder(s.fixed_order)});
  }
  if (plan.scip_base) OpenScip(streams, *plan.scip_base);
  streams_ = std::move(streams);
}

void SensorPorts::OpenScip(const std::vector<Stream>& streams, std::uint16_t base) {
  std::size_t lasers = 0;
  for (const Stream& s : streams) lasers += s.source >= comm::kFirstLaserSource;
  CheckRange("--scip-port", base, lasers);
  for (std::size_t k = 0; k < streams.size(); ++k) {
    const Stream& s = streams[k];
    if (s.source < comm::kFirstLaserSource) continue;
    const auto port = static_cast<std::uint16_t>(base == 0 ? 0 : base + scip_.size());
    ScipPort p{k, server_.Listen(s.vehicle + "/" + s.sensor + "/scip", port, true),
               std::make_unique<comm::ScipDevice>(comm::ScipIdentity{s.vehicle + "/" + s.sensor, "marssim"})};
    PublisherOf(s.vehicle).scip_of_source[s.source] = p.device.get();
    scip_.push_back(std::move(p));
  }
}

SensorPorts::Publisher& SensorPorts::PublisherOf(const std::string& vehicle) {
  const auto v = std::find(vehicles_.begin(), vehicles_.end(), vehicle);
  if (v == vehicles_.end()) throw std::logic_error("SensorPorts: a stream of no vehicle '" + vehicle + "'");
  return *publishers_[static_cast<std::size_t>(v - vehicles_.begin())];
}

void SensorPorts::SetByteOrders(std::vector<Stream>& streams, const std::vector<std::string>& words) {
  for (const std::string& word : words) {
    const std::size_t eq = word.find('=');
    const std::string name = eq == std::string::npos ? "" : word.substr(0, eq);
    const std::string order = eq == std::string::npos ? word : word.substr(eq + 1);
    if (order != "little" && order != "big") {
      throw core::InputError("--fixed-byte-order " + word + ": expected little, big, or VEHICLE/SENSOR=little|big");
    }
    bool named = name.empty();
    for (Stream& s : streams) {
      if (!name.empty() && name != s.vehicle + "/" + s.sensor) continue;
      s.fixed_order = order == "big" ? comm::ByteOrder::kBig : comm::ByteOrder::kLittle;
      named = true;
    }
    if (!named) {
      std::string known;
      for (const Stream& s : streams) known += (known.empty() ? "" : ", ") + s.vehicle + "/" + s.sensor;
      throw core::InputError("--fixed-byte-order " + word + ": no stream '" + name + "'; the streams are " + known);
    }
  }
}

std::size_t SensorPorts::stream_clients() const {
  std::size_t n = 0;
  for (const Stream& s : streams_) n += server_.stats(s.endpoint).clients + server_.stats(s.fixed_endpoint).clients;
  return n;
}

void SensorPorts::CheckRange(const char* option, std::uint16_t base, std::size_t ports) {
  if (base != 0 && base + ports - 1 > 65535) {
    throw core::InputError(std::string(option) + " " + std::to_string(base) + ": " + std::to_string(ports) +
                           " ports are needed, which would pass 65535");
  }
}

bool SensorPorts::AnswerScip(const comm::Request& request) {
  for (const std::uint64_t gone : server_.TakeDepartures()) {
    for (ScipPort& p : scip_) p.device->Forget(gone);
  }
  for (ScipPort& p : scip_) {
    if (p.endpoint != request.endpoint) continue;
    server_.Send(request.client, p.device->Handle(request.client, request.line));
    return true;
  }
  return false;
}

std::optional<std::size_t> SensorPorts::CommandedVehicle(std::size_t endpoint) const {
  for (std::size_t v = 0; v < command_endpoints_.size(); ++v) {
    if (command_endpoints_[v] == endpoint) return v;
  }
  return std::nullopt;
}

SensorPorts::~SensorPorts() = default;

comm::MessageSink& SensorPorts::listener(std::size_t vehicle) { return *publishers_.at(vehicle); }

std::string SensorPorts::Json(const std::string& bind, const std::string& mode) const {
  nlohmann::ordered_json j;
  j["bind"] = bind;
  j["mode"] = mode;
  j["control"] = server_.port(control_);
  j["wire_version"] = comm::kWireVersion;
  nlohmann::ordered_json streams = nlohmann::ordered_json::array();
  for (const Stream& s : streams_) {
    streams.push_back({{"vehicle", s.vehicle}, {"sensor", s.sensor}, {"source", s.source}, {"port", server_.port(s.endpoint)}});
  }
  j["streams"] = streams;
  nlohmann::ordered_json fixed = nlohmann::ordered_json::array();
  for (const Stream& s : streams_) {
    fixed.push_back({{"vehicle", s.vehicle}, {"sensor", s.sensor}, {"port", server_.port(s.fixed_endpoint)},
                     {"doubles", comm::FixedRecordDoubles(s.source)},
                     {"byte_order", s.fixed_order == comm::ByteOrder::kBig ? "big" : "little"}});
  }
  j["fixed"] = fixed;
  if (!command_endpoints_.empty()) {
    nlohmann::ordered_json commands = nlohmann::ordered_json::array();
    for (std::size_t v = 0; v < vehicles_.size(); ++v) {
      commands.push_back({{"vehicle", vehicles_[v]}, {"port", server_.port(command_endpoints_[v])}});
    }
    j["commands"] = commands;
  }
  if (!scip_.empty()) {
    nlohmann::ordered_json scip = nlohmann::ordered_json::array();
    for (const ScipPort& p : scip_) {
      const Stream& s = streams_[p.stream];
      scip.push_back({{"vehicle", s.vehicle}, {"laser", s.sensor}, {"port", server_.port(p.endpoint)}});
    }
    j["scip"] = scip;
  }
  return j.dump(2) + "\n";
}

void SensorPorts::Print(std::ostream& out, const std::string& bind) const {
  out << "control  " << bind << ":" << server_.port(control_) << "\n";
  for (const Stream& s : streams_) out << s.vehicle << "/" << s.sensor << "  " << bind << ":" << server_.port(s.endpoint) << "\n";
  for (std::size_t v = 0; v < command_endpoints_.size(); ++v) {
    out << vehicles_[v] << "/command  " << bind << ":" << server_.port(command_endpoints_[v]) << "\n";
  }
  for (const Stream& s : streams_) out << server_.name(s.fixed_endpoint) << "  " << bind << ":" << server_.port(s.fixed_endpoint) << "\n";
  for (const ScipPort& p : scip_) out << server_.name(p.endpoint) << "  " << bind << ":" << server_.port(p.endpoint) << "\n";
  out << std::flush;
}

std::string SensorPorts::StatsJson() const {
  nlohmann::ordered_json ports = nlohmann::ordered_json::array();
  for (std::size_t e = 0; e < server_.endpoints(); ++e) {
    const comm::EndpointStats& s = server_.stats(e);
    ports.push_back({{"name", server_.name(e)},
                     {"port", server_.port(e)},
                     {"clients_accepted", s.accepted},
                     {"clients_refused", s.refused},
                     {"clients_dropped_for_protocol", s.protocol_drops},
                     {"frames_queued", s.frames_queued},
                     {"frames_dropped", s.frames_dropped},
                     {"bytes_sent", s.bytes_sent}});
  }
  return nlohmann::ordered_json{{"ports", ports}}.dump(2) + "\n";
}

comm::StreamServerConfig ServerConfig(const NetworkOptions& o) {
  comm::StreamServerConfig c;
  c.bind = o.bind;
  c.max_queue_bytes = static_cast<std::size_t>(o.queue_mb * 1024 * 1024);
  return c;
}

SensorPorts::Plan PortPlan(const NetworkOptions& o, bool commands) {
  return {static_cast<std::uint16_t>(o.port_base), commands, static_cast<std::uint16_t>(o.scip_port), o.fixed_byte_order};
}

}  // namespace marssim::app

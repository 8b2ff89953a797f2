// `marssim bridge SCENE --vehicle V --out DIR`: vehicle V's on-board stack run
// live on the wire-frame streams of a rover — or of `marssim serve` or
// `marssim replay` — over TCP, and on lasers read over SCIP 2.0
// (docs/protocol.md). The scene describes the
// rover: what its stack knows of its hardware and where it starts. The links'
// frames are merged into the stamp order a run hands its stack, so a bridge
// fed by a replay of a run's record reproduces the run's estimate byte for byte.
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>

#include "marssim/app/commands.hpp"
#include "marssim/app/outputs.hpp"
#include "marssim/app/world.hpp"
#include "marssim/comm/frame_links.hpp"
#include "marssim/comm/record.hpp"
#include "marssim/core/atomic_file.hpp"
#include "marssim/core/error.hpp"
#include "marssim/estimation/occupancy_mapper.hpp"
#include "link_merge.hpp"
#include "onboard_navigation.hpp"
#include "scip_stamps.hpp"
#include "stop_signals.hpp"
#include "true_times.hpp"

namespace marssim::app {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

void Log(const std::string& line) { std::cerr << "marssim: bridge: " << line << std::endl; }

std::size_t VehicleIndex(const World& w, const std::string& name, const std::string& scene) {
  for (std::size_t v = 0; v < w.vehicles.size(); ++v) {
    if (w.vehicles[v].name != name) continue;
    if (!w.config.vehicles[v].navigation) throw core::InputError(scene + ": vehicle '" + name + "' has no navigation key");
    return v;
  }
  throw core::InputError("--vehicle: the scene " + scene + " has no vehicle '" + name + "'");
}

/// The links of `vehicle` in serve's or replay's port map.
std::vector<comm::LinkAddress> LinksFromPortsJson(const std::string& path, const std::string& vehicle) {
  std::ifstream in(path);
  if (!in) throw core::InputError("--ports-json: cannot read " + path);
  const Json j = Json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.contains("bind") || !j.contains("streams") || !j["streams"].is_array()) {
    throw core::InputError(path + ": not a port map of marssim serve or replay (expected 'bind' and 'streams')");
  }
  std::vector<comm::LinkAddress> links;
  try {
    std::string host = j["bind"].get<std::string>();
    if (host == "0.0.0.0") host = "127.0.0.1";
    for (const Json& s : j["streams"]) {
      if (s.at("vehicle").get<std::string>() != vehicle) continue;
      const std::string name = vehicle + "/" + s.at("sensor").get<std::string>();
      links.push_back(comm::ParseLinkAddress(path + ": " + name, host + ":" + std::to_string(s.at("port").get<int>())));
      links.back().name = name;
    }
  } catch (const Json::exception& e) {
    throw core::InputError(path + ": not a port map of marssim serve or replay (" + e.what() + ")");
  }
  if (links.empty()) throw core::InputError(path + ": no streams of vehicle '" + vehicle + "'");
  return links;
}

/// The --scip links: each laser named, by its source, on its HOST:PORT.
std::vector<comm::LinkAddress> ScipLinks(const World& w, std::size_t v, const std::vector<std::string>& words) {
  std::vector<comm::LinkAddress> links;
  const std::vector<LaserInstance>& lasers = w.vehicles[v].lasers;
  for (const std::string& word : words) {
    const std::size_t eq = word.find('=');
    const std::string name = word.substr(0, eq == std::string::npos ? 0 : eq);
    std::size_t k = 0;
    while (k < lasers.size() && lasers[k].name != name) ++k;
    if (k == lasers.size()) {
      std::string known;
      for (const LaserInstance& l : lasers) known += (known.empty() ? "" : ", ") + l.name;
      throw core::InputError("--scip " + word + ": expected LASER=HOST:PORT with LASER one of the vehicle's lasers (" +
                             (known.empty() ? "it has none" : known) + ")");
    }
    comm::LinkAddress a = comm::ParseLinkAddress("--scip " + word, word.substr(eq + 1));
    a.name = w.vehicles[v].name + "/" + name + " (SCIP)";
    a.scip_source = comm::LaserSource(k);
    links.push_back(a);
  }
  return links;
}

/// Where the links' frames go: a laser read over SCIP takes its scans from its
/// SCIP link (on its sync pulses' stamps, ScipStamps) and no more from the
/// wire; truth never goes on.
class Intake {
 public:
  Intake(const World& w, std::size_t v, const std::vector<comm::LinkAddress>& links) : links_(links) {
    for (std::size_t k = 0; k < links.size(); ++k) {
      if (!links[k].scip_source) continue;
      const std::size_t laser = *links[k].scip_source - comm::kFirstLaserSource;
      scip_.emplace(*links[k].scip_source, Scip{k, ScipStamps(w.config.vehicles[v].lasers[laser].mount == "turret")});
    }
  }
  void Take(std::size_t k, comm::Frame&& f, LinkMerge& merge) {
    const auto now = LinkMerge::Clock::now();
    if (std::holds_alternative<comm::TruthPose>(f.message)) {  // the stack never takes the simulator's truth
      if (truth_refused_++ == 0) Log(links_[k].name + ": a truth-pose frame; dropped (and any more, counted)");
      return;
    }
    const auto scip = scip_.find(f.source);
    if (scip == scip_.end()) return merge.Add(k, f, now);
    Scip& s = scip->second;
    auto add = [&](std::vector<comm::LaserScan>&& scans) {
      for (comm::LaserScan& scan : scans) merge.Add(s.link, comm::Frame{f.source, std::move(scan)}, now);
    };
    if (links_[k].scip_source) return add(s.stamps.AddScan(std::get<comm::LaserScan>(std::move(f.message))));
    if (std::holds_alternative<comm::LaserScan>(f.message)) {
      ++replaced_;  // the wire's copy of a scan the SCIP link brings
      return;
    }
    if (const auto* sync = std::get_if<comm::TurretSync>(&f.message)) {
      const core::Time stamp = sync->stamp;
      merge.Add(k, f, now);
      return add(s.stamps.AddSync(stamp));
    }
    merge.Add(k, f, now);
  }
  Json Figures() const {
    std::uint64_t unmatched = 0;
    for (const auto& [source, s] : scip_) unmatched += s.stamps.unmatched();
    return {{"truth_frames_refused", truth_refused_}, {"wire_scans_replaced_by_scip", replaced_},
            {"scip_scans_without_sync", unmatched}};
  }

 private:
  struct Scip {
    std::size_t link;
    ScipStamps stamps;
  };
  const std::vector<comm::LinkAddress>& links_;
  std::map<std::uint16_t, Scip> scip_;
  std::uint64_t truth_refused_ = 0, replaced_ = 0;
};

/// After the merge: the record of what the stack was handed, then the stack,
/// each IMU frame with its true time when a times file gives them.
class ToStack : public comm::MessageSink {
 public:
  ToStack(OnboardNavigation& navigation, const std::string& record, std::vector<core::Time> true_times, std::string times)
      : navigation_(navigation), record_(record), true_times_(std::move(true_times)), times_(std::move(times)) {}
  void Consume(const comm::Delivery& d) override {
    if (std::holds_alternative<comm::ImuSample>(d.message) && !times_.empty()) {
      if (imu_ == true_times_.size()) throw core::InputError(times_ + ": more IMU frames came than it has times");
      navigation_.SetTrueTime(true_times_[imu_]);
    }
    imu_ += std::holds_alternative<comm::ImuSample>(d.message) ? 1 : 0;
    record_.Consume(d);
    navigation_.stack().Consume(d);
    ++frames_;
  }
  void Close() { record_.Close(); }
  std::size_t frames() const { return frames_; }
  std::size_t imu() const { return imu_; }
  std::size_t times() const { return true_times_.size(); }

 private:
  OnboardNavigation& navigation_;
  comm::RecordWriter record_;
  std::vector<core::Time> true_times_;
  std::string times_;
  std::size_t imu_ = 0, frames_ = 0;
};

/// The vehicle's own cloud and OctoMap, of the scans its stack placed.
class BridgeMap {
 public:
  BridgeMap(const World& w, std::size_t v, const fs::path& out)
      : name_(w.vehicles[v].name), rgb_(KindColour(w.vehicles[v].kind)), mapper_(w.config.mapping),
        cloud_((out / "clouds" / (name_ + ".ply")).string(), w.frame), out_(out) {}
  void Add(std::vector<estimation::PlacedScan>&& scans) {
    for (const estimation::PlacedScan& s : scans) {
      if (!s.placed) {
        ++unplaced_;
        continue;
      }
      std::vector<Eigen::Vector3d> p_W;
      p_W.reserve(s.placed->points_A.size());
      for (const Eigen::Vector3d& q : s.placed->points_A) p_W.push_back(core::MapFrame::NavToWorld(q));
      mapper_.InsertScan(core::MapFrame::NavToWorld(s.placed->origin_A), p_W);
      cloud_.Append(s.placed->points_A, rgb_);
      ++placed_;
    }
  }
  void Close() {
    cloud_.Close();
    mapper_.WriteBinary((out_ / "maps" / (name_ + ".bt")).string());
  }
  Json Figures() const { return {{"scans_placed", placed_}, {"scans_unplaced", unplaced_}, {"points", cloud_.count()}}; }

 private:
  std::string name_;
  std::array<std::uint8_t, 3> rgb_;
  estimation::OccupancyMapper mapper_;
  PlyStream cloud_;
  fs::path out_;
  std::size_t placed_ = 0, unplaced_ = 0;
};

Json LinkFigures(const comm::FrameLinks& links, const LinkMerge& merge, std::size_t k) {
  const comm::LinkStats s = links.stats(k);
  const MergedLinkStats& m = merge.stats(k);
  return {{"link", links.address(k).name}, {"address", links.address(k).host + ":" + std::to_string(links.address(k).port)},
          {"bytes", s.bytes}, {"frames", s.frames.frames}, {"bytes_skipped", s.frames.bytes_skipped},
          {"bad_crc", s.frames.bad_crc}, {"oversized", s.frames.oversized}, {"bad_version", s.frames.bad_version},
          {"undecodable", s.frames.undecodable}, {"broke_off_bytes", s.broke_off_bytes}, {"late", m.late},
          {"stalls", m.stalls}};
}

/// Hands on what the links bring until every one has closed or a signal
/// came; a progress line every 10 s.
void Relay(comm::FrameLinks& links, LinkMerge& merge, OnboardNavigation& navigation, BridgeMap& map, const ToStack& to_stack) {
  std::vector<bool> open(links.size(), true);
  auto next_progress = LinkMerge::Clock::now() + std::chrono::seconds(10);
  while (!stop_signal() && links.Poll(100)) {
    for (std::size_t k = 0; k < links.size(); ++k) {
      if (open[k] && !links.stats(k).open) merge.Close(k);
      open[k] = links.stats(k).open;
    }
    const auto now = LinkMerge::Clock::now();
    merge.Release(now);
    map.Add(navigation.TakePlacedScans());
    if (now >= next_progress) {
      Log(std::to_string(to_stack.frames()) + " frames to the stack so far");
      next_progress = now + std::chrono::seconds(10);
    }
  }
}

void WriteReport(const fs::path& path, const std::string& vehicle, const ToStack& to_stack, const Intake& intake,
                 const BridgeMap& map, const comm::FrameLinks& links, const LinkMerge& merge) {
  Json j = {{"vehicle", vehicle}, {"frames_to_stack", to_stack.frames()}, {"imu_frames", to_stack.imu()}};
  j.update(intake.Figures());
  j["map"] = map.Figures();
  j["links"] = Json::array();
  for (std::size_t k = 0; k < links.size(); ++k) j["links"].push_back(LinkFigures(links, merge, k));
  core::WriteFileAtomically(path, j.dump(2) + "\n");
}

}  // namespace

void BridgeCommand(const BridgeOptions& o) {
  if (o.ports_json.empty() == o.streams.empty()) throw core::InputError("bridge: expected --ports-json FILE or --stream HOST:PORT (one of them)");
  PrepareRunFolder(o.out, o.force);
  const World w = BuildWorld(LoadScene(o.scene, o.overrides));
  const std::size_t v = VehicleIndex(w, o.vehicle, o.scene);
  std::vector<comm::LinkAddress> addresses;
  if (!o.ports_json.empty()) addresses = LinksFromPortsJson(o.ports_json, o.vehicle);
  for (const std::string& s : o.streams) addresses.push_back(comm::ParseLinkAddress("--stream " + s, s));
  std::vector<core::Time> true_times;
  if (!o.times.empty()) true_times = ReadTrueTimes(o.times);

  // The links first: nothing is written for a rover that does not answer.
  for (comm::LinkAddress& a : ScipLinks(w, v, o.scip)) addresses.push_back(std::move(a));
  std::optional<LinkMerge> merge;
  Intake intake(w, v, addresses);
  comm::FrameLinks links(addresses, [&](std::size_t k, comm::Frame&& f) { intake.Take(k, std::move(f), *merge); }, Log);
  const StopSignals signals;
  links.Connect(o.connect_timeout_s);
  Log("connected to " + std::to_string(links.size()) + " links of vehicle '" + o.vehicle + "'");

  const fs::path out(o.out);
  for (const char* sub : {"records", "trajectories", "estimates", "clouds", "maps"}) fs::create_directories(out / sub);
  OnboardNavigation navigation(w, v, o.out, OnboardNavigation::Placement::kAlways);
  BridgeMap map(w, v, out);
  ToStack to_stack(navigation, (out / "records" / (o.vehicle + ".msgs")).string(), std::move(true_times), o.times);
  std::vector<std::string> names;
  for (const comm::LinkAddress& a : addresses) names.push_back(a.name);
  merge.emplace(names, to_stack, std::chrono::duration_cast<LinkMerge::Clock::duration>(std::chrono::duration<double>(o.stall_s)), Log);
  Relay(links, *merge, navigation, map, to_stack);
  if (stop_signal()) Log(std::string(stop_signal() == SIGINT ? "SIGINT" : "SIGTERM") + ": stopped; writing the outputs");
  links.CloseAll();
  merge->Flush();
  navigation.FinishScans();
  map.Add(navigation.TakePlacedScans());
  navigation.Close();
  to_stack.Close();
  map.Close();
  if (!o.times.empty() && to_stack.imu() != to_stack.times()) {
    Log(o.times + ": has times for " + std::to_string(to_stack.times()) + " IMU frames; " + std::to_string(to_stack.imu()) + " came");
  }
  WriteReport(out / "bridge.json", o.vehicle, to_stack, intake, map, links, *merge);
  std::cout << "wrote " << o.out << " (vehicle " << o.vehicle << ", " << to_stack.frames() << " frames from "
            << links.size() << " links)" << std::endl;
}

}  // namespace marssim::app

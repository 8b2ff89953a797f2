// `marssim serve`: a run whose sensors stream over TCP while it goes, paced by
// the wall clock or stepped by an external controller (docs/protocol.md).
// Requests are taken and answered only between AdvanceTo calls, so what the
// network does never reaches inside a step: lock-step outputs equal `marssim run`'s.
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <vector>

#include "marssim/app/commands.hpp"
#include "marssim/app/outputs.hpp"
#include "marssim/app/runner.hpp"
#include "marssim/app/scene_config.hpp"
#include "marssim/core/atomic_file.hpp"
#include "marssim/core/error.hpp"
#include "sensor_ports.hpp"
#include "stop_signals.hpp"

namespace marssim::app {
namespace {

using core::Time;
using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

constexpr Time kPumpEvery = core::kNanosecondsPerSecond / 10;  // sim time between batches of frames inside a long step
constexpr Time kRealTimeTick = core::kNanosecondsPerSecond / 100;

void Log(const std::string& line) { std::cerr << "marssim: serve: " << line << std::endl; }

/// The run and its ports, and the control port's protocol.
class Server {
 public:
  Server(Simulation& sim, comm::StreamServer& server, SensorPorts& ports, const ServeOptions& o)
      : sim_(sim), server_(server), ports_(ports), o_(o), rate_hz_(sim.world().config.physics_rate_hz) {}

  void Lockstep() {
    auto heard = Clock::now();
    while (Serving()) {
      server_.Pump(50);
      if (Answer()) heard = Clock::now();
      if (Clock::now() - heard > std::chrono::duration<double>(o_.wait_report_s)) {
        std::ostringstream line;
        line << "waiting for a step on the control port " << server_.port(ports_.control()) << " at t = "
             << core::ToSeconds(sim_.time()) << " s (no step for " << o_.wait_report_s << " s)";
        Log(line.str());
        heard = Clock::now();
      }
    }
  }

  void RealTime() {
    const auto start = Clock::now();
    bool warned = false;
    while (Serving()) {
      const Time to = std::min(sim_.end(), sim_.time() + kRealTimeTick);
      sim_.AdvanceTo(to);
      for (;;) {
        const Time ahead = to - std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - start).count();
        server_.Pump(static_cast<int>(std::clamp<Time>(ahead / 1000000, 0, 50)));
        Answer();
        if (ahead <= 0 || !Serving()) {
          if (-ahead > core::kNanosecondsPerSecond && !warned) {
            Log("the simulation runs behind the wall clock (more than 1 s at t = " + std::to_string(core::ToSeconds(to)) + " s)");
            warned = true;
          }
          break;
        }
      }
    }
  }

  /// Advances to the scene's end, pumping between chunks (after `finish`).
  void Finish() {
    while (sim_.time() < sim_.end() && !stop_signal()) Advance(sim_.end());
  }

 private:
  bool Serving() const { return !stop_signal() && !finishing_ && sim_.time() < sim_.end(); }

  /// Advances to `t`, what was published sent every kPumpEvery of sim time.
  void Advance(Time t) {
    t = std::min(t, sim_.end());
    while (sim_.time() < t) {
      sim_.AdvanceTo(std::min(t, sim_.time() + kPumpEvery));
      server_.Pump(0);
    }
  }

  /// Answers every request line; true when one was a step.
  bool Answer() {
    bool stepped = false;
    for (const comm::Request& r : server_.TakeRequests()) {
      if (ports_.AnswerScip(r)) continue;
      const std::optional<std::size_t> vehicle = ports_.CommandedVehicle(r.endpoint);
      server_.Send(r.client, (vehicle ? CommandReply(*vehicle, r.line) : Reply(r.line, &stepped)) + "\n");
    }
    return stepped;
  }

  std::string Reply(const std::string& line, bool* stepped) {
    std::istringstream in(line);
    std::string verb;
    in >> verb;
    if (verb == "time") return Now();
    if (verb == "finish") {
      finishing_ = true;
      return Now();
    }
    if (verb != "step") return "error unknown request '" + line + "': expected step N, time or finish";
    if (!o_.lockstep) return "error step: this server runs in real time; start it with --lockstep to step it";
    long long n = 0;
    std::string rest;
    if (!(in >> n) || (in >> rest) || n < 1 || n > 100000000) {
      return "error '" + line + "': expected step N with N physics steps in [1, 100000000]";
    }
    steps_ += n;
    Advance(core::FromSeconds(static_cast<double>(steps_) / rate_hz_));
    *stepped = true;
    return Now();
  }

  /// A command port's request: the vehicle drives on it from the next physics step.
  std::string CommandReply(std::size_t vehicle, const std::string& line) {
    std::istringstream in(line);
    std::string verb;
    in >> verb;
    std::vector<double> values;
    for (double x; in >> x;) values.push_back(x);
    const bool whole = in.eof();  // nothing but numbers after the verb
    const bool ugv = sim_.world().vehicles.at(vehicle).kind == "ugv";
    using Kind = vehicles::ExternalCommand::Kind;
    try {
      if (verb == "pilot" && values.empty() && whole) {
        sim_.Command(vehicle, std::nullopt);
      } else if ((verb == "wheels" || verb == "rotors") && values.size() == 4 && whole) {
        vehicles::ExternalCommand c{verb == "wheels" ? Kind::kWheelSpeeds : Kind::kRotorSpeeds, {}};
        std::copy(values.begin(), values.end(), c.radps.begin());
        sim_.Command(vehicle, c);
      } else if (verb == "velocity" && values.size() == 2 && whole) {
        sim_.Command(vehicle, vehicles::ExternalCommand{Kind::kBodyVelocity, {}, values[0], values[1]});
      } else if (verb == "waypoint" && values.size() >= 2 && values.size() <= (ugv ? 3u : 4u) && whole) {
        if (!ugv && values.size() < 4) return "error '" + line + "': a quadrotor's waypoint needs its height: waypoint E N SPEED AGL";
        sim_.Redirect(vehicle, values[0], values[1], values.size() > 2 ? values[2] : 0.5, values.size() > 3 ? values[3] : 0.0);
      } else {
        return "error '" + line + "': expected wheels FL FR RL RR or rotors R0 R1 R2 R3 [rad/s], velocity V W [m/s, rad/s], "
               "waypoint E N [SPEED [AGL]] [map m, m/s, m], or pilot";
      }
    } catch (const core::InputError& e) {
      return std::string("error ") + e.what();
    }
    return Now();
  }

  /// "ok T" with T the sim time in ns, or "end T" once the scene is over.
  std::string Now() const { return (sim_.time() >= sim_.end() ? "end " : "ok ") + std::to_string(sim_.time()); }

  Simulation& sim_;
  comm::StreamServer& server_;
  SensorPorts& ports_;
  const ServeOptions& o_;
  double rate_hz_;
  long long steps_ = 0;
  bool finishing_ = false;
};

}  // namespace

void ServeCommand(const ServeOptions& o) {
  PrepareRunFolder(o.run.out, o.run.force);
  SceneConfig config = LoadScene(o.run.scene, o.run.overrides);
  if (o.run.seed) config.seed = *o.run.seed;
  if (config.frames) Log("the scene's frames are not drawn by serve (marssim run draws them)");
  comm::StreamServer network(ServerConfig(o.network), Log);  // a bad --bind before the world is built
  auto world = BuildWorldForRun(config, o.run.progress);
  auto sim = std::make_unique<Simulation>(*world, o.run.out, false);
  SensorPorts ports(SensorPorts::VehiclesOf(*world), SensorPorts::StreamsOf(*world), network,
                    PortPlan(o.network, true));
  for (std::size_t v = 0; v < world->vehicles.size(); ++v) sim->Listen(v, ports.listener(v));
  const std::string mode = o.lockstep ? "lockstep" : "realtime";
  core::WriteFileAtomically(fs::path(o.run.out) / "ports.json", ports.Json(o.network.bind, mode));
  ports.Print(std::cout, o.network.bind);

  const StopSignals signals;
  Server server(*sim, network, ports, o);
  if (o.lockstep) {
    server.Lockstep();
  } else {
    server.RealTime();
  }
  server.Finish();
  if (stop_signal()) {
    Log(std::string(stop_signal() == SIGINT ? "SIGINT" : "SIGTERM") + ": the ports close; the run goes on unpaced to write every output");
    network.CloseAll();
  }
  sim->WriteOutputs();
  ReportFaults(*sim);
  if (!stop_signal() && !network.Drain(5000)) Log("some clients had not read everything after 5 s; their last frames are lost");
  core::WriteFileAtomically(fs::path(o.run.out) / "serve.json", ports.StatsJson());
  std::cout << "wrote " << o.run.out << " (scene " << config.name << ", seed " << config.seed << ", " << mode << ")"
            << std::endl;
}

}  // namespace marssim::app

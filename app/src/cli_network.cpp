// The command line of `marssim serve`, `marssim replay` and `marssim bridge` (docs/protocol.md).
#include "cli_options.hpp"

namespace marssim::app::cli {
namespace {

void AddNetwork(CLI::App* c, NetworkOptions& o) {
  c->add_option("--bind", o.bind, "IPv4 address to listen on; 0.0.0.0 for every interface")->capture_default_str();
  c->add_option("--port-base", o.port_base, "The control port; the sensor ports follow it. 0: the system picks each")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
  c->add_option("--scip-port", o.scip_port,
                "The first laser's SCIP 2.0 port (UTM-30LX-EW emulation); the others follow. 0: the system picks each")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
  c->add_option("--queue-mb", o.queue_mb, "Bytes a client may fall behind before it loses frames [MiB]")
      ->check(Bounded(0.0625, 4096))
      ->capture_default_str();
  c->add_option("--fixed-byte-order", o.fixed_byte_order,
                "The fixed-layout ports' byte order: little (the default) or big, or VEHICLE/SENSOR=little|big for one (repeatable)")
      ->type_name("ORDER");
}

}  // namespace

void AddServe(CLI::App& app, ServeOptions& o) {
  auto* c = app.add_subcommand("serve", "Run a scene with every sensor streamed over TCP (docs/protocol.md)");
  AddSceneRun(c, o.run, "Output folder (created): the run's outputs, ports.json and serve.json");
  AddNetwork(c, o.network);
  auto* lockstep = c->add_flag("--lockstep", o.lockstep, "Advance only when a controller sends 'step N' on the control port");
  c->add_flag("--realtime", "Pace the run by the wall clock (the default)")->excludes(lockstep);
  c->add_option("--wait-report-s", o.wait_report_s, "Lock-step: report a silent controller after this long [s]")
      ->check(Bounded(0.1, 86400))
      ->capture_default_str();
  c->add_flag("!--no-progress", o.run.progress, "No progress line on the terminal while the world is built");
  c->callback([&o] { ServeCommand(o); });
}

void AddReplay(CLI::App& app, ReplayOptions& o) {
  auto* c = app.add_subcommand("replay", "Serve message records again over TCP, paced by their stamps (docs/protocol.md)");
  c->add_option("records", o.records, "RUN/records/<vehicle>.msgs, one per vehicle")->required();
  AddNetwork(c, o.network);
  c->add_option("--speed", o.speed, "Stamp seconds per wall second; 0: as fast as the slowest client reads")
      ->check(Bounded(0, 1e6))
      ->capture_default_str();
  c->add_option("--wait-clients", o.wait_clients, "Start once this many clients are on the sensor ports")
      ->check(CLI::Range(0, 100000));
  c->add_option("--ports-json", o.ports_json, "Write the port map to this file");
  c->callback([&o] { ReplayCommand(o); });
}

void AddBridge(CLI::App& app, BridgeOptions& o) {
  auto* c = app.add_subcommand("bridge", "Run a vehicle's on-board stack live on a rover's streams over TCP (docs/protocol.md)");
  c->add_option("scene", o.scene, "Scene file describing the rover: its sensors, mounts and start (docs/scene-format.md)")->required();
  AddOverrides(c, o.overrides);
  c->add_option("--vehicle", o.vehicle, "The scene's vehicle the streams come from")->required();
  c->add_option("--out", o.out, "Output folder (created): record, estimate, cloud, map and bridge.json")->required();
  AddForce(c, o.force);
  auto* ports = c->add_option("--ports-json", o.ports_json, "Take the vehicle's streams from marssim serve's or replay's port map");
  c->add_option("--stream", o.streams, "HOST:PORT of one of the rover's links (repeatable)")->excludes(ports);
  c->add_option("--scip", o.scip, "LASER=HOST:PORT: that laser's scans read from a UTM-30LX over SCIP 2.0 (repeatable)")
      ->type_name("LASER=HOST:PORT");
  c->add_option("--times", o.times, "A run's records/<vehicle>.times: the estimate on the truth's time axis (evaluation)");
  c->add_option("--connect-timeout-s", o.connect_timeout_s, "How long a link may refuse to connect [s]")
      ->check(Bounded(0, 86400))
      ->capture_default_str();
  c->add_option("--stall-s", o.stall_s, "A link silent this long is no longer waited for [s]")
      ->check(Bounded(0.01, 86400))
      ->capture_default_str();
  c->callback([&o] { BridgeCommand(o); });
}

}  // namespace marssim::app::cli

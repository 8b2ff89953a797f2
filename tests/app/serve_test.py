#!/usr/bin/env python3
"""`marssim serve` end to end, with the Python standard library only, as a
user's controller would do it (docs/protocol.md).

  serve_test.py MARSSIM SCENE WORKDIR

1. Lock-step: a client connects to every sensor port of the scene, steps the
   run to its end on the control port, and checks that each port carried the
   wire frames of its sensor, byte for byte as records/<vehicle>.msgs holds
   them, every CRC right.
2. The served run's outputs equal `marssim run`'s (records, trajectories,
   estimates, clouds, maps): the network never reaches inside a step.
3. Two lock-step runs stepped by different step sizes give the same outputs.
4. Control-port errors are answered and survived; a silent controller is
   reported while the run waits.
5. Command ports: a body velocity, then the pilot again; bad commands are
   answered and survived; two runs with one command script are identical.
6. In real time, a scene takes its own length of wall time and steps are
   refused; SIGINT closes the ports and still writes every output.
"""
import hashlib
import json
import os
import selectors
import shutil
import socket
import subprocess
import sys
import time

import marssim_wire
from marssim_wire import check, exit_code, record_frames, source_of, whole_frames

MARSSIM, SCENE, WORK = sys.argv[1], sys.argv[2], sys.argv[3]


def start_serve(out, *extra, mode="--lockstep"):
    return marssim_wire.start_serve(MARSSIM, SCENE, out, mode, *extra)


def connect(port):
    s = socket.create_connection(("127.0.0.1", port), timeout=10)
    s.setblocking(False)
    return s


class Control:
    def __init__(self, port):
        self.sock = socket.create_connection(("127.0.0.1", port), timeout=600)
        self.buffer = b""

    def ask(self, line, streams=None):
        """Sends one request and returns its reply line, reading the streams meanwhile."""
        self.sock.sendall(line.encode() + b"\n")
        self.sock.setblocking(False)
        while b"\n" not in self.buffer:
            if streams:
                streams.read(0.01)
            try:
                chunk = self.sock.recv(4096)
                if not chunk:
                    raise SystemExit("the control port closed")
                self.buffer += chunk
            except BlockingIOError:
                if not streams:
                    time.sleep(0.01)
        reply, self.buffer = self.buffer.split(b"\n", 1)
        return reply.decode()


class Streams:
    def __init__(self, ports):
        self.sel = selectors.DefaultSelector()
        self.data = {}
        for s in ports["streams"]:
            key = (s["vehicle"], s["source"])
            self.data[key] = bytearray()
            self.sel.register(connect(s["port"]), selectors.EVENT_READ, key)
        self.open = len(self.data)

    def read(self, timeout):
        for key, _ in self.sel.select(timeout):
            chunk = key.fileobj.recv(1 << 20)
            if chunk:
                self.data[key.data] += chunk
            else:
                self.sel.unregister(key.fileobj)
                key.fileobj.close()
                self.open -= 1

    def read_to_end(self, seconds):
        deadline = time.time() + seconds
        while self.open and time.time() < deadline:
            self.read(0.1)


def frames(data, what):
    """The frames of a whole byte stream, each checked: magic, length and CRC-32."""
    out, tail = whole_frames(data, what)
    check(tail == 0, f"{what}: no frame broken off at the end")
    return out


def record_frames_checked(path):
    out, tail = record_frames(path)
    check(tail == 0, f"{path}: no frame broken off at the end")
    return out


def served_run(out, step):
    proc, ports = start_serve(out)
    streams = Streams(ports)
    control = Control(ports["control"])
    check(control.ask("time", streams) == "ok 0", "time before the first step")
    reply = ""
    while not reply.startswith("end"):
        reply = control.ask(f"step {step}", streams)
        check(reply.startswith(("ok ", "end ")), f"step reply '{reply}'")
    streams.read_to_end(60)
    stdout, stderr = proc.communicate(timeout=300)
    check(proc.returncode == 0, f"serve exit {proc.returncode}: {stderr}")
    return ports, streams, stderr


def digest(run, names):
    h = {}
    for sub in names:
        for root, _, files in os.walk(os.path.join(run, sub)):
            for name in sorted(files):
                path = os.path.join(root, name)
                with open(path, "rb") as f:
                    h[os.path.relpath(path, run)] = hashlib.md5(f.read()).hexdigest()
    return h


def test_streams_equal_records():
    ports, streams, _ = served_run(os.path.join(WORK, "served_a"), 50)
    check(len(ports["streams"]) >= 4, "the bus scene has at least four sensor ports")
    for s in ports["streams"]:
        key = (s["vehicle"], s["source"])
        got = frames(streams.data[key], f"{s['vehicle']}/{s['sensor']}")
        rec = [f for f in record_frames_checked(os.path.join(WORK, "served_a", "records", s["vehicle"] + ".msgs"))
               if source_of(f) == s["source"]]
        check(len(rec) > 0, f"{s['vehicle']}/{s['sensor']}: the record has frames")
        check(got == rec, f"{s['vehicle']}/{s['sensor']}: {len(got)} frames served, {len(rec)} recorded, equal")
        print(f"{s['vehicle']}/{s['sensor']}: {len(got)} frames, {len(streams.data[key])} bytes, equal to the record",
              flush=True)
    with open(os.path.join(WORK, "served_a", "serve.json")) as f:
        stats = json.load(f)
    check(all(p["frames_dropped"] == 0 for p in stats["ports"]), "no frame dropped for a reading client")


OUTPUTS = ["records", "trajectories", "estimates", "clouds", "maps", "sensors"]


def test_outputs_equal_run_and_other_steps():
    run = os.path.join(WORK, "run")
    shutil.rmtree(run, ignore_errors=True)
    subprocess.run([MARSSIM, "run", SCENE, "--out", run, "--no-progress"], check=True, stdout=subprocess.DEVNULL)
    reference = digest(run, OUTPUTS)
    check(len(reference) > 5, "the run wrote its outputs")
    check(digest(os.path.join(WORK, "served_a"), OUTPUTS) == reference, "served (step 50) outputs equal marssim run's")
    served_run(os.path.join(WORK, "served_b"), 977)
    check(digest(os.path.join(WORK, "served_b"), OUTPUTS) == reference, "served (step 977) outputs equal marssim run's")


def test_control_errors_and_waiting():
    out = os.path.join(WORK, "served_c")
    proc, ports = start_serve(out, "--wait-report-s", "0.3")
    control = Control(ports["control"])
    for bad, expected in [("jump 5", "error unknown request 'jump 5'"), ("step", "error 'step'"),
                          ("step -3", "error 'step -3'"), ("step 5 6", "error 'step 5 6'"),
                          ("step 1e9", "error 'step 1e9'"), ("", "error unknown request ''")]:
        reply = control.ask(bad)
        check(reply.startswith(expected), f"'{bad}' answered '{reply}'")
    junk = socket.create_connection(("127.0.0.1", ports["control"]))
    junk.sendall(b"x" * 5000)  # an oversized request line: that client is dropped
    junk.close()
    time.sleep(1.0)  # silent: the run waits and says so
    check(control.ask("time") == "ok 0", "the run did not move without a step")
    check(control.ask("step 10").startswith("ok "), "a step after the errors")
    check(control.ask("finish").startswith("ok "), "finish")
    stdout, stderr = proc.communicate(timeout=300)
    check(proc.returncode == 0, f"serve exit {proc.returncode}")
    check("waiting for a step on the control port" in stderr, "the wait is reported: " + stderr[-500:])
    check("a request line over" in stderr, "the oversized line is reported")
    check(os.path.exists(os.path.join(out, "summary.json")), "finish wrote the outputs")


def commanded_run(out, script):
    """A lock-step run of the scene driven by `script`: (port, request) pairs, port "control" or a vehicle's name."""
    proc, ports = start_serve(out)
    control = Control(ports["control"])
    commands = {c["vehicle"]: Control(c["port"]) for c in ports["commands"]}
    replies = [(control if port == "control" else commands[port]).ask(line) for port, line in script]
    while not control.ask("step 1000").startswith("end"):
        pass
    proc.communicate(timeout=300)
    check(proc.returncode == 0, f"commanded serve exit {proc.returncode}")
    return replies


def final_position(run, vehicle):
    with open(os.path.join(run, "trajectories", vehicle + "_truth.tum")) as f:
        return [float(x) for x in f.read().split("\n")[-2].split()[1:4]]


def test_commands():
    script = [("control", "step 1000"), ("ugv", "velocity 0.15 0.3"), ("control", "step 1000"), ("ugv", "pilot"),
              ("ugv", "wheels 1 2 3"), ("ugv", "rotors 100 100 100 100"), ("ugv", "velocity 9 0"),
              ("uav", "wheels 1 1 1 1"), ("uav", "rotors 1e9 0 0 0"), ("ugv", "fly 1 2"), ("ugv", "wheels 1 1 1 1 x")]
    a, b = os.path.join(WORK, "commanded_a"), os.path.join(WORK, "commanded_b")
    replies = commanded_run(a, script)
    check(replies[1].startswith("ok ") and replies[3].startswith("ok "), f"velocity and pilot accepted: {replies[:4]}")
    expected = ["error 'wheels 1 2 3': expected", "error vehicle 'ugv': a UGV takes wheel speeds",
                "error vehicle 'ugv': speed", "error vehicle 'uav': a quadrotor takes rotor speeds",
                "error vehicle 'uav': speed", "error 'fly 1 2': expected", "error 'wheels 1 1 1 1 x': expected"]
    for reply, want in zip(replies[4:], expected):
        check(reply.startswith(want), f"'{reply}' starts with '{want}'")
    commanded_run(b, script)
    check(digest(a, OUTPUTS) == digest(b, OUTPUTS), "two runs driven by the same command script have the same outputs")
    moved = [p - q for p, q in zip(final_position(a, "ugv"), final_position(os.path.join(WORK, "run"), "ugv"))]
    check(sum(d * d for d in moved) ** 0.5 > 0.1, f"the commanded UGV ended elsewhere than the uncommanded one ({moved})")


def test_waypoints():
    goal = (604020.0, 5792015.0)  # 1.5 m ahead of the parked UGV
    script = [("control", "step 1000"), ("ugv", f"waypoint {goal[0]} {goal[1]} 0.4"), ("ugv", "waypoint 1 2"),
              ("ugv", "waypoint 604020 5792015 0.4 5"), ("ugv", "waypoint 604020 5792015 99"),
              ("uav", "waypoint 604030 5792017"), ("uav", "waypoint 604030 5792017 2 -5"), ("ugv", "waypoint 604020")]
    out = os.path.join(WORK, "waypoint")
    replies = commanded_run(out, script)
    check(replies[1].startswith("ok "), f"a waypoint is accepted: {replies[1]}")
    expected = ["error vehicle 'ugv': a waypoint at map (1.00, 2.00) is off the DEM", "error 'waypoint 604020 5792015 0.4 5': expected",
                "error vehicle 'ugv': waypoint speed 99.000 m/s", "error 'waypoint 604030 5792017': a quadrotor's waypoint needs its height",
                "error vehicle 'uav': waypoint height -5.00 m", "error 'waypoint 604020': expected"]
    for reply, want in zip(replies[2:], expected):
        check(reply.startswith(want), f"'{reply}' starts with '{want}'")
    with open(os.path.join(out, "trajectories", "ugv_truth.tum")) as f:
        rows = [[float(x) for x in r.split()[:4]] for r in f if r[0] != "#"]
    before = [r for r in rows if r[0] <= 4.9]  # its INS aligns for 5 s (the scene's navigation.alignment_s)
    still = max(((r[1] - before[0][1]) ** 2 + (r[2] - before[0][2]) ** 2) ** 0.5 for r in before)
    check(still < 0.02, f"the UGV stands still while its INS aligns: {still:.3f} m moved before 4.9 s")
    end = final_position(out, "ugv")
    miss = ((end[0] - goal[0]) ** 2 + (end[1] - goal[1]) ** 2) ** 0.5
    check(miss < 0.5, f"the UGV drove to its waypoint, after its alignment: {miss:.2f} m from it at the end")


def test_real_time_and_signals():
    out = os.path.join(WORK, "served_rt")
    began = time.time()
    proc, ports = start_serve(out, "--set", "duration_s=6", "--set", "frames.at_s=[1]", mode="--realtime")
    streams = Streams(ports)
    control = Control(ports["control"])
    first = int(control.ask("time", streams).split()[1])
    check(control.ask("step 5", streams).startswith("error step: this server runs in real time"), "step refused")
    time.sleep(1.0)
    later = control.ask("time", streams)
    check(later.startswith(("ok ", "end ")) and int(later.split()[1]) > first, f"time moves on its own: {first}, {later}")
    streams.read_to_end(60)
    proc.communicate(timeout=120)
    wall = time.time() - began
    check(proc.returncode == 0 and wall >= 6.0, f"6 s of scene took {wall:.2f} s of wall time, exit {proc.returncode}")
    imu = [k for k in streams.data if k[1] == 1]
    check(all(len(frames(streams.data[k], "imu")) > 1000 for k in imu), "6 s of IMU frames arrived in real time")

    out = os.path.join(WORK, "served_int")
    proc, ports = start_serve(out, mode="--realtime")
    time.sleep(1.0)
    proc.send_signal(2)
    stdout, stderr = proc.communicate(timeout=300)
    check(proc.returncode == 0, f"SIGINT: exit {proc.returncode}")
    check("SIGINT: the ports close" in stderr, "SIGINT is reported")
    check(os.path.exists(os.path.join(out, "summary.json")), "SIGINT: every output written")


def main():
    os.makedirs(WORK, exist_ok=True)
    test_streams_equal_records()
    test_outputs_equal_run_and_other_steps()
    test_control_errors_and_waiting()
    test_commands()
    test_waypoints()
    test_real_time_and_signals()
    return exit_code(WORK)


if __name__ == "__main__":
    sys.exit(main())

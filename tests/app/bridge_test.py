#!/usr/bin/env python3
"""`marssim bridge` on loopback, with the Python standard library only.

  bridge_test.py MARSSIM SCENE WORKDIR

1. A run's records replayed by `marssim replay`, as fast as the bridges read
   and paced at --speed 4: a bridge on each vehicle that navigates reproduces the run's record,
   estimate, cloud and map byte for byte (with the run's true times); without
   them, every column but t_true_s.
2. `marssim serve --lockstep` with a bridge on a vehicle's streams and its
   laser's SCIP 2.0 port: the bridge's record, cloud and map are the served
   run's, byte for byte, its scans read over SCIP.
3. A fake rover whose links carry the run's frames with damage between them —
   garbage, a wrong CRC, an oversized length, an unknown type, another wire
   version, a truth pose — and a link that breaks off in the middle of a
   frame: each is logged and counted, and the estimate is still the run's.
4. SIGTERM: the bridge stops and writes every output.
5. Bad command lines: each exits 2 with one line naming what was wrong.
"""
import json
import os
import shutil
import signal
import socket
import struct
import subprocess
import sys
import threading
import time
import zlib

from marssim_wire import check, exit_code, record_frames, source_of, start_serve

MARSSIM, SCENE, WORK = sys.argv[1], sys.argv[2], sys.argv[3]
OUTPUTS = ["records/{v}.msgs", "estimates/{v}.csv", "trajectories/{v}_estimate.tum", "clouds/{v}.ply", "maps/{v}.bt"]


def read(path):
    with open(path, "rb") as f:
        return f.read()


def bridge(vehicle, out, *links, times=None, extra=()):
    """Starts `marssim bridge` on `links` (--ports-json FILE or --stream ... arguments)."""
    shutil.rmtree(out, ignore_errors=True)
    cmd = [MARSSIM, "bridge", SCENE, "--vehicle", vehicle, "--out", out, *links, *extra]
    if times:
        cmd += ["--times", times]
    return subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def finish(proc, what):
    stdout, stderr = proc.communicate(timeout=300)
    check(proc.returncode == 0, f"{what}: exits 0 ({proc.returncode}): {stderr[-400:]}")
    return stderr


def same_outputs(run, out, vehicle, what, files=OUTPUTS):
    for f in files:
        f = f.format(v=vehicle)
        a, b = os.path.join(run, f), os.path.join(out, f)
        check(os.path.exists(b) and read(a) == read(b), f"{what}: {f} byte-identical to the run's ({os.path.getsize(a)} bytes)")


def replay_ports(records, extra, clients):
    ports_file = os.path.join(WORK, "ports.json")
    if os.path.exists(ports_file):
        os.remove(ports_file)
    streams = sum(len({source_of(f) for f in record_frames(r)[0]}) for r in records if os.path.basename(r)[:-5] in clients)
    proc = subprocess.Popen([MARSSIM, "replay", *records, "--port-base", "0", "--scip-port", "0", "--ports-json", ports_file,
                             "--wait-clients", str(streams), *extra],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    while not os.path.exists(ports_file):
        if proc.poll() is not None:
            raise SystemExit("replay failed: " + proc.communicate()[1])
        time.sleep(0.05)
    return proc, ports_file


def records_of(run):
    return sorted(os.path.join(run, "records", n) for n in os.listdir(os.path.join(run, "records")) if n.endswith(".msgs"))


def bridges_on_replay(run, vehicles, speed, times=True):
    """Every record of the run replayed, and a bridge on each of `vehicles`."""
    replay, ports_file = replay_ports(records_of(run), ["--speed", speed], vehicles)
    outs = {v: os.path.join(WORK, f"bridge_{v}_{speed}_{times}") for v in vehicles}
    procs = {v: bridge(v, outs[v], "--ports-json", ports_file, "--stall-s", "60",
                       times=os.path.join(run, "records", v + ".times") if times else None) for v in vehicles}
    for v in vehicles:
        finish(procs[v], f"bridge {v} on replay --speed {speed}")
    replay.communicate(timeout=120)
    return outs


def check_without_truth(run, out, vehicle):
    ours = read(os.path.join(out, "estimates", vehicle + ".csv")).decode().splitlines()
    runs = read(os.path.join(run, "estimates", vehicle + ".csv")).decode().splitlines()
    stripped = [r.split(",", 1)[1] for r in runs[1:]]
    check(len(ours) == len(runs) and all(r.startswith(",") for r in ours[1:]) and [r[1:] for r in ours[1:]] == stripped,
          f"without true times: {len(ours) - 1} estimates, t_true_s empty, every other column the run's")
    tum = [r for r in read(os.path.join(out, "trajectories", vehicle + "_estimate.tum")).decode().splitlines() if r[0] != "#"]
    stamps = [r.split(",")[1] for r in runs[1:]]
    check(len(tum) == len(stamps) and all(float(t.split()[0]) == float(s) for t, s in zip(tum, stamps)),
          "without true times: the TUM trajectory is on the stamps' axis")


def frame(type_, payload, source=1, version=1):
    head = b"MSIM" + bytes([version, type_]) + struct.pack("<HI", source, len(payload)) + payload
    return head + struct.pack("<I", zlib.crc32(head))


def damaged_link(frames):
    """The frames of one link with damaged ones and garbage between them; the
    good frames stay whole and in order. Returns (bytes, faults by kind)."""
    bad_crc = bytearray(frames[3])
    bad_crc[14] ^= 0x40
    oversized = bytearray(frames[5][:12])
    oversized[8:12] = struct.pack("<I", 10 ** 7)
    truth = frame(5, struct.pack("<q3d4d", 1, 0, 0, 0, 0, 0, 0, 1))
    inserts = {10: bytes(bad_crc), 20: bytes(oversized), 30: frame(77, b"\x00" * 8), 40: frame(1, b"\x00" * 56, version=2),
               50: b"garbage between frames\xff\x00MS", 60: truth, 70: frame(1, b"\x00" * 3)}
    out = bytearray()
    for i, f in enumerate(frames):
        out += inserts.get(i, b"") + f
    return bytes(out)


def fake_rover(run, vehicle):
    """Listens on one port per sensor of the record and one that breaks off,
    serving each link's frames once the bridge connects. Returns (ports, threads)."""
    frames = record_frames(os.path.join(run, "records", vehicle + ".msgs"))[0]
    by_source = {}
    for f in frames:
        by_source.setdefault(source_of(f), []).append(f)
    payloads = [damaged_link(fs) if s == 1 else b"".join(fs) for s, fs in sorted(by_source.items())]
    payloads.append(frames[0][:20])  # half a frame, then the link closes
    ports, threads = [], []
    for data in payloads:
        server = socket.socket()
        server.bind(("127.0.0.1", 0))
        server.listen(1)
        ports.append(server.getsockname()[1])

        def serve(server=server, data=data):
            conn, _ = server.accept()
            conn.sendall(data)
            conn.close()
            server.close()
        threads.append(threading.Thread(target=serve, daemon=True))
        threads[-1].start()
    return ports, threads


def check_faults(run, vehicle):
    ports, threads = fake_rover(run, vehicle)
    out = os.path.join(WORK, "fake_rover")
    streams = [a for p in ports for a in ("--stream", f"127.0.0.1:{p}")]
    stderr = finish(bridge(vehicle, out, *streams, "--stall-s", "60", times=os.path.join(run, "records", vehicle + ".times")),
                    "bridge on a damaged rover")
    for t in threads:
        t.join(10)
    same_outputs(run, out, vehicle, "damaged links")
    report = json.load(open(os.path.join(out, "bridge.json")))
    imu = report["links"][0]
    for key, n in [("bad_crc", 1), ("oversized", 1), ("undecodable", 2), ("bad_version", 1)]:
        check(imu[key] == n, f"bridge.json counts {key} {imu[key]} (expected {n})")
    check(imu["bytes_skipped"] > 20, f"bridge.json counts {imu['bytes_skipped']} bytes skipped")
    check(report["truth_frames_refused"] == 1, "the truth-pose frame is refused, counted")
    check(report["links"][-1]["broke_off_bytes"] == 20, "the link that broke off: its 20 bytes counted")
    for words in ["failed its CRC", "payload length 10000000", "unknown message type 77", "wire version 2",
                  "began no frame", "truth-pose frame", "in the middle of a frame (20 bytes dropped)", "payload ends inside"]:
        check(words in stderr, f"logged: '{words}'")


def check_sigterm(run, vehicle):
    replay, ports_file = replay_ports([os.path.join(run, "records", vehicle + ".msgs")], ["--speed", "1"], [vehicle])
    out = os.path.join(WORK, "sigterm")
    proc = bridge(vehicle, out, "--ports-json", ports_file)
    time.sleep(3)
    proc.send_signal(signal.SIGTERM)
    stderr = finish(proc, "bridge stopped by SIGTERM")
    replay.kill()
    replay.communicate()
    record = read(os.path.join(out, "records", vehicle + ".msgs"))
    whole = read(os.path.join(run, "records", vehicle + ".msgs"))
    check("SIGTERM: stopped" in stderr and 16 < len(record) < len(whole) and whole.startswith(record),
          f"SIGTERM: the bridge's record is a prefix of the run's ({len(record)} of {len(whole)} bytes)")
    check(os.path.exists(os.path.join(out, "bridge.json")) and os.path.getsize(os.path.join(out, "maps", vehicle + ".bt")) > 0,
          "SIGTERM: bridge.json and the map are written")


def check_bad_command_lines(run):
    silent = socket.socket()
    silent.bind(("127.0.0.1", 0))
    port = silent.getsockname()[1]
    silent.close()  # nothing listens there now
    bad_ports = os.path.join(WORK, "bad_ports.json")
    with open(bad_ports, "w") as f:
        f.write("{ not json")
    wrong_port = os.path.join(WORK, "wrong_port.json")
    with open(wrong_port, "w") as f:
        f.write('{"bind": "127.0.0.1", "streams": [{"vehicle": "ugv", "sensor": "imu", "port": "x"}]}')
    cases = [
        (["--vehicle", "ugv", "--stream", f"127.0.0.1:{port}", "--connect-timeout-s", "0.3"], "did not accept a connection"),
        (["--vehicle", "rover9", "--stream", "127.0.0.1:1"], "no vehicle 'rover9'"),
        (["--vehicle", "ugv", "--stream", "localhost:80"], "is not HOST:PORT"),
        (["--vehicle", "ugv", "--stream", "127.0.0.1:70000"], "is not HOST:PORT"),
        (["--vehicle", "ugv", "--ports-json", bad_ports], "not a port map"),
        (["--vehicle", "ugv", "--ports-json", wrong_port], "type must be number"),
        (["--vehicle", "ugv", "--stream", "127.0.0.1:1", "--scip", "lidar=127.0.0.1:2"], "LASER one of the vehicle's lasers"),
        (["--vehicle", "ugv", "--stream", "127.0.0.1:1", "--scip", "utm_turret=127.0.0.1"], "is not HOST:PORT"),
        (["--vehicle", "ugv"], "expected --ports-json FILE or --stream"),
        (["--vehicle", "ugv", "--stream", "127.0.0.1:1", "--times", os.path.join(run, "summary.json")], "summary.json"),
    ]
    for args, words in cases:
        out = os.path.join(WORK, "bad")
        shutil.rmtree(out, ignore_errors=True)
        p = subprocess.run([MARSSIM, "bridge", SCENE, "--out", out, *args], capture_output=True, text=True, timeout=120)
        check(p.returncode == 2 and words in p.stderr and p.stderr.count("\n") == 1,
              f"bridge {' '.join(args[2:4])}: exit 2, one line with '{words}' ({p.returncode}: {p.stderr.strip()[-160:]})")
        check(not os.path.exists(os.path.join(out, "records")), "  and nothing written")


def main():
    os.makedirs(WORK, exist_ok=True)
    run = os.path.join(WORK, "run")
    shutil.rmtree(run, ignore_errors=True)
    subprocess.run([MARSSIM, "run", SCENE, "--out", run, "--no-progress"], check=True, stdout=subprocess.DEVNULL)
    # The vehicles that navigate: those with true times for their estimates.
    vehicles = sorted(n[:-6] for n in os.listdir(os.path.join(run, "records")) if n.endswith(".times"))
    check(len(records_of(run)) == 2 and len(vehicles) >= 1, f"two records, and vehicles that navigate: {vehicles}")

    for speed in ["0", "4"]:
        outs = bridges_on_replay(run, vehicles, speed)
        for v in vehicles:
            same_outputs(run, outs[v], v, f"replay --speed {speed}, bridge {v}")
    outs = bridges_on_replay(run, vehicles[:1], "0", times=False)
    check_without_truth(run, outs[vehicles[0]], vehicles[0])

    served = os.path.join(WORK, "served")
    proc, ports = start_serve(MARSSIM, SCENE, served, "--lockstep")
    out = os.path.join(WORK, "bridge_served")
    scip = next(s["port"] for s in ports["scip"] if s["vehicle"] == vehicles[-1])
    laser = next(s["laser"] for s in ports["scip"] if s["vehicle"] == vehicles[-1])
    b = bridge(vehicles[-1], out, "--ports-json", os.path.join(served, "ports.json"), "--scip", f"{laser}=127.0.0.1:{scip}",
               "--stall-s", "60")
    lines = [b.stderr.readline(), b.stderr.readline()]  # connected, and scanning, before the first step
    check("connected to" in lines[0] and "SCIP: scanning steps 0 to 1080" in lines[1],
          f"the bridge connects to serve's streams and its laser's SCIP port: {lines}")
    control = socket.create_connection(("127.0.0.1", ports["control"]))
    control.sendall(b"finish\n")
    control.recv(100)
    proc.communicate(timeout=300)
    finish(b, "bridge on serve --lockstep")
    same_outputs(served, out, vehicles[-1], "serve --lockstep, bridge with the laser over SCIP", OUTPUTS[:1] + OUTPUTS[3:])
    check_without_truth(served, out, vehicles[-1])
    report = json.load(open(os.path.join(out, "bridge.json")))
    check(report["wire_scans_replaced_by_scip"] == report["links"][-1]["frames"] > 400 and report["scip_scans_without_sync"] == 0,
          f"every scan came over SCIP, on its sync pulse: {report['links'][-1]['frames']} scans")

    check_faults(run, vehicles[-1])
    check_sigterm(run, vehicles[-1])
    check_bad_command_lines(run)
    return exit_code(WORK)


if __name__ == "__main__":
    sys.exit(main())

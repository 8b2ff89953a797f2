#!/usr/bin/env python3
"""`marssim replay` and crash-safe records, with the Python standard library only.

  replay_test.py MARSSIM SCENE WORKDIR

1. A finished run's records, replayed as fast as the client reads, arrive on
   one port per sensor, frame for frame as the records hold them.
2. Paced at --speed 4, the replay takes a quarter of the records' stamp span.
3. A run killed with SIGKILL while it records leaves records that are a
   prefix of the finished run's, byte for byte, broken off at most inside one
   frame; replay serves every whole frame before the break.
4. Bad input: a file that is not a record, two records of one vehicle.
5. The fixed-layout ports (Simulink's TCP/IP Client Receive block): every
   message of each sensor as a record of doubles in the port's byte order.
"""
import json
import math
import os
import selectors
import shutil
import signal
import socket
import struct
import subprocess
import sys
import time

from marssim_wire import check, exit_code, record_frames, source_of, whole_frames

MARSSIM, SCENE, WORK = sys.argv[1], sys.argv[2], sys.argv[3]


def by_source(frames):
    out = {}
    for f in frames:
        out.setdefault(source_of(f), []).append(f)
    return out


def replay(records, *extra):
    ports_file = os.path.join(WORK, "ports.json")
    if os.path.exists(ports_file):
        os.remove(ports_file)
    n_streams = sum(len(by_source(record_frames(r)[0])) for r in records)
    proc = subprocess.Popen([MARSSIM, "replay", *records, "--port-base", "0", "--scip-port", "0", "--ports-json", ports_file,
                             "--wait-clients", str(2 * n_streams), "--fixed-byte-order", "ugv/imu=big", *extra],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    while not os.path.exists(ports_file):
        if proc.poll() is not None:
            raise SystemExit("replay failed: " + proc.communicate()[1])
        time.sleep(0.05)
    with open(ports_file) as f:
        ports = json.load(f)
    sel, data = selectors.DefaultSelector(), {}
    for s in ports["streams"] + ports["fixed"]:
        key = (s["vehicle"], s["source"]) if "source" in s else (s["vehicle"], s["sensor"], s["byte_order"], s["doubles"])
        sock = socket.create_connection(("127.0.0.1", s["port"]))
        data[key] = bytearray()
        sel.register(sock, selectors.EVENT_READ, key)
    began = time.time()
    while sel.get_map():
        for key, _ in sel.select(1.0):
            chunk = key.fileobj.recv(1 << 20)
            if chunk:
                data[key.data] += chunk
            else:
                sel.unregister(key.fileobj)
                key.fileobj.close()
    wall = time.time() - began
    stdout, stderr = proc.communicate(timeout=120)
    check(proc.returncode == 0, f"replay exits 0 ({proc.returncode}): {stderr[-300:]}")
    return data, wall, stdout, stderr


def fixed_records(frames):
    """What the fixed-layout port of these frames' sensor must send (comm/fixed_layout.hpp)."""
    out, sync, nan = [], [math.nan] * 3, math.nan
    for f in frames:
        kind, p = f[5], f[12:-4]
        stamp = struct.unpack_from("<q", p)[0] * 1e-9
        if kind == 1:
            out.append([stamp, *struct.unpack_from("<6d", p, 8)])
        elif kind == 2:
            out.append([stamp, struct.unpack_from("<d", p, 8)[0]])
        elif kind == 6:
            out.append([stamp, *(float(c) for c in struct.unpack_from("<4q", p, 8))])
        elif kind == 4:
            sync = [stamp, *struct.unpack_from("<2d", p, 8)]
        elif kind == 3:
            period, steps, front, first, n = struct.unpack_from("<qiiiI", p, 8)
            ranges = struct.unpack_from(f"<{n}f", p, 32)
            status = p[32 + 4 * n:32 + 5 * n]
            beams = [r if s == 0 else (nan if s == 1 else -1.0) for r, s in zip(ranges, status)]
            out.append([stamp, period * 1e-9, steps, front, first, n, *sync, *beams, *[nan] * (1440 - n)])
    return out


def check_fixed(records, ports, data):
    """Every fixed-layout port sends each message of its sensor as a record of
    doubles in its byte order, equal to the frame's values (NaN for NaN)."""
    for path in records:
        vehicle = os.path.basename(path)[:-5]
        frames = by_source(record_frames(path)[0])
        for s in ports["fixed"]:
            if s["vehicle"] != vehicle:
                continue
            source = next(t["source"] for t in ports["streams"] if t["vehicle"] == vehicle and t["sensor"] == s["sensor"])
            want = fixed_records(frames[source])
            raw = data[(vehicle, s["sensor"], s["byte_order"], s["doubles"])]
            n = s["doubles"]
            order = ">" if s["byte_order"] == "big" else "<"
            got = [list(struct.unpack_from(f"{order}{n}d", raw, 8 * n * i)) for i in range(len(raw) // (8 * n))]
            same = len(raw) % (8 * n) == 0 and len(got) == len(want) and all(
                all(a == b or (math.isnan(a) and math.isnan(b)) for a, b in zip(g, w)) for g, w in zip(got, want))
            check(same, f"{vehicle}/{s['sensor']} fixed layout ({n} doubles, {s['byte_order']}-endian): "
                        f"{len(got)} records, {len(want)} expected, equal")


def check_served(records, data):
    for path in records:
        vehicle = os.path.basename(path)[:-5]
        for source, frames in by_source(record_frames(path)[0]).items():
            served, tail = whole_frames(data[(vehicle, source)])
            check(served == frames and tail == 0, f"{vehicle} source {source}: {len(served)} frames served, "
                                                  f"{len(frames)} in the record, equal")


def main():
    os.makedirs(WORK, exist_ok=True)
    run = os.path.join(WORK, "run")
    shutil.rmtree(run, ignore_errors=True)
    subprocess.run([MARSSIM, "run", SCENE, "--out", run, "--no-progress"], check=True, stdout=subprocess.DEVNULL)
    records = sorted(os.path.join(run, "records", n) for n in os.listdir(os.path.join(run, "records")) if n.endswith(".msgs"))
    check(len(records) >= 2, "the scene recorded two vehicles")

    data, _, stdout, _ = replay(records, "--speed", "0")
    check_served(records, data)
    with open(os.path.join(WORK, "ports.json")) as f:
        check_fixed(records, json.load(f), data)
    total = sum(len(record_frames(r)[0]) for r in records)
    check(f"replayed {total} frames of {len(records)} records" in stdout, f"replay counts {total} frames: {stdout[-80:]}")

    imu = [f for f in record_frames(records[0])[0] if f[5] == 1]
    span = (struct.unpack_from("<q", imu[-1], 12)[0] - struct.unpack_from("<q", imu[0], 12)[0]) * 1e-9
    data, wall, _, _ = replay(records, "--speed", "4")
    check_served(records, data)
    check(span / 4 - 0.1 <= wall <= span / 4 + 3.0, f"--speed 4: {span:.1f} s of stamps in {wall:.2f} s of wall time")

    killed = os.path.join(WORK, "killed")
    shutil.rmtree(killed, ignore_errors=True)
    proc = subprocess.Popen([MARSSIM, "run", SCENE, "--out", killed, "--no-progress"], stdout=subprocess.DEVNULL)
    path = os.path.join(killed, "records", os.path.basename(records[-1]))
    deadline = time.time() + 60
    while (not os.path.exists(path) or os.path.getsize(path) < 200000) and time.time() < deadline:
        time.sleep(0.01)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    with open(path, "rb") as f:
        cut = f.read()
    with open(records[-1], "rb") as f:
        finished = f.read()
    check(200000 <= len(cut) < len(finished), f"killed while recording: {len(cut)} of {len(finished)} bytes")
    check(finished.startswith(cut), "the killed run's record is a prefix of the finished run's")
    frames, tail = whole_frames(cut[16:])
    check(tail < 65536, f"at most one frame broke off ({tail} bytes)")
    killed_records = [os.path.join(killed, "records", os.path.basename(r)) for r in records]
    data, _, stdout, stderr = replay(killed_records, "--speed", "0")
    check_served(killed_records, data)
    check(tail == 0 or "breaks off at byte" in stderr, "a broken-off frame is reported")

    for bad, expected in [([os.path.join(run, "summary.json")], "expected a message record"),
                          ([records[0], records[0]], "a second record of vehicle"),
                          ([records[0], "--fixed-byte-order", "middle"], "expected little, big"),
                          ([records[0], "--fixed-byte-order", "ugv/lidar=big"], "no stream 'ugv/lidar'")]:
        p = subprocess.run([MARSSIM, "replay", *bad, "--port-base", "0"], capture_output=True, text=True, timeout=60)
        check(p.returncode == 2 and expected in p.stderr and p.stderr.count("\n") == 1,
              f"{bad[-1]}: exit {p.returncode}, '{p.stderr.strip()}'")
    return exit_code(WORK)


if __name__ == "__main__":
    sys.exit(main())

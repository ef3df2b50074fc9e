#!/usr/bin/env python3
"""Soak-and-abuse run against a release build, on 127.0.0.1 only, bounded in time.

Starts the service (SERVICE_BIN, default target/release/vibration-api) on a free port, measures
/health latency and the process's RSS while idle, then under each abuse in turn, and prints a
table: /health p50 and p99 (ms) and the peak RSS (MB) under each, with their ratios to idle,
and whether the process was still up. Last, it checks that SIGTERM with a slowloris connection
open ends the process within the drain deadline.

    cargo build --release && python3 scripts/abuse.py        # about two minutes

Only the standard library; every loop is bounded in count and time and stops by itself.
"""

import asyncio
import json
import os
import signal
import socket
import statistics
import subprocess
import sys
import threading
import time

BIN = os.environ.get("SERVICE_BIN", "target/release/vibration-api")
HOST = "127.0.0.1"
SCENARIO_SECONDS = float(os.environ.get("SCENARIO_SECONDS", "8"))


def free_port():
    with socket.socket() as s:
        s.bind((HOST, 0))
        return s.getsockname()[1]


class Rss:
    """Samples the server's resident set every 20 ms in a thread."""

    def __init__(self, pid):
        self.pid, self.peak, self.running = pid, 0, False

    def read(self):
        try:
            with open(f"/proc/{self.pid}/status") as f:
                for line in f:
                    if line.startswith("VmRSS:"):
                        return int(line.split()[1]) / 1024
        except OSError:
            return 0
        return 0

    def __enter__(self):
        self.peak, self.running = self.read(), True
        self.thread = threading.Thread(target=self.loop, daemon=True)
        self.thread.start()
        return self

    def loop(self):
        while self.running:
            self.peak = max(self.peak, self.read())
            time.sleep(0.02)

    def __exit__(self, *_):
        self.running = False
        self.thread.join()


async def request(port, raw, read=True, timeout=10.0):
    """Sends raw bytes on a new connection; returns (status, body bytes) or (0, b'')."""
    try:
        r, w = await asyncio.wait_for(asyncio.open_connection(HOST, port), timeout)
        w.write(raw)
        await w.drain()
        if not read:
            w.reader = r
            return w
        data = await asyncio.wait_for(r.read(), timeout)
        w.close()
        head, _, body = data.partition(b"\r\n\r\n")
        parts = head.split(b" ")
        return (int(parts[1]) if len(parts) > 1 and parts[1].isdigit() else 0), body
    except (OSError, asyncio.TimeoutError, ValueError):
        return (0, b"")


def post(path, body, extra=""):
    data = json.dumps(body).encode()
    return (
        f"POST {path} HTTP/1.1\r\nHost: x\r\nConnection: close\r\n"
        f"Content-Type: application/json\r\nContent-Length: {len(data)}\r\n{extra}\r\n"
    ).encode() + data


def get(path):
    return f"GET {path} HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n".encode()


async def health_probe(port, stop, samples):
    """/health every 20 ms on a fresh connection, until stop is set."""
    while not stop.is_set():
        t = time.perf_counter()
        status, _ = await request(port, get("/health"), timeout=5)
        samples.append((time.perf_counter() - t) * 1000 if status == 200 else 5000.0)
        await asyncio.sleep(0.02)


# Each abuse runs for at most SCENARIO_SECONDS and returns a short note.


async def deep_query(port, stop):
    key = ".".join(["a"] * 3600)
    statuses = [(await request(port, get(f"/v1/free-response?{key}=1")))[0] for _ in range(20)]
    return f"statuses {sorted(set(statuses))}"


async def cpu_bomb(port, stop):
    body = {"system": {"mass": 1e300, "stiffness": 1},
            "excitation": {"type": "harmonic", "force": 1, "frequency": 1000},
            "samples": {"points": 5}}
    got = await asyncio.gather(*[request(port, post("/v1/transient-response", body))
                                 for _ in range(16)])
    return f"statuses {sorted(set(s for s, _ in got))}"


async def batch_amplification(port, stop):
    item = {"analysis": "free-response",
            "input": {"system": {"natural_frequency": 1}, "samples": {"points": 190000}}}
    got = await asyncio.gather(*[request(port, post("/v1/batch", {"items": [item] * 100}))
                                 for _ in range(4)])
    return f"statuses {sorted(set(s for s, _ in got))}"


async def never_read(port, stop):
    body = {"system": {"natural_frequency": 50, "damping_ratio": 0.01},
            "initial": {"displacement": 1}, "samples": {"points": 1000000}}
    writers = [await request(port, post("/v1/free-response", body), read=False) for _ in range(2)]
    # Both answers under way (their status lines read, the rest never) before the next one is
    # sent: otherwise it may take a slot before the second has, and the family measures a race.
    for w in writers:
        if hasattr(w, "reader"):
            try:
                await asyncio.wait_for(w.reader.readuntil(b"\r\n"), 10)
            except (OSError, asyncio.TimeoutError, asyncio.IncompleteReadError):
                pass
    # Another large request, until it is answered (the stalled ones are dropped by then).
    small = {"system": {"natural_frequency": 5}, "samples": {"points": 30000}}
    t0, status = time.time(), 0
    while time.time() - t0 < 2 * SCENARIO_SECONDS and status != 200:
        status, _ = await request(port, post("/v1/free-response", small))
        await asyncio.sleep(0.2)
    for w in writers:
        if hasattr(w, "close"):
            w.close()
    return f"large request answered {status} after {time.time() - t0:.1f} s"


async def half_sent(port, stop):
    held = []
    for _ in range(15000):
        try:
            r, w = await asyncio.open_connection(HOST, port)
            w.write(b"POST /v1/free-response HTTP/1.1\r\nHost: x\r\nContent-")
            held.append(w)
        except OSError:
            break
    await asyncio.sleep(2)
    for w in held:
        w.close()
    return f"{len(held)} half-sent connections opened"


async def large_heads(port, stop):
    # Each connection sends a 400 KB head, slowly finished (never): held until the header-read
    # timeout, or refused (431) once past the head limit.
    held, refused = [], 0
    pad = b"GET /health HTTP/1.1\r\nHost: x\r\nX-Pad: " + b"a" * 400_000
    for _ in range(2000):
        try:
            r, w = await asyncio.open_connection(HOST, port)
            w.write(pad)
            await asyncio.wait_for(w.drain(), 2)
            held.append((r, w))
        except (OSError, asyncio.TimeoutError):
            refused += 1
    await asyncio.sleep(1)
    answered = 0
    for r, w in held:
        try:
            if (await asyncio.wait_for(r.read(64), 0.05)).startswith(b"HTTP/1.1 431"):
                answered += 1
        except (OSError, asyncio.TimeoutError):
            pass
        w.close()
    return f"{len(held)} sent whole, {answered} of them answered 431; {refused} cut off"


async def sweeps(port, stop):
    body = {"system": {"mass": 1, "stiffness": 100}, "force": {"amplitude": 1},
            "sweep": {"from": 0.1, "to": 10, "points": 100000}}
    got = await asyncio.gather(*[request(port, post("/v1/forced-response", body), timeout=30)
                                 for _ in range(32)])
    statuses = [s for s, _ in got]
    return f"{statuses.count(200)} answered, {statuses.count(503)} turned away (503)"


async def methods(port, stop):
    for i in range(3000):
        await request(port, f"M{i}X /health HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n".encode())
    _, body = await request(port, get("/metrics"))
    return f"/metrics: {len(body.splitlines())} lines"


async def big_declared_and_trickle(port, stop):
    raw = (b"POST /v1/free-response HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
           b"Content-Length: 10000000000\r\nExpect: 100-continue\r\n\r\n")
    t = time.perf_counter()
    s413 = await request(port, raw)
    took = time.perf_counter() - t
    trickle = (b"POST /v1/free-response HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
               b"Content-Length: 100\r\nConnection: close\r\n\r\n{\"sys")
    s408 = await request(port, trickle, timeout=30)
    return f"declared 10 GB: {s413[0]} in {took * 1000:.0f} ms; trickled body: {s408[0]}"


async def srs_hang(port, stop):
    # The 150-byte GET that once hung a worker for good (ωn² overflowed, a sample count
    # saturated, the estimate said cheap), 16 at once, half-sine and haversine.
    paths = [f"/v1/shock-response-spectrum?excitation.type={p}&excitation.peak=50"
             "&excitation.duration=1e-160&frequencies.from=1e158&frequencies.to=1e159"
             "&frequencies.points=2" for p in ["half_sine", "haversine"] * 8]
    t = time.perf_counter()
    got = await asyncio.gather(*[request(port, get(path), timeout=SCENARIO_SECONDS)
                                 for path in paths])
    return (f"statuses {sorted(set(s for s, _ in got))} "
            f"in {(time.perf_counter() - t) * 1000:.0f} ms")


async def csv_unit(port, stop):
    # A 250 kB CSV body whose header unit is 100,000 factors (it was copied into every cell).
    unit = "*".join(["m"] * 100_000)
    rows = "".join(f"{i * 1e-3},{(i % 50) / 50}\n" for i in range(2000))
    data = f"time [s],value [{unit}]\n{rows}".encode()
    raw = (f"POST /v1/identify HTTP/1.1\r\nHost: x\r\nConnection: close\r\n"
           f"Content-Type: text/csv\r\nContent-Length: {len(data)}\r\n\r\n").encode() + data
    t = time.perf_counter()
    got = await asyncio.gather(*[request(port, raw, timeout=SCENARIO_SECONDS) for _ in range(4)])
    return (f"statuses {sorted(set(s for s, _ in got))} "
            f"in {(time.perf_counter() - t) * 1000:.0f} ms")


async def record_uploads(port, stop):
    # Eight million-sample records (20 MB of JSON each) posted at once to the route whose body
    # limit is 48 MiB: a body that large is read only inside a heavy slot, so two are read and
    # answered, the others refused (503) before a byte of theirs is held.
    values = ",".join(f"{((i * 7919) % 1000) / 1000 - 0.5:.15f}" for i in range(1_000_000))
    data = ('{"record": {"sample_rate": 20000, "values": [' + values + ']}, "unit": "g"}').encode()
    head = (f"POST /v1/spectral-density HTTP/1.1\r\nHost: x\r\nConnection: close\r\n"
            f"Content-Type: application/json\r\nContent-Length: {len(data)}\r\n\r\n").encode()

    async def one():
        # The head first: a refusal arrives before the body is sent; else the body follows.
        try:
            r, w = await asyncio.wait_for(asyncio.open_connection(HOST, port), 10)
            w.write(head)
            await w.drain()
            try:
                early = await asyncio.wait_for(r.read(64), 0.5)
            except asyncio.TimeoutError:
                early = b""
            if not early:
                w.write(data)
                await w.drain()
                early = await asyncio.wait_for(r.read(64), 60)
            w.close()
            parts = early.split(b" ")
            return int(parts[1]) if len(parts) > 1 and parts[1].isdigit() else 0
        except (OSError, asyncio.TimeoutError, ValueError):
            return 0

    t = time.perf_counter()
    statuses = sorted(await asyncio.gather(*[one() for _ in range(8)]))
    return (f"{len(data) / 1e6:.0f} MB each: statuses {statuses} "
            f"in {(time.perf_counter() - t) * 1000:.0f} ms")


def examples(port):
    with socket.create_connection((HOST, port), timeout=5) as s:
        s.sendall(get("/openapi.json"))
        data = b""
        while chunk := s.recv(65536):
            data += chunk
    spec = json.loads(data.split(b"\r\n\r\n", 1)[1])
    out = []
    for path, item in spec["paths"].items():
        ref = item.get("post", {}).get("requestBody", {}).get("content", {}).get(
            "application/json", {}).get("schema", {}).get("$ref", "")
        example = spec["components"]["schemas"].get(ref.rsplit("/", 1)[-1], {}).get("example")
        if path.startswith("/v1/") and path != "/v1/batch" and isinstance(example, dict):
            out.append((path, example))
    return out


def numeric_paths(value, path=()):
    if isinstance(value, bool):
        return
    if isinstance(value, (int, float)):
        yield path
    elif isinstance(value, dict):
        for k, v in value.items():
            yield from numeric_paths(v, path + (k,))
    elif isinstance(value, list):
        for i, v in enumerate(value):
            yield from numeric_paths(v, path + (i,))


async def extreme_values(port, stop):
    # Every analysis's example with each numeric field at each extreme, 8 at a time.
    import copy
    extremes = [5e-324, 1e-300, 1e-160, 1e160, 1e300, 1.7e308, -1e300]
    bodies = []
    for path, example in examples(port):
        for field in numeric_paths(example):
            for x in extremes:
                body = copy.deepcopy(example)
                at = body
                for k in field[:-1]:
                    at = at[k]
                at[field[-1]] = x
                bodies.append((path, body))
    statuses, slowest = {}, 0.0
    for i in range(0, len(bodies), 8):
        t = time.perf_counter()
        got = await asyncio.gather(*[request(port, post(p, b), timeout=SCENARIO_SECONDS)
                                     for p, b in bodies[i:i + 8]])
        slowest = max(slowest, time.perf_counter() - t)
        for s, _ in got:
            statuses[s] = statuses.get(s, 0) + 1
    return (f"{len(bodies)} requests: "
            + ", ".join(f"{n} × {s}" for s, n in sorted(statuses.items()))
            + f"; slowest group of 8 {slowest * 1000:.0f} ms")


DRAIN_FLAGS = os.environ.get(
    "DRAIN_FLAGS", "--drain-timeout-secs 2 --body-read-timeout-secs 600").split()

SCENARIOS = [
    ("deep query key (20 GETs)", deep_query),
    ("16 tiny CPU bombs (mass 1e300)", cpu_bomb),
    ("4 batches of 100 x 190,000 points", batch_amplification),
    ("2 clients never reading 1M points", never_read),
    ("15,000 half-sent requests", half_sent),
    ("2,000 heads of 400 KB", large_heads),
    ("32 concurrent 100,000-point sweeps", sweeps),
    ("3,000 invented methods", methods),
    ("16 shock spectra that hung a worker", srs_hang),
    ("4 CSV bodies with a 100,000-factor unit", csv_unit),
    ("every example's numbers at the extremes", extreme_values),
    ("10 GB declared body; trickled body", big_declared_and_trickle),
    ("8 million-sample records at once (20 MB each)", record_uploads),
]


async def measure(port, pid, abuse):
    stop, samples = asyncio.Event(), []
    with Rss(pid) as rss:
        probe = asyncio.create_task(health_probe(port, stop, samples))
        note = ""
        if abuse:
            try:
                note = await asyncio.wait_for(abuse(port, stop), SCENARIO_SECONDS + 25)
            except asyncio.TimeoutError:
                note = "abuse did not finish in time"
        else:
            await asyncio.sleep(2)
        await asyncio.sleep(0.5)
        stop.set()
        await probe
    p50 = statistics.median(samples) if samples else float("nan")
    p99 = sorted(samples)[int(0.99 * (len(samples) - 1))] if samples else float("nan")
    return p50, p99, rss.peak, note


def start(port, *flags):
    env = dict(os.environ, RUST_LOG="warn")
    proc = subprocess.Popen([BIN, "--port", str(port), *flags], env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    for _ in range(200):
        try:
            socket.create_connection((HOST, port), timeout=0.1).close()
            return proc
        except OSError:
            time.sleep(0.05)
    proc.kill()
    sys.exit("the server did not start")


async def main():
    if not os.path.exists(BIN):
        sys.exit(f"{BIN} not found: cargo build --release first")
    port = free_port()
    proc = start(port)
    try:
        idle = await measure(port, proc.pid, None)
        print(f"idle: /health p50 {idle[0]:.2f} ms, p99 {idle[1]:.2f} ms, RSS {idle[2]:.0f} MB\n")
        print("| abuse | /health p50 ms (× idle) | p99 ms | peak RSS MB (× idle) | up | what happened |")
        print("| --- | --- | --- | --- | --- | --- |")
        for name, abuse in SCENARIOS:
            p50, p99, rss, note = await measure(port, proc.pid, abuse)
            up = proc.poll() is None
            print(f"| {name} | {p50:.2f} ({p50 / idle[0]:.1f}×) | {p99:.1f} | "
                  f"{rss:.0f} ({rss / idle[2]:.1f}×) | {'yes' if up else 'NO: restarted'} "
                  f"| {note} |", flush=True)
            if not up:
                port = free_port()
                proc = start(port)
            elif abuse is not SCENARIOS[-1][1]:
                # A fresh process for the next abuse: peaks are not inherited.
                proc.kill()
                proc.wait()
                port = free_port()
                proc = start(port)
    finally:
        proc.kill()
        proc.wait()
    # SIGTERM with a slow request in flight (its body trickles): exits at the drain deadline.
    port = free_port()
    proc = start(port, *DRAIN_FLAGS)
    s = socket.create_connection((HOST, port))
    s.send(b"POST /v1/free-response HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
           b"Content-Length: 100\r\n\r\n{\"sys")
    time.sleep(0.3)
    t = time.time()
    proc.send_signal(signal.SIGTERM)
    try:
        code = proc.wait(timeout=15)
        print(f"\nSIGTERM with a slow request in flight: exited {code} after "
              f"{time.time() - t:.2f} s (drain deadline 2 s)")
    except subprocess.TimeoutExpired:
        proc.kill()
        print("\nSIGTERM with a slow request in flight: still running after 15 s")
    s.close()


if __name__ == "__main__":
    asyncio.run(main())

#!/usr/bin/env python3
"""A million-sample PSD through the socket beside scipy.signal.welch, in one run.

    psd-bench.py [SERVICE_BIN]

Starts the service (RUST_LOG=warn) on a free loopback port and times, five times each and
alternately, a 1,000,000-sample record posted as JSON and as CSV to /v1/spectral-density, and
scipy's welch on the same record (as a numpy array, and after parsing the same JSON), with the
same segment length. Prints the median and the minimum of each (BENCHMARKS.md).
"""
import json, time, sys, urllib.request
import service
import numpy as np
from scipy import signal
binary = sys.argv[1] if len(sys.argv) > 1 else "target/release/vibration-api"
srv, base = service.start(binary, env={"RUST_LOG": "warn"})
rng = np.random.default_rng(1)
x = np.sin(2*np.pi*1234.5*np.arange(1_000_000)/20000.0) + rng.normal(0, 0.3, 1_000_000)
body = json.dumps({"record": {"sample_rate": 20000, "values": x.tolist()}, "unit": "g"}).encode()
csv = ("acceleration [g]\n" + "\n".join(repr(float(v)) for v in x)).encode()
def post(data, ct, q=""):
    req = urllib.request.Request(f"{base}/v1/spectral-density{q}", data=data, headers={"Content-Type": ct})
    t = time.perf_counter(); r = urllib.request.urlopen(req, timeout=60).read(); return time.perf_counter() - t, len(r)
res = {"json": [], "csv": [], "scipy": [], "scipy_parse": []}
for _ in range(5):
    res["json"].append(post(body, "application/json")[0])
    res["csv"].append(post(csv, "text/csv", "?record.sample_rate=20000")[0])
    t = time.perf_counter(); signal.welch(x, 20000.0, nperseg=131072); res["scipy"].append(time.perf_counter() - t)
    t = time.perf_counter(); y = np.array(json.loads(body)["record"]["values"]); signal.welch(y, 20000.0, nperseg=131072); res["scipy_parse"].append(time.perf_counter() - t)
srv.terminate()
print(f"body {len(body)/1e6:.1f} MB JSON, {len(csv)/1e6:.1f} MB CSV")
for k, v in res.items():
    print(f"{k:12s} median {np.median(v)*1000:7.1f} ms  min {min(v)*1000:7.1f} ms")

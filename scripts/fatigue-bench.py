#!/usr/bin/env python3
"""Fatigue through the socket beside FLife and pyyeti on the same inputs, in one run.

    fatigue-bench.py [SERVICE_BIN]

Starts the service (RUST_LOG=warn) on a free loopback port and times, five times each and
alternately:

- the five spectral methods on a 10,000-point stress PSD: /v1/fatigue-damage, and FLife 2.3
  (SpectralData from the PSD, then Narrowband, WirschingLight, TovoBenasciutti, Dirlik,
  ZhaoBaker);
- the FDS of a 100,000-sample base-acceleration record (10 kHz) at 92 oscillators (1/12
  octave from 10 Hz to 2 kHz, Q = 10): /v1/damage-spectrum, and pyyeti 1.4.7's fdepsd on the
  same record and frequencies (pseudo-velocity damage, 300 amplitude bins, no filtering: its
  own definition, not the same numbers; the work of a peer on the same question).

Prints the median and the minimum of each (BENCHMARKS.md).
"""

import json
import pathlib
import sys
import time
import urllib.request

import service

import numpy as np
import FLife
from pyyeti import fdepsd


def main(binary):
    srv, base = service.start(binary, env={"RUST_LOG": "warn"})

    def post(path, body):
        req = urllib.request.Request(base + path, data=body, headers={"Content-Type": "application/json"})
        t = time.perf_counter()
        urllib.request.urlopen(req, timeout=120).read()
        return time.perf_counter() - t

    f = np.arange(10_000) * 0.2
    g = 1.0 * (np.exp(-((f - 50) / 5) ** 2) + 0.2 * np.exp(-((f - 600) / 40) ** 2))  # MPa²/Hz
    g[g < 1e-60] = 0.0  # the tails below the service's computable range (1e-100 in SI) are 0
    psd_body = json.dumps({"sn_curve": {"exponent": 5, "reference_stress": "200 MPa", "reference_cycles": 1e6},
                           "psd": {"frequencies": f.tolist(), "values": (g * 1e12).tolist()},
                           "duration": 3600}).encode()
    C, k = 1e6 * 200.0**5, 5.0
    rng = np.random.default_rng(1)
    n, sr = 100_000, 10_000.0
    x = rng.uniform(-0.5, 0.5, n)
    times = np.arange(n) / sr
    freqs = 10.0 * 2 ** (np.arange(92) / 12)
    rec_body = json.dumps({"record": {"times": times.tolist(), "accelerations": x.tolist()},
                           "fatigue_exponent": 5, "q_factor": 10,
                           "natural_frequencies": {"from": 10, "to": 2000, "points_per_octave": 12}}).encode()
    res = {k: [] for k in ("service five methods", "FLife five methods", "service FDS of the record", "pyyeti fdepsd")}
    for _ in range(5):
        res["service five methods"].append(post("/v1/fatigue-damage", psd_body))
        t = time.perf_counter()
        sd = FLife.SpectralData(input={"PSD": g, "f": f})
        for m in (FLife.Narrowband, FLife.WirschingLight, FLife.TovoBenasciutti, FLife.Dirlik, FLife.ZhaoBaker):
            m(sd).get_life(C, k)
        res["FLife five methods"].append(time.perf_counter() - t)
        res["service FDS of the record"].append(post("/v1/damage-spectrum", rec_body))
        t = time.perf_counter()
        fdepsd.fdepsd(x, sr, freqs, 10.0, resp="pvelo", hpfilter=None, winends=None, parallel="no")
        res["pyyeti fdepsd"].append(time.perf_counter() - t)
    srv.terminate()
    for name, v in res.items():
        print(f"{name:28s} median {np.median(v) * 1000:9.2f} ms  min {min(v) * 1000:9.2f} ms")


if __name__ == "__main__":
    root = pathlib.Path(__file__).resolve().parent.parent
    main(sys.argv[1] if len(sys.argv) > 1 else str(root / "target/release/vibration-api"))

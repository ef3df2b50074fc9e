#!/usr/bin/env python3
"""The service's spectral density against scipy.signal.welch, through its socket.

    welch-check.py [SERVICE_BIN]

Starts the service on a free loopback port and posts records (tones, a trend, noise; odd and
even lengths) for every window and detrend, odd and even segment lengths and overlaps 0, 0.5
and 0.75. Each answer's density must equal scipy's `welch(values, fs, window, nperseg,
noverlap=floor(overlap*nperseg), detrend, scaling="density")` to 1e-12 of its largest value,
bin for bin, with the same frequencies; the confidence factors must equal
ν/chi2.ppf(0.95, ν) and ν/chi2.ppf(0.05, ν) to 1e-12; the rms of the rectangular window
without overlap and detrend must equal the record's (Parseval) to 1e-12; the band levels must
equal an independent computation (numpy, the bins as rectangles) to 1e-12; and the CSV body
and the times must give the same answer as the JSON with a sample rate.
"""

import json
import math
import pathlib
import sys
import urllib.error
import urllib.request

import service

import numpy as np
from scipy import signal, stats

WINDOWS = {"hann": "hann", "hamming": "hamming", "blackman": "blackman", "rectangular": "boxcar", "flattop": "flattop"}
DETRENDS = {"constant": "constant", "linear": "linear", "none": False}
TOLERANCE = 1e-12


def record(n, fs, seed):
    rng = np.random.default_rng(seed)
    t = np.arange(n) / fs
    return 0.4 * np.sin(2 * np.pi * 0.11 * fs * t) + 0.1 * np.cos(2 * np.pi * 0.31 * fs * t) + 0.3 * t + 0.05 + rng.normal(0, 0.2, n)


def post(base, body, query="", content_type="application/json"):
    data = body.encode() if isinstance(body, str) else json.dumps(body).encode()
    req = urllib.request.Request(f"{base}/v1/spectral-density{query}", data=data, headers={"Content-Type": content_type})
    try:
        with urllib.request.urlopen(req, timeout=60) as r:
            return json.load(r)
    except urllib.error.HTTPError as e:
        raise SystemExit(f"{e.code} for {query or 'a JSON body'}: {e.read().decode()[:600]}")


def bands_reference(density, df, fs, tenths):
    """Band rms from the bins as rectangles, written independently of the service."""
    half = 10 ** (tenths / 20)
    out = []
    f = np.arange(len(density)) * df
    for k in range(-200, 200):
        c = 1000 * 10 ** (tenths * k / 10)
        lo, hi = c / half, c * half
        if lo < df / 2 * (1 - 1e-9) or hi > fs / 2 * (1 + 1e-9):
            continue
        inside = np.clip(np.minimum(f + df / 2, hi) - np.maximum(f - df / 2, lo), 0, None)
        out.append((c, math.sqrt(float(np.sum(density * inside)))))
    return out


def main(binary):
    server, base = service.start(binary)
    failures, cases, worst = [], 0, 0.0
    try:
        for n, fs, seed in [(4096, 2000.0, 1), (3001, 512.0, 2)]:
            x = record(n, fs, seed)
            for window, scipy_window in WINDOWS.items():
                for detrend, scipy_detrend in DETRENDS.items():
                    for nperseg in (256, 255):
                        for overlap in (0.0, 0.5, 0.75):
                            noverlap = math.floor(overlap * nperseg)
                            body = {"record": {"sample_rate": fs, "values": x.tolist()}, "segment_points": nperseg,
                                    "overlap": overlap, "window": window, "detrend": detrend, "unit": "m/s^2"}
                            got = post(base, body)
                            f, p = signal.welch(x, fs, window=scipy_window, nperseg=nperseg, noverlap=noverlap,
                                                detrend=scipy_detrend, scaling="density")
                            name = f"n={n} {window} {detrend} N={nperseg} overlap={overlap}"
                            cases += 1
                            mine = np.array(got["psd"]["density"])
                            err = float(np.max(np.abs(mine - p)) / np.max(p))
                            worst = max(worst, err)
                            if len(mine) != len(p) or err > TOLERANCE:
                                failures.append(f"{name}: density off by {err:.3e} of the largest")
                            if np.max(np.abs(np.array(got["psd"]["frequency_hz"]) - f)) > 1e-12 * fs:
                                failures.append(f"{name}: frequencies differ")
                            nu = got["degrees_of_freedom"]
                            lower, upper = nu / stats.chi2.ppf(0.95, nu), nu / stats.chi2.ppf(0.05, nu)
                            c = got["confidence_90"]
                            if abs(c["lower"] - lower) > TOLERANCE * lower or abs(c["upper"] - upper) > TOLERANCE * upper:
                                failures.append(f"{name}: confidence {c} against {lower}, {upper}")
        # Parseval: rectangular, no overlap, no detrend, segments that cover the record.
        x = record(4096, 1000.0, 3)
        got = post(base, {"record": {"sample_rate": 1000, "values": x.tolist()}, "segment_points": 512, "overlap": 0,
                          "window": "rectangular", "detrend": "none"})
        rms = math.sqrt(float(np.mean(x * x)))
        cases += 1
        if abs(got["rms_from_psd"] - rms) > TOLERANCE * rms or abs(got["rms"] - rms) > TOLERANCE * rms:
            failures.append(f"Parseval: rms_from_psd {got['rms_from_psd']}, rms {got['rms']}, record {rms}")
        # Bands, in g: the density in g²/Hz, levels in g and in m/s².
        for kind, tenths in (("third_octave", 1), ("octave", 3)):
            got = post(base, {"record": {"sample_rate": 1000, "values": x.tolist()}, "unit": "g", "bands": kind})
            want = bands_reference(np.array(got["psd"]["density_in_unit"]), got["resolution_hz"], 1000.0, tenths)
            b = got["bands"]
            cases += 1
            if [round(c, 9) for c, _ in want] != [round(c, 9) for c in b["center_hz"]]:
                failures.append(f"{kind}: centres {b['center_hz']} against {[c for c, _ in want]}")
            else:
                for (c, r), mine, si in zip(want, b["rms_in_unit"], b["rms"]):
                    if abs(mine - r) > TOLERANCE * r or abs(si - r * 9.80665) > TOLERANCE * si:
                        failures.append(f"{kind}: band {c} Hz rms {mine} against {r}")
            f, p = signal.welch(x, 1000.0, nperseg=got["segment_points"])
            if np.max(np.abs(np.array(got["psd"]["density_in_unit"]) - p)) > TOLERANCE * np.max(p):
                failures.append(f"{kind}: the default options are not scipy's defaults with nperseg")
        # The same record as times, and as CSV with the unit in the header.
        x = record(1000, 250.0, 4)
        t = np.arange(1000) / 250.0
        a = post(base, {"record": {"sample_rate": 250, "values": x.tolist()}, "unit": "g"})
        b = post(base, {"record": {"times": t.tolist(), "values": x.tolist()}, "unit": "g"})
        csv = "time [s],acceleration [g]\n" + "\n".join(f"{float(ti)!r},{float(xi)!r}" for ti, xi in zip(t, x))
        c = post(base, csv, content_type="text/csv")
        cases += 3
        for name, other in (("times", b), ("csv", c)):
            err = np.max(np.abs(np.array(other["psd"]["density"]) - np.array(a["psd"]["density"]))) / np.max(a["psd"]["density"])
            if err > TOLERANCE or other["unit"] != "g":
                failures.append(f"{name}: differs from the sample-rate answer by {err:.3e}")
        print(f"spectral-density against scipy {__import__('scipy').__version__}: {cases} cases, "
              f"largest difference {worst:.2e} of the largest value (tolerance {TOLERANCE})")
        if failures:
            print("\n".join(failures))
            sys.exit(1)
    finally:
        server.terminate()
        server.wait()


if __name__ == "__main__":
    root = pathlib.Path(__file__).resolve().parent.parent
    main(sys.argv[1] if len(sys.argv) > 1 else str(root / "target/release/vibration-api"))
